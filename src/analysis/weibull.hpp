// Weakest-link statistics of onset ramps (MODEL.md §8). The failure levels Θ_f of an
// ensemble follow C(Θ) = 1 − exp[−((Θ − Θc)/β)^α]; a composite of M uncorrelated
// subsystems has the same α and β_M = β M^(−1/α), so at stream-wise lengths W the mean
// excess ⟨Θ_f⟩ − Θc = β_W Γ(1 + 1/α) falls as W^(−1/α).
//
// The fit is one maximum-likelihood model for all sizes at once: Θc and α shared, one
// β per size (for one size this is the ordinary two- or three-parameter Weibull). For
// given (Θc, α) each β_W has the closed form (mean_W x^α)^(1/α); α is found by a golden
// section on ln α, Θc (when not given) by a grid and golden section on the profile
// likelihood below the smallest Θ_f. Intervals: percentile bootstrap, resampling within
// each size. Goodness of fit: Kolmogorov–Smirnov distance per size, its p-value by
// parametric bootstrap (samples drawn from the fit and refitted: the Lilliefors
// correction for estimated parameters).
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

namespace sedonset {

struct WeibullModel {
  double alpha = 0.0;
  double theta_c = 0.0;
  std::vector<double> beta;  ///< one per size
  double log_likelihood = 0.0;
  bool ok = false;
};

/// ML fit. samples[g] are the Θ_f of size g (at least 3 each); theta_c fixed if given
/// (then every Θ_f must exceed it).
WeibullModel fit_weibull(const std::vector<std::vector<double>>& samples, std::optional<double> theta_c);

/// Kolmogorov–Smirnov distance of the sample from C(Θ) with (theta_c, alpha, beta).
double ks_distance(std::vector<double> sample, double theta_c, double alpha, double beta);

struct Interval {
  double lo = 0.0, hi = 0.0;
};

struct WeibullAnalysis {
  WeibullModel fit;
  Interval alpha, theta_c;          ///< theta_c: {Θc, Θc} when given
  std::vector<Interval> beta;       ///< per size
  std::vector<double> mean_excess;  ///< ⟨Θ_f⟩ − Θc per size
  std::vector<double> ks, ks_p;     ///< per size
  double slope = 0.0;               ///< d ln(mean excess)/d ln W (NaN for one size)
  Interval slope_ci;
  int bootstrap = 0;
};

/// Fit, bootstrap intervals (b resamples), parametric-bootstrap KS p-values (b draws) and
/// the slope of ln(mean excess) against ln W. sizes[g] is W of samples[g].
WeibullAnalysis analyse_weibull(const std::vector<std::vector<double>>& samples, const std::vector<double>& sizes,
                                std::optional<double> theta_c, int b, std::uint64_t seed);

/// The inverse of C(x) = 1 − exp[−((x − theta_c)/β)^α]: a Weibull sample from a uniform u in (0, 1).
inline double weibull_quantile(double u, double theta_c, double alpha, double beta) {
  return theta_c + beta * std::pow(-std::log1p(-u), 1.0 / alpha);
}

}  // namespace sedonset
