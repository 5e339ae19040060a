// The two fits of Θc (MODEL.md §8) on synthetic data drawn from the laws with known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/power_fits.hpp"
#include "core/rng.hpp"

using namespace sedonset;

TEST(PowerFits, FluxVanishingRecoversThetaCAndBeta) {
  // q = 2 (Θ − 0.08)^1.5, 10 runs per level with 10 % multiplicative scatter.
  Rng rng(11);
  std::vector<LevelValue> runs;
  for (double t : {0.085, 0.09, 0.1, 0.12, 0.15, 0.2})
    for (int m = 0; m < 10; ++m) runs.push_back({t, 2.0 * std::pow(t - 0.08, 1.5) * std::exp(0.1 * rng.normal())});
  const PowerFit f = fit_flux_vanishing(runs);
  ASSERT_TRUE(f.ok) << f.why;
  EXPECT_EQ(f.levels, 6);
  // The bootstrap σ must cover the truth at 4σ and be a real, small number.
  EXPECT_GT(f.theta_c_err, 0.0);
  EXPECT_LT(f.theta_c_err, 0.005);
  EXPECT_NEAR(f.theta_c, 0.08, 4 * f.theta_c_err + 1e-4);
  EXPECT_NEAR(f.exponent, 1.5, 0.25);
}

TEST(PowerFits, ExactFluxDataGiveTheExactThreshold) {
  std::vector<LevelValue> runs;
  for (double t : {0.06, 0.07, 0.09, 0.12, 0.2}) runs.push_back({t, 0.7 * std::pow(t - 0.05, 0.8)});
  const PowerFit f = fit_flux_vanishing(runs, 0);
  ASSERT_TRUE(f.ok) << f.why;
  EXPECT_NEAR(f.theta_c, 0.05, 1e-6);  // golden section in log(Θmin − Θc) to ~1e-9 relative
  EXPECT_NEAR(f.exponent, 0.8, 1e-4);
  EXPECT_NEAR(f.amplitude, 0.7, 1e-4);
}

TEST(PowerFits, StoppingDivergenceRecoversThetaC) {
  // t_s = 20 + 3 (0.1 − Θ)^(−1), exact: the profile must find all four parameters.
  std::vector<LevelValue> runs;
  for (double t : {0.05, 0.07, 0.08, 0.09, 0.095, 0.097}) runs.push_back({t, 20.0 + 3.0 / (0.1 - t)});
  const PowerFit f = fit_stopping_divergence(runs, 0);
  ASSERT_TRUE(f.ok) << f.why;
  EXPECT_NEAR(f.theta_c, 0.1, 1e-4);
  EXPECT_NEAR(f.exponent, 1.0, 0.02);
  EXPECT_NEAR(f.offset, 20.0, 1.0);

  Rng rng(3);
  std::vector<LevelValue> noisy;
  for (const LevelValue& r : runs)
    for (int m = 0; m < 10; ++m) noisy.push_back({r.theta, r.value * (1.0 + 0.05 * rng.normal())});
  const PowerFit g = fit_stopping_divergence(noisy);
  ASSERT_TRUE(g.ok) << g.why;
  EXPECT_GT(g.theta_c_err, 0.0);
  EXPECT_NEAR(g.theta_c, 0.1, 4 * g.theta_c_err + 1e-4);
}

TEST(PowerFits, TooFewLevelsSayWhy) {
  std::vector<LevelValue> runs{{0.1, 1.0}, {0.2, 2.0}, {0.3, 3.0}};
  const PowerFit f = fit_flux_vanishing(runs);
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.why.find("fewer than 4"), std::string::npos);
  const PowerFit g = fit_stopping_divergence(runs);
  EXPECT_FALSE(g.ok);
  EXPECT_NE(g.why.find("fewer than 5"), std::string::npos);
}
