// Head-on binary collisions and floor bounces against the closed-form restitution and
// duration of the linear spring-dashpot (MODEL.md §3), at the default dt = τ_c/30.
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

namespace {
/// A nearly head-on collision of two mean grains, u_n = 0.05, u_t = 0.01 u_n. Returns
/// the (normal, tangential) relative-velocity ratios out/in. The normal turns by
/// u_t t/D during the contact, so the normal force feeds ~u_n τ_c/D ≈ 1.5e-3 of u_t
/// into the tangential ratio whatever u_t is: u_n is kept small for that.
template <int D>
std::pair<double, double> glancing(double e_n, bool relative) {
  EngineParams p = testkit::bare_params(e_n);
  p.relative_damping = relative;
  Grains<D> g;
  Vec<D> a{}, b{};
  a[0] = 4.4995;  // 0.001 apart
  b[0] = 5.5005;
  a[kZ<D>] = b[kZ<D>] = 5.0;
  g.add(a, 1.0, Species::kSmall);
  g.add(b, 1.0, Species::kSmall);
  g.v[0][0] = 0.025;
  g.v[1][0] = -0.025;
  g.v[0][kZ<D>] = 0.00025;
  g.v[1][kZ<D>] = -0.00025;
  Engine<D> e(std::move(g), testkit::cube<D>(20.0), p);
  const Vec<D> p_in = e.momentum();
  for (int k = 0; k < 600; ++k) e.step();              // 0.02 t0 to contact, 30 steps in it, then free flight
  EXPECT_NEAR(norm(e.momentum() - p_in), 0.0, 1e-16);  // pair forces: momentum exact
  const Vec<D> dv = e.grains().v[0] - e.grains().v[1];
  return {-dv[0] / 0.05, dv[kZ<D>] / 0.0005};
}
}  // namespace

TEST(Collision, RelativeDampingAlsoDampsSliding) {
  // contact.damping = "relative": F^d = −γ m_ij (v_i − v_j). Its tangential part obeys
  // u_t' = −γ u_t during the contact, so u_t leaves at exp(−γ τ_c) = e_n² of its value
  // (e_n = exp(−γ τ_c/2)); the normal motion is the usual one, e_n (1 %, as head-on).
  // The turn of the normal adds 1.3e-3 … 3.3e-3 to the tangential ratio (measured with
  // normal damping, where it is the whole change): hence 5e-3 on u_t.
  for (double e : {0.1, 0.5, 0.9}) {
    const auto [n3, t3] = glancing<3>(e, true);
    EXPECT_NEAR(n3 / e, 1.0, 0.01) << e;
    EXPECT_NEAR(t3, e * e, 5e-3) << e;
    const auto [n2, t2] = glancing<2>(e, true);
    EXPECT_NEAR(n2 / e, 1.0, 0.01) << e;
    EXPECT_NEAR(t2, e * e, 5e-3) << e;
    // The default normal damping leaves sliding alone (to the turn of the normal).
    const auto [nn, tn] = glancing<3>(e, false);
    EXPECT_NEAR(nn / e, 1.0, 0.01) << e;
    EXPECT_NEAR(tn, 1.0, 5e-3) << e;
  }
}

namespace {
/// Two large grains (D_l = 1.4, m = D_l^D) head-on at relative speed v, one at rest, at
/// the K that NormalLaw::stiffness_for_overlap gives for a largest overlap of 0.1: the
/// engine's largest overlap over the collision, and the deepest contact's estimate of the
/// impact speed at that moment.
template <int D>
std::pair<double, double> stiff_enough(double e_n, double v, int steps_per_collision) {
  const double dl = 1.4, m_ij = 0.5 * std::pow(dl, D);
  const double K = NormalLaw::stiffness_for_overlap(e_n, 0.1, v, m_ij, dl);
  EngineParams p = testkit::bare_params(e_n, K, steps_per_collision);
  p.d_large = dl;
  Grains<D> g;
  Vec<D> a{}, b{};
  a[0] = 5.0 - 1.4 - 0.01;
  b[0] = 5.0;
  a[kZ<D>] = b[kZ<D>] = 5.0;
  g.add(a, dl, Species::kLarge);
  g.add(b, dl, Species::kLarge);
  g.v[0][0] = v;
  Engine<D> e(std::move(g), testkit::cube<D>(20.0), p);
  double worst = 0.0, speed_at_worst = 0.0;
  for (int k = 0; k < 100000 && e.grains().v[1][0] < e.grains().v[0][0] + 1e-12 * v; ++k) {
    e.step();
    if (e.max_overlap() > worst) worst = e.max_overlap(), speed_at_worst = e.deepest_contact().impact_speed;
  }
  return {worst, speed_at_worst};
}
}  // namespace

TEST(Collision, StiffnessForOverlapBoundsTheEnginesOverlap) {
  // contact.stiffness = "auto" picks K from the exact damped-spring maximum; the engine's
  // own collision must reach that overlap (0.1). At dt = τ_c/300 the scheme's error is
  // small (0.3 %). At the default τ_c/30 the damping, evaluated on the predicted velocity,
  // is first-order in γ dt (≈ 0.15 at e_n = 0.1): measured within ±2.1 %, asserted within
  // 3 %, far inside the factor 2 between the auto overlap 0.1 and the blow-up limit 0.2.
  for (double e : {0.1, 0.5, 0.9, 1.0})
    for (double v : {1.0, 50.0}) {
      const auto [xi3, u3] = stiff_enough<3>(e, v, 300);
      EXPECT_NEAR(xi3 / 0.1, 1.0, 0.003) << "3D, e_n = " << e << ", v = " << v;
      const auto [xi2, u2] = stiff_enough<2>(e, v, 300);
      EXPECT_NEAR(xi2 / 0.1, 1.0, 0.003) << "2D, e_n = " << e << ", v = " << v;
      EXPECT_NEAR(stiff_enough<3>(e, v, 30).first / 0.1, 1.0, 0.03) << "3D, τ_c/30, e_n = " << e;
      EXPECT_NEAR(stiff_enough<2>(e, v, 30).first / 0.1, 1.0, 0.03) << "2D, τ_c/30, e_n = " << e;
      // At the deepest point an elastic contact has turned all of v into spring energy:
      // the estimate sqrt(v_n² + ω0² δ²) is v; damping has taken some, so the estimate is
      // lower, never higher.
      if (e == 1.0) {
        EXPECT_NEAR(u3 / v, 1.0, 0.003);
      }
      EXPECT_LE(u3, v * 1.003);
    }
}
