// Cundall–Strack friction (MODEL.md §3) against analytic results and invariants: the law's
// stick and slip, a grain pressed on a (heavy) grain and pushed by a slowly growing
// tangential load, sliding collisions whose tangential impulse is μ times the normal
// impulse while linear and angular momentum are conserved to round-off (2D and 3D),
// and contact history that survives list rebuilds and spatial re-sorts.
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.hpp"
#include "io/run_plan.hpp"

using namespace sedonset;

TEST(FrictionLaw, SticksAsASpringThenSlidesAtTheCoulombCap) {
  const TangentialLaw law{0.4};
  const double k_t = 100.0, f_n = 2.0, dt = 1e-3;
  Vec<3> u{}, n{{0, 0, 1}};
  const Vec<3> vt{{1.0, 0.0, 0.0}};
  for (int k = 1; k <= 20000; ++k) {
    const Vec<3> F = law.update(u, n, vt, dt, k_t, f_n);
    const double stretched = k * dt;  // u_t = ∫ v_t dt while sticking
    if (k_t * stretched <= law.mu * f_n) {
      EXPECT_NEAR(F[0], -k_t * stretched, 1e-9);  // F = −k_t u_t
    } else {
      EXPECT_NEAR(norm(F), law.mu * f_n, 1e-12);  // |F| = μ F_n, opposing the motion
      EXPECT_LT(F[0], 0.0);
    }
  }
}

TEST(FrictionLaw, TurningTheContactKeepsTheStoredDisplacementInThePlane) {
  const TangentialLaw law{10.0};  // no sliding here
  Vec<3> u{{0.01, 0.0, 0.0}};
  const double a = 0.3;  // the normal turns by 0.3 rad about y
  const Vec<3> n{{std::sin(a), 0.0, std::cos(a)}};
  const Vec<3> F = law.update(u, n, Vec<3>{}, 1e-3, 50.0, 1.0);
  EXPECT_NEAR(dot(u, n), 0.0, 1e-15);  // in the new tangent plane
  EXPECT_NEAR(norm(u), 0.01, 1e-15);   // with its length kept
  EXPECT_NEAR(norm(F), 50.0 * 0.01, 1e-13);
}

TEST(FrictionLaw, ZeroNormalForceCarriesNoTangentialForce) {
  const TangentialLaw law{0.5};
  Vec<2> u{{0.2, 0.0}};
  const Vec<2> F = law.update(u, Vec<2>{{0.0, 1.0}}, Vec<2>{{1.0, 0.0}}, 1e-3, 10.0, 0.0);
  EXPECT_EQ(norm(F), 0.0);
  EXPECT_EQ(norm(u), 0.0);
}

namespace {

EngineParams frictional(double e_n, double mu, double stiffness = 5000.0) {
  EngineParams p = testkit::bare_params(e_n, stiffness);
  p.friction = Friction::kCundallStrack;
  p.tangential.mu = mu;
  p.sort_interval = 0;
  return p;
}

}  // namespace

TEST(Friction, PressedGrainSticksThenSlidesAtMuTimesTheLoad) {
  // Grain 1 (D = 1) rests on a grain 0 of D = 40 and mass 10^9 (which stays put, and is
  // nearly flat on the scale of the slide), pressed by F_n = 1 along −z and pushed along
  // x by F_x = r t. Its spin is locked (I = 10^9) so it cannot roll. Stick: the spring
  // k_t = K/(3 D_ij) carries the load, and with no tangential damping
  // x_1 − x_1(0) = (r/k_t)(t − sin(ω t)/ω), ω = sqrt(k_t/m). Slip starts when the spring
  // reaches μ F_n; then it stays at the cap μ K ξ and m a = F_x − μ F_n. A stiff contact
  // (ω = 90/t0) keeps the slip's start within 1/ω = 0.011 t0 of μ F_n/r.
  const double mu = 0.5, f_n = 1.0, rate = 0.05, K = 5e5;
  const double d_big = 40.0, d_ij = 0.5 * (1.0 + d_big);
  EngineParams p = frictional(0.5, mu, K);
  p.d_large = d_big;
  Grains<3> g;
  g.add(Vec<3>{{60.0, 60.0, 60.0}}, d_big, Species::kLarge);
  g.add(Vec<3>{{60.0, 60.0, 60.0 + d_ij * (1.0 - f_n / K)}}, 1.0, Species::kSmall);  // K ξ = F_n: at rest
  g.mass[0] = 1e9, g.inv_mass[0] = 1e-9, g.inertia[0] = 1e12;
  g.inertia[1] = 1e9;
  Engine<3> e(std::move(g), testkit::cube<3>(120.0), p);
  const double x0 = e.grains().x[1][0], k_t = K / (3.0 * d_ij), omega = std::sqrt(k_t);
  const double t_slip = mu * f_n / rate;
  double v_slip = 0.0, worst_stick = 0.0;
  while (e.time() < t_slip + 1.0) {
    const double fx = rate * (e.time() + p.dt);  // the load during the coming step
    e.set_external_force({Vec<3>{{0, 0, 0}}, Vec<3>{{fx, 0.0, -f_n}}});
    e.step();
    const double t = e.time();
    const double dx = e.grains().x[1][0] - x0;
    if (t > 1.0 && t < 0.95 * t_slip) {
      const double exact = rate / k_t * (t - std::sin(omega * t) / omega);
      worst_stick = std::max(worst_stick, std::abs(dx - exact) / (rate * t / k_t));
    }
    if (t > t_slip + 0.2) {
      // Sliding: the spring sits exactly at the cap μ K ξ (ξ from the positions), and
      // K ξ carries the load (to 1 %: the normal tilts as the grain slides over the other).
      const double xi = 1.0 - norm(e.grains().x[1] - e.grains().x[0]) / d_ij;
      const double spring = k_t * norm(e.tangential_springs()[0]);
      EXPECT_NEAR(spring / (mu * K * xi), 1.0, 1e-9) << "t = " << t;
      EXPECT_NEAR(K * xi / f_n, 1.0, 0.01) << "t = " << t;
    }
    v_slip = e.grains().v[1][0];
  }
  // The undamped oscillation (amplitude 1/(ω t) ≤ 1.1 % of the displacement here) picks up
  // a phase error of O(ω dt) = 0.01 per period from the explicit spring update.
  EXPECT_LT(worst_stick, 5e-3);
  // Sliding from t_slip: v = ∫ (r t − μ F_n) dt / m = r (t − t_slip)²/2 = 0.025 at +1 t0;
  // a start 1/ω early or late changes that by 2.2 %.
  EXPECT_NEAR(v_slip / (0.5 * rate * 1.0), 1.0, 0.03);
}

namespace {

/// Two mean grains meet with normal speed 1 and tangential speed 5 along `t`: the
/// tangential spring saturates at once (v_t/3 > μ v_n) and the contact slides throughout.
/// γ = 0 (e_n = 1) makes the normal impulse exactly Σ K ξ dt, so the tangential impulse,
/// μ Σ K ξ dt, is exactly μ times it. A stiff contact (K = 5·10^6) keeps the normal
/// turning by under 0.01 rad, so impulses measured along the initial n and from the spin
/// agree with the exact ones to better than 0.1 %.
template <int D>
void sliding_collision(double mu) {
  EngineParams p = frictional(1.0, mu, 5e6);
  p.dt = p.normal.collision_time() / 60.0;
  Grains<D> g;
  Vec<D> a{}, b{};
  a[0] = 4.48, b[0] = 5.52;  // they touch at t = 0.04, by then level in z
  a[kZ<D>] = 4.9, b[kZ<D>] = 5.1;
  g.add(a, 1.0, Species::kSmall);
  g.add(b, 1.0, Species::kSmall);
  g.v[0][0] = 0.5, g.v[1][0] = -0.5;
  g.v[0][kZ<D>] = 2.5, g.v[1][kZ<D>] = -2.5;  // tangential relative speed 5 along z
  Engine<D> e(std::move(g), testkit::cube<D>(20.0), p);
  const Vec<D> p0 = e.momentum();
  const Spin<D> l0 = e.angular_momentum();
  const Vec<D> v_in = e.grains().v[0];
  int steps = 0;
  bool touched = false;
  while (steps < 100000) {
    e.step();
    ++steps;
    const bool touching = norm(e.grains().x[1] - e.grains().x[0]) < 1.0;
    if (touching) touched = true;
    if (touched && !touching) break;
  }
  ASSERT_TRUE(touched);
  const double j_n = -(e.grains().v[0][0] - v_in[0]);  // m = 1; n ≈ −x̂ for grain 0
  double spin = 0.0;
  if constexpr (D == 2)
    spin = e.grains().omega[0];
  else
    spin = norm(e.grains().omega[0]);
  // J_t from the spin: I Δω = a |J_t| with arm a = R(1 − ξ) ≈ R (ξ < 10^-3 here).
  const double j_t = e.grains().inertia[0] * std::abs(spin) / 0.5;
  EXPECT_NEAR(j_t / (mu * j_n), 1.0, 2e-3) << "D = " << D << ", μ = " << mu;
  // Linear and angular momentum: every pair force and torque acts equal and opposite,
  // with torque arms that add up to the centre distance.
  const Vec<D> dp = e.momentum() - p0;
  EXPECT_LT(norm(dp), 1e-13);
  if constexpr (D == 2)
    EXPECT_NEAR(e.angular_momentum(), l0, 1e-12 * (std::abs(l0) + 1.0));
  else
    EXPECT_LT(norm(e.angular_momentum() - l0), 1e-12 * (norm(l0) + 1.0));
  // Sliding friction dissipates: the kinetic energy fell.
  EXPECT_LT(e.kinetic_energy(), 0.5 * (2 * 0.5 * 0.5 + 2 * 2.5 * 2.5));
}

}  // namespace

TEST(Friction, SlidingCollisionTangentialImpulseIsMuTimesNormal2D) {
  for (double mu : {0.05, 0.3}) sliding_collision<2>(mu);
}
TEST(Friction, SlidingCollisionTangentialImpulseIsMuTimesNormal3D) {
  for (double mu : {0.05, 0.3}) sliding_collision<3>(mu);
}

namespace {

const char* kFrictionBed = R"(
[system]
dim = 3
n = 300
fill_height = 4.0
[contact]
friction = "cundall-strack"
mu = 0.5
restitution = 0.5
[fluid]
theta = 0.3
re_star = 10.0
[run]
t_max = 10.0
)";

}  // namespace

TEST(Friction, HistorySurvivesRebuildsAndResorts) {
  // A falling, colliding frictional bed: a thin skin with a re-sort at every build against
  // a thick skin that never re-sorts. Contacts last across many of the thin run's builds
  // and re-sorts; had any lost its u_t, the trajectories would part at O(μ F dt/m), far
  // above the round-off of the reordered sums.
  auto run = [](const std::string& skin, const std::string& sort) {
    // φ at every scheduled refresh: with fluid.phi_skip the two runs' round-off could cross
    // the skip's threshold at different steps, a difference of O(δ) in φ, not of history.
    PlanResult p =
        plan_from_text(kFrictionBed, "bed.toml", {"run.skin=" + skin, "run.sort_interval=" + sort, "fluid.phi_skip=0"});
    Engine<3> e = build_engine<3>(*p.plan);
    while (e.time() < 3.0) e.step();
    return std::make_tuple(testkit::unwrapped_by_id(e), e.lists().builds(), e.sorts());
  };
  const auto [a, builds_a, sorts_a] = run("0.1", "1");
  const auto [b, builds_b, sorts_b] = run("0.6", "0");
  EXPECT_GT(builds_a, 3 * builds_b);
  EXPECT_GT(sorts_a, 10);
  EXPECT_EQ(sorts_b, 0);
  double worst = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) worst = std::max(worst, norm(a[k] - b[k]));
  EXPECT_LT(worst, 1e-8);
}

TEST(Friction, ZeroMuIsTheFrictionlessTrajectory) {
  auto run = [](const std::vector<std::string>& over) {
    PlanResult p = plan_from_text(kFrictionBed, "bed.toml", over);
    Engine<3> e = build_engine<3>(*p.plan);
    while (e.time() < 1.0) e.step();
    return e.grains().x;
  };
  EXPECT_TRUE(run({"contact.mu=0"}) == run({"contact.friction=\"none\""}));
}

TEST(Friction, ThreadCountDoesNotChangeABit) {
  auto run = [](int threads) {
    PlanResult p = plan_from_text(kFrictionBed, "bed.toml", {"system.n=2400"});
    Engine<3> e = build_engine<3>(*p.plan, threads);
    while (e.time() < 0.5) e.step();
    return std::make_pair(e.grains().x, e.grains().omega);
  };
  const auto one = run(1), two = run(2);
  EXPECT_TRUE(one.first == two.first);
  EXPECT_TRUE(one.second == two.second);
}
