// Gear's sixth-order predictor–corrector (MODEL.md §5) against the exact motion of a grain
// bouncing gently on the floor spring, its convergence order, and Verlet on a frictional
// 2D bed.
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.hpp"
#include "io/run_plan.hpp"

using namespace sedonset;

namespace {

/// A mean 3D grain resting in the floor spring (e_n = 1, no damping) with gravity,
/// started 10 % of the static overlap above equilibrium so it never leaves the floor:
/// z'' = −ω² (z − z_eq) with ω² = 2K/(m D), z_eq = (D/2)(1 − m g/K). Returns the error of
/// z at t = 1 against z_eq + A cos ω t.
double oscillator_error(Integrator integrator, double steps_per_period) {
  const double K = 5000.0, omega = std::sqrt(2.0 * K);
  EngineParams p = testkit::bare_params(1.0, K);
  p.gravity = 1.0;
  p.floor = true;
  p.integrator = integrator;
  p.dt = 2.0 * kPi / omega / steps_per_period;
  const double z_eq = 0.5 * (1.0 - 1.0 / K), amp = 0.1 * (0.5 - z_eq);
  Grains<3> g;
  g.add(Vec<3>{{5.0, 5.0, z_eq + amp}}, 1.0, Species::kSmall);
  Engine<3> e(std::move(g), testkit::cube<3>(10.0), p);
  const long steps = std::lround(1.0 / p.dt);
  for (long k = 0; k < steps; ++k) e.step();
  const double t = e.time();
  return std::abs(e.grains().x[0][2] - (z_eq + amp * std::cos(omega * t))) / amp;
}

}  // namespace

TEST(Gear6, HarmonicOscillatorConvergesAtHighOrder) {
  // Errors at 20, 40, 80 steps per period; the slope of log error against log dt.
  double e[3];
  const double n[3] = {20.0, 40.0, 80.0};
  for (int k = 0; k < 3; ++k) e[k] = oscillator_error(Integrator::kGear6, n[k]);
  const double slope = std::log(e[0] / e[2]) / std::log(n[2] / n[0]);
  // The 6-value Gear (c0 = 3/16, for velocity-dependent forces) is at least fourth order
  // for x'' = F. Measured: 2.8e-3, 2.0e-5, 1.6e-6 (slope 5.4 over the range; the finest
  // step is limited by the start, where r3 … r5 are set to zero).
  EXPECT_GT(slope, 3.6) << e[0] << " " << e[1] << " " << e[2];
  EXPECT_LT(e[1], 5e-5);
  // Verlet, for comparison, is second order: the same dt gives a far larger error.
  const double v0 = oscillator_error(Integrator::kVerlet, n[0]), v2 = oscillator_error(Integrator::kVerlet, n[2]);
  EXPECT_NEAR(std::log(v0 / v2) / std::log(n[2] / n[0]), 2.0, 0.2);
  EXPECT_LT(e[2], 0.01 * v2);
}

namespace {
const char* kFrictionBed2 = R"(
[system]
dim = 2
n = 120
fill_height = 6.0
[contact]
friction = "cundall-strack"
mu = 0.5
restitution = 0.5
[fluid]
theta = 0.05
re_star = 10.0
drag = "linear"
[run]
t_max = 60.0
)";
}  // namespace

TEST(Gear6, MatchesVerletOnAFrictional2DBed) {
  auto run = [](const std::string& integrator, double t_end) {
    PlanResult p = plan_from_text(kFrictionBed2, "bed.toml", {"run.integrator=\"" + integrator + "\""});
    Engine<2> e = build_engine<2>(*p.plan);
    while (e.time() < t_end) e.step();
    return testkit::unwrapped_by_id(e);
  };
  // In free fall (t = 0.2) the two agree to 1e-9. From t ≈ 0.3 the lowest rows collide,
  // and Verlet's contact error, O((ω dt)²) ≈ 1 % of each collision's deflection at
  // dt = τ_c/30, separates them: 3.6e-4 D at t = 0.6 (measured), growing through the
  // chain of collisions.
  const auto a = run("verlet", 0.6), b = run("gear6", 0.6);
  double worst = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) worst = std::max(worst, norm(a[k] - b[k]));
  EXPECT_LT(worst, 1e-3);
  EXPECT_GT(worst, 1e-6);  // really two integrators
  // The settled beds: both stop, at the same packing fraction within the spread of seeds.
  RunPlan pv = *plan_from_text(kFrictionBed2, "bed.toml", {}).plan;
  RunPlan pg = *plan_from_text(kFrictionBed2, "bed.toml", {"run.integrator=\"gear6\""}).plan;
  Engine<2> ev = build_engine<2>(pv), eg = build_engine<2>(pg);
  const CessationResult rv = run_cessation(ev, pv.cessation, {}), rg = run_cessation(eg, pg.cessation, {});
  EXPECT_EQ(rv.status, RunStatus::kStopped);
  EXPECT_EQ(rg.status, RunStatus::kStopped);
  EXPECT_NEAR(rv.bed.phi_bulk, rg.bed.phi_bulk, 0.02);
}
