// The fit of the lift constant c (MODEL.md §8) on synthetic thresholds.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/lift_fit.hpp"

using namespace sedonset;

namespace {
/// A Shields-like Θc(Re*, 0) and the lifted thresholds of the law with constant c,
/// bracketed ±half_width (relative) around the true value.
std::vector<LiftPoint> synthetic(double c, double half_width) {
  std::vector<LiftPoint> pts;
  for (double re : {0.1, 1.0, 10.0, 100.0, 1000.0}) {
    const double t0 = 0.05 + 0.1 / (1.0 + re);
    for (double lam : {0.0, 1.0, 2.0, 3.0}) {
      const double t = lift_model(t0, c, lam);
      pts.push_back({re, lam, t, t * (1 - half_width), t * (1 + half_width)});
    }
  }
  return pts;
}
}  // namespace

TEST(LiftFit, ExactThresholdsGiveTheExactConstant) {
  const LiftFit f = fit_lift(synthetic(2.5, 0.0), 100, 1);
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.c, 2.5, 1e-10);
  EXPECT_EQ(f.re_values, 5);
  EXPECT_EQ(f.points, 15);
  EXPECT_NEAR(f.c_lo, 2.5, 1e-10);  // no bracket, no spread
  EXPECT_NEAR(f.c_hi, 2.5, 1e-10);
}

TEST(LiftFit, BracketsWidenTheIntervalAroundTheTruth) {
  // Brackets of ±5 %: 1/Θc moves by ±5 % of ≈ 10–20, against c λ ≈ 2.5–7.5, so the interval
  // is a sizeable fraction of c but must hold it.
  const LiftFit f = fit_lift(synthetic(2.5, 0.05), 400, 2);
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.c, 2.5, 1e-10);  // the midpoints are the truth
  EXPECT_LT(f.c_lo, 2.5);
  EXPECT_GT(f.c_hi, 2.5);
  EXPECT_GT(f.c_hi - f.c_lo, 0.1);
  EXPECT_LT(f.c_hi - f.c_lo, 2.5);
}

TEST(LiftFit, PointsWithoutAZeroLiftPartnerAreIgnored) {
  std::vector<LiftPoint> pts = synthetic(1.0, 0.0);
  pts.push_back({5000.0, 2.0, 0.01, 0.01, 0.01});  // no λ = 0 at Re* = 5000
  const LiftFit f = fit_lift(pts, 10, 3);
  EXPECT_NEAR(f.c, 1.0, 1e-10);
  EXPECT_EQ(f.points, 15);
  EXPECT_FALSE(fit_lift({{1.0, 1.0, 0.1, 0.1, 0.1}}, 10, 3).ok);
}
