// The exact local packing fraction against closed forms (MODEL.md §4): an isolated grain,
// touching and overlapping pairs, a grain at the floor, a regular lattice, a grain
// across the periodic edge, a grain among its own images; the lift asymmetry.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "analysis/phi_layers.hpp"
#include "core/packing.hpp"
#include "core/parallel.hpp"
#include "core/probe_simd.hpp"
#include "core/rng.hpp"
#include "fluid/geometry.hpp"
#include "helpers.hpp"

using namespace sedonset;
using geometry::measure;

namespace {

using testkit::kDl;

template <int D>
void compute(Grains<D>& g, const Box<D>& box, bool lift = false, PhiMode mode = PhiMode::kLocal) {
  NeighborLists<D> nl(kDl, probe_reach(kDl, lift), 0.3);
  nl.build(g, box);
  PackingScratch s;
  local_packing(g, nl, kDl, lift, s, 1, mode);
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

TEST(LocalPacking, OthersLeavesTheGrainItselfOut) {
  // fluid.phi = "others": the same lenses, without the grain's own volume.
  Grains<3> alone;
  alone.add({5, 5, 20}, 1.0, Species::kSmall);
  compute(alone, testkit::cube<3>(10.0), false, PhiMode::kOthers);
  EXPECT_EQ(alone.phi[0], 0.0);
  for (double d : {0.9, 1.5, 2.0}) {
    Grains<3> g;
    g.add({5, 5, 20}, 1.0, Species::kSmall);
    g.add({5 + d, 5, 20}, 1.2, Species::kLarge);
    compute(g, testkit::cube<3>(12.0), false, PhiMode::kOthers);
    const double P0 = 0.5 + kDl, P1 = 0.6 + kDl;
    EXPECT_NEAR(g.phi[0], lens3(P0, 0.6, d) / measure<3>(P0), 1e-13) << d;
    EXPECT_NEAR(g.phi[1], lens3(P1, 0.5, d) / measure<3>(P1), 1e-13) << d;
  }
  // The floor's part still counts as covered.
  Grains<2> f;
  f.add({5, 0.5}, 1.0, Species::kSmall);
  compute(f, testkit::cube<2>(10.0), false, PhiMode::kOthers);
  const double P = 0.5 + kDl;
  EXPECT_NEAR(f.phi[0], (P * P * std::acos(0.5 / P) - 0.5 * std::sqrt(P * P - 0.25)) / measure<2>(P), 1e-14);
}

TEST(LocalPacking, CentresCountsWholeGrainsWhoseCentreIsInTheProbe) {
  // fluid.phi = "centres": grain j counts with its whole volume exactly when its centre
  // lies within grain i's probe radius, and not at all otherwise, though part of it is in.
  const double P0 = 0.5 + kDl, P1 = 0.6 + kDl;  // 1.7 and 1.8
  for (double d : {0.9, 1.69, 1.75, 2.0}) {
    Grains<3> g;
    g.add({5, 5, 20}, 1.0, Species::kSmall);
    g.add({5 + d, 5, 20}, 1.2, Species::kLarge);
    compute(g, testkit::cube<3>(12.0), false, PhiMode::kCentres);
    EXPECT_NEAR(g.phi[0], (measure<3>(0.5) + (d < P0 ? measure<3>(0.6) : 0.0)) / measure<3>(P0), 1e-14) << d;
    EXPECT_NEAR(g.phi[1], (measure<3>(0.6) + (d < P1 ? measure<3>(0.5) : 0.0)) / measure<3>(P1), 1e-14) << d;
    Grains<2> h;
    h.add({5, 20}, 1.0, Species::kSmall);
    h.add({5 + d, 20}, 1.2, Species::kLarge);
    compute(h, testkit::cube<2>(12.0), false, PhiMode::kCentres);
    EXPECT_NEAR(h.phi[0], (measure<2>(0.5) + (d < P0 ? measure<2>(0.6) : 0.0)) / measure<2>(P0), 1e-14) << d;
  }
}

namespace {
/// The horizontal average of the exact probe coverage at height zc, by brute force: the
/// probe placed at every node of a fine periodic grid, Σ_j |grain_j ∩ P| over the nearest
/// images plus the part below the floor, averaged. Independent of the slab profile.
template <int D>
double brute_layer_phi(const Grains<D>& g, const Box<D>& box, double P, double zc, int nodes) {
  double sum = 0.0;
  long count = 0;
  const int ny = D == 3 ? nodes : 1;
  for (int a = 0; a < nodes; ++a)
    for (int b = 0; b < ny; ++b) {
      Vec<D> c{};
      c[0] = (a + 0.5) * box.length[0] / nodes;
      if constexpr (D == 3) c[1] = (b + 0.5) * box.length[1] / nodes;
      c[kZ<D>] = zc;
      double cov = geometry::below_plane<D>(P, zc);
      for (std::size_t j = 0; j < g.size(); ++j) {
        Vec<D> d = g.x[j] - c;
        for (int k = 0; k < kZ<D>; ++k) d[k] -= box.length[k] * std::round(d[k] / box.length[k]);
        cov += geometry::overlap<D>(P, 0.5 * g.diameter[j], norm(d));
      }
      sum += std::min(1.0, cov / geometry::measure<D>(P));
      ++count;
    }
  return sum / static_cast<double>(count);
}
}  // namespace

TEST(LayerPacking, IsTheHorizontalAverageOfTheProbePhi) {
  // fluid.phi = "layer" against the brute-force average over probe positions, at heights
  // inside, at the surface of and above a random bed. With 0.01 D bins the profile's
  // binning error is below 1e-4; the 3D grid of 60² nodes over 4 D averages to ~1e-4
  // (the coverage is smooth in the position); 2D uses 4000 nodes.
  // Grains on a jittered lattice of spacing 1.25 (diameters 0.9 and 1.2, jitter ±0.02):
  // no two overlap and none crosses the floor, so no clamp at 1 acts on either side.
  Rng rng(7);
  Grains<3> g;
  const Box<3> box = testkit::cube<3>(5.0);
  auto jit = [&] { return 0.04 * (rng.uniform() - 0.5); };
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) {
        const bool large = (i + j + k) % 2;
        g.add({1.25 * (i + 0.5) + jit(), 1.25 * (j + 0.5) + jit(), 0.62 + 1.25 * k + jit()}, large ? 1.2 : 0.9,
              large ? Species::kLarge : Species::kSmall);
      }
  std::vector<double> prof;
  layer_profile(g, box, 0.01, prof);
  for (double z : {0.3, 1.0, 2.2, 3.4, 4.5}) {
    const double P = 0.45 + kDl;
    EXPECT_NEAR(layer_probe_phi<3>(prof, 0.01, P, z), brute_layer_phi(g, box, P, z, 60), 3e-4) << z;
  }
  Grains<2> h;
  const Box<2> b2 = testkit::cube<2>(5.0);
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 4; ++i) {
      const bool large = (i + k) % 2;
      h.add({1.25 * (i + 0.5) + jit(), 0.62 + 1.25 * k + jit()}, large ? 1.2 : 0.9,
            large ? Species::kLarge : Species::kSmall);
    }
  layer_profile(h, b2, 0.01, prof);
  for (double z : {0.4, 1.5, 3.0, 4.2}) {
    const double P = 0.6 + kDl;
    EXPECT_NEAR(layer_probe_phi<2>(prof, 0.01, P, z), brute_layer_phi(h, b2, P, z, 4000), 3e-4) << z;
  }
  // Far above everything only nothing is covered; deep below the floor everything is.
  layer_profile(g, box, 0.25, prof);
  EXPECT_EQ(layer_probe_phi<3>(prof, 0.25, 1.5, 10.0), 0.0);
  EXPECT_EQ(layer_probe_phi<3>(prof, 0.25, 1.5, -2.0), 1.0);
}

TEST(PhiLayers, EachColumnIsTheMeanOverTheGrainsOfItsLayer) {
  // analysis/phi_layers: the local, others and layer columns are the means, over the
  // grains centred in each layer, of local_packing (both modes) and of layer_probe_phi at
  // the grain's height; "others" lies below "local" by each grain's own volume over its
  // probe, (R/(R + D_l))³.
  Rng rng(3);
  Grains<3> g;
  const Box<3> box = testkit::cube<3>(5.0);
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i)
        g.add({1.25 * (i + 0.5) + 0.02 * rng.uniform(), 1.25 * (j + 0.5), 0.6 + 1.25 * k}, 1.0, Species::kSmall);
  const std::vector<PhiLayerRow> rows = phi_layers<3>(g, box, kDl, 0.25, 1.25);
  ASSERT_EQ(rows.size(), 3u);
  Grains<3> h = g;
  compute(h, box);
  std::vector<double> prof;
  layer_profile(g, box, 0.25, prof);
  for (int k = 0; k < 3; ++k) {
    double local = 0, layer = 0;
    for (int q = 0; q < 16; ++q) {
      local += h.phi[16 * k + q] / 16;
      layer += layer_probe_phi<3>(prof, 0.25, 0.5 + kDl, g.x[16 * k + q][2]) / 16;
    }
    EXPECT_EQ(rows[k].grains, 16);
    EXPECT_NEAR(rows[k].local, local, 1e-14);
    EXPECT_NEAR(rows[k].layer, layer, 1e-14);
    EXPECT_NEAR(rows[k].local - rows[k].others, std::pow(0.5 / (0.5 + kDl), 3), 1e-14);
  }
}

namespace {

/// The Highway probe pass (core/probe_simd) against the scalar reference, bit for bit:
/// a dense polydisperse bed in a box so small (3 D) that grains meet their own images,
/// some grains below a probe radius off the floor, both counting modes, one and two
/// threads. A probe radius of 2.7 D gives 3D rows of more than 64 pairs, so the kernel's
/// block loop wraps too (that loop is the same code in 2D).
template <int D>
void expect_vector_kernel_gives_scalar_bits(int grains, double height) {
  for (const double dl : {1.2, 2.2}) {
    Rng rng(11);
    Grains<D> base;
    const Box<D> box = testkit::cube<D>(3.0);
    for (int k = 0; k < grains; ++k) {
      const double d = rng.uniform() < 0.5 ? 1.0 : 1.2;
      Vec<D> x{};
      for (int a = 0; a + 1 < D; ++a) x[a] = 3.0 * rng.uniform();
      x[kZ<D>] = 0.3 + height * rng.uniform();
      base.add(x, d, d > 1.1 ? Species::kLarge : Species::kSmall);
    }
    for (const bool lift : {false, true}) {
      NeighborLists<D> nl(dl, probe_reach(dl, lift), 0.3);
      Grains<D> g = base;
      nl.build(g, box);
      std::size_t longest = 0;
      for (std::size_t i = 0; i < g.size(); ++i)
        longest = std::max<std::size_t>(longest, nl.probe().start[i + 1] - nl.probe().start[i]);
      if (D == 3 && dl > 2.0) {
        EXPECT_GT(longest, 64u);
      }
      for (const PhiMode mode : {PhiMode::kLocal, PhiMode::kOthers})
        for (const int threads : {1, 2}) {
          Grains<D> scalar = g, vector = g;
          PackingScratch ss, sv;
          local_packing(scalar, nl, dl, lift, ss, 1, mode, PhiKernel::kScalar);
          local_packing(vector, nl, dl, lift, sv, threads, mode, PhiKernel::kVector);
          // On one thread (60 grains never get two) the vector pass adds the partner sums
          // straight on, and leaves them zero; PartnerSumsGiveTheSlotsBits has the slots.
          ASSERT_EQ(sv.partner_phi.size(), g.size());
          EXPECT_EQ(std::count(sv.partner_phi.begin(), sv.partner_phi.end(), 0.0), static_cast<long>(g.size()));
          std::size_t differ = 0, lift_differ = 0;
          for (std::size_t i = 0; i < g.size(); ++i)
            differ += scalar.phi[i] != vector.phi[i], lift_differ += scalar.lift[i] != vector.lift[i];
          EXPECT_EQ(differ, 0u) << D << "D, D_l " << dl << ", lift " << lift << ", " << probe_simd_target()
                                << ", threads " << threads;
          EXPECT_EQ(lift_differ, 0u) << D << "D, D_l " << dl << ", " << probe_simd_target() << ", threads " << threads;
          // Not a vacuous comparison: the bed is dense and covers the clamp's both sides,
          // and with lift the probes above and below differ, by various amounts.
          const auto [lo, hi] = std::minmax_element(vector.phi.begin(), vector.phi.end());
          EXPECT_LT(*lo, 0.9);
          EXPECT_GT(*hi, 0.3);
          if (lift) {
            const auto [l_lo, l_hi] = std::minmax_element(vector.lift.begin(), vector.lift.end());
            EXPECT_GT(*l_hi, 0.1);
            EXPECT_LT(*l_lo, *l_hi - 0.1);
          }
        }
    }
  }
}

}  // namespace

TEST(Packing, VectorKernelGivesTheScalarBits) { expect_vector_kernel_gives_scalar_bits<3>(60, 8.0); }

/// The vector pass's two forms of the partner sums: added straight on (one thread) or
/// through the slots (two threads, from 2000 grains on), against the scalar slots, in
/// 3D and 2D, each pass twice in a row (the second starts from the partner sums the
/// first left).
template <int D>
void expect_partner_sums_give_the_slots_bits(int grains, double side, double height) {
  Rng rng(17);
  Grains<D> g;
  const Box<D> box = testkit::cube<D>(side);
  for (int k = 0; k < grains; ++k) {
    const double d = rng.uniform() < 0.5 ? 1.0 : 1.2;
    Vec<D> x{};
    for (int a = 0; a + 1 < D; ++a) x[a] = side * rng.uniform();
    x[kZ<D>] = 0.3 + height * rng.uniform();
    g.add(x, d, d > 1.1 ? Species::kLarge : Species::kSmall);
  }
  const double dl = 1.2;
  NeighborLists<D> nl(dl, probe_reach(dl, false), 0.3);
  nl.build(g, box);
  ASSERT_EQ(team_size(2, g.size()), 2);
  Grains<D> scalar = g, one = g, two = g;
  PackingScratch ss, s1, s2;
  for (int pass = 0; pass < 2; ++pass) {
    local_packing(scalar, nl, dl, false, ss, 1, PhiMode::kLocal, PhiKernel::kScalar);
    local_packing(one, nl, dl, false, s1, 1, PhiMode::kLocal, PhiKernel::kVector);
    local_packing(two, nl, dl, false, s2, 2, PhiMode::kLocal, PhiKernel::kVector);
    std::size_t differ = 0, slots = 0;
    for (std::size_t i = 0; i < g.size(); ++i) differ += (one.phi[i] != scalar.phi[i]) + (two.phi[i] != scalar.phi[i]);
    for (std::size_t q = 0; q < ss.phi.size(); ++q) slots += s2.phi[q] != ss.phi[q];
    EXPECT_EQ(differ, 0u) << D << "D, pass " << pass;
    EXPECT_EQ(slots, 0u) << D << "D, pass " << pass;
  }
  EXPECT_EQ(s1.partner_phi.size(), g.size());  // one thread: straight on
  EXPECT_TRUE(s2.partner_phi.empty());         // two: the slots
  const auto [lo, hi] = std::minmax_element(one.phi.begin(), one.phi.end());
  EXPECT_LT(*lo, 0.9);  // not vacuous: many partners, both sides of the clamp
  EXPECT_GT(*hi, 0.3);
}

TEST(Packing, PartnerSumsGiveTheSlotsBits) {
  expect_partner_sums_give_the_slots_bits<3>(2400, 12.0, 30.0);
  expect_partner_sums_give_the_slots_bits<2>(2400, 100.0, 30.0);
}

TEST(Packing, VectorKernelGivesTheScalarBitsIn2D) {
  // Disks: the lens takes four acos per pair (geometry::acos_poly, the same polynomial in
  // scalar code and in every lane), on both sides of its branch point |c| = 1/2 and at
  // c < 0 (a partner whose centre lies inside the other's probe).
  expect_vector_kernel_gives_scalar_bits<2>(60, 12.0);
}

TEST(Packing, VectorKernelReadsThePartnersAgainAfterEachBuild) {
  // The vector pass keeps each probe pair's partner radius and volume from one pass to
  // the next (PackingScratch::pair_rj), for as long as the list is the same filling.
  // Here a build leaves everything else as it was: the same grains' arrays (the sizes
  // swapped in place between neighbours), the same positions, so as many pairs. A pass
  // that kept the old partner data would differ from the scalar reference.
  Rng rng(5);
  Grains<3> g;
  const Box<3> box = testkit::cube<3>(3.0);
  for (int k = 0; k < 60; ++k)
    g.add({3.0 * rng.uniform(), 3.0 * rng.uniform(), 0.3 + 8.0 * rng.uniform()}, k % 2 == 0 ? 1.0 : 1.3,
          k % 2 == 0 ? Species::kSmall : Species::kLarge);
  const double dl = 1.3;
  NeighborLists<3> nl(dl, probe_reach(dl, false), 0.3);
  nl.build(g, box);
  const std::size_t pairs = nl.probe().pairs();
  PackingScratch sv;
  local_packing(g, nl, dl, false, sv, 1, PhiMode::kLocal, PhiKernel::kVector);
  const std::vector<double> before = g.phi;
  for (std::size_t i = 0; i + 1 < g.size(); i += 2) {
    std::swap(g.diameter[i], g.diameter[i + 1]);
    std::swap(g.volume[i], g.volume[i + 1]);
  }
  nl.build(g, box);
  ASSERT_EQ(nl.probe().pairs(), pairs);
  Grains<3> scalar = g;
  PackingScratch ss;
  local_packing(scalar, nl, dl, false, ss, 1, PhiMode::kLocal, PhiKernel::kScalar);
  local_packing(g, nl, dl, false, sv, 1, PhiMode::kLocal, PhiKernel::kVector);
  std::size_t differ = 0, changed = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    differ += scalar.phi[i] != g.phi[i];
    changed += std::abs(g.phi[i] - before[i]) > 1e-3;
  }
  EXPECT_EQ(differ, 0u);
  EXPECT_GT(changed, g.size() / 2);  // the swap changed φ: the comparison means something
}
