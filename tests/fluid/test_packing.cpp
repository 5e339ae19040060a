// The exact local packing fraction against closed forms (SPEC §4): an isolated grain,
// touching and overlapping pairs, a grain at the floor, a regular lattice, a grain
// across the periodic edge, a grain among its own images; the lift asymmetry.
#include <gtest/gtest.h>

#include <cmath>

#include "fluid/geometry.hpp"
#include "fluid/packing.hpp"
#include "helpers.hpp"

using namespace sedonset;
using geometry::measure;

namespace {

constexpr double kDl = 1.2;  // the probe adds D_l to the grain radius

template <int D>
void compute(Grains<D>& g, const Box<D>& box, bool lift = false) {
  NeighborLists<D> nl(kDl, probe_reach(kDl, lift), 0.3);
  nl.build(g, box);
  PackingScratch s;
  local_packing(g, nl, kDl, lift, s);
}

// Closed forms for the lens of two balls/disks, written out independently of
// geometry.hpp: sum of two caps (3D), two circular segments (2D).
// A grain within R − r of the probe centre lies wholly inside it; note that with
// D_l ≥ D_j a touching neighbour always does (R_i + D_l − R_j ≥ R_i + R_j).
double lens3(double R, double r, double d) {
  if (d >= R + r) return 0.0;
  if (d <= R - r) return 4.0 / 3.0 * M_PI * r * r * r;
  const double x = (d * d + R * R - r * r) / (2 * d);  // plane of the intersection circle
  const double h1 = R - x, h2 = r - (d - x);
  auto cap = [](double rad, double h) { return M_PI * h * h * (3 * rad - h) / 3; };
  return cap(R, h1) + cap(r, h2);
}
double lens2(double R, double r, double d) {
  if (d >= R + r) return 0.0;
  if (d <= R - r) return M_PI * r * r;
  const double x = (d * d + R * R - r * r) / (2 * d);
  auto seg = [](double rad, double a) { return rad * rad * std::acos(a / rad) - a * std::sqrt(rad * rad - a * a); };
  return seg(R, x) + seg(r, d - x);
}

}  // namespace

TEST(LocalPacking, IsolatedGrain) {
  Grains<3> g3;
  g3.add({5, 5, 20}, 1.0, Species::kSmall);
  compute(g3, testkit::cube<3>(10.0));
  EXPECT_NEAR(g3.phi[0], std::pow(0.5 / (0.5 + kDl), 3), 1e-15);  // (R/(R + D_l))³
  Grains<2> g2;
  g2.add({5, 20}, 1.0, Species::kSmall);
  compute(g2, testkit::cube<2>(10.0));
  EXPECT_NEAR(g2.phi[0], std::pow(0.5 / (0.5 + kDl), 2), 1e-15);
}

TEST(LocalPacking, TouchingAndOverlappingPairs) {
  // Touching (R_i + R_j = 1.1), overlapping, then apart so that the neighbour is only
  // partly inside the probe (d > P − R_j).
  for (double d : {1.1, 0.9, 1.5, 2.0, 2.25}) {
    Grains<3> g;
    g.add({5, 5, 20}, 1.0, Species::kSmall);
    g.add({5 + d, 5, 20}, 1.2, Species::kLarge);
    compute(g, testkit::cube<3>(12.0));
    const double P0 = 0.5 + kDl, P1 = 0.6 + kDl;
    EXPECT_NEAR(g.phi[0], (measure<3>(0.5) + lens3(P0, 0.6, d)) / measure<3>(P0), 1e-13) << d;
    EXPECT_NEAR(g.phi[1], (measure<3>(0.6) + lens3(P1, 0.5, d)) / measure<3>(P1), 1e-13) << d;

    Grains<2> h;
    h.add({5, 20}, 1.0, Species::kSmall);
    h.add({5 + d, 20}, 1.2, Species::kLarge);
    compute(h, testkit::cube<2>(12.0));
    EXPECT_NEAR(h.phi[0], (measure<2>(0.5) + lens2(P0, 0.6, d)) / measure<2>(P0), 1e-13) << d;
    EXPECT_NEAR(h.phi[1], (measure<2>(0.6) + lens2(P1, 0.5, d)) / measure<2>(P1), 1e-13) << d;
  }
}

TEST(LocalPacking, GrainAtTheFloorCountsTheFloorAsSolid) {
  const double z = 0.5;  // resting on the floor
  const double P = 0.5 + kDl, h = P - z;
  Grains<3> g;
  g.add({5, 5, z}, 1.0, Species::kSmall);
  compute(g, testkit::cube<3>(10.0));
  const double cap = M_PI * h * h * (3 * P - h) / 3;
  EXPECT_NEAR(g.phi[0], (measure<3>(0.5) + cap) / measure<3>(P), 1e-14);
  Grains<2> g2;
  g2.add({5, z}, 1.0, Species::kSmall);
  compute(g2, testkit::cube<2>(10.0));
  const double seg = P * P * std::acos(z / P) - z * std::sqrt(P * P - z * z);
  EXPECT_NEAR(g2.phi[0], (measure<2>(0.5) + seg) / measure<2>(P), 1e-14);
}

TEST(LocalPacking, RegularLatticeEveryGrainAlike) {
  // Simple cubic lattice of spacing a, periodic in x, y, far above the floor and many
  // layers deep: a grain in the middle layer sees the lattice shells at a, a√2, a√3, 2a.
  const double a = 1.0, dg = 1.0;
  const int m = 6, layers = 9;
  Grains<3> g;
  for (int k = 0; k < layers; ++k)
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) g.add({(i + 0.5) * a, (j + 0.5) * a, 30 + k * a}, dg, Species::kSmall);
  compute(g, testkit::cube<3>(m * a));
  const double P = 0.5 * dg + kDl;
  double expect = measure<3>(0.5 * dg);
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j)
      for (int k = -3; k <= 3; ++k)
        if (i || j || k) expect += lens3(P, 0.5 * dg, a * std::sqrt(double(i * i + j * j + k * k)));
  expect /= measure<3>(P);
  const int mid = (layers / 2) * m * m;
  for (int q = 0; q < m * m; ++q) EXPECT_NEAR(g.phi[mid + q], expect, 1e-12) << q;
}

TEST(LocalPacking, PairAcrossThePeriodicEdgeEqualsPairInTheMiddle) {
  Grains<3> edge, mid;
  edge.add({0.2, 3, 20}, 1.0, Species::kSmall);
  edge.add({7.4, 3, 20}, 1.2, Species::kLarge);  // 0.8 apart through x = 0 ≡ 8
  mid.add({4.0, 3, 20}, 1.0, Species::kSmall);
  mid.add({4.8, 3, 20}, 1.2, Species::kLarge);
  compute(edge, testkit::cube<3>(8.0));
  compute(mid, testkit::cube<3>(8.0));
  EXPECT_NEAR(edge.phi[0], mid.phi[0], 1e-14);
  EXPECT_NEAR(edge.phi[1], mid.phi[1], 1e-14);
}

TEST(LocalPacking, GrainAmongItsOwnImages) {
  // One disk in a 2D box of length 1.3 < probe reach: its images at ±1.3, ±2.6 lie in its probe.
  const double L = 1.3, P = 0.5 + kDl;
  Grains<2> g;
  g.add({0.4, 20}, 1.0, Species::kSmall);
  compute(g, testkit::cube<2>(L));
  double expect = measure<2>(0.5);
  for (int k = 1; k <= 3; ++k) expect += 2 * lens2(P, 0.5, k * L);
  EXPECT_NEAR(g.phi[0], expect / measure<2>(P), 1e-13);
}

TEST(LocalPacking, ClampedAtOne) {
  Grains<2> g;
  g.add({5, 0.05}, 1.0, Species::kSmall);  // pressed into the floor: probe mostly below it
  for (int k = 0; k < 6; ++k) g.add({4.2 + 0.3 * k, 0.5}, 1.0, Species::kSmall);
  compute(g, testkit::cube<2>(10.0));
  for (double p : g.phi) EXPECT_LE(p, 1.0);
}

TEST(Lift, PointsUpAtTheSurfaceVanishesDeepAndAbove) {
  const double a = 1.0;
  const int m = 5, layers = 8;
  Grains<3> g;
  for (int k = 0; k < layers; ++k)
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) g.add({(i + 0.5) * a, (j + 0.5) * a, 0.5 + k * a}, 1.0, Species::kSmall);
  g.add({2.0, 2.0, 40.0}, 1.0, Species::kSmall);  // far above the bed
  compute(g, testkit::cube<3>(m * a), true);
  const int top = (layers - 1) * m * m, deep = 4 * m * m;
  EXPECT_GT(g.lift[top], 0.5);  // upper probe half empty: Δφ of order φ_bed/2 → l ~ 1
  // A lattice plane is a mirror plane of the lattice: the two probes see the same solid.
  EXPECT_NEAR(g.lift[deep], 0.0, 1e-12);
  EXPECT_EQ(g.lift.back(), 0.0);
}

TEST(Lift, ExactForAPairThatOnlyTheShiftedProbesReach) {
  // Grain j straight above grain i, beyond i's own probe (d > P_i + R_j) but within its
  // upper lift probe (centre R_i higher): Δφ_i = −lens(P_i, R_j, d − R_i)/|P_i|, and
  // symmetrically j's lower probe sees i. Both grains far above the floor.
  const double ri = 0.5, rj = 0.6, Pi = ri + kDl, Pj = rj + kDl;
  for (double d : {Pi + rj + 0.1, Pi + rj + 0.45}) {
    Grains<3> g;
    g.add({5, 5, 20}, 2 * ri, Species::kSmall);
    g.add({5, 5, 20 + d}, 2 * rj, Species::kLarge);
    compute(g, testkit::cube<3>(12.0), true);
    EXPECT_NEAR(g.phi[0], measure<3>(ri) / measure<3>(Pi), 1e-15) << d;  // own probe: alone
    EXPECT_NEAR(g.lift[0], -lens3(Pi, rj, d - ri) / measure<3>(Pi) / 0.3, 1e-13) << d;
    EXPECT_NEAR(g.lift[1], lens3(Pj, ri, d - rj) / measure<3>(Pj) / 0.3, 1e-13) << d;
    EXPECT_LT(g.lift[0], -1e-4);  // the case really is reached
  }
}

TEST(LayerPacking, ProfileHoldsAllTheSolid) {
  Grains<3> g;
  Rng rng(5);
  for (int i = 0; i < 50; ++i)
    g.add({rng.uniform() * 6, rng.uniform() * 6, 0.6 + rng.uniform() * 4}, 1.0, Species::kSmall);
  const Box<3> box = testkit::cube<3>(6.0);
  std::vector<double> prof;
  layer_profile(g, box, 0.25, prof);
  double solid = 0.0;
  for (double p : prof) solid += p * box.area() * 0.25;
  EXPECT_NEAR(solid, 50 * measure<3>(0.5), 1e-10);
}
