// The arrest hazard of a threshold study's beds (MODEL.md §8, SPEC §13): near Θc a bed
// creeps and then stops by an abrupt arrest, at a rate that depends on Θ. Every member of
// every level is one observation: stopped at t_s, or still moving at its cap (censored).
// The law fitted to all of them at once is a Weibull in the time at risk τ = t − t_d
// (after a settling delay t_d during which no bed is counted at risk), with one shape k
// and its rate log-linear in Θ:
//   S(τ | Θ) = exp(−(λ(Θ) τ)^k),  λ(Θ) = exp(A + b Θ).
// At fixed k the likelihood in (k A, k b) is a Poisson regression with exposures τ^k
// (concave: Newton's method), and k is profiled out by golden section on ln k. The test
// of the form is the deviance against one rate per level (same k), χ² with levels − 2
// degrees of freedom. Θc(T), the Θ at which half of the beds still move after an
// observation time T, solves (λ(Θ) (T − t_d))^k = ln 2.
#pragma once

#include <string>
#include <vector>

namespace sedonset {

/// One member of one level: its Θ, and the time it stopped (arrested) or was last seen
/// moving (its cap; censored), in t0 from the start of its run.
struct ArrestObservation {
  double theta = 0.0;
  double time = 0.0;
  bool arrested = false;
};

struct ArrestHazardFit {
  bool ok = false;
  std::string why;                   ///< when not ok: why the hazard cannot be fitted (say so, do not extrapolate)
  double A = 0.0, b = 0.0, k = 1.0;  ///< λ(Θ) = exp(A + b Θ) in 1/t0; shape k
  double se_A = 0.0, se_b = 0.0, se_k = 0.0;
  double cov_Ab = 0.0;  ///< covariance of A and b at k̂
  double delay = 0.0;   ///< t_d, t0
  int levels = 0, members = 0, arrests = 0;
  double log_likelihood = 0.0;
  double deviance = 0.0;  ///< against one rate per level
  int dof = 0;            ///< levels − 2
  double p_value = 1.0;   ///< of the deviance under χ²(dof)
  bool rejected = false;  ///< p_value < 0.05: the log-linear form does not describe the levels
};

/// The fit of all observations; delay t_d (t0, at most the earliest arrest). Not ok when
/// fewer than two levels hold arrests, or fewer than 5 arrests in all.
ArrestHazardFit fit_arrest_hazard(const std::vector<ArrestObservation>& obs, double delay);

/// Θc(T) and its standard error (delta method in A and b at k̂): the root of
/// A + b Θ + ln(T − t_d) = ln(ln 2)/k. NaN when T ≤ t_d or b = 0.
struct ThetaAtTime {
  double theta = 0.0, se = 0.0;
};
ThetaAtTime theta_at_time(const ArrestHazardFit& f, double T);

/// P(χ²(dof) ≥ x): the regularized upper incomplete gamma Q(dof/2, x/2).
double chi2_upper(double x, int dof);

}  // namespace sedonset
