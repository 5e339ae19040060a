// fluid.phi_skip: a scheduled φ refresh is skipped while no grain has moved
// δ since the last one (scope "bed"), or only the probe pairs of the grains moved δ/2
// since their own last refresh are recomputed (scope "grain"). A bed at rest then keeps
// its φ and steps ~3× faster; the trajectory stays within a stated tolerance of the
// exact one, φ is never staler than the motion δ allows, and with a few grains moving
// the grain scope refreshes only their neighbourhood.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

#include "helpers.hpp"
#include "io/run_plan.hpp"
#include "protocol/cessation.hpp"

using namespace sedonset;

namespace {

const char* kBed =
    "[system]\nn = 100\nfill_height = 3.0\n[fluid]\ntheta = 0.02\nre_star = 190.0\n[run]\nt_max = 200.0\n";

RunPlan plan_with(const std::string& toml, double skip, const std::string& scope = "bed") {
  PlanResult p =
      plan_from_text(toml, "bed", {"fluid.phi_skip=" + std::to_string(skip), "fluid.phi_skip_scope=" + scope});
  if (!p.plan) throw std::runtime_error(p.errors.empty() ? "no plan" : p.errors.front());
  return *p.plan;
}

/// A copy of `from`'s whole state in an engine of `plan` (the checkpoint path).
template <int D>
Engine<D> copy_into(const RunPlan& plan, const Engine<D>& from) {
  Engine<D> e = build_engine<D>(plan, 1);
  StateWriter w;
  from.save(w);
  StateReader r(w.bytes(), "copy");
  e.load(r);
  r.finish();
  return e;
}

/// Steps `e` `steps` times; every `every` steps compares its φ with a fresh refresh of
/// the same state under `exact_plan`. Returns the largest |Δφ| seen.
template <int D>
double worst_phi_error(Engine<D>& e, const RunPlan& exact_plan, int steps, int every) {
  double worst = 0.0;
  for (int k = 1; k <= steps; ++k) {
    e.step();
    if (k % every != 0) continue;
    Engine<D> fresh = copy_into(exact_plan, e);
    fresh.refresh_fluid();
    for (std::size_t i = 0; i < e.grains().size(); ++i)
      worst = std::max(worst, std::abs(e.grains().phi[i] - fresh.grains().phi[i]));
  }
  return worst;
}

}  // namespace

/// A bed settled by the exact model: kBed, or kWideBed.
Engine<3> settle(const char* text) {
  const RunPlan plan = plan_with(text, 0.0);
  Engine<3> e = build_engine<3>(plan, 1);
  const CessationResult settled = run_cessation(e, plan.cessation, {});
  if (settled.status != RunStatus::kStopped) throw std::runtime_error("the bed must be at rest to start with");
  return e;
}
const Engine<3>& settled_bed() {
  static const Engine<3> bed = settle(kBed);
  return bed;
}
/// kBed four times as wide (400 grains, the same depth): a grain's probe neighbourhood
/// is a small part of it.
const char* kWideBed =
    "[system]\nn = 400\nfill_height = 3.0\n[fluid]\ntheta = 0.02\nre_star = 190.0\n[run]\nt_max = 200.0\n";
const Engine<3>& settled_wide_bed() {
  static const Engine<3> bed = settle(kWideBed);
  return bed;
}

class PhiSkipScope : public testing::TestWithParam<const char*> {};
INSTANTIATE_TEST_SUITE_P(Scopes, PhiSkipScope, testing::Values("bed", "grain"));

TEST_P(PhiSkipScope, ABedAtRestKeepsItsPhiAndStaysOnTheExactTrajectory) {
  const RunPlan exact_plan = plan_with(kBed, 0.0), skip_plan = plan_with(kBed, 0.01, GetParam());
  Engine<3> exact = copy_into(exact_plan, settled_bed()), skipping = copy_into(skip_plan, settled_bed());
  const long steps = 20000;  // ≈ 28 t0
  for (long k = 0; k < steps; ++k) exact.step(), skipping.step();
  // Nearly every refresh is skipped: nothing moves by 0.01 D in a bed at rest.
  EXPECT_GT(skipping.phi_skips(), 9 * skipping.phi_refreshes());
  EXPECT_EQ(exact.phi_skips(), 0);
  double dx = 0.0;
  const auto xa = testkit::unwrapped_by_id(exact), xb = testkit::unwrapped_by_id(skipping);
  for (std::size_t i = 0; i < xa.size(); ++i) dx = std::max(dx, std::sqrt(norm2(xa[i] - xb[i])));
  // Tolerance: the grains creep by less than δ = 0.01 D over the whole run (or a
  // refresh would have been made), so the two trajectories differ by less than that.
  EXPECT_LT(dx, 0.01);
  RecordProperty("max_displacement_difference", std::to_string(dx));
  std::cout << "max |x_skip − x_exact| = " << dx << " D; skips " << skipping.phi_skips() << ", refreshes "
            << skipping.phi_refreshes() << "\n";
}

/// A moving bed: refreshes are skipped between motions of δ = 0.02. Every 100 steps the
/// skipped φ is compared with a fresh one of the same state; the worst |Δφ| must be
/// below `bound` δ.
template <int D>
void expect_phi_never_staler(const char* moving, const char* scope, double bound) {
  const double skip = 0.02;
  const RunPlan exact_plan = plan_with(moving, 0.0), skip_plan = plan_with(moving, skip, scope);
  Engine<D> e = build_engine<D>(skip_plan, 1);
  const double worst = worst_phi_error(e, exact_plan, 3000, 100);
  EXPECT_GT(e.phi_skips(), 0);
  EXPECT_GT(e.phi_refreshes(), 0);
  testing::Test::RecordProperty("worst_phi_error", std::to_string(worst));
  std::cout << "worst |Δφ| = " << worst << " with δ = " << skip << ", skips " << e.phi_skips() << ", refreshes "
            << e.phi_refreshes() << "\n";
  EXPECT_LT(worst, bound * skip);
}

TEST_P(PhiSkipScope, PhiIsNeverStalerThanTheMotionAllows) {
  // Bound: a grain moved by s changes the solid volume in a probe by at most its
  // cross-section times s (π/4 D² s), i.e. φ by 0.056 s for the 3D probe of radius
  // 1.5 D; each of the ≈ 20 grains a probe reaches moved less than δ: |Δφ| < 1.1 δ.
  expect_phi_never_staler<3>("[system]\nn = 100\nfill_height = 3.0\n[fluid]\ntheta = 0.3\nre_star = 190.0\n",
                             GetParam(), 1.1);
}

TEST_P(PhiSkipScope, PhiIsNeverStalerThanTheMotionAllowsIn2D) {
  // The same in 2D (the default fluid.phi_skip applies there too). Bound: a disk moved
  // by s changes its area in a probe by at most its diameter times s (≤ D_l s, D_l = 1.17
  // at size ratio 1.4); the smallest probe, of radius D_s/2 + D_l = 1.58 D, has area
  // 7.9 D², so φ changes by ≤ 0.148 s per disk; each of the ≈ 14 disks a probe reaches
  // moved less than δ: |Δφ| < 2.1 δ.
  expect_phi_never_staler<2>("[system]\ndim = 2\nn = 100\nfill_height = 5.0\n[fluid]\ntheta = 0.3\nre_star = 190.0\n",
                             GetParam(), 2.1);
}

TEST(PhiSkip, WithAFewGrainsMovingTheGrainScopeRefreshesOnlyTheirNeighbourhood) {
  // The settled wide bed with its top grain pushed stream-wise (2 m g'): it slides over
  // the surface and jostles its neighbours, the rest stays at rest. The bed scope
  // refreshes the whole bed whenever it moves; the grain scope only the grains within
  // probe reach of a moved grain, far fewer; both keep φ within the bound of the test
  // above.
  const double skip = 0.01;
  auto run = [&](const char* scope) {
    const RunPlan plan = plan_with(kWideBed, skip, scope), exact_plan = plan_with(kWideBed, 0.0);
    Engine<3> e = copy_into(plan, settled_wide_bed());
    const auto& g = e.grains();
    std::size_t top = 0;
    for (std::size_t i = 1; i < g.size(); ++i)
      if (g.x[i][2] > g.x[top][2]) top = i;
    std::vector<Vec<3>> push(g.size(), Vec<3>{});
    push[top] = Vec<3>{2.0 / g.inv_mass[top], 0.0, 0.0};
    e.set_external_force(push);
    const double worst = worst_phi_error(e, exact_plan, 4000, 200);
    EXPECT_LT(worst, 1.1 * skip) << scope;
    EXPECT_GT(e.phi_refreshes(), 100) << scope << ": the pushed grain must keep moving";
    return static_cast<double>(e.phi_grains_refreshed()) / static_cast<double>(e.phi_refreshes() * g.size());
  };
  const double bed = run("bed"), grain = run("grain");
  // One grain's neighbourhood: itself and its probe partners, (1 + 2 P/N)/N of the bed
  // for P probe pairs; a refresh recomputes at least one flagged grain's.
  const Engine<3>& w = settled_wide_bed();
  const double n = static_cast<double>(w.grains().size());
  const double one = (1.0 + 2.0 * static_cast<double>(w.lists().probe().pairs()) / n) / n;
  RecordProperty("refreshed_fraction_grain_scope", std::to_string(grain));
  std::cout << "grains refreshed per refresh: bed scope " << bed << " of the bed, grain scope " << grain
            << "; one grain's neighbourhood " << one << "\n";
  EXPECT_EQ(bed, 1.0);
  EXPECT_GT(grain, 0.5 * one);
  EXPECT_LT(grain, 4.0 * one);
}
