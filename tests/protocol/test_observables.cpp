// Flux and profile binning against hand-built configurations.
#include <gtest/gtest.h>

#include <cmath>

#include "fluid/geometry.hpp"
#include "helpers.hpp"
#include "protocol/observables.hpp"

using namespace sedonset;

namespace {
Engine<3> engine_with(Grains<3> g, double L) {
  EngineParams p = testkit::bare_params(0.9);
  p.fluid.enabled = true;
  p.fluid.v0 = 0.5;
  p.fluid.B1 = 1.0;
  p.fluid.profile = {0.42, 0.70, 5.0};
  return Engine<3>(std::move(g), testkit::cube<3>(L), p);
}
}  // namespace

TEST(Observables, FluxAndMaxima) {
  Grains<3> g;
  g.add({1, 1, 3.0}, 1.0, Species::kSmall);
  g.add({3, 3, 6.0}, 1.2, Species::kLarge);
  g.v[0] = {2.0, 0.0, 0.0};
  g.v[1] = {-1.0, 0.0, 0.5};
  const Engine<3> e = engine_with(g, 4.0);
  const Sample s = measure(e, 1e-3);
  // q = Σ V_i v_x,i / (L_x L_y).
  const double q = (geometry::measure<3>(0.5) * 2.0 - geometry::measure<3>(0.6) * 1.0) / 16.0;
  EXPECT_NEAR(s.q_star, q, 1e-15);
  EXPECT_EQ(s.mobile, 2);
  EXPECT_NEAR(s.v_max, 2.0, 1e-15);
  EXPECT_NEAR(s.z_max_mobile, 6.0, 1e-15);
  EXPECT_NEAR(s.kinetic_energy, 0.5 * 1.0 * 4.0 + 0.5 * std::pow(1.2, 3) * 1.25, 1e-12);
}

TEST(Observables, ProfileOfOneGrain) {
  Grains<3> g;
  g.add({1, 1, 1.0}, 1.0, Species::kSmall);
  g.v[0] = {2.0, 0.0, 0.0};
  const Engine<3> e = engine_with(g, 2.0);
  ProfileAccumulator acc(0.25, 3.0, 0.5);
  acc.add(e);
  const Profiles p = acc.average(0.0);
  ASSERT_EQ(p.z.size(), 12u);
  double solid = 0.0;
  for (std::size_t k = 0; k < p.z.size(); ++k) {
    solid += p.phi[k] * 4.0 * 0.25;  // φ A dz
    // Bins [0.5, 1.5) hold the grain: its velocity there, zero elsewhere.
    if (p.z[k] > 0.5 && p.z[k] < 1.5)
      EXPECT_DOUBLE_EQ(p.vx_grain[k], 2.0) << k;
    else
      EXPECT_EQ(p.vx_grain[k], 0.0) << k;
  }
  EXPECT_NEAR(solid, geometry::measure<3>(0.5), 1e-14);
  // Bin [0.75, 1.0) is the slab 0.25 below the centre: π ∫_{−0.25}^{0} (R² − t²) dt / (A dz).
  const double slab = M_PI * (0.25 * 0.25 - std::pow(0.25, 3) / 3.0);
  EXPECT_NEAR(p.phi[3], slab / (4.0 * 0.25), 1e-14);
  const FluidProfile prof{0.42, 0.70, 5.0};
  EXPECT_NEAR(p.vx_fluid[3], 0.5 * prof.f3(p.phi[3]), 1e-14);
  EXPECT_NEAR(p.vx_fluid[11], 0.5 * prof.f3(0.0), 1e-14);  // clear fluid above
}

TEST(Observables, BedShapeOfAStepProfile) {
  Profiles p;
  p.dz = 0.25;
  for (int k = 0; k < 40; ++k) {
    p.z.push_back((k + 0.5) * 0.25);
    p.phi.push_back(p.z.back() < 5.0 ? 0.6 : 0.0);
  }
  const BedShape b = bed_shape(p, 3.0);
  EXPECT_DOUBLE_EQ(b.phi_bulk, 0.6);
  // φ falls from 0.6 (z = 4.875) to 0 (z = 5.125): half at 5.0.
  EXPECT_NEAR(b.surface, 5.0, 1e-12);
}

TEST(Observables, AveragingWindowKeepsLateSamplesAndDecimates) {
  Grains<3> g;
  g.add({1, 1, 1.0}, 1.0, Species::kSmall);
  Engine<3> e = engine_with(g, 2.0);
  ProfileAccumulator acc(0.25, 3.0, 0.5, 8);
  for (int k = 0; k < 50; ++k) {
    acc.add(e);
    e.step();
  }
  const Profiles all = acc.average(0.0);
  EXPECT_LE(all.samples, 8);  // bounded memory
  EXPECT_GE(all.samples, 4);
}
