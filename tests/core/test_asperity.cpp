// Asperity-cluster geometry (MODEL.md §3): union area and polar moment against closed forms
// and an independent grid integration, and the geometric friction μ_eff with its inverse.
#include <gtest/gtest.h>

#include <cmath>

#include "core/asperity.hpp"
#include "core/contact_law.hpp"

using namespace sedonset;

namespace {

/// Grid integration of the union's indicator (and r²) on a G × G grid over its
/// bounding box: independent of the arc construction. Error ~ perimeter · h² / area.
UnionMoments grid_moments(const std::vector<Vec<2>>& c, double rho, int G) {
  double lo = 1e300, hi = -1e300;
  for (const auto& p : c) lo = std::min({lo, p[0] - rho, p[1] - rho}), hi = std::max({hi, p[0] + rho, p[1] + rho});
  const double h = (hi - lo) / G;
  double area = 0.0, j = 0.0;
  for (int ix = 0; ix < G; ++ix)
    for (int iy = 0; iy < G; ++iy) {
      // Offsets off the half cell, so that no row of points lines up with a disk centre.
      const Vec<2> q{{lo + (ix + 0.3719) * h, lo + (iy + 0.6281) * h}};
      for (const auto& p : c)
        if (norm2(q - p) < rho * rho) {
          area += h * h;
          j += h * h * norm2(q);
          break;
        }
    }
  return {area, j};
}

}  // namespace

TEST(Asperity, UnionOfDisksMatchesClosedForms) {
  const double r = 0.5, disk = kPi * r * r;
  UnionMoments u = union_of_disks({Vec<2>{{0.0, 0.0}}}, r);
  EXPECT_NEAR(u.area, disk, 1e-15);
  EXPECT_NEAR(u.polar_moment, kPi * std::pow(r, 4) / 2, 1e-15);
  // Coincident disks (a = 0) are one disk.
  u = union_of_disks(asperity_centres(3, 0.0), r);
  EXPECT_NEAR(u.area, disk, 1e-14);
  // Disjoint disks (n = 4, a = 1: neighbours 1.41 apart): n disks, parallel-axis moments.
  u = union_of_disks(asperity_centres(4, 1.0), r);
  EXPECT_NEAR(u.area, 4 * disk, 1e-14);
  EXPECT_NEAR(u.polar_moment, 4 * (kPi * std::pow(r, 4) / 2 + disk * 1.0), 1e-13);
  // Two overlapping disks at distance s: 2πr² minus the lens 2r² acos(s/2r) − (s/2) sqrt(4r² − s²).
  const double s = 0.6;
  u = union_of_disks(asperity_centres(2, s / 2), r);
  const double lens = 2 * r * r * std::acos(s / (2 * r)) - 0.5 * s * std::sqrt(4 * r * r - s * s);
  EXPECT_NEAR(u.area, 2 * disk - lens, 1e-14);
}

TEST(Asperity, UnionAreaAndMomentAgreeWithAGridIntegration) {
  // Every n with several a/d, including rings with a hole in the middle (n = 5, a/d = 0.6)
  // and disjoint asperities (n = 3, a/d = 0.75). A 1500² grid resolves area and moment
  // to about 1e-5 relative; the tolerance is 1e-4.
  const std::pair<int, double> cases[] = {{2, 0.1},  {2, 0.4}, {3, 0.2}, {3, 0.5}, {3, 0.75}, {4, 0.5},
                                          {4, 0.75}, {4, 1.0}, {5, 0.1}, {5, 0.4}, {5, 0.6}};
  for (const auto& [n, ad] : cases) {
    const auto c = asperity_centres(n, ad);
    const UnionMoments exact = union_of_disks(c, 0.5), grid = grid_moments(c, 0.5, 1500);
    EXPECT_NEAR(exact.area / grid.area, 1.0, 1e-4) << n << " " << ad;
    EXPECT_NEAR(exact.polar_moment / grid.polar_moment, 1.0, 1e-4) << n << " " << ad;
  }
}

TEST(Asperity, ClusterShapeHasTheEffectiveDiameter) {
  for (int n = 2; n <= 5; ++n)
    for (double ad : {0.1, 0.4, 0.75}) {
      const ClusterShape c = cluster_shape(n, ad);
      const UnionMoments u = union_of_disks(asperity_centres(n, c.a), 0.5 * c.d);
      EXPECT_NEAR(u.area, kPi / 4, 1e-13) << n << " " << ad;  // D = sqrt(4A/π) = 1
      EXPECT_NEAR(c.a / c.d, ad, 1e-15);
      EXPECT_NEAR(c.inertia_per_mass, u.polar_moment / u.area, 1e-13);
      EXPECT_GE(c.inertia_per_mass, 0.125 - 1e-12);  // no shape of area π/4 beats the disk, D²/8
    }
  EXPECT_THROW(cluster_shape(6, 0.2), std::invalid_argument);
  EXPECT_THROW(cluster_shape(3, -0.1), std::invalid_argument);
}

TEST(Asperity, MuEffMatchesTheTwoAsperityClosedForm) {
  // n = 2: B1, B2 opposite, P at (sqrt(d² − a²), 0); the force B1→P and the line from the
  // contact point to the centre make the angle 2 asin(a/d).
  for (double ad : {0.05, 0.1, 0.2, 0.4, 0.6}) EXPECT_NEAR(mu_eff(2, ad), std::tan(2 * std::asin(ad)), 1e-13) << ad;
  EXPECT_NEAR(max_a_over_d(2), std::sqrt(0.5), 1e-12);  // 2 asin(a/d) = 90°
  // MODEL.md §9's materials span μ_eff ≈ 0.1 … 2 (n = 5, a/d = 0.1 → 0.110; n = 3, a/d = 0.75 → 2.03).
  EXPECT_NEAR(mu_eff(5, 0.1), 0.110, 5e-4);
  EXPECT_NEAR(mu_eff(3, 0.75), 2.030, 5e-4);
  EXPECT_NEAR(mu_eff(4, 1.0), 2.000, 1e-9);  // square: the angle is atan 2 exactly
}

TEST(Asperity, InverseRoundTripsAndRangesAreErrors) {
  for (int n = 2; n <= 5; ++n) {
    for (double mu : {0.1, 0.6, 2.0, 5.0}) {
      const double ad = a_over_d_for_mu_eff(n, mu);
      EXPECT_NEAR(mu_eff(n, ad), mu, 1e-9 * mu) << n;
    }
    EXPECT_THROW(mu_eff(n, 0.0), std::invalid_argument);
    EXPECT_THROW(mu_eff(n, max_a_over_d(n) * 1.01), std::invalid_argument);
    EXPECT_THROW(a_over_d_for_mu_eff(n, -1.0), std::invalid_argument);
  }
  try {
    mu_eff(2, 0.9);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--a-over-d 0.9: for n = 2"), std::string::npos) << e.what();
  }
}
