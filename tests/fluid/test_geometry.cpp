// Exact overlap measures against closed forms and an independent numerical integral.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>

#include "fluid/geometry.hpp"

using namespace sedonset::geometry;

namespace {
// Independent reference: integrate along the line of centres. 3D: cross-sections of
// both balls are concentric disks, so the overlap is ∫ π min(ρ1², ρ2²) dx; 2D: ∫ 2 min(h1, h2) dx.
double overlap_by_integral(int dim, double r1, double r2, double d) {
  const int n = 200000;
  const double a = std::max(-r1, d - r2), b = std::min(r1, d + r2);
  if (b <= a) return 0.0;
  double s = 0.0;
  const double h = (b - a) / n;
  for (int k = 0; k < n; ++k) {
    const double x = a + (k + 0.5) * h;
    const double q1 = r1 * r1 - x * x, q2 = r2 * r2 - (x - d) * (x - d);
    const double q = std::max(0.0, std::min(q1, q2));
    s += dim == 3 ? M_PI * q : 2.0 * std::sqrt(q);
  }
  return s * h;
}
}  // namespace

TEST(Geometry, DiskOverlapClosedForms) {
  EXPECT_EQ(disk_overlap(1.0, 1.0, 2.0), 0.0);                                         // touching
  EXPECT_DOUBLE_EQ(disk_overlap(2.0, 0.5, 1.0), M_PI * 0.25);                          // contained
  EXPECT_NEAR(disk_overlap(1.0, 1.0, 1.0), 2 * M_PI / 3 - std::sqrt(3.0) / 2, 1e-14);  // unit lens at d = 1
  EXPECT_NEAR(disk_overlap(1.0, 1.0, 0.0), M_PI, 1e-14);
}

TEST(Geometry, BallOverlapClosedForms) {
  EXPECT_EQ(ball_overlap(1.0, 1.0, 2.0), 0.0);
  EXPECT_DOUBLE_EQ(ball_overlap(2.0, 0.5, 1.0), 4.0 / 3.0 * M_PI * 0.125);
  EXPECT_NEAR(ball_overlap(1.0, 1.0, 1.0), 5.0 * M_PI / 12.0, 1e-14);  // unit balls at d = 1
}

TEST(Geometry, OverlapsMatchIndependentIntegral) {
  // Midpoint rule with 2e5 points: error ~1e-9 for the smooth 3D integrand; the 2D one
  // has square-root ends, so ~1e-7.
  for (double d : {0.3, 0.9, 1.4, 1.9, 2.4}) {
    EXPECT_NEAR(ball_overlap(1.6, 0.55, d), overlap_by_integral(3, 1.6, 0.55, d), 1e-8) << d;
    EXPECT_NEAR(disk_overlap(1.6, 0.55, d), overlap_by_integral(2, 1.6, 0.55, d), 1e-6) << d;
  }
}

TEST(Geometry, BelowPlaneAndSlabs) {
  EXPECT_NEAR(below_plane<3>(1.0, 0.0), 2.0 / 3.0 * M_PI, 1e-14);  // half ball
  EXPECT_NEAR(below_plane<2>(1.0, 0.0), M_PI / 2, 1e-14);          // half disk
  EXPECT_EQ(below_plane<3>(1.0, 1.0), 0.0);
  EXPECT_NEAR(below_plane<3>(1.0, -1.0), 4.0 / 3.0 * M_PI, 1e-14);
  // Cap of height h = 0.5 of a unit ball: π h² (3 − h)/3.
  EXPECT_NEAR(below_plane<3>(1.0, 0.5), M_PI * 0.25 * 2.5 / 3.0, 1e-14);
  // Slabs tile the grain exactly.
  for (double zc : {0.37, 1.0, 2.61}) {
    double s2 = 0, s3 = 0;
    for (int k = -10; k < 20; ++k) {
      s2 += in_slab<2>(0.55, zc, 0.25 * k, 0.25 * (k + 1));
      s3 += in_slab<3>(0.55, zc, 0.25 * k, 0.25 * (k + 1));
    }
    EXPECT_NEAR(s2, measure<2>(0.55), 1e-13);
    EXPECT_NEAR(s3, measure<3>(0.55), 1e-13);
  }
  EXPECT_NEAR(in_slab<3>(1.0, 0.0, 0.0, 5.0), 2.0 / 3.0 * M_PI, 1e-14);
}

namespace {
/// Distance in units in the last place between two finite doubles of the same sign
/// (or zero): the count of representable doubles between them.
std::int64_t ulps_apart(double a, double b) {
  std::int64_t ia = 0, ib = 0;
  std::memcpy(&ia, &a, sizeof a);
  std::memcpy(&ib, &b, sizeof b);
  return ia > ib ? ia - ib : ib - ia;
}
}  // namespace

TEST(Geometry, AcosPolyIsWithinOneUlpOfLibm) {
  // acos_poly replaces std::acos in the disk lens so that the vector probe pass can give
  // the scalar bits. Its polynomial is SLEEF's (max error 1 ulp claimed there): checked
  // against glibc's acos (itself correctly rounded to < 1 ulp) on a dense grid of [−1, 1],
  // on both sides of the branch point |x| = 1/2 and at the ends, where acos(x) → 0 makes
  // a relative error easiest to see.
  std::int64_t worst = 0;
  double worst_x = 0.0;
  auto check = [&](double x) {
    const std::int64_t u = ulps_apart(acos_poly(x), std::acos(x));
    if (u > worst) worst = u, worst_x = x;
  };
  constexpr int kGrid = 2000001;
  for (int k = 0; k < kGrid; ++k) check(-1.0 + 2.0 * k / (kGrid - 1));
  for (const double edge : {0.5, -0.5, 1.0, -1.0, 0.0, -0.0})
    for (int k = -2000; k <= 2000; ++k) {
      const double x = edge + k * 1e-16 * (edge == 0.0 ? 1e-200 : 1.0);
      if (std::abs(x) <= 1.0) check(x);
    }
  EXPECT_LE(worst, 1) << "at x = " << worst_x;
  EXPECT_EQ(acos_poly(1.0), 0.0);
  EXPECT_EQ(acos_poly(-1.0), M_PI);
  EXPECT_EQ(acos_poly(0.0), M_PI / 2);
  // Not the same function by accident: the polynomial is not glibc's, so some results
  // differ in the last bit (if none did, this test would not be testing acos_poly).
  int differ = 0;
  for (int k = 0; k < 10001; ++k) {
    const double x = -1.0 + 2.0 * k / 10000.0;
    differ += acos_poly(x) != std::acos(x);
  }
  EXPECT_GT(differ, 0);
}
