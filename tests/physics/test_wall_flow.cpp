// The near-bed flow of MODEL.md §12 in the engine: fluid.profile = "wall" (the law of the
// wall above the bed's zero plane) and fluid.lift_model = "wiberg-smith", against the
// formulas evaluated by hand for one grain high above a bed, at three Re*; Wiberg &
// Smith's lift on the study's profile; the same bits on one and two threads; and the
// keys' errors and their silence in the config of a run that does not use them.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/packing.hpp"
#include "core/state_hash.hpp"
#include "fluid/wall_law.hpp"
#include "helpers.hpp"
#include "high_grain.hpp"
#include "io/run_plan.hpp"
#include "run/run.hpp"

using namespace sedonset;

using testkit::plan_errors;
using testkit::with_high_grain;

namespace {

RunPlan plan(const std::string& toml, std::vector<std::string> sets = {}) { return testkit::plan_with(toml, sets); }

const std::string kWallBed = "[system]\nn = 200\nfill_height = 3.0\n[fluid]\ntheta = 0.1\nre_star = 10.0\n";

}  // namespace

TEST(WallFlow, DragAndLiftOnOneGrainAtThreeReStar) {
  for (const double re : {0.3, 10.0, 300.0}) {
    const RunPlan p = plan(kWallBed, {"fluid.profile=\"wall\"", "fluid.re_star_convention=\"stokes\"",
                                      "fluid.lift_model=\"wiberg-smith\"", fmt::format("fluid.re_star={}", re)});
    const FluidModel& fl = p.engine.fluid;
    ASSERT_TRUE(fl.wall && fl.wiberg_smith);
    Engine<3> e = with_high_grain(p, 14.0);
    const Grains<3>& g = e.grains();
    const std::size_t i = g.size() - 1;
    // The zero plane lies in the lattice's top layer: below its top, above its last layer's
    // centres less a grain.
    const double zb = e.zero_plane();
    double top = 0.0;
    for (std::size_t k = 0; k < i; ++k) top = std::max(top, g.x[k][2] + 0.5 * g.diameter[k]);
    EXPECT_LT(zb, top) << re;
    EXPECT_GT(zb, top - 1.5) << re;
    // By hand: u* = sqrt(sΘ) = sqrt(0.3); z⁺ = Re* z; u = u* ⟨u⁺⟩ over the sphere's chords.
    WallLaw law;
    law.re_star = re;
    const double us = std::sqrt(3.0 * 0.1), h = 14.0 - zb;
    const double u = us * law.mean_over_grain(h, 0.5, 3);
    EXPECT_NEAR(g.u_fluid[i], u, 1e-5 * u) << re;
    // The grain is at rest: w = (u, 0, 0). Drag B1 u + B2 u² (the stokes B1, quadratic B2),
    // lift 0.2 × ½ × (6/π)/3 × u*² [u⁺(h + ½)² − u⁺(h − ½)²] × π/4, gravity −1.
    const double b1 = p.coeffs.B1, b2 = p.coeffs.B2;
    const double u_top = us * law.u_plus(h + 0.5), u_bottom = us * law.u_plus(h - 0.5);
    const double lift = 0.2 * 0.5 * (6.0 / kPi / 3.0) * (u_top * u_top - u_bottom * u_bottom) * kPi / 4.0;
    EXPECT_NEAR(g.f[i][0], b1 * g.u_fluid[i] + b2 * g.u_fluid[i] * g.u_fluid[i], 1e-12) << re;
    EXPECT_NEAR(g.f[i][1], 0.0, 1e-15) << re;
    EXPECT_NEAR(g.f[i][2], -1.0 + lift, 1e-4 * lift + 1e-12) << re;
    EXPECT_GT(lift, 0.0) << re;
  }
}

TEST(WallFlow, TheLiftTermGrowsFromTheViscousToTheBufferLayer) {
  // The engine's per-grain lift term u_t² − u_b² is u*² [u⁺(h + ½)² − u⁺(h − ½)²]; for the
  // same grain at the same Θ it grows by 30² × (the sublayer's linear u⁺ bending in the
  // buffer layer) from Re* = 0.1 to 3.
  double term[2];
  int k = 0;
  for (const double re : {0.1, 3.0}) {
    const RunPlan p = plan(kWallBed, {"fluid.profile=\"wall\"", "fluid.re_star_convention=\"stokes\"",
                                      "fluid.lift_model=\"wiberg-smith\"", fmt::format("fluid.re_star={}", re)});
    Engine<3> e = with_high_grain(p, 14.0);
    WallLaw law;
    law.re_star = re;
    const double h = 14.0 - e.zero_plane();
    const double t = law.u_plus(h + 0.5), b = law.u_plus(h - 0.5);
    term[k++] = e.grains().lift.back();
    EXPECT_NEAR(e.grains().lift.back(), 0.3 * (t * t - b * b), 1e-4 * 0.3 * t * t) << re;
  }
  EXPECT_GT(term[1], 10.0 * term[0]);
  EXPECT_LT(term[1], 900.0 * term[0]);
}

TEST(WallFlow, WibergSmithLiftOnTheStudysProfile) {
  // u_t and u_b are the study's v0 f(φ) at the lift probes R_i above and below the grain.
  const RunPlan p = plan(kWallBed, {"fluid.lift_model=\"wiberg-smith\""});
  ASSERT_TRUE(p.engine.fluid.wiberg_smith && !p.engine.fluid.wall && p.engine.fluid.lift_probes());
  Engine<3> e = build_engine<3>(p, 1);
  const Grains<3>& g = e.grains();
  const auto f = p.engine.fluid.profile.curve<3>();
  const double v0 = p.coeffs.v0;
  // The lift term by hand from the lift probes' φ: rebuild them with the packing pass.
  Grains<3> copy = g;
  PackingScratch s;
  s.keep_lift_phis = true;
  s.lift_phi_below.resize(g.size()), s.lift_phi_above.resize(g.size());
  local_packing(copy, e.lists(), p.engine.d_large, true, s, 1, PhiMode::kLocal, PhiKernel::kScalar);
  double worst = 0.0;
  int lifted = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double ut = v0 * f(s.lift_phi_above[i]), ub = v0 * f(s.lift_phi_below[i]);
    worst = std::max(worst, std::abs(g.lift[i] - (ut * ut - ub * ub)));
    lifted += ut > ub ? 1 : 0;
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(lifted, 0);  // the top grains see faster fluid above than below
}

TEST(WallFlow, OneAndTwoThreadsGiveTheSameBits) {
  const std::string big = "[system]\nn = 2400\nfill_height = 3.0\n[fluid]\ntheta = 0.2\nre_star = 10.0\n";
  for (const bool study_profile : {false, true}) {
    std::vector<std::string> sets = {"fluid.lift_model=\"wiberg-smith\""};
    if (!study_profile) sets.insert(sets.end(), {"fluid.profile=\"wall\"", "fluid.re_star_convention=\"stokes\""});
    const RunPlan p = plan(big, sets);
    Engine<3> one = build_engine<3>(p, 1), two = build_engine<3>(p, 2);
    ASSERT_EQ(two.threads_in_use(), 2);
    for (int k = 0; k < 300; ++k) one.step(), two.step();
    EXPECT_EQ(hex64(state_hash(one.grains())), hex64(state_hash(two.grains()))) << study_profile;
    EXPECT_GT(*std::max_element(one.grains().u_fluid.begin(), one.grains().u_fluid.end()), 0.0);
  }
}

TEST(WallFlow, KeysAreCheckedAndSilentWhenUnused) {
  EXPECT_NE(plan_errors(kWallBed + "profile = \"wall\"\n").find("fluid.re_star_convention = \"stokes\""),
            std::string::npos);
  EXPECT_NE(plan_errors(kWallBed + "lift = 0.5\nlift_model = \"wiberg-smith\"\n").find("fluid.lift = 0.5"),
            std::string::npos);
  EXPECT_NE(plan_errors(kWallBed + "smooth_below = 80.0\n").find("fluid.smooth_below = 80"), std::string::npos);
  EXPECT_NE(plan_errors(kWallBed + "profile = \"log\"\n").find("fluid.profile"), std::string::npos);
  // A run of the study's model lists none of the new keys, so its files are as before.
  const std::string plain = resolved_toml(plan(kWallBed));
  for (const char* k : {"profile =", "kappa", "reichardt_c", "roughness", "lift_model", "lift_coefficient", "u_star"})
    EXPECT_EQ(plain.find(k), std::string::npos) << k;
  const std::string wall =
      resolved_toml(plan(kWallBed, {"fluid.profile=\"wall\"", "fluid.re_star_convention=\"stokes\""}));
  EXPECT_NE(wall.find("profile = \"wall\""), std::string::npos);
  EXPECT_NE(wall.find("u_star = "), std::string::npos);
  EXPECT_EQ(wall.find("lift_model"), std::string::npos);  // still at its default
}
