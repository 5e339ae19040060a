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
  const std::vector<HopLandings> landed = hops.landings();
  ASSERT_EQ(landed.size(), 1u);
  ASSERT_EQ(landed[0].count, 1);
  const HopLandings& hop = landed[0];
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
  EXPECT_TRUE(hops.landings().empty());
}

TEST(Hops, OnlyTheAveragingWindowIsKeptAndItsStatsAreExact) {
  // Three grains bounce elastically off the floor for 200 t0 (e_n = 1, hops of 2 vz =
  // 2, 3 and 4 t0: ≈ 230 hops). A tracker told that only the last 10 % of the run will be
  // asked about keeps only the looks with landings in that part, and its stats for the
  // run's window t ≥ 0.9 t_end are those of a tracker that keeps everything, bit for bit.
  EngineParams p = testkit::bare_params(1.0);
  p.gravity = 1.0;
  p.floor = true;
  Grains<3> g;
  const double vz[] = {1.0, 1.5, 2.0};
  for (int k = 0; k < 3; ++k) {
    g.add({1.5 + 2.0 * k, 2.0, 0.5 + 1e-9}, 1.0, Species::kSmall);
    g.v[static_cast<std::size_t>(k)][2] = vz[k];
  }
  Engine<3> e(std::move(g), testkit::cube<3>(8.0), p);
  HopTracker<3> all(0.5, 1.0), window(0.5, 0.1);
  while (e.time() < 200.0) {
    e.step();
    if (e.steps() % 10 == 0) {
      all.update(e);
      window.update(e);
    }
  }
  const double t_end = e.time(), t_from = (1.0 - 0.1) * t_end;
  const HopStats a = all.stats(t_from, t_end - t_from, 3), w = window.stats(t_from, t_end - t_from, 3);
  EXPECT_GT(a.hops, 20);  // ≈ 20 t0 of three grains' hops
  EXPECT_EQ(w.hops, a.hops);
  EXPECT_EQ(w.mean_duration, a.mean_duration);
  EXPECT_EQ(w.mean_length, a.mean_length);
  EXPECT_EQ(w.mean_height, a.mean_height);
  long total = 0;
  for (const HopLandings& l : all.landings()) total += l.count;
  EXPECT_GT(total, 200);
  // Kept: the window's looks, and at most as many again before it (dropped in halves).
  const std::vector<HopLandings> kept = window.landings();
  EXPECT_LT(kept.size(), all.landings().size() / 4);
  for (const HopLandings& l : kept) EXPECT_GE(l.t_land, t_from - 0.1 * t_end);
}
