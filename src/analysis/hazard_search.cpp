#include "analysis/hazard_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace sedonset {

std::string to_string(HazardEnd e) {
  switch (e) {
    case HazardEnd::kRunning:
      return "running";
    case HazardEnd::kTarget:
      return "fitted";
    case HazardEnd::kBisection:
      return "bracketed";
    case HazardEnd::kLimit:
      return "unconverged";
    case HazardEnd::kBelowRange:
      return "below_range";
    case HazardEnd::kAboveRange:
      return "above_range";
  }
  return "?";
}

HazardSearch::HazardSearch(const HazardSearchSettings& s, std::function<double(double)> cap)
    : s_(s), cap_(std::move(cap)), bisect_([&] {
        SearchSettings b = s.search;
        b.fit_levels = 0;
        return b;
      }()) {}

SearchState HazardSearch::state() const {
  if (lo_ > 0.0 && hi_ > 0.0) return SearchState::kBracketed;
  if (end_ == HazardEnd::kBelowRange) return SearchState::kBelowRange;
  if (end_ == HazardEnd::kAboveRange) return SearchState::kAboveRange;
  return SearchState::kRunning;
}

double HazardSearch::theta_c() const {
  if (usable_) return est_.theta;
  if (lo_ > 0.0 && hi_ > 0.0) return std::sqrt(lo_ * hi_);
  return lo_ > 0.0 ? lo_ : hi_;
}

int HazardSearch::levels_left() const {
  if (done()) return 0;
  const int room = std::max(1, s_.max_levels - levels());
  if (bisecting_ && !usable_) return std::min(room, bisect_.levels_left() + 1);
  if (!usable_ || !(est_.theta > 0.0)) return 1;
  // The variance falls about as 1/levels: levels × (width/target)² in all.
  const double ratio = 2.0 * est_.se / est_.theta / s_.search.tol;
  const int n = static_cast<int>(std::ceil(levels() * (ratio * ratio - 1.0)));
  return std::clamp(n, 1, room);
}

void HazardSearch::refit() {
  usable_ = false;
  est_ = {NAN, NAN};
  if (!(lo_ > 0.0 && hi_ > 0.0)) return;  // no fit before the bracket exists
  // The law is local in Θ: when the levels within the range reject it, the levels within
  // half the range may not.
  for (double range : {s_.range, 0.5 * s_.range})
    if (refit(range)) return;
}

bool HazardSearch::refit(double range) {
  double centre = std::sqrt(lo_ * hi_);
  const double reach = std::log1p(range);
  for (int pass = 0; pass < 4; ++pass) {
    std::vector<ArrestObservation> obs;
    double lowest = std::numeric_limits<double>::infinity(), highest = 0.0;
    for (const Level& l : levels_)
      if (std::abs(std::log(l.theta / centre)) <= reach + 1e-12) {
        obs.insert(obs.end(), l.obs.begin(), l.obs.end());
        lowest = std::min(lowest, l.theta), highest = std::max(highest, l.theta);
      }
    fit_ = obs.empty() ? ArrestHazardFit{} : fit_arrest_hazard(obs, s_.delay);
    if (!fit_.ok || fit_.rejected || !(fit_.b < 0.0)) return false;
    // Θc(T): at the given T, or at the run length at Θc(T) itself (a fixed point).
    ThetaAtTime e{NAN, NAN};
    double T = s_.time;
    if (T > 0.0) {
      e = theta_at_time(fit_, T);
    } else {
      double theta = centre;
      for (int i = 0; i < 20; ++i) {
        T = cap_(theta);
        e = theta_at_time(fit_, T);
        if (!(e.theta > 0.0) || std::abs(e.theta / theta - 1.0) < 1e-10) break;
        theta = e.theta;
      }
    }
    if (!(e.theta > 0.0) || !std::isfinite(e.se)) return false;
    if (std::abs(std::log(e.theta / centre)) > 0.1 * reach && pass < 3) {  // re-centre the fit's levels on it
      centre = e.theta;
      continue;
    }
    // No extrapolation in Θ: the estimate lies among the levels it was fitted to.
    if (e.theta < lowest || e.theta > highest || e.theta < s_.search.theta_min || e.theta > s_.search.theta_max)
      return false;
    usable_ = true;
    est_ = e;
    time_ = T;
    range_ = range;
    return true;
  }
  return false;
}

void HazardSearch::report(double theta, bool mobile, const std::vector<ArrestObservation>& obs) {
  auto it = std::find(pending_.begin(), pending_.end(), theta);
  if (it == pending_.end()) return;  // not asked for (or reported twice): ignored
  pending_.erase(it);
  levels_.push_back({theta, mobile, obs});
  if (bisecting_) bisect_.report(theta, mobile);
  std::vector<std::pair<double, bool>> verdicts;  // the bracket, as ThresholdSearch keeps it
  for (const Level& l : levels_) verdicts.emplace_back(l.theta, l.mobile);
  bracket_of(verdicts, lo_, hi_);
  if (pending_.empty()) refit();
}

double HazardSearch::expected_run(double theta) const {
  const double cap = cap_(theta), tau = cap - s_.delay;
  if (!(tau > 0.0)) return cap;
  const double lam = std::exp(fit_.A + fit_.b * theta), k = fit_.k;
  // t_d + ∫_0^τ exp(−(λt)^k) dt, Simpson's rule on 256 intervals.
  const int n = 256;
  const double h = tau / n;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += w * std::exp(-std::pow(lam * i * h, k));
  }
  return s_.delay + sum * h / 3.0;
}

double HazardSearch::design_level() const {
  const double theta_c = est_.theta, b = fit_.b, k = fit_.k;
  const double C00 = fit_.se_A * fit_.se_A, C11 = fit_.se_b * fit_.se_b, C01 = fit_.cov_Ab;
  const double g0 = -1.0 / b, g1 = -theta_c / b;  // ∂Θc(T)/∂(A, b) at fixed T
  const double gC0 = C00 * g0 + C01 * g1, gC1 = C01 * g0 + C11 * g1;
  const double reach = std::log1p(range_);
  std::vector<double> cand = s_.candidates;
  if (cand.empty())
    for (int i = 0; i < s_.grid; ++i) cand.push_back(theta_c * std::exp(reach * (2.0 * i / (s_.grid - 1) - 1.0)));
  auto used = [&](double t) {
    return std::any_of(levels_.begin(), levels_.end(),
                       [&](const Level& l) { return std::abs(l.theta / t - 1.0) < 1e-3; });
  };
  double best = 0.0, best_score = 0.0;
  for (double t : cand) {
    if (!(t >= s_.search.theta_min && t <= s_.search.theta_max) || used(t)) continue;
    if (std::abs(std::log(t / theta_c)) > reach + 1e-12) continue;
    const double tau = cap_(t) - s_.delay;
    if (!(tau > 0.0)) continue;
    const double lam = std::exp(fit_.A + b * t);
    const double p = -std::expm1(-std::pow(lam * tau, k));  // P(arrest before the cap)
    // Only where the law is measured, not extrapolated: levels whose beds arrest by their
    // cap with a chance between p_min and p_max. Further below Θc every bed stops in the
    // settling transient, a process the creeping beds' hazard does not describe (such
    // levels get the form rejected); further above, no bed arrests.
    if (p < s_.p_min || p > s_.p_max) continue;
    const double w = s_.members * k * k * p;
    const double gCx = gC0 + gC1 * t, xCx = C00 + 2.0 * C01 * t + C11 * t * t;
    const double gain = gCx * gCx * w / (1.0 + w * xCx);
    const double score = gain / (s_.members * expected_run(t));
    if (score > best_score) best = t, best_score = score;
  }
  return best;
}

double HazardSearch::bisection_level() {
  auto seen = [&](double t) {
    return std::any_of(levels_.begin(), levels_.end(),
                       [&](const Level& l) { return std::abs(l.theta / t - 1.0) < 1e-9; });
  };
  if (lo_ > 0.0 && hi_ > 0.0) {
    double m = std::sqrt(lo_ * hi_);
    if (!s_.candidates.empty()) {  // a replay: the unused recorded level nearest the middle, inside the bracket
      double best = 0.0;
      for (double t : s_.candidates)
        if (t > lo_ && t < hi_ && !seen(t) && (best == 0.0 || std::abs(std::log(t / m)) < std::abs(std::log(best / m))))
          best = t;
      m = best;
    }
    if (hi_ / lo_ - 1.0 > s_.search.tol && m > 0.0 && !seen(m)) return m;
    end_ = HazardEnd::kBisection;
    return 0.0;
  }
  // One-sided (noisy verdicts can undo a bracket): extend it as ThresholdSearch does.
  if (lo_ == 0.0) {
    const double t = hi_ / s_.search.expand;
    if (t >= s_.search.theta_min) return t;
    end_ = HazardEnd::kBelowRange;
  } else {
    const double t = lo_ * s_.search.expand;
    if (t <= s_.search.theta_max) return t;
    end_ = HazardEnd::kAboveRange;
  }
  return 0.0;
}

std::vector<double> HazardSearch::next() {
  if (!pending_.empty() || done()) return {};
  std::vector<double> out;
  if (bisecting_ && !usable_) {
    out = bisect_.next();
    if (out.empty() && bisect_.done()) {
      end_ = bisect_.state() == SearchState::kBelowRange   ? HazardEnd::kBelowRange
             : bisect_.state() == SearchState::kAboveRange ? HazardEnd::kAboveRange
                                                           : HazardEnd::kBisection;
    }
    choice_ = "bisection";
    pending_ = out;
    return out;
  }
  bisecting_ = false;
  if (usable_ && 2.0 * est_.se / est_.theta <= s_.search.tol) {
    end_ = HazardEnd::kTarget;
    return {};
  }
  if (levels() >= s_.max_levels) {
    end_ = HazardEnd::kLimit;
    return {};
  }
  double t = 0.0;
  if (usable_) {
    t = design_level();
    choice_ = "design";
    if (!(t > 0.0)) {  // every candidate used (a replay's recorded levels): the target is out of reach
      end_ = HazardEnd::kLimit;
      return {};
    }
  } else {  // the fit stopped being usable: bisect the bracket
    t = bisection_level();
    choice_ = "bisection";
  }
  if (t > 0.0) out = {t};
  pending_ = out;
  return out;
}

}  // namespace sedonset
