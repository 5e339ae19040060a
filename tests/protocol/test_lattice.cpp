#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "fluid/geometry.hpp"
#include "protocol/lattice.hpp"

using namespace sedonset;

TEST(BoxForBed, FollowsFromNFillAndPhi) {
  const auto s2 = Bidisperse::from_ratio(1.4);
  EXPECT_NEAR(s2.small, 2.0 / 2.4, 1e-15);
  EXPECT_NEAR(0.5 * (s2.small + s2.large), 1.0, 1e-15);  // number-mean diameter is D
  const double A = 0.5 * (M_PI / 4) * (s2.small * s2.small + s2.large * s2.large);
  EXPECT_NEAR((box_for_bed<2>(200, s2, 10.0, 0.82, 0, 0).length[0]), 200 * A / (0.82 * 10.0), 1e-12);

  const auto s3 = Bidisperse::from_ratio(1.2);
  const double V = 0.5 * (M_PI / 6) * (std::pow(s3.small, 3) + std::pow(s3.large, 3));
  const Box<3> b = box_for_bed<3>(400, s3, 5.0, 0.6, 0, 0);
  EXPECT_NEAR(b.length[0] * b.length[1], 400 * V / 3.0, 1e-10);
  EXPECT_DOUBLE_EQ(b.length[0], b.length[1]);
  const Box<3> c = box_for_bed<3>(400, s3, 5.0, 0.6, 0, 4.0);  // cross-stream width given
  EXPECT_DOUBLE_EQ(c.length[1], 4.0);
  EXPECT_NEAR(c.length[0] * 4.0, 400 * V / 3.0, 1e-10);
}

TEST(LatticeStart, HalfAndHalfOnDistinctSitesAboveTheFloor) {
  const auto s = Bidisperse::from_ratio(1.2);
  const Box<3> box = box_for_bed<3>(101, s, 5.0, 0.6, 0, 0);
  Rng rng(9);
  const Grains<3> g = lattice_start<3>(101, s, box, rng, 0.05);
  ASSERT_EQ(g.size(), 101u);
  int small = 0;
  for (auto sp : g.species) small += sp == Species::kSmall;
  EXPECT_EQ(small, 50);
  for (std::size_t i = 0; i < g.size(); ++i) {
    EXPECT_GE(g.x[i][2], 0.5 * s.large);
    EXPECT_LT(g.x[i][0], box.length[0]);
    for (std::size_t j = 0; j < i; ++j) {
      Vec<3> d = g.x[i] - g.x[j];
      for (int k = 0; k < 2; ++k) d[k] -= box.length[k] * std::round(d[k] / box.length[k]);
      EXPECT_GE(norm(d), s.large - 1e-12);  // lattice spacing ≥ D_l, also across the edge
    }
  }
}

TEST(LatticeStart, SeedDecidesOrderAndVelocities) {
  const auto s = Bidisperse::from_ratio(1.4);
  const Box<2> box = box_for_bed<2>(50, s, 5.0, 0.82, 0, 0);
  Rng a(1), b(1), c(2);
  const auto ga = lattice_start<2>(50, s, box, a, 0.05);
  const auto gb = lattice_start<2>(50, s, box, b, 0.05);
  const auto gc = lattice_start<2>(50, s, box, c, 0.05);
  EXPECT_EQ(ga.species, gb.species);
  EXPECT_EQ(ga.v, gb.v);
  EXPECT_NE(ga.species, gc.species);
}

TEST(LatticeStart, SpacingFactorAndGapUnderTheLattice) {
  // system.lattice_spacing = 1.5, system.lattice_z0 = 2: a horizontal spacing of
  // L/floor(L/(1.5 D_l)) ≥ 1.5 D_l, the same vertical spacing, the lowest centres at 2 + a_z/2.
  const auto s = Bidisperse::from_ratio(1.2);
  const Box<3> box = box_for_bed<3>(100, s, 5.0, 0.6, 0, 0);
  Rng rng(9);
  const Grains<3> g = lattice_start<3>(100, s, box, rng, 0.05, 0.0, 1.5, 2.0);
  const int per = static_cast<int>(std::floor(box.length[0] / (1.5 * s.large)));
  const double a = box.length[0] / per;
  double zmin = 1e9, zmax = 0;
  for (std::size_t i = 0; i < g.size(); ++i) zmin = std::min(zmin, g.x[i][2]), zmax = std::max(zmax, g.x[i][2]);
  EXPECT_NEAR(zmin, 2.0 + 0.5 * a, 1e-12);
  const int layers = (100 + per * per - 1) / (per * per);
  EXPECT_NEAR(zmax, 2.0 + (layers - 0.5) * a, 1e-12);
  EXPECT_GE(a, 1.5 * s.large);
}
