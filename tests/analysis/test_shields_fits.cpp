// The published Shields-curve fits against the values tabulated in REFERENCES.md
// (computed there from the papers' formulas), and their conversion to the Re* plane.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/shields_fits.hpp"

using namespace sedonset;

namespace {
// The table gives four decimals: half a unit of the last digit, plus round-off.
constexpr double kTableTol = 0.5e-4 + 1e-9;
}  // namespace

TEST(ShieldsFits, DStarFormsMatchTheTable) {
  struct Row {
    double d_star, soulsby, paphitis, van_rijn, cao;
  };
  const Row rows[] = {{1, 0.1375, 0.1441, 0.2400, 0.1414},  {2, 0.0904, 0.1008, 0.1200, 0.1113},
                      {5, 0.0481, 0.0610, 0.0500, 0.0635},  {10, 0.0330, 0.0453, 0.0321, 0.0349},
                      {20, 0.0301, 0.0392, 0.0296, 0.0324}, {100, 0.0500, 0.0447, 0.0494, 0.0450}};
  for (const Row& r : rows) {
    SCOPED_TRACE(r.d_star);
    EXPECT_NEAR(soulsby_whitehouse(r.d_star), r.soulsby, kTableTol);
    EXPECT_NEAR(paphitis_d_star(r.d_star), r.paphitis, kTableTol);
    EXPECT_NEAR(van_rijn(r.d_star), r.van_rijn, kTableTol);
    EXPECT_NEAR(cao_pender_meng(std::pow(r.d_star, 1.5)), r.cao, kTableTol);  // Re_p = D*^(3/2)
  }
}

TEST(ShieldsFits, BrownlieMatchesTheTableInsideItsRange) {
  // Brownlie is valid for 3 < Re_p < 9000: the table has no values at D* = 1, 2.
  const double d_star[] = {5, 10, 20, 100}, expected[] = {0.0526, 0.0341, 0.0330, 0.0488};
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(brownlie(std::pow(d_star[k], 1.5)), expected[k], kTableTol) << d_star[k];
}

TEST(ShieldsFits, PaphitisReStarFormMatchesTheTable) {
  const double re[] = {0.01, 0.1, 1, 10, 100}, expected[] = {0.2004, 0.1853, 0.1088, 0.0360, 0.0420};
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(paphitis_re_star(re[k]), expected[k], kTableTol) << re[k];
}

TEST(ShieldsFits, CaoIsNearlyContinuousAtBothJoins) {
  // REFERENCES.md calls the fit continuous; with the paper's rounded constants the pieces
  // meet to 0.2 % at Re_p = 282.84 and to 1.5 % at 6.61 (0.0915 against 0.0901), so the
  // test allows 2 %: a wrong constant moves a piece by far more.
  for (double join : {6.61, 282.84}) {
    const double below = cao_pender_meng(join * (1 - 1e-9)), above = cao_pender_meng(join * (1 + 1e-9));
    EXPECT_NEAR(below / above, 1.0, 0.02) << join;
  }
}

TEST(ShieldsFits, CurvesLieOnTheFitAndInsideTheirValidity) {
  for (const ShieldsFit& f : shields_fits()) {
    SCOPED_TRACE(f.id);
    const auto pts = shields_curve(f, 0.01, 1e4);
    ASSERT_GT(pts.size(), 20u);
    for (const CurvePoint& p : pts) {
      EXPECT_GE(p.re_star, 0.01);
      EXPECT_LE(p.re_star, 1e4);
      if (f.variable == FitVariable::kReStar) {
        EXPECT_DOUBLE_EQ(p.theta_c, f.theta_c(p.re_star));
      } else {
        // Invert Re* = sqrt(Θc) D*^(3/2) for D* and check the point lies on the fit.
        const double d_star = std::pow(p.re_star / std::sqrt(p.theta_c), 2.0 / 3.0);
        const double x = f.variable == FitVariable::kDStar ? d_star : std::pow(d_star, 1.5);
        EXPECT_NEAR(p.theta_c, f.theta_c(x), 1e-12 * p.theta_c);
        if (!f.range_in_re_star) {
          EXPECT_GE(x, f.valid_lo * (1 - 1e-12));
          EXPECT_LE(x, f.valid_hi * (1 + 1e-12));
        }
      }
      if (f.range_in_re_star || f.variable == FitVariable::kReStar) {
        EXPECT_GE(p.re_star, f.valid_lo);
        EXPECT_LE(p.re_star, f.valid_hi);
      }
    }
  }
}

TEST(ShieldsFits, BrownlieIsDrawnOnlyOverItsRange) {
  const ShieldsFit* b = nullptr;
  for (const ShieldsFit& f : shields_fits())
    if (f.id == "brownlie1981") b = &f;
  ASSERT_NE(b, nullptr);
  const auto pts = shields_curve(*b, 0.01, 1e4);
  // Re_p = 3 ↔ D* = 2.08, Θc ≈ 0.115 → Re* ≈ 1.02; Re_p = 9000 ↔ Re* ≈ 9000 sqrt(0.05) ≈ 2000.
  EXPECT_GT(pts.front().re_star, 0.9);
  EXPECT_LT(pts.back().re_star, 2.2e3);
}
