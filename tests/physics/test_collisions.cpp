// Head-on binary collisions and floor bounces against the closed-form restitution and
// duration of the linear spring-dashpot (SPEC §3), at the default dt = τ_c/30.
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.hpp"

using namespace sedonset;

namespace {

struct Bounce {
  double restitution;
  double duration;
};

/// Overlap-zero crossing times are interpolated linearly between steps, so the duration
/// is resolved far below dt.
template <int D, class Gap, class RelVel>
Bounce measure_bounce(Engine<D>& e, Gap gap, RelVel rel_vel) {
  const double v_in = rel_vel(e);
  double t_start = -1, t_end = -1, prev_gap = gap(e), prev_t = e.time();
  for (int k = 0; k < 100000 && t_end < 0; ++k) {
    e.step();
    const double g = gap(e);
    if (t_start < 0 && g < 0 && prev_gap >= 0) t_start = prev_t + (e.time() - prev_t) * prev_gap / (prev_gap - g);
    if (t_start >= 0 && g >= 0 && prev_gap < 0) t_end = prev_t + (e.time() - prev_t) * (-prev_gap) / (g - prev_gap);
    prev_gap = g;
    prev_t = e.time();
  }
  e.step();  // free flight: velocities no longer change
  return {-rel_vel(e) / v_in, t_end - t_start};
}

template <int D>
void head_on(double e_n) {
  EngineParams p = testkit::bare_params(e_n);
  Grains<D> g;
  Vec<D> a{}, b{};
  a[0] = 4.4;
  b[0] = 5.6;
  a[kZ<D>] = b[kZ<D>] = 5.0;
  g.add(a, 1.0, Species::kSmall);  // two mean grains, m = D = 1
  g.add(b, 1.0, Species::kSmall);
  g.v[0][0] = 0.5;
  g.v[1][0] = -0.5;
  Engine<D> e(std::move(g), testkit::cube<D>(20.0), p);
  const Bounce r = measure_bounce(
      e, [](const Engine<D>& en) { return norm(en.grains().x[1] - en.grains().x[0]) - 1.0; },
      [](const Engine<D>& en) { return en.grains().v[0][0] - en.grains().v[1][0]; });
  const double tau_c = p.normal.collision_time();
  // Issue #2 tolerances: restitution within 1 %, duration within 2 % of τ_c.
  EXPECT_NEAR(r.restitution / e_n, 1.0, 0.01) << "e_n = " << e_n;
  EXPECT_NEAR(r.duration / tau_c, 1.0, 0.02) << "e_n = " << e_n;
}

template <int D>
void off_the_floor(double e_n) {
  EngineParams p = testkit::bare_params(e_n);
  p.floor = true;
  Grains<D> g;
  Vec<D> a{};
  a[0] = 2.0;
  a[kZ<D>] = 0.6;
  g.add(a, 1.0, Species::kSmall);
  g.v[0][kZ<D>] = -1.0;
  Engine<D> e(std::move(g), testkit::cube<D>(10.0), p);
  const Bounce r = measure_bounce(
      e, [](const Engine<D>& en) { return en.grains().x[0][kZ<D>] - 0.5; },
      [](const Engine<D>& en) { return en.grains().v[0][kZ<D>]; });
  // The mirror-image floor force with reduced mass m_i gives the same ω0 and γ as a
  // head-on collision of mean grains, hence the same e_n and τ_c.
  EXPECT_NEAR(r.restitution / e_n, 1.0, 0.01) << "e_n = " << e_n;
  EXPECT_NEAR(r.duration / p.normal.collision_time(), 1.0, 0.02) << "e_n = " << e_n;
}

}  // namespace

TEST(Collision, HeadOn3D) {
  for (double e : {0.1, 0.5, 0.9}) head_on<3>(e);
}
TEST(Collision, HeadOn2D) {
  for (double e : {0.1, 0.5, 0.9}) head_on<2>(e);
}
TEST(Collision, FloorBounce3D) {
  for (double e : {0.1, 0.5, 0.9}) off_the_floor<3>(e);
}
TEST(Collision, FloorBounce2D) {
  for (double e : {0.1, 0.5, 0.9}) off_the_floor<2>(e);
}
