// The law of the wall and Wiberg & Smith's lift (fluid/wall_law.hpp) against their
// limits and against values worked out by hand from the formulas of MODEL.md §12.
#include <gtest/gtest.h>

#include <cmath>

#include "fluid/geometry.hpp"
#include "fluid/wall_law.hpp"

using namespace sedonset;

namespace {

WallLaw law_at(double re_star) {
  WallLaw w;
  w.re_star = re_star;
  return w;
}

// A fine midpoint rule for the chord-weighted (3D) or plain (2D) mean of u⁺ over a grain,
// the reference for the Gauss–Legendre quadrature.
double mean_by_midpoints(const WallLaw& w, double z_c, double r, int dim) {
  const int n = 200000;
  double num = 0.0, den = 0.0;
  for (int k = 0; k < n; ++k) {
    const double t = -1.0 + (k + 0.5) * 2.0 / n;
    const double wt = dim == 3 ? std::sqrt(1.0 - t * t) : 1.0;
    num += wt * w.u_plus(z_c + r * t);
    den += wt;
  }
  return num / den;
}

}  // namespace

TEST(WallLaw, ReichardtIsLinearInTheViscousSublayer) {
  const WallLaw w;
  // u⁺ = z⁺ − κ z⁺²/2 + C z⁺² (1/33 − 1/242) + O(z⁺³): within 1 % of z⁺ for z⁺ ≤ 0.05.
  for (const double zp : {1e-4, 1e-3, 0.01, 0.05}) EXPECT_NEAR(w.smooth(zp) / zp, 1.0, 0.01) << zp;
  // At z⁺ = 1 the quadratic terms are −0.205 + 0.204: u⁺(1) = 1.00 to 1 %.
  EXPECT_NEAR(w.smooth(1.0), 1.0, 0.01);
}

TEST(WallLaw, ReichardtIsTheLogLawFarFromTheWall) {
  const WallLaw w;
  // For z⁺ ≫ 30: u⁺ → (1/κ) ln z⁺ + (1/κ) ln κ + C = (1/κ) ln z⁺ + 5.625; the terms dropped
  // are 1/(κ² z⁺) and C (z⁺/11) e^(−z⁺/3), below 0.2 % of u⁺ from z⁺ = 300.
  const double b = std::log(0.41) / 0.41 + 7.8;
  EXPECT_NEAR(b, 5.6253, 1e-4);
  for (const double zp : {300.0, 1e3, 1e4, 1e5})
    EXPECT_NEAR(w.smooth(zp), std::log(zp) / 0.41 + b, 2e-3 * w.smooth(zp)) << zp;
}

TEST(WallLaw, ReichardtByHand) {
  // z⁺ = 10: ln(5.1)/0.41 = 3.97363; 7.8 [1 − e^(−10/11) − (10/11) e^(−10/3)]
  // = 7.8 (1 − 0.402890 − 0.032431) = 4.40462; u⁺ = 8.37825.
  EXPECT_NEAR(WallLaw{}.smooth(10.0), 8.37825, 1e-4);
}

TEST(WallLaw, RoughLawAndItsZeroPlane) {
  WallLaw w;
  w.ks = 1.0;
  EXPECT_NEAR(w.rough(1.0), std::log(30.0) / 0.41, 1e-12);  // 8.29560
  EXPECT_NEAR(w.rough(0.5), std::log(15.0) / 0.41, 1e-12);
  EXPECT_EQ(w.rough(1.0 / 30.0), 0.0);  // z0 = k_s/30
  EXPECT_EQ(w.rough(0.01), 0.0);
  w.ks = 2.0;
  EXPECT_NEAR(w.rough(1.0), std::log(15.0) / 0.41, 1e-12);
}

TEST(WallLaw, TheBlendIsSmoothBelowFiveRoughAboveSeventyAndMonotoneBetween) {
  EXPECT_EQ(law_at(1.0).rough_weight(), 0.0);
  EXPECT_EQ(law_at(5.0).rough_weight(), 0.0);
  EXPECT_EQ(law_at(70.0).rough_weight(), 1.0);
  EXPECT_EQ(law_at(1000.0).rough_weight(), 1.0);
  // k_s⁺ = 10: t = ln 2 / ln 14 = 0.262650, w = t²(3 − 2t) = 0.170717.
  EXPECT_NEAR(law_at(10.0).rough_weight(), 0.170717, 1e-6);
  double last = 0.0;
  for (double re = 5.0; re <= 70.0; re *= 1.1) {
    const double w = law_at(re).rough_weight();
    EXPECT_GE(w, last);
    last = w;
  }
  // Wiberg & Smith's switch: both bounds at 100.
  WallLaw ws = law_at(99.0);
  ws.smooth_below = ws.rough_above = 100.0;
  EXPECT_EQ(ws.rough_weight(), 0.0);
  ws.re_star = 101.0;
  EXPECT_EQ(ws.rough_weight(), 1.0);
}

TEST(WallLaw, UPlusBlendsTheTwoLawsByHand) {
  // Re* = 10, z = 1 D: z⁺ = 10, smooth 8.37825, rough ln 30/0.41 = 8.29560, w = 0.170717:
  // u⁺ = 0.829283 × 8.37825 + 0.170717 × 8.29560 = 8.36414.
  EXPECT_NEAR(law_at(10.0).u_plus(1.0), 8.36414, 1e-4);
  EXPECT_EQ(law_at(10.0).u_plus(0.0), 0.0);
  EXPECT_EQ(law_at(10.0).u_plus(-0.5), 0.0);
  // Fully smooth and fully rough ends are the two laws themselves.
  EXPECT_DOUBLE_EQ(law_at(1.0).u_plus(2.0), WallLaw{}.smooth(2.0));
  EXPECT_DOUBLE_EQ(law_at(500.0).u_plus(2.0), WallLaw{}.rough(2.0));
}

TEST(WallLaw, TheGrainMeanIsTheQuadratureOfTheProfile) {
  // Against a fine midpoint rule, for a grain above the plane, one straddling it and
  // one under it; 16 Gauss–Legendre points resolve the chord weight's square-root edge to
  // a few 1e-4 of the mean.
  for (const double re : {0.3, 10.0, 300.0}) {
    const WallLaw w = law_at(re);
    for (const int dim : {2, 3}) {
      for (const double zc : {1.5, 0.5, 0.1, -0.2}) {
        const double ref = mean_by_midpoints(w, zc, 0.5, dim);
        EXPECT_NEAR(w.mean_over_grain(zc, 0.5, dim), ref, 1e-3 * std::max(ref, 1e-3)) << re << " " << dim << " " << zc;
      }
      EXPECT_EQ(w.mean_over_grain(-0.6, 0.5, dim), 0.0);
    }
  }
  // In the viscous sublayer u⁺ = Re* z is linear, so the mean is u⁺ at the centre.
  const WallLaw tiny = law_at(1e-3);
  EXPECT_NEAR(tiny.mean_over_grain(2.0, 0.5, 3), tiny.u_plus(2.0), 1e-3 * tiny.u_plus(2.0));
}

TEST(WallLaw, WibergSmithLiftByHand) {
  // 3D, d = 1, s = 3: ρ_f = (6/π)/3 = 0.63662, A = π/4: F = 0.2 × 0.5 × 0.63662 ×
  // (u_t² − u_b²) × 0.785398 = 0.05 (u_t² − u_b²).
  EXPECT_NEAR(wiberg_smith_lift(0.2, 2.0, 1.0, 1.0, 3.0, 3), 0.05 * 3.0, 1e-12);
  // 2D, d = 1.2, s = 2: ρ_f = (4/π)/2, A = 1.2: 0.2 × 0.5 × 0.63662 × 3 × 1.2 = 0.229183.
  EXPECT_NEAR(wiberg_smith_lift(0.2, 2.0, 1.0, 1.2, 2.0, 2), 0.229183, 1e-6);
  EXPECT_EQ(wiberg_smith_lift(0.2, 1.0, 1.0, 1.0, 3.0, 3), 0.0);
  EXPECT_NEAR(shear_velocity(0.05, 3.0), std::sqrt(0.15), 1e-15);
}

TEST(WallLaw, LiftIsSmallAtLowReStarAndRisesThroughTheBufferLayer) {
  // A grain resting on the zero plane of a smooth bed (bottom at z = 0, top at z = D):
  // u_b = 0 and u_t = u* u⁺(z⁺ = Re*). At fixed Θ its lift grows as u⁺(Re*)²: as Re*² in
  // the viscous sublayer, more slowly through the buffer layer, as ln² above it.
  const double theta = 0.05, s = 3.0;
  const double us = shear_velocity(theta, s);
  auto lift_at = [&](double re) {
    WallLaw w = law_at(re);
    w.smooth_below = w.rough_above = 1e12;  // the smooth law alone
    return wiberg_smith_lift(0.2, us * w.u_plus(1.0), 0.0, 1.0, s, 3);
  };
  // The mean grain weighs 1 (m g'): the lift is 7.5e-5 of it at Re* = 0.1 and 0.76 % at 1.
  EXPECT_NEAR(lift_at(0.1), 7.5012e-5, 1e-8);
  EXPECT_NEAR(lift_at(1.0), 7.6167e-3, 1e-6);
  EXPECT_NEAR(lift_at(0.1) / lift_at(0.2), 0.25, 0.01);  // ∝ Re*² while u⁺ ≈ z⁺
  for (double re = 0.1; re < 1e4; re *= 1.5) EXPECT_LT(lift_at(re), lift_at(1.5 * re)) << re;
  // Through the buffer layer (z⁺ = 5–30) it rises 7.7×, far less than the sublayer's
  // Re*² = 36: u⁺ falls below z⁺ there.
  EXPECT_NEAR(lift_at(30.0) / lift_at(5.0), 7.7064, 1e-3);
}

TEST(WallLaw, TheZeroPlaneIsWhereTheBedsPackingFallsToHalfItsBulk) {
  // A bed of φ = 0.6 up to z = 3 D, clear above, in bins of 0.25 D: the 1 D window average
  // is 0.36 at the bin centred at 2.875 and 0.24 at 3.125, so half the bulk, 0.3, is
  // crossed half-way between them, at z = 3 exactly.
  std::vector<double> phi(20, 0.0);
  for (int k = 0; k < 12; ++k) phi[k] = 0.6;
  EXPECT_NEAR(zero_plane_height(phi, 0.25), 3.0, 1e-12);
  // A layered bulk (0.5 and 0.7 alternating) is averaged out by the window.
  for (int k = 0; k < 12; ++k) phi[k] = k % 2 ? 0.7 : 0.5;
  EXPECT_NEAR(zero_plane_height(phi, 0.25), 3.0, 0.13);
  EXPECT_EQ(zero_plane_height({}, 0.25), 0.0);
  EXPECT_EQ(zero_plane_height(std::vector<double>(8, 0.0), 0.25), 0.0);
}

TEST(WallLaw, TheTableGivesTheProfilesValues) {
  // Linear interpolation on a 1e-3 D grid: within 1e-5 of u⁺'s scale of the direct
  // quadrature, below the plane 0, above the table's top the direct value itself.
  for (const double re : {0.3, 10.0, 300.0}) {
    const WallLaw w = law_at(re);
    const WallTable t(w, 0.6, 3, 5.0);
    for (const double h : {-0.7, -0.6, -0.3, 0.0, 0.25, 0.6, 1.3, 4.99}) {
      EXPECT_NEAR(t.mean_u_plus(h), w.mean_over_grain(h, 0.6, 3), 1e-5 * (1.0 + w.u_plus(5.0))) << re << " " << h;
      const double top = w.u_plus(h + 0.6), bottom = w.u_plus(h - 0.6);
      EXPECT_NEAR(t.lift_term(h), top * top - bottom * bottom, 1e-4 * (1.0 + top * top)) << re << " " << h;
    }
    EXPECT_DOUBLE_EQ(t.mean_u_plus(8.0), w.mean_over_grain(8.0, 0.6, 3));
  }
}
