// The arrest-hazard fit (analysis/arrest_hazard.hpp) on samples drawn from known laws:
// a Weibull in the time at risk with its rate log-linear in Θ is recovered within its
// standard errors and not rejected (and over 20 seeds the errors are calibrated); a law
// whose log-rate bends in Θ is rejected; too few arrests are said, not extrapolated;
// Θc(T) solves (λ (T − t_d))^k = ln 2; the χ² tail against tabulated values.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "analysis/arrest_hazard.hpp"
#include "core/rng.hpp"

using namespace sedonset;

namespace {

// λ(Θ) = exp(A + b Θ + c (Θ − 0.23)²) over Θ = 0.20 … 0.26 (7 levels), `members` each,
// after a delay t_d, censored at the cap: near the middle level about half arrest.
std::vector<ArrestObservation> sample(std::uint64_t seed, double A, double b, double k, double c = 0.0,
                                      int members = 60, double delay = 10.0, double cap = 500.0) {
  Rng rng(seed);
  std::vector<ArrestObservation> obs;
  for (int l = 0; l < 7; ++l) {
    const double theta = 0.20 + 0.01 * l;
    const double lambda = std::exp(A + b * theta + c * (theta - 0.23) * (theta - 0.23));
    for (int m = 0; m < members; ++m) {
      const double u = 1.0 - rng.uniform();  // (0, 1]
      const double t = delay + std::pow(-std::log(u), 1.0 / k) / lambda;
      obs.push_back(t < cap ? ArrestObservation{theta, t, true} : ArrestObservation{theta, cap, false});
    }
  }
  return obs;
}

constexpr double kA = 13.8, kB = -80.0, kK = 1.5;  // e-fold per 0.0125 in Θ, λ(0.23) ≈ 0.01/t0

}  // namespace

TEST(ArrestHazard, RecoversAKnownLawWithinItsErrors) {
  const ArrestHazardFit f = fit_arrest_hazard(sample(1, kA, kB, kK), 10.0);
  ASSERT_TRUE(f.ok) << f.why;
  EXPECT_EQ(f.levels, 7);
  EXPECT_EQ(f.members, 420);
  EXPECT_NEAR(f.A, kA, 4.0 * f.se_A);
  EXPECT_NEAR(f.b, kB, 4.0 * f.se_b);
  EXPECT_NEAR(f.k, kK, 4.0 * f.se_k);
  EXPECT_LT(f.se_b, 10.0);  // the sample says something about b
  EXPECT_EQ(f.dof, 5);
  EXPECT_FALSE(f.rejected) << "p = " << f.p_value;
}

TEST(ArrestHazard, ItsErrorsAreCalibratedOverSeeds) {
  // z = (b̂ − b)/se_b over 20 samples: mean within 3/sqrt(20) of 0, spread near 1, and the
  // form rejected on few seeds (5 % expected: at most 4 of 20 by the binomial's 99.7 %).
  double sum = 0.0, sum2 = 0.0;
  int rejected = 0;
  for (std::uint64_t s = 100; s < 120; ++s) {
    const ArrestHazardFit f = fit_arrest_hazard(sample(s, kA, kB, kK), 10.0);
    ASSERT_TRUE(f.ok) << f.why;
    const double z = (f.b - kB) / f.se_b;
    sum += z, sum2 += z * z;
    rejected += f.rejected ? 1 : 0;
  }
  const double mean = sum / 20.0, sd = std::sqrt(sum2 / 20.0 - mean * mean);
  EXPECT_LT(std::abs(mean), 3.0 / std::sqrt(20.0));
  EXPECT_GT(sd, 0.6);
  EXPECT_LT(sd, 1.5);
  EXPECT_LE(rejected, 4);
}

TEST(ArrestHazard, ALawThatBendsInThetaIsRejected) {
  // ln λ bends by 5000 (Θ − 0.23)²: 4.5 at the end levels, far beyond a straight line.
  const ArrestHazardFit f = fit_arrest_hazard(sample(2, kA, kB, kK, 5000.0), 10.0);
  ASSERT_TRUE(f.ok) << f.why;
  EXPECT_TRUE(f.rejected);
  EXPECT_LT(f.p_value, 1e-3);
}

TEST(ArrestHazard, TooFewArrestsAreSaidNotFitted) {
  std::vector<ArrestObservation> none = {{0.2, 500.0, false}, {0.21, 500.0, false}, {0.22, 500.0, false}};
  ArrestHazardFit f = fit_arrest_hazard(none, 0.0);
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.why.find("too few arrests"), std::string::npos);
  // Every bed stops in the settling transient: arrests before the delay.
  f = fit_arrest_hazard({{0.2, 5.0, true}, {0.21, 6.0, true}}, 10.0);
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.why.find("settling delay"), std::string::npos);
  EXPECT_TRUE(std::isnan(theta_at_time(f, 100.0).theta));
}

TEST(ArrestHazard, ThetaAtTimeIsWhereHalfStillMove) {
  ArrestHazardFit f;
  f.ok = true, f.A = kA, f.b = kB, f.k = kK, f.delay = 10.0, f.se_A = 0.5, f.se_b = 2.0, f.cov_Ab = -0.9;
  for (const double T : {100.0, 400.0, 1600.0}) {
    const ThetaAtTime r = theta_at_time(f, T);
    const double lambda = std::exp(kA + kB * r.theta);
    EXPECT_NEAR(std::exp(-std::pow(lambda * (T - 10.0), kK)), 0.5, 1e-12) << T;
    const double var = (0.25 + r.theta * r.theta * 4.0 - 2.0 * r.theta * 0.9) / (kB * kB);
    EXPECT_NEAR(r.se, std::sqrt(var), 1e-15) << T;
  }
  // Θc(T) rises by ln 2/|b| per doubling of T − t_d, whatever k.
  EXPECT_NEAR(theta_at_time(f, 10.0 + 400.0).theta - theta_at_time(f, 10.0 + 200.0).theta, -std::log(2.0) / kB, 1e-12);
}

TEST(ArrestHazard, ChiSquareTailMatchesTables) {
  EXPECT_NEAR(chi2_upper(3.841459, 1), 0.05, 1e-6);
  EXPECT_NEAR(chi2_upper(11.070498, 5), 0.05, 1e-6);
  EXPECT_NEAR(chi2_upper(2.0, 2), std::exp(-1.0), 1e-14);
  // Five degrees of freedom in closed form: erfc(sqrt(x/2)) + sqrt(2x/π) e^(−x/2) (1 + x/3).
  const double x = 30.0;
  const double q5 = std::erfc(std::sqrt(x / 2.0)) + std::sqrt(2.0 * x / M_PI) * std::exp(-x / 2.0) * (1.0 + x / 3.0);
  EXPECT_NEAR(chi2_upper(x, 5), q5, 1e-12 * q5 + 1e-18);
  EXPECT_EQ(chi2_upper(1.0, 0), 1.0);
}

TEST(ArrestHazard, AgreesWithTheResearchScriptOnItsSample) {
  // tests/analysis/data/arrest_sample.csv: 7 levels × 60 members drawn in Python (random
  // seed 3, A = 13.8, b = −80, k = 1.5, t_d = 10, cap 500), as (Θ, t, arrested). Fitted
  // by bench/validation/arrest_rates.py's weibull_rate_fit, the same law by another
  // code: A = 13.246429958780638, b = −77.6274853698444, k = 1.5614447995422132,
  // se_A = 0.42461578550963275, se_b = 1.8831905300917373, log L = −1758.2511313991838.
  // Both profile k by golden section, so they agree to its tolerance, not to the bit.
  std::ifstream in(std::string(SEDONSET_SOURCE_DIR) + "/tests/analysis/data/arrest_sample.csv");
  ASSERT_TRUE(in.good());
  std::vector<ArrestObservation> obs;
  double theta = 0.0, t = 0.0;
  int arrested = 0;
  char c1 = 0, c2 = 0;
  while (in >> theta >> c1 >> t >> c2 >> arrested) obs.push_back({theta, t, arrested == 1});
  ASSERT_EQ(obs.size(), 420u);
  const ArrestHazardFit f = fit_arrest_hazard(obs, 10.0);
  ASSERT_TRUE(f.ok) << f.why;
  EXPECT_NEAR(f.A, 13.246429958780638, 1e-6);
  EXPECT_NEAR(f.b, -77.6274853698444, 1e-5);
  EXPECT_NEAR(f.k, 1.5614447995422132, 1e-6);
  EXPECT_NEAR(f.se_A, 0.42461578550963275, 1e-5);
  EXPECT_NEAR(f.se_b, 1.8831905300917373, 1e-4);
  EXPECT_NEAR(f.log_likelihood, -1758.2511313991838, 1e-6);
}
