// The two independent estimates of Θc of MODEL.md §8, from the levels a study evaluated:
//   flux vanishing       q̄(Θ) = A (Θ − Θc)^β           on the mobile side (Θ > Θc),
//   stopping divergence  t̄_s(Θ) = t_s0 + A (Θc − Θ)^(−γ) on the static side (Θ < Θc).
// Each level contributes the mean of its runs' values. The flux law is fitted in log q
// (the scatter between runs is multiplicative), the stopping law in t_s. The nonlinear
// parameters (Θc, and γ) are found on a profile: for fixed Θc (and γ) the rest is a
// linear least-squares problem. The uncertainty of Θc is the standard deviation over
// bootstrap resamples of the runs within each level (fixed seed: reproducible).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace sedonset {

/// One run's value at one Θ level.
struct LevelValue {
  double theta;
  double value;
};

struct PowerFit {
  bool ok = false;
  std::string why;  ///< why there is no fit (too few levels, best Θc at the edge, …)
  double theta_c = 0.0, theta_c_err = 0.0;
  double exponent = 0.0;   ///< β (flux) or γ (stopping time)
  double amplitude = 0.0;  ///< A
  double offset = 0.0;     ///< t_s0 (stopping time only)
  int levels = 0;
};

/// q̄ = A (Θ − Θc)^β; needs ≥ 4 levels with q > 0. Θc is searched in (0, min Θ).
PowerFit fit_flux_vanishing(const std::vector<LevelValue>& runs, int bootstrap = 200, std::uint64_t seed = 1);

/// t̄_s = t_s0 + A (Θc − Θ)^(−γ); needs ≥ 5 levels. Θc is searched in (max Θ, 2 max Θ),
/// γ in [0.1, 10].
PowerFit fit_stopping_divergence(const std::vector<LevelValue>& runs, int bootstrap = 200, std::uint64_t seed = 2);

}  // namespace sedonset
