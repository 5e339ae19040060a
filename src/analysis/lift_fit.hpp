// The lift analysis of MODEL.md §8: Θc(Re*, λ) = Θc(Re*, 0) / (1 + c Θc(Re*, 0) λ), one
// constant c for every Re* and λ = F_l/F_d. In 1/Θc the law is linear,
// 1/Θc(λ) − 1/Θc(0) = c λ, so c is the least-squares slope through the origin of those
// differences against λ. Its interval: bootstrap over the Re* values (resampled with
// replacement), with each Θc drawn uniformly inside its bisection bracket — the bracket
// is all a threshold search knows about where Θc lies.
#pragma once

#include <cstdint>
#include <vector>

namespace sedonset {

struct LiftPoint {
  double re_star = 0.0;
  double lambda = 0.0;
  double theta_c = 0.0;
  double lo = 0.0, hi = 0.0;  ///< bracket (lo = hi = theta_c if none)
};

struct LiftFit {
  bool ok = false;
  double c = 0.0, c_lo = 0.0, c_hi = 0.0;  ///< estimate and 95 % interval
  int re_values = 0;                       ///< Re* values with λ = 0 and some λ > 0
  int points = 0;                          ///< (Re*, λ > 0) pairs used
};

inline double lift_model(double theta_c0, double c, double lambda) { return theta_c0 / (1.0 + c * theta_c0 * lambda); }

/// Fits c; points without a λ = 0 partner at their Re* are ignored.
LiftFit fit_lift(const std::vector<LiftPoint>& points, int bootstrap, std::uint64_t seed);

}  // namespace sedonset
