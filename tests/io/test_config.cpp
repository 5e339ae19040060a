// Bad input: every kind of config error names key, value and the allowed range, all
// errors at once; presets and resolved configs load back.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "io/config.hpp"
#include "io/presets.hpp"
#include "io/run_plan.hpp"

using namespace sedonset;

namespace {
const char* kMinimal = R"(
[fluid]
theta = 0.1
re_star = 10.0
)";

std::vector<std::string> errors_of(const std::string& text, const std::vector<std::string>& over = {}) {
  return plan_from_text(text, "test.toml", over).errors;
}

bool any_contains(const std::vector<std::string>& v, const std::string& s) {
  return std::any_of(v.begin(), v.end(), [&](const std::string& e) { return e.find(s) != std::string::npos; });
}
}  // namespace

TEST(Config, MinimalConfigGetsEveryDefault) {
  const PlanResult r = plan_from_text(kMinimal, "test.toml", {});
  ASSERT_TRUE(r.plan) << r.errors.front();
  const Config& c = r.plan->config;
  EXPECT_EQ(c.dim, 3);
  EXPECT_EQ(c.integer("system.n"), 400);
  EXPECT_DOUBLE_EQ(c.real("system.size_ratio"), 1.2);
  EXPECT_DOUBLE_EQ(c.real("fluid.phi_t"), 0.42);
  EXPECT_TRUE(c.has("system.lx"));  // derived
  EXPECT_DOUBLE_EQ(r.plan->engine.dt, r.plan->tau_c / 30.0);
}

TEST(Config, DimensionDependentDefaults) {
  const PlanResult r = plan_from_text(std::string(kMinimal) + "[system]\ndim = 2\n", "t", {});
  ASSERT_TRUE(r.plan);
  EXPECT_DOUBLE_EQ(r.plan->config.real("system.size_ratio"), 1.4);
  EXPECT_DOUBLE_EQ(r.plan->config.real("system.phi_bed"), 0.82);
  EXPECT_DOUBLE_EQ(r.plan->config.real("fluid.phi_t"), 0.5);
  EXPECT_FALSE(r.plan->config.has("fluid.phi_m"));
}

TEST(Config, RangeErrorNamesKeyValueAndRange) {
  const auto e = errors_of(std::string(kMinimal) + "[contact]\nrestitution = 1.5\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0], "contact.restitution = 1.5: must be in (0, 1]");
}

TEST(Config, UnknownKeySuggestsTheNearest) {
  const auto e = errors_of("[fluid]\nthetta = 0.1\nre_star = 1.0\n");
  EXPECT_TRUE(any_contains(e, "fluid.thetta: unknown key (did you mean fluid.theta?)")) << e[0];
  const auto f = errors_of(std::string(kMinimal) + "[system]\ntheta = 3\n");
  EXPECT_TRUE(any_contains(f, "system.theta: unknown key (did you mean fluid.theta?)"));
  const auto g = errors_of(std::string(kMinimal) + "[fluids]\nb = 3\n");
  EXPECT_TRUE(any_contains(g, "fluids.b: unknown key (did you mean fluid.b?)"));
}

TEST(Config, AllErrorsAtOnce) {
  const auto e = errors_of(R"(
[system]
n = 1
size_ratio = 0.5
[fluid]
theta = -1
drag = "cubic"
re_star = "ten"
[run]
seed = 1.5
)");
  EXPECT_EQ(e.size(), 6u);
  EXPECT_TRUE(any_contains(e, "system.n = 1: must be an integer in [2, 1e+07]"));
  EXPECT_TRUE(any_contains(e, "system.size_ratio = 0.5: must be in [1, 3]"));
  EXPECT_TRUE(any_contains(e, "fluid.theta = -1: must be in (0, 100]"));
  EXPECT_TRUE(any_contains(e, "fluid.drag = \"cubic\": must be one of \"linear\" \"quadratic\""));
  EXPECT_TRUE(any_contains(e, "fluid.re_star = \"ten\": must be in (0, 1e+07]"));
  EXPECT_TRUE(any_contains(e, "run.seed = 1.5: must be an integer"));
}

TEST(Config, MissingRequiredAndDimensionOnlyKeys) {
  const auto e = errors_of("[system]\ndim = 2\nly = 4.0\n");
  EXPECT_TRUE(any_contains(e, "fluid.theta: missing"));
  EXPECT_TRUE(any_contains(e, "fluid.re_star: missing"));
  EXPECT_TRUE(any_contains(e, "system.ly = 4.0: only applies to system.dim = 3"));
  const auto f = errors_of("[system]\ndim = 4\n");
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0], "system.dim = 4: must be an integer in [2, 3]");
}

TEST(Config, SyntaxErrorHasLineAndColumn) {
  const auto e = errors_of("[fluid\ntheta = 1\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_TRUE(any_contains(e, "test.toml:1:")) << e[0];
  EXPECT_TRUE(any_contains(e, "TOML syntax error"));
}

TEST(Config, TopLevelKeyAndTables) {
  const auto e = errors_of(std::string("theta = 0.1\n") + kMinimal + "[run.extra]\nx = 1\n");
  EXPECT_TRUE(any_contains(e, "theta: top-level keys must sit in a section"));
  EXPECT_TRUE(any_contains(e, "run.extra: unknown key"));
}

TEST(Config, PhysicalFormConvertsAndChecks) {
  const PlanResult r = plan_from_text(R"(
[physical]
diameter = 1e-3
grain_density = 2650.0
fluid_density = 1000.0
viscosity = 1e-6
u_star = 0.02
)",
                                      "t", {});
  ASSERT_TRUE(r.plan) << r.errors.front();
  EXPECT_NEAR(r.plan->fluid_inputs.theta, 0.0247120, 1e-7);
  EXPECT_NEAR(r.plan->fluid_inputs.re_star, 20.0, 1e-12);
  EXPECT_NEAR(r.plan->fluid_inputs.density_ratio, 2.65, 1e-15);
  // Physical input gets the grain's own Stokes drag, B1 = 3πρ_f ν D, which in reduced
  // units is B1 = 18 sqrt(Θ)/(√s Re*) (MODEL.md §4).
  EXPECT_EQ(r.plan->fluid_inputs.convention, ReStarConvention::kStokes);
  EXPECT_NEAR(r.plan->coeffs.B1, 18.0 * std::sqrt(0.0247120) / (std::sqrt(2.65) * 20.0), 1e-6);
  EXPECT_NEAR(r.plan->coeffs.re_star_stokes, 20.0, 1e-9);
  // The resolved config says so, and reads back to the same plan.
  EXPECT_NE(resolved_toml(*r.plan).find("re_star_convention = \"stokes\""), std::string::npos);
  // A config that names its convention keeps it.
  const PlanResult s = plan_from_text(
      "[physical]\ndiameter = 1e-3\ngrain_density = 2650.0\nfluid_density = 1000.0\nviscosity = 1e-6\n"
      "u_star = 0.02\n[fluid]\nre_star_convention = \"study\"\n",
      "t", {});
  ASSERT_TRUE(s.plan) << s.errors.front();
  EXPECT_EQ(s.plan->fluid_inputs.convention, ReStarConvention::kStudy);

  const auto e = errors_of("[physical]\ndiameter = 1e-3\n[fluid]\ntheta = 0.1\nre_star = 1.0\n");
  EXPECT_TRUE(any_contains(e, "physical.u_star: missing"));
  EXPECT_TRUE(any_contains(e, "fluid.theta = 0.1: not allowed with the [physical] form"));
  const auto f = errors_of(
      "[physical]\ndiameter = 1e-3\ngrain_density = 900.0\nfluid_density = 1000.0\nviscosity = 1e-6\nu_star = 0.02\n");
  EXPECT_TRUE(any_contains(f, "physical.grain_density = 900.0: must exceed physical.fluid_density"));
}

TEST(Config, CrossFieldRules) {
  const auto e = errors_of(kMinimal, {"fluid.phi_m=0.3"});
  EXPECT_TRUE(any_contains(e, "fluid.phi_m = 0.3: must exceed fluid.phi_t = 0.42"));
  // Re* = 0.001 at Θ = 0.5: τ_ν far below dt.
  const auto f = errors_of("[fluid]\ntheta = 0.5\nre_star = 0.001\n");
  ASSERT_EQ(f.size(), 1u);
  EXPECT_TRUE(any_contains(f, "run.steps_per_collision = 30: dt = ")) << f[0];
  EXPECT_TRUE(any_contains(f, "raise run.steps_per_collision to at least"));
  const auto h = errors_of(kMinimal, {"contact.damping=relative", "contact.friction=cundall-strack"});
  EXPECT_TRUE(any_contains(h, "contact.damping = \"relative\": needs contact.friction = \"none\""));
  const auto g = errors_of(kMinimal, {"system.lx=1.0"});
  EXPECT_TRUE(any_contains(g, "system.lx = 1: must be at least the large diameter"));
  const auto k = errors_of(kMinimal, {"fluid.phi=layer", "fluid.phi_skip=0.01", "fluid.phi_skip_scope=grain"});
  EXPECT_TRUE(any_contains(k, "fluid.phi_skip_scope = \"grain\": needs a probe φ")) << (k.empty() ? "" : k[0]);
  EXPECT_TRUE(errors_of(kMinimal, {"fluid.phi_skip=0.01", "fluid.phi_skip_scope=grain"}).empty());
  const auto s = errors_of(kMinimal, {"fluid.phi_skip_scope=pair"});
  EXPECT_TRUE(any_contains(s, "fluid.phi_skip_scope")) << (s.empty() ? "" : s[0]);
}

TEST(Config, AdvectiveFloorRaisesTheRunLengthWhereTheFluidIsSlow) {
  // S-1 physics at Re* = 0.05, Θ = 0.14: v0 = 1.5 Θ/B1 to first order in B2, about
  // 0.016 sqrt(g'D), so 100 D/v0 is about 6000 t0, far above run.t_max = 150.
  const std::vector<std::string> low = {"fluid.theta=0.14", "fluid.re_star=0.05", "run.t_max=150"};
  std::vector<std::string> o = low;
  o.push_back("run.t_max_advective=100");
  const PlanResult r = plan_from_text(kMinimal, "t", o);
  ASSERT_TRUE(r.plan) << r.errors.front();
  EXPECT_DOUBLE_EQ(r.plan->cessation.t_max, 100.0 / r.plan->coeffs.v0);
  EXPECT_GT(r.plan->cessation.t_max, 5000.0);
  // Off (the default), the run lasts run.t_max.
  const PlanResult off = plan_from_text(kMinimal, "t", low);
  ASSERT_TRUE(off.plan);
  EXPECT_DOUBLE_EQ(off.plan->cessation.t_max, 150.0);
  // At Re* = 1000 the fluid is fast (v0 ≈ 0.8) and run.t_max is the longer one.
  const PlanResult high =
      plan_from_text(kMinimal, "t", {"fluid.re_star=1000", "run.t_max=150", "run.t_max_advective=100"});
  ASSERT_TRUE(high.plan);
  EXPECT_DOUBLE_EQ(high.plan->cessation.t_max, 150.0);
  // Without a moving fluid there is no v0: the floor does nothing.
  const PlanResult still = plan_from_text(
      kMinimal, "t", {"fluid.flow=still", "fluid.re_star=0.05", "run.t_max=150", "run.t_max_advective=100"});
  ASSERT_TRUE(still.plan);
  EXPECT_DOUBLE_EQ(still.plan->cessation.t_max, 150.0);
  EXPECT_NE(resolved_toml(*r.plan).find("t_run_max = "), std::string::npos);
}

TEST(Config, OverridesParseAsTomlValuesOrBareWords) {
  const PlanResult r =
      plan_from_text(kMinimal, "t", {"fluid.drag=linear", "system.n=50", "fluid.theta=0.2", "system.floor=true"});
  ASSERT_TRUE(r.plan) << r.errors.front();
  EXPECT_EQ(r.plan->fluid_inputs.drag, Drag::kLinear);
  EXPECT_EQ(r.plan->n, 50u);
  EXPECT_DOUBLE_EQ(r.plan->fluid_inputs.theta, 0.2);
  const auto e = errors_of(kMinimal, {"fluid.thta=1", "novalue"});
  EXPECT_TRUE(any_contains(e, "fluid.thta: unknown key (did you mean fluid.theta?) (--set)"));
  EXPECT_TRUE(any_contains(e, "--set novalue: expected section.key=value"));
}

TEST(Config, ResolvedConfigReadsBackToTheSamePlan) {
  const PlanResult r = plan_from_text(kMinimal, "t", {"system.n=123", "contact.restitution=0.3"});
  ASSERT_TRUE(r.plan);
  const std::string text = resolved_toml(*r.plan);
  const PlanResult back = plan_from_text(text, "config.toml", {});
  ASSERT_TRUE(back.plan) << back.errors.front();
  EXPECT_EQ(resolved_toml(*back.plan), text);
  EXPECT_EQ(back.plan->engine.dt, r.plan->engine.dt);
  EXPECT_EQ(back.plan->lx, r.plan->lx);
}

TEST(Config, EveryPresetPlansCleanly) {
  ASSERT_GE(presets().size(), 8u);
  for (const Preset& p : presets()) {
    const PlanResult r = plan_from_text(p.toml, p.name, {});
    EXPECT_TRUE(r.plan) << p.name << ": " << (r.errors.empty() ? "" : r.errors.front());
  }
  EXPECT_NE(find_preset("S-1-quick"), nullptr);
}

TEST(Config, ReferenceTableListsEveryKey) {
  const std::string md = schema_markdown();
  for (const KeySpec& k : schema()) EXPECT_NE(md.find("`" + k.key + "`"), std::string::npos) << k.key;
}

TEST(Config, ConfigDocHoldsTheCurrentReferenceTable) {
  std::ifstream in(std::string(SEDONSET_SOURCE_DIR) + "/docs/CONFIG.md");
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_NE(s.str().find(schema_markdown()), std::string::npos)
      << "docs/CONFIG.md's table is stale: run scripts/update-keys-table.sh build/sedonset";
}

TEST(Config, AutoStiffnessPicksTheKOfTheClearFluidImpact) {
  // contact.stiffness = "auto": the smallest K ≥ contact.stiffness_floor at which two
  // large grains meeting head-on at f(0) v0 overlap at most contact.auto_overlap.
  auto plan = [](std::vector<std::string> o) {
    o.push_back("contact.stiffness=auto");
    PlanResult r = plan_from_text(kMinimal, "t", o);
    EXPECT_TRUE(r.plan) << (r.errors.empty() ? "" : r.errors.front());
    return r;
  };
  // S-2 physics at Re* = 67, Θ = 0.2 (VALIDATION.md §c: blows up at K = 5000):
  // v0 f(0) ≈ 270 sqrt(g'D).
  const PlanResult fast = plan({"fluid.drag=linear", "fluid.re_star=67", "fluid.theta=0.2"});
  ASSERT_TRUE(fast.plan);
  const RunPlan& p = *fast.plan;
  const double dl = p.sizes.large, m_ij = 0.5 * dl * dl * dl;
  const double v = p.engine.fluid.profile.f<3>(0.0) * p.coeffs.v0;
  EXPECT_DOUBLE_EQ(p.auto_impact_speed, v);
  EXPECT_NEAR(v, 270.0, 15.0);
  const double K = p.engine.normal.stiffness;
  EXPECT_GT(K, 5000.0);
  EXPECT_NEAR(NormalLaw::from_restitution(K, 0.9).head_on_max_overlap(v, m_ij, dl), 0.1, 1e-12);
  // dt follows K (τ_c/30), and the resolved config keeps "auto" and writes K in [derived].
  EXPECT_DOUBLE_EQ(p.engine.dt, p.engine.normal.collision_time() / 30.0);
  const std::string toml = resolved_toml(p);
  EXPECT_NE(toml.find("stiffness = \"auto\""), std::string::npos) << toml;
  EXPECT_NE(toml.find("K chosen by contact.stiffness = \"auto\""), std::string::npos);
  const PlanResult back = plan_from_text(toml, "config.toml", {});
  ASSERT_TRUE(back.plan);
  EXPECT_EQ(back.plan->engine.normal.stiffness, K);
  // A slow fluid needs less than the floor: the floor holds.
  const PlanResult slow = plan({"fluid.re_star=0.3", "fluid.theta=0.1"});
  EXPECT_EQ(slow.plan->engine.normal.stiffness, 5000.0);
  EXPECT_EQ(plan({"fluid.re_star=0.3", "contact.stiffness_floor=12000"}).plan->engine.normal.stiffness, 12000.0);
  // A smaller allowed overlap needs K ∝ 1/ξ².
  const PlanResult tight =
      plan({"fluid.drag=linear", "fluid.re_star=67", "fluid.theta=0.2", "contact.auto_overlap=0.05"});
  EXPECT_NEAR(tight.plan->engine.normal.stiffness / K, 4.0, 1e-9);
  // An onset ramp picks K for the highest Θ of its ramp, as a cessation run at that Θ.
  const PlanResult ramp = plan({"fluid.drag=linear", "fluid.re_star=67", "run.protocol=onset", "onset.theta_max=0.2"});
  EXPECT_DOUBLE_EQ(ramp.plan->engine.normal.stiffness, K);
  // run.t_max_collisions follows K: 10^6 τ_c.
  const PlanResult longer =
      plan({"fluid.drag=linear", "fluid.re_star=67", "fluid.theta=0.2", "run.t_max=1", "run.t_max_collisions=1e6"});
  EXPECT_DOUBLE_EQ(longer.plan->cessation.t_max, 1e6 * longer.plan->tau_c);
}

TEST(Config, AutoStiffnessBadInput) {
  const auto soft = errors_of(kMinimal, {"contact.stiffness=soft"});
  EXPECT_TRUE(any_contains(soft, "contact.stiffness = \"soft\": must be \"auto\" or a number in (0, 1e+09]"))
      << soft.front();
  EXPECT_TRUE(any_contains(errors_of(kMinimal, {"contact.stiffness=auto", "contact.stiffness_floor=2e9"}),
                           "contact.stiffness_floor = 2000000000.0: must be in (0, 1e+09]"));
  for (const char* f : {"contact.auto_overlap=0", "contact.auto_overlap=0.6"})
    EXPECT_TRUE(any_contains(errors_of(kMinimal, {"contact.stiffness=auto", f}), "must be in (0, 0.5]")) << f;
  EXPECT_TRUE(any_contains(errors_of(kMinimal, {"contact.stiffness=auto", "fluid.enabled=false"}),
                           "contact.stiffness = \"auto\": needs a moving model fluid"));
  // Beyond the limit of K: say what it would need.
  const auto huge = errors_of(kMinimal, {"contact.stiffness=auto", "fluid.drag=linear", "fluid.re_star=2000",
                                         "fluid.theta=1", "contact.auto_overlap=0.01"});
  EXPECT_TRUE(any_contains(huge, "above the limit 1e9")) << (huge.empty() ? "" : huge.front());
}

TEST(Config, ListKeysParseCheckAndRoundTrip) {
  // A TOML array, an override list, or a single number (a list of one).
  const PlanResult file =
      plan_from_text(std::string(kMinimal) + "[study]\nre_stars = [0.3, 190]\nmaterials = [\"3:0.4\", \"5:0.1\"]\n",
                     "t", {"study.lambdas=[0, 2.5]", "study.thetas=0.2"});
  ASSERT_TRUE(file.plan) << file.errors.front();
  const Config& c = file.plan->config;
  EXPECT_EQ(c.reals("study.re_stars"), (std::vector<double>{0.3, 190.0}));
  EXPECT_EQ(c.texts("study.materials"), (std::vector<std::string>{"3:0.4", "5:0.1"}));
  EXPECT_EQ(c.reals("study.lambdas"), (std::vector<double>{0.0, 2.5}));
  EXPECT_EQ(c.reals("study.thetas"), (std::vector<double>{0.2}));
  const std::string toml = resolved_toml(*file.plan);
  EXPECT_NE(toml.find("re_stars = [0.3, 190.0]"), std::string::npos) << toml;
  EXPECT_NE(toml.find("materials = [\"3:0.4\", \"5:0.1\"]"), std::string::npos) << toml;
  const PlanResult back = plan_from_text(toml, "config.toml", {});
  ASSERT_TRUE(back.plan) << back.errors.front();
  EXPECT_EQ(resolved_toml(*back.plan), toml);
  // Each element is checked against the key's range; empty and mixed lists are errors.
  const auto e = errors_of(
      kMinimal, {"study.re_stars=[1, -2]", "study.restitutions=[]", "study.mu=[1, \"a\"]", "study.materials=[1, 2]"});
  EXPECT_TRUE(any_contains(e, "study.re_stars = [1.0, -2.0]: must be a non-empty list of numbers, each in (0, 1e+07]"));
  EXPECT_TRUE(any_contains(e, "study.restitutions = []: must be a non-empty list of numbers, each in (0, 1]"));
  EXPECT_TRUE(any_contains(e, "study.mu: must be a number, string, boolean or a list"));
  EXPECT_TRUE(any_contains(e, "study.materials = [1.0, 2.0]: must be a non-empty list of strings"));
  // A list where a number belongs is an error too.
  EXPECT_TRUE(any_contains(errors_of(kMinimal, {"fluid.b=[1, 2]"}), "fluid.b = [1.0, 2.0]: must be in (0, 100]"));
}
