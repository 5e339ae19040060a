#include "analysis/lift_fit.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/rng.hpp"

namespace sedonset {

namespace {

struct ReSet {
  LiftPoint zero;
  std::vector<LiftPoint> lifted;
};

/// Σ λ y and Σ λ² of one Re*, with each Θc given by pick().
template <class Pick>
void accumulate(const ReSet& s, Pick pick, double& sxy, double& sxx) {
  const double inv0 = 1.0 / pick(s.zero);
  for (const LiftPoint& p : s.lifted) {
    const double y = 1.0 / pick(p) - inv0;
    sxy += p.lambda * y;
    sxx += p.lambda * p.lambda;
  }
}

}  // namespace

LiftFit fit_lift(const std::vector<LiftPoint>& points, int bootstrap, std::uint64_t seed) {
  std::map<double, ReSet> by_re;
  std::map<double, bool> has_zero;
  for (const LiftPoint& p : points)
    if (p.lambda == 0.0 && p.theta_c > 0) by_re[p.re_star].zero = p, has_zero[p.re_star] = true;
  for (const LiftPoint& p : points)
    if (p.lambda > 0.0 && p.theta_c > 0 && has_zero.count(p.re_star)) by_re[p.re_star].lifted.push_back(p);
  std::vector<ReSet> sets;
  LiftFit f;
  for (auto& [re, s] : by_re)
    if (has_zero.count(re) && !s.lifted.empty()) {
      f.points += static_cast<int>(s.lifted.size());
      sets.push_back(s);
    }
  f.re_values = static_cast<int>(sets.size());
  if (sets.empty()) return f;
  double sxy = 0.0, sxx = 0.0;
  for (const ReSet& s : sets)
    accumulate(
        s, [](const LiftPoint& p) { return p.theta_c; }, sxy, sxx);
  f.c = sxy / sxx;
  f.ok = std::isfinite(f.c);

  Rng rng(seed);
  std::vector<double> cs;
  for (int b = 0; b < bootstrap; ++b) {
    double bxy = 0.0, bxx = 0.0;
    for (std::size_t k = 0; k < sets.size(); ++k) {
      const ReSet& s = sets[rng.below(sets.size())];
      accumulate(
          s,
          [&](const LiftPoint& p) {
            const double lo = p.lo > 0 ? p.lo : p.theta_c, hi = p.hi > 0 ? p.hi : p.theta_c;
            return lo + (hi - lo) * rng.uniform();
          },
          bxy, bxx);
    }
    cs.push_back(bxy / bxx);
  }
  std::sort(cs.begin(), cs.end());
  if (!cs.empty()) {
    f.c_lo = cs[static_cast<std::size_t>(0.025 * static_cast<double>(cs.size() - 1))];
    f.c_hi = cs[static_cast<std::size_t>(std::ceil(0.975 * static_cast<double>(cs.size() - 1)))];
  } else {
    f.c_lo = f.c_hi = f.c;
  }
  return f;
}

}  // namespace sedonset
