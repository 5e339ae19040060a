// Weakest-link statistics (MODEL.md §8) on synthetic samples with known parameters.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/weibull.hpp"
#include "core/rng.hpp"

using namespace sedonset;

namespace {
std::vector<double> draw(Rng& rng, std::size_t n, double c, double alpha, double beta) {
  std::vector<double> s(n);
  for (double& v : s) v = weibull_quantile(rng.uniform() * (1 - 1e-15) + 1e-16, c, alpha, beta);
  return s;
}
}  // namespace

TEST(Weibull, RecoversAlphaAndBetaWithThetaCGiven) {
  // n = 2000: the ML standard errors are ≈ 0.78 α/√n = 0.044 for α and ≈ 1.05 β/(α√n) = 0.0010
  // for β; the tolerances are 3σ.
  Rng rng(5);
  const WeibullModel f = fit_weibull({draw(rng, 2000, 0.08, 2.5, 0.05)}, 0.08);
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.alpha, 2.5, 0.13);
  EXPECT_NEAR(f.beta[0], 0.05, 0.0015);
  EXPECT_EQ(f.theta_c, 0.08);
}

TEST(Weibull, RecoversThetaCAsAThirdParameter) {
  // α = 2.5 > 2: the three-parameter likelihood is regular. With n = 2000 the spread of
  // Θc is ≈ 0.003 (checked against the bootstrap interval below), so 0.01 is ≈ 3σ.
  Rng rng(6);
  const std::vector<std::vector<double>> s{draw(rng, 2000, 0.08, 2.5, 0.05)};
  const WeibullAnalysis a = analyse_weibull(s, {10.0}, std::nullopt, 60, 1);
  ASSERT_TRUE(a.fit.ok);
  EXPECT_NEAR(a.fit.theta_c, 0.08, 0.01);
  EXPECT_NEAR(a.fit.alpha, 2.5, 0.5);
  EXPECT_NEAR(a.fit.beta[0], 0.05, 0.01);
  EXPECT_LT(a.theta_c.lo, a.fit.theta_c);
  EXPECT_GT(a.theta_c.hi, a.fit.theta_c);
  EXPECT_LT(a.theta_c.hi - a.theta_c.lo, 0.03);
}

TEST(Weibull, BootstrapIntervalsHaveTheirCoverage) {
  // 120 samples of 40: a 95 % interval should hold the truth in ≈ 95 % of them. The
  // binomial σ of the count is √(120·0.05·0.95) = 2.4, and percentile intervals of small
  // samples run a little narrow, so 88–100 % is accepted (a broken interval gives ≪ 80 %).
  Rng rng(7);
  int alpha_in = 0, beta_in = 0;
  const int kSets = 120;
  for (int k = 0; k < kSets; ++k) {
    const WeibullAnalysis a = analyse_weibull({draw(rng, 40, 0.1, 2.0, 0.03)}, {1.0}, 0.1, 200, 100 + k);
    ASSERT_TRUE(a.fit.ok);
    alpha_in += a.alpha.lo <= 2.0 && 2.0 <= a.alpha.hi;
    beta_in += a.beta[0].lo <= 0.03 && 0.03 <= a.beta[0].hi;
  }
  EXPECT_GE(alpha_in, 0.88 * kSets);
  EXPECT_GE(beta_in, 0.88 * kSets);
  EXPECT_LE(alpha_in, kSets);
}

TEST(Weibull, MinimumOfMSamplesScalesBetaAsMToTheMinusOneOverAlpha) {
  // A composite of M subsystems fails at the weakest: min of M draws has the same α and
  // β_M = β M^(−1/α). Fitted jointly over M = 1, 2, 4, 8 (600 composites each), α and each
  // β_M come back within 4 % (σ ≈ 1.5 %), and the slope of ln(mean excess) against ln M
  // is −1/α = −0.5 within its bootstrap interval.
  Rng rng(8);
  const double c = 0.05, alpha = 2.0, beta = 0.1;
  std::vector<std::vector<double>> s;
  std::vector<double> M{1, 2, 4, 8};
  for (double m : M) {
    std::vector<double> g(600);
    for (double& v : g) {
      v = 1e300;
      for (int k = 0; k < static_cast<int>(m); ++k) v = std::min(v, draw(rng, 1, c, alpha, beta)[0]);
    }
    s.push_back(g);
  }
  const WeibullAnalysis a = analyse_weibull(s, M, c, 100, 3);
  ASSERT_TRUE(a.fit.ok);
  EXPECT_NEAR(a.fit.alpha, alpha, 0.04 * alpha);
  for (std::size_t g = 0; g < M.size(); ++g)
    EXPECT_NEAR(a.fit.beta[g], beta * std::pow(M[g], -1.0 / alpha), 0.04 * beta * std::pow(M[g], -1.0 / alpha)) << g;
  EXPECT_NEAR(a.slope, -0.5, 0.05);
  EXPECT_LT(a.slope_ci.lo, -0.5);
  EXPECT_GT(a.slope_ci.hi, -0.5);
}

TEST(Weibull, GoodnessOfFitAcceptsWeibullAndRejectsABimodalSample) {
  Rng rng(9);
  const WeibullAnalysis ok = analyse_weibull({draw(rng, 150, 0.1, 3.0, 0.05)}, {1.0}, 0.1, 200, 4);
  EXPECT_GT(ok.ks_p[0], 0.01);  // fails 1 % of seeds at most; this seed is fixed
  // Two well-separated clusters are no Weibull: the KS p-value must be tiny.
  std::vector<double> bimodal = draw(rng, 75, 0.1, 8.0, 0.01);
  for (double v : draw(rng, 75, 0.2, 8.0, 0.01)) bimodal.push_back(v);
  const WeibullAnalysis bad = analyse_weibull({bimodal}, {1.0}, 0.1, 200, 4);
  EXPECT_LT(bad.ks_p[0], 0.01);
}

TEST(Weibull, KsDistanceOfAPerfectQuantileSampleIsHalfAStep) {
  // x_i at the mid quantiles (i − 1/2)/n: the KS distance is exactly 1/(2n).
  std::vector<double> s;
  for (int i = 1; i <= 20; ++i) s.push_back(weibull_quantile((i - 0.5) / 20.0, 0.0, 1.7, 2.0));
  EXPECT_NEAR(ks_distance(s, 0.0, 1.7, 2.0), 0.025, 1e-12);
}
