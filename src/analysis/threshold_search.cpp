#include "analysis/threshold_search.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace sedonset {

std::vector<std::string> validate(const SearchSettings& s) {
  std::vector<std::string> e;
  auto positive = [&](const char* key, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) e.push_back(fmt::format("{} = {:g}: must be in (0, ∞)", key, v));
  };
  positive("study.theta_lo", s.theta_lo);
  positive("study.theta_hi", s.theta_hi);
  positive("study.theta_min", s.theta_min);
  positive("study.theta_max", s.theta_max);
  if (!(s.tol >= 1e-3 && s.tol <= 1.0)) e.push_back(fmt::format("study.tol = {:g}: must be in [0.001, 1]", s.tol));
  if (!(s.expand > 1.0)) e.push_back(fmt::format("expand = {:g}: must be > 1", s.expand));
  if (s.fit_levels < 0 || s.fit_levels > 20)
    e.push_back(fmt::format("study.fit_levels = {}: must be in [0, 20]", s.fit_levels));
  if (e.empty() && !(s.theta_lo < s.theta_hi))
    e.push_back(fmt::format("study.theta_lo = {:g}: must be below study.theta_hi = {:g}", s.theta_lo, s.theta_hi));
  if (e.empty() && !(s.theta_min <= s.theta_lo && s.theta_hi <= s.theta_max))
    e.push_back(
        fmt::format("study.theta_min = {:g}, study.theta_max = {:g}: must enclose [theta_lo, theta_hi] = [{:g}, {:g}]",
                    s.theta_min, s.theta_max, s.theta_lo, s.theta_hi));
  return e;
}

std::string to_string(SearchState s) {
  switch (s) {
    case SearchState::kRunning:
      return "running";
    case SearchState::kBracketed:
      return "bracketed";
    case SearchState::kBelowRange:
      return "below_range";
    case SearchState::kAboveRange:
      return "above_range";
  }
  return "?";
}

ThresholdSearch::ThresholdSearch(const SearchSettings& s) : s_(s) {}

double ThresholdSearch::theta_c() const {
  if (lo_ > 0.0 && hi_ > 0.0) return std::sqrt(lo_ * hi_);
  return lo_ > 0.0 ? lo_ : hi_;
}

int ThresholdSearch::levels_left() const {
  if (done()) return 0;
  int extra = 2 * s_.fit_levels;
  if (state_ != SearchState::kRunning) return fit_done_ ? 0 : extra;
  // Bisection steps from the current (or guessed) bracket down to tol.
  const double lo = lo_ > 0.0 ? lo_ : s_.theta_lo, hi = hi_ > 0.0 ? hi_ : s_.theta_hi;
  const double steps = std::log2(std::log(hi / lo) / std::log1p(s_.tol));
  return std::max(0, static_cast<int>(std::ceil(steps))) + (lo_ > 0.0 ? 0 : 1) + (hi_ > 0.0 ? 0 : 1) + extra;
}

std::vector<double> ThresholdSearch::next() {
  if (!pending_.empty() || done()) return {};
  std::vector<double> out;
  if (!started_) {
    started_ = true;
    out = {s_.theta_lo, s_.theta_hi};  // both ends at once: twice the parallel work
  } else if (state_ == SearchState::kRunning) {
    if (lo_ == 0.0) {
      const double t = hi_ / s_.expand;
      if (t < s_.theta_min) {
        state_ = SearchState::kBelowRange;
      } else {
        out = {t};
      }
    } else if (hi_ == 0.0) {
      const double t = lo_ * s_.expand;
      if (t > s_.theta_max) {
        state_ = SearchState::kAboveRange;
      } else {
        out = {t};
      }
    } else if (hi_ / lo_ - 1.0 > s_.tol) {
      out = {std::sqrt(lo_ * hi_)};
    } else {
      state_ = SearchState::kBracketed;
    }
  }
  if (out.empty() && state_ != SearchState::kRunning && !fit_done_) {
    fit_done_ = true;
    // Extra levels on both sides, spaced by 1 + 2 tol, for the two fits of MODEL.md §8.
    const double r = 1.0 + 2.0 * std::max(s_.tol, 0.025);
    auto seen = [&](double t) {
      return std::any_of(verdicts_.begin(), verdicts_.end(),
                         [&](const Verdict& v) { return std::abs(v.theta / t - 1.0) < 1e-9; });
    };
    for (int k = 1; k <= s_.fit_levels; ++k) {
      if (lo_ > 0.0 && lo_ * std::pow(r, -k) >= s_.theta_min && !seen(lo_ * std::pow(r, -k)))
        out.push_back(lo_ * std::pow(r, -k));
      if (hi_ > 0.0 && hi_ * std::pow(r, k) <= s_.theta_max && !seen(hi_ * std::pow(r, k)))
        out.push_back(hi_ * std::pow(r, k));
    }
  }
  pending_ = out;
  return out;
}

void ThresholdSearch::report(double theta, bool mobile) {
  auto it = std::find(pending_.begin(), pending_.end(), theta);
  if (it == pending_.end()) return;  // not asked for (or reported twice): ignored
  pending_.erase(it);
  verdicts_.push_back({theta, mobile});
  if (state_ == SearchState::kRunning) update_bracket();
}

void bracket_of(const std::vector<std::pair<double, bool>>& verdicts, double& lo, double& hi) {
  hi = 0.0;
  for (const auto& [theta, mobile] : verdicts)
    if (mobile && (hi == 0.0 || theta < hi)) hi = theta;
  lo = 0.0;
  for (const auto& [theta, mobile] : verdicts)
    if (!mobile && (hi == 0.0 || theta < hi) && theta > lo) lo = theta;
}

void ThresholdSearch::update_bracket() {
  std::vector<std::pair<double, bool>> v;
  for (const Verdict& x : verdicts_) v.emplace_back(x.theta, x.mobile);
  bracket_of(v, lo_, hi_);
}

}  // namespace sedonset
