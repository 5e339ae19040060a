// Hops (protocol/hops.hpp) against ballistic flights: a grain launched off the floor in
// gravity, no fluid, lands after the exact time of flight, at the exact distance.
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.hpp"
#include "protocol/hops.hpp"

using namespace sedonset;

namespace {
template <int D>
void ballistic(double vx, double vz) {
  EngineParams p = testkit::bare_params(0.5);
  p.gravity = 1.0;
  p.floor = true;
  Grains<D> g;
  Vec<D> x{};
  x[0] = 5.0;
  x[kZ<D>] = 0.5;  // resting on the floor: in contact at the first look
  g.add(x, 1.0, Species::kSmall);
  Grains<D> h = g;
  h.v[0][0] = vx;
  h.v[0][kZ<D>] = vz;
  h.x[0][kZ<D>] = 0.5 + 1e-9;                           // just off the floor, rising: the flight starts at once
  Engine<D> e(std::move(h), testkit::cube<D>(7.0), p);  // lands past the periodic edge
  HopTracker<D> hops(0.5);
  const int every = 10;  // looks every 10 steps: the times' resolution
  const double look = every * p.dt;
  hops.update(e);
  // Up to 1 t0 after the landing: the bounce (e_n = 0.5, vz/2 up) is still in the air.
  while (e.time() < 2.0 * vz + 1.0) {
    e.step();
    if (e.steps() % every == 0) hops.update(e);
  }
  // z(t) = 0.5 + vz t − t²/2 touches z = 0.5 again at t = 2 vz; x moves by vx t.
  ASSERT_EQ(hops.hops().size(), 1u);
  const Hop& hop = hops.hops()[0];
  EXPECT_NEAR(hop.duration, 2.0 * vz, look + 1e-9);
  EXPECT_NEAR(hop.length, vx * 2.0 * vz, vx * look + 1e-9);
  EXPECT_NEAR(hop.height, 0.5 * vz * vz, vz * look);  // the top is seen within one look
  const HopStats s = hops.stats(0.0, 3.0, 1);
  EXPECT_EQ(s.hops, 1);
  EXPECT_DOUBLE_EQ(s.mean_length, hop.length);
  EXPECT_DOUBLE_EQ(s.rate, 1.0 / 3.0);
  EXPECT_EQ(hops.stats(hop.t_land + 1e-9, 1.0, 1).hops, 0);  // landed before the window
}
}  // namespace

TEST(Hops, BallisticFlightOffTheFloor) {
  ballistic<3>(2.0, 1.5);
  ballistic<2>(2.0, 1.5);
}

TEST(Hops, ShortFlightsAndRestingGrainsAreNoHops) {
  // A hop of 2 vz = 0.4 t0 < 0.5 t0 does not count; a grain at rest on the floor never flies.
  EngineParams p = testkit::bare_params(0.5);
  p.gravity = 1.0;
  p.floor = true;
  Grains<3> g;
  g.add({2.0, 2.0, 0.5 + 1e-9}, 1.0, Species::kSmall);
  g.v[0][2] = 0.2;
  g.add({5.0, 5.0, 0.5}, 1.0, Species::kSmall);
  Engine<3> e(std::move(g), testkit::cube<3>(8.0), p);
  HopTracker<3> hops(0.5);
  for (int k = 0; k < 2000; ++k) {
    e.step();
    if (k % 10 == 0) hops.update(e);
  }
  EXPECT_TRUE(hops.hops().empty());
}
