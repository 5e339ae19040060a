// Exact invariants: energy with e_n = 1, momentum with contacts only, and the floor's
// infinite friction.
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.hpp"

using namespace sedonset;

namespace {

/// A periodic gas of bidisperse grains on a loose lattice with random velocities.
template <int D>
Engine<D> gas(double e_n, std::uint64_t seed) {
  const double L = 7.2;
  Grains<D> g;
  Rng rng(seed);
  const int per = 6, layers = D == 3 ? 5 : 12;
  for (int k = 0; k < layers; ++k)
    for (int j = 0; j < (D == 3 ? per : 1); ++j)
      for (int i = 0; i < per; ++i) {
        Vec<D> x{};
        x[0] = (i + 0.5) * L / per;
        if constexpr (D == 3) x[1] = (j + 0.5) * L / per;
        x[kZ<D>] = 2.0 + 1.2 * k;
        const bool large = rng.uniform() < 0.5;
        g.add(x, large ? 1.1 : 0.9, large ? Species::kLarge : Species::kSmall);
      }
  for (auto& v : g.v)
    for (int k = 0; k < D; ++k) v[k] = rng.normal();
  return Engine<D>(std::move(g), testkit::cube<D>(L), testkit::bare_params(e_n));
}

template <int D>
void energy_is_conserved() {
  Engine<D> e = gas<D>(1.0, 11);
  const double e0 = e.kinetic_energy() + e.elastic_energy();
  long contacts_seen = 0;
  for (int k = 0; k < 100000; ++k) {
    e.step();
    if (k % 100 == 0 && e.max_overlap() > 0) ++contacts_seen;
  }
  ASSERT_GT(contacts_seen, 50);  // the gas really collides (sampled every 100 steps)
  const double e1 = e.kinetic_energy() + e.elastic_energy();
  EXPECT_LT(std::abs(e1 - e0) / e0, 1e-3);  // the energy bound over 10^5 steps
}

template <int D>
void momentum_is_conserved() {
  Engine<D> e = gas<D>(0.3, 12);  // dissipative contacts still conserve momentum
  const Vec<D> p0 = e.momentum();
  for (int k = 0; k < 20000; ++k) e.step();
  const Vec<D> p1 = e.momentum();
  // Pairwise forces cancel exactly in pairs; what remains is summation round-off of
  // ~N terms of order 1: N ε ≈ 1e-14.
  for (int k = 0; k < D; ++k) EXPECT_NEAR(p1[k], p0[k], 1e-11) << "component " << k;
  EXPECT_LT(e.kinetic_energy(), 0.9 * 0.5 * D * static_cast<double>(e.grains().size()));  // and it did dissipate
}

}  // namespace

TEST(Invariants, EnergyWithElasticContacts3D) { energy_is_conserved<3>(); }
TEST(Invariants, EnergyWithElasticContacts2D) { energy_is_conserved<2>(); }
TEST(Invariants, MomentumWithContactsOnly3D) { momentum_is_conserved<3>(); }
TEST(Invariants, MomentumWithContactsOnly2D) { momentum_is_conserved<2>(); }

TEST(Invariants, FloorHoldsTouchingGrainsHorizontally) {
  EngineParams p = testkit::bare_params(0.5);
  p.floor = true;
  p.gravity = 1.0;
  p.fluid.enabled = true;
  p.fluid.B1 = 1.0;
  p.fluid.v0 = 1.0;
  p.fluid.profile = {0.42, 0.70, 5.0};
  Grains<3> g;
  g.add({2.0, 2.0, 0.4999}, 1.0, Species::kSmall);  // at rest on the floor: 2z/D = 1 − m g'/K
  g.add({5.0, 5.0, 3.0}, 1.0, Species::kSmall);     // free
  g.v[0] = {0.3, -0.2, 0.0};                        // even a grain that arrives sliding is held
  Engine<3> e(std::move(g), testkit::cube<3>(8.0), p);
  for (int k = 0; k < 2000; ++k) {
    e.step();
    ASSERT_TRUE(e.on_floor(0));
    ASSERT_EQ(e.grains().v[0][0], 0.0);
    ASSERT_EQ(e.grains().v[0][1], 0.0);
  }
  EXPECT_EQ(e.grains().x[0][0], 2.0);
  EXPECT_EQ(e.grains().x[0][1], 2.0);
  EXPECT_GT(e.grains().v[1][0], 0.1);  // the fluid does push the free grain
  // Resting on the floor: K (1 − 2z/D) = m g', so 2z/D = 1 − 1/K.
  EXPECT_NEAR(e.grains().x[0][2], 0.5 * (1.0 - 1.0 / 5000.0), 1e-6);
}
