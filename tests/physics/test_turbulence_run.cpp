// fluid.turbulence in the engine (MODEL.md §12): the force on one grain high above a bed
// against the drag law at Θ X(t) ("stress", on the study's and the wall's profile) and
// with the field's u′ ("field"); X(t) over a run against its law; the same bits on one
// and two threads; the keys' errors and their silence in a run that does not use them.
// Resuming from a checkpoint is checked with the beds of checkpoint_beds.hpp.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/state_hash.hpp"
#include "core/state_io.hpp"
#include "core/turbulence.hpp"
#include "fluid/wall_law.hpp"
#include "helpers.hpp"
#include "high_grain.hpp"
#include "io/run_plan.hpp"
#include "run/run.hpp"

using namespace sedonset;

using testkit::plan_errors;
using testkit::with_high_grain;

namespace {

const std::string kTurbulenceBed = "[system]\nn = 200\nfill_height = 3.0\n[fluid]\ntheta = 0.1\nre_star = 10.0\n";

}  // namespace

TEST(TurbulenceRun, StressScalesTheDragAsTheBalanceAtThetaXGives) {
  // The grain feels B1 w + B2 |w| w, w = u x̂ − v_p, with u = v0(Θ X) f(φ) on the study's
  // profile and u* sqrt(X) ⟨u⁺⟩ on the wall's, X the process's value at that step.
  for (const bool wall : {false, true}) {
    std::vector<std::string> sets = {"fluid.turbulence=\"stress\"", "fluid.turbulence_intensity=0.5"};
    if (wall) sets.insert(sets.end(), {"fluid.profile=\"wall\"", "fluid.re_star_convention=\"stokes\""});
    const RunPlan p = testkit::plan_with(kTurbulenceBed, sets);
    Engine<3> e = with_high_grain(p, 30.0);
    const double b1 = p.coeffs.B1, b2 = p.coeffs.B2, v0 = p.coeffs.v0;
    double lo = 1e9, hi = 0.0;
    for (int k = 0; k < 60; ++k) {
      const double X = e.stress_factor();
      lo = std::min(lo, X), hi = std::max(hi, X);
      const std::size_t i = e.grains().size() - 1;
      ASSERT_GT(e.grains().x[i][2], 8.0) << wall << k;  // still falling, far above the bed
      const double scale = wall ? std::sqrt(X) : v0_from_balance(0.1 * X, b1, b2) / v0;
      Vec<3> w = -e.grains().vp[i];
      w[0] += e.grains().u_fluid[i] * scale;
      const double drag = w[0] * (b1 + b2 * norm(w));
      EXPECT_NEAR(e.grains().f[i][0], drag, 1e-12 * drag) << wall << k;
      for (int s = 0; s < 5; ++s) e.step();
    }
    EXPECT_LT(lo, 0.95) << wall;  // X moved, both ways
    EXPECT_GT(hi, 1.05) << wall;
  }
}

TEST(TurbulenceRun, TheStressFactorOfARunFollowsItsLaw) {
  // 2·10^4 steps at τ = 0.027 D/u*: n dt/τ correlation times, about half as many
  // independent samples, so the mean of X is 1 within 4 standard errors I sqrt(2τ/(n dt)),
  // and its spread I within 5 (the log-normal's tail widens the spread's error).
  const RunPlan p = testkit::plan_with(kTurbulenceBed, {"fluid.turbulence=\"stress\"", "fluid.turbulence_time=0.027"});
  Engine<3> e = build_engine<3>(p, 1);
  const double tau = 0.027 / p.engine.fluid.u_star, dt = p.engine.dt, I = 0.4;
  double m = 0.0, m2 = 0.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    e.step();
    m += e.stress_factor(), m2 += e.stress_factor() * e.stress_factor();
  }
  m /= n, m2 /= n;
  const double se = I * std::sqrt(2.0 * tau / (n * dt));
  ASSERT_LT(se, 0.05);  // the run is long enough to say something
  EXPECT_NEAR(m, 1.0, 4.0 * se);
  EXPECT_NEAR(std::sqrt(m2 - m * m), I, 5.0 * se);
}

TEST(TurbulenceRun, TheFieldAddsItsVelocityToTheDrag) {
  // u′ at the grain is u* f(φ)/f(0) times the field at the grain's position and the time
  // of the last update; the drag is B1 w + B2 |w| w with w = u x̂ + u′ − v_p.
  const RunPlan p = testkit::plan_with(kTurbulenceBed, {"fluid.turbulence=\"field\""});
  Engine<3> e = with_high_grain(p, 14.0);
  const std::size_t i = e.grains().size() - 1;
  const double us = std::sqrt(3.0 * 0.1);
  const auto f = p.engine.fluid.profile.curve<3>();
  for (int k = 0; k < 3; ++k) {
    const Grains<3>& g = e.grains();
    const Vec<3> du = e.fluctuations()[i];
    EXPECT_GT(norm(du), 0.0);
    Vec<3> w = du - g.vp[i];
    w[0] += g.u_fluid[i];
    const Vec<3> drag = w * (p.coeffs.B1 + p.coeffs.B2 * norm(w));
    EXPECT_NEAR(g.f[i][0], drag[0], 1e-12);
    EXPECT_NEAR(g.f[i][2], drag[2] - 1.0, 1e-12);
    for (int s = 0; s < e.fluctuation_interval(); ++s) e.step();
    // Right after an update u′ is the field now at the grain's place.
    const Vec<3> now = e.fluctuation_field().velocity(e.grains().x[i], e.time()) * (us * f(e.grains().phi[i]) / f(0.0));
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(e.fluctuations()[i][a], now[a], 1e-12);
  }
}

TEST(TurbulenceRun, TheFieldsTimeScaleFollowsAnOnsetRampsShearVelocity) {
  // An onset ramp raises Θ, and with it u*: the field's frequencies scale with u* from
  // there on, its phases continuous. With u* doubled at t_1 the modes' time is
  // t_f = t_1 + 2 (t − t_1), the update interval halves, and a saved and loaded engine goes
  // on with the same bits.
  const RunPlan p = testkit::plan_with(kTurbulenceBed, {"fluid.turbulence=\"field\""});
  Engine<3> e = with_high_grain(p, 14.0);
  const std::size_t i = e.grains().size() - 1;
  const auto f = p.engine.fluid.profile.curve<3>();
  const int before = e.fluctuation_interval();
  for (int s = 0; s < 2 * before; ++s) e.step();
  const double t1 = e.time(), us0 = p.engine.fluid.u_star, us1 = 2.0 * us0;
  const Vec<3> at_t1 = e.fluctuations()[i];
  e.set_fluid_coefficients(p.coeffs.B1, p.coeffs.B2, p.coeffs.v0, us1);
  EXPECT_EQ(e.fluctuation_interval(), field_update_interval(p.engine.fluid.turbulence.time / us1, p.engine.dt));
  EXPECT_LE(std::abs(2 * e.fluctuation_interval() - before), 1);
  for (int a = 0; a < 3; ++a) EXPECT_EQ(e.fluctuations()[i][a], at_t1[a]);  // nothing jumps at t_1
  Engine<3> twin = e;
  for (int updates = 0; updates < 3;) {  // compared right after each update
    e.step();
    if (e.steps() % e.fluctuation_interval() != 0) continue;
    ++updates;
    const double tf = t1 + 2.0 * (e.time() - t1);
    const Vec<3> want = e.fluctuation_field().velocity(e.grains().x[i], tf) * (us1 * f(e.grains().phi[i]) / f(0.0));
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(e.fluctuations()[i][a], want[a], 1e-12 * (1.0 + std::abs(want[a])));
  }
  // The clock travels in the state: the twin, saved and loaded into an engine of the
  // plan (built at u*_0), makes the same steps as e did.
  StateWriter w;
  twin.save(w);
  Engine<3> loaded = with_high_grain(p, 14.0);
  StateReader r(w.bytes(), "twin");
  loaded.load(r);
  r.finish();
  EXPECT_EQ(loaded.fluctuation_interval(), e.fluctuation_interval());
  while (loaded.steps() < e.steps()) loaded.step();
  EXPECT_EQ(hex64(state_hash(loaded.grains())), hex64(state_hash(e.grains())));
}

TEST(TurbulenceRun, OneAndTwoThreadsGiveTheSameBits) {
  const std::string big = "[system]\nn = 2400\nfill_height = 3.0\n[fluid]\ntheta = 0.2\nre_star = 10.0\n";
  for (const char* kind : {"stress", "field"}) {
    const RunPlan p = testkit::plan_with(big, {std::string("fluid.turbulence=\"") + kind + "\""});
    Engine<3> one = build_engine<3>(p, 1), two = build_engine<3>(p, 2);
    ASSERT_EQ(two.threads_in_use(), 2);
    for (int k = 0; k < 300; ++k) one.step(), two.step();
    EXPECT_EQ(hex64(state_hash(one.grains())), hex64(state_hash(two.grains()))) << kind;
  }
}

TEST(TurbulenceRun, KeysAreCheckedAndSilentWhenUnused) {
  EXPECT_NE(plan_errors(kTurbulenceBed + "turbulence = \"field\"\nturbulence_reynolds_stress = 3.0\n")
                .find("fluid.turbulence_reynolds_stress = 3"),
            std::string::npos);
  EXPECT_NE(
      plan_errors(kTurbulenceBed + "turbulence = \"stress\"\nflow = \"still\"\n").find("fluid.turbulence = \"stress\""),
      std::string::npos);
  EXPECT_NE(plan_errors(kTurbulenceBed + "turbulence = \"gusts\"\n").find("fluid.turbulence"), std::string::npos);
  EXPECT_NE(plan_errors(kTurbulenceBed + "turbulence_time = 0\n").find("fluid.turbulence_time"), std::string::npos);
  const std::string plain = resolved_toml(testkit::plan_with(kTurbulenceBed));
  for (const char* k : {"turbulence", "u_star"}) EXPECT_EQ(plain.find(k), std::string::npos) << k;
  const std::string on = resolved_toml(testkit::plan_with(kTurbulenceBed, {"fluid.turbulence=\"stress\""}));
  EXPECT_NE(on.find("turbulence = \"stress\""), std::string::npos);
  EXPECT_NE(on.find("turbulence_time_t0 = "), std::string::npos);
  EXPECT_EQ(on.find("turbulence_length"), std::string::npos);  // still at its default
}
