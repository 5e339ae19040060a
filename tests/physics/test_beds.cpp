// Whole cessation runs of small beds: a weak flow lets the bed stop at a random-close
// packing, a strong one keeps it moving; the same seed gives identical files.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <tuple>

#include "helpers.hpp"
#include "io/files.hpp"
#include "io/run_plan.hpp"
#include "run/run.hpp"

using namespace sedonset;

namespace {

const char* kBed3 = R"(
[system]
dim = 3
n = 100
[contact]
restitution = 0.9
[fluid]
theta = 0.05
re_star = 10.0
drag = "quadratic"
[run]
t_max = 200.0
)";

const char* kBed2 = R"(
[system]
dim = 2
n = 100
fill_height = 10.0
[contact]
restitution = 0.5
[fluid]
theta = 0.1
re_star = 10.0
drag = "linear"
[run]
t_max = 200.0
)";

RunOutcome run(const std::string& text, const std::vector<std::string>& over, const std::filesystem::path& dir) {
  PlanResult p = plan_from_text(text, "bed.toml", over);
  if (!p.plan) throw std::runtime_error(p.errors.front());
  std::ostringstream log;
  RunOptions opt;
  opt.out_dir = dir;
  return execute_run(*p.plan, opt, log);
}

std::string summary_without_timing(const std::filesystem::path& dir) {
  std::istringstream in(read_file(dir / "summary.json"));
  std::string line, out;
  while (std::getline(in, line))
    if (line.find("wall_seconds") == std::string::npos && line.find("particle_steps_per_second") == std::string::npos)
      out += line + "\n";
  return out;
}

}  // namespace

TEST(Beds, WeakFlowStopsAtRandomClosePacking3D) {
  // Issue #2: bulk packing of a stopped frictionless bidisperse sphere bed in [0.55, 0.66],
  // as the mean of three seeds: one 100-grain bed scatters by about ±0.01 (0.623–0.660
  // over seeds 1–8), so a single bed can touch the bound by chance.
  double sum = 0.0;
  for (int seed = 1; seed <= 3; ++seed) {
    const RunOutcome o =
        run(kBed3, {"run.seed=" + std::to_string(seed)}, testkit::temp_dir("bed3_stop_" + std::to_string(seed)));
    ASSERT_EQ(o.result.status, RunStatus::kStopped) << "seed " << seed;
    EXPECT_GT(o.result.t_stop, 5.0);  // it had to settle first
    EXPECT_LT(std::abs(o.result.q_star), 1e-3);
    sum += o.result.bed.phi_bulk;
  }
  EXPECT_GE(sum / 3.0, 0.55);
  EXPECT_LE(sum / 3.0, 0.66);
}

TEST(Beds, WeakFlowStopsAtRandomClosePacking2D) {
  const RunOutcome o = run(kBed2, {}, testkit::temp_dir("bed2_stop"));
  ASSERT_EQ(o.result.status, RunStatus::kStopped);
  // Disks: [0.78, 0.86].
  EXPECT_GE(o.result.bed.phi_bulk, 0.78);
  EXPECT_LE(o.result.bed.phi_bulk, 0.86);
}

TEST(Beds, StrongFlowKeepsMoving) {
  // At Θ = 0.5 grains meet at about 20 sqrt(g'D), faster than K = 5000 holds to a fifth
  // of a diameter's overlap (the 2D bed blew up so in one of twelve seeds): the stiffness
  // is set for the flow's speed ("auto", docs/USAGE.md "Blow-ups").
  const RunOutcome o3 =
      run(kBed3, {"fluid.theta=0.5", "run.t_max=60", "contact.stiffness=auto"}, testkit::temp_dir("bed3_move"));
  EXPECT_EQ(o3.result.status, RunStatus::kMoving);
  EXPECT_GT(o3.result.q_star, 0.1);
  EXPECT_GT(o3.result.mobile, 50);
  const RunOutcome o2 =
      run(kBed2, {"fluid.theta=0.5", "run.t_max=60", "contact.stiffness=auto"}, testkit::temp_dir("bed2_move"));
  EXPECT_EQ(o2.result.status, RunStatus::kMoving);
  EXPECT_GT(o2.result.q_star, 0.1);
}

TEST(Beds, SameSeedIdenticalFilesOtherSeedDifferent) {
  const auto a = testkit::temp_dir("det_a"), b = testkit::temp_dir("det_b"), c = testkit::temp_dir("det_c");
  const std::vector<std::string> over = {"fluid.theta=0.2", "run.t_max=20"};
  run(kBed3, over, a);
  run(kBed3, over, b);
  auto other = over;
  other.push_back("run.seed=2");
  run(kBed3, other, c);
  for (const char* f : {"config.toml", "timeseries.csv", "profiles.csv", "final.xyz"})
    EXPECT_EQ(read_file(a / f), read_file(b / f)) << f;
  EXPECT_EQ(summary_without_timing(a), summary_without_timing(b));
  EXPECT_NE(read_file(a / "timeseries.csv"), read_file(c / "timeseries.csv"));
  EXPECT_NE(read_file(a / "final.xyz"), read_file(c / "final.xyz"));
}

TEST(Beds, FluidIsRefreshedExactlyOnSchedule) {
  // With fluid.phi_interval = k the fluid velocity a grain sees is recomputed at every
  // k-th step and held in between; a fresh computation then agrees with it exactly.
  PlanResult p = plan_from_text(kBed3, "bed.toml", {"fluid.theta=0.5", "fluid.phi_interval=3"});
  ASSERT_TRUE(p.plan);
  Engine<3> e = build_engine<3>(*p.plan);
  while (e.time() < 5.0) e.step();
  while (e.steps() % 3 != 0) e.step();
  const std::vector<double> fresh = e.grains().u_fluid;
  e.refresh_fluid();
  EXPECT_EQ(e.grains().u_fluid, fresh);  // refreshed at this step: identical
  e.step();
  e.step();
  const std::vector<double> held = e.grains().u_fluid;
  EXPECT_EQ(held, fresh);  // held for the next two steps
  e.refresh_fluid();
  EXPECT_NE(e.grains().u_fluid, held);  // the bed moved: φ did change meanwhile
}

TEST(Beds, InterruptEndsTheRunWithEveryFile) {
  PlanResult p = plan_from_text(kBed3, "bed.toml", {});
  ASSERT_TRUE(p.plan);
  std::atomic<bool> stop{true};  // as if Ctrl-C came at once
  RunOptions opt;
  opt.out_dir = testkit::temp_dir("bed_interrupt");
  opt.interrupt = &stop;
  std::ostringstream log;
  const RunOutcome o = execute_run(*p.plan, opt, log);
  EXPECT_EQ(o.exit_code, 130);
  EXPECT_EQ(o.result.status, RunStatus::kInterrupted);
  for (const char* f : {"config.toml", "summary.json", "timeseries.csv", "profiles.csv", "final.xyz"})
    EXPECT_TRUE(std::filesystem::exists(opt.out_dir / f)) << f;
}

TEST(Beds, SpatialSortingLeavesTheTrajectoryUnchanged) {
  // Re-sorting changes only the order of floating-point sums: over a short stretch, before
  // chaos amplifies round-off, the trajectory (compared grain by grain through the stable
  // ids) agrees to round-off, whether grains are re-sorted at every build or never.
  const double T = 3.0;  // the bed lands at t ≈ 0.5: a few hundred collisions, little chaos yet
  auto trajectory = [T](int sort_interval) {
    PlanResult p =
        plan_from_text(kBed3, "bed.toml", {"fluid.theta=0.3", "run.sort_interval=" + std::to_string(sort_interval)});
    Engine<3> e = build_engine<3>(*p.plan);
    while (e.time() < T) e.step();
    return std::make_pair(testkit::unwrapped_by_id(e), e.sorts());
  };
  const auto [sorted, sorts] = trajectory(1);
  const auto [plain, sorts_plain] = trajectory(0);
  EXPECT_GT(sorts, 0);  // sorting did happen, at every build
  EXPECT_EQ(sorts_plain, 0);
  double worst = 0.0;
  for (std::size_t k = 0; k < sorted.size(); ++k) worst = std::max(worst, norm(sorted[k] - plain[k]));
  EXPECT_LT(worst, 1e-9);  // round-off grown over ~1000 steps of a falling, colliding bed
  EXPECT_GT(worst, 0.0);   // the sums really were taken in another order (2e-13 when written)
}

TEST(Beds, NeighborSkinLeavesTheTrajectoryUnchanged) {
  // The skin decides only which non-touching pairs are listed and how often lists are
  // rebuilt; the forces and φ are the same up to the order of sums (round-off).
  auto trajectory = [](double skin) {
    PlanResult p = plan_from_text(kBed3, "bed.toml", {"fluid.theta=0.3", "run.skin=" + std::to_string(skin)});
    Engine<3> e = build_engine<3>(*p.plan);
    while (e.time() < 3.0) e.step();
    return std::make_pair(testkit::unwrapped_by_id(e), e.lists().builds());
  };
  const auto [thin, builds_thin] = trajectory(0.15);
  const auto [thick, builds_thick] = trajectory(0.6);
  EXPECT_GT(builds_thin, 2 * builds_thick);  // the skins really differ in effect
  double worst = 0.0;
  for (std::size_t k = 0; k < thin.size(); ++k) worst = std::max(worst, norm(thin[k] - thick[k]));
  EXPECT_LT(worst, 1e-9);
}

TEST(Beds, ThreadCountDoesNotChangeABit) {
  // Every parallel loop writes only its own grain or its own pair slots, and each grain
  // sums its slots in one fixed order: 1 and 2 threads give the same bits, list builds,
  // φ refreshes, re-sorts and all.
  // The same with φ refreshed pair by pair (fluid.phi_skip_scope = "grain").
  for (const char* scope : {"", "grain"}) {
    SCOPED_TRACE(*scope ? "phi_skip_scope = grain" : "exact φ");
    auto state = [&](int threads) {
      std::vector<std::string> set = {"system.n=2400", "fluid.theta=0.3"};
      if (*scope)
        set.insert(set.end(), {"fluid.phi_skip=0.01", std::string("fluid.phi_skip_scope=") + scope});
      else
        set.push_back("fluid.phi_skip=0");
      PlanResult p = plan_from_text(kBed3, "bed.toml", set);
      Engine<3> e = build_engine<3>(*p.plan, threads);
      while (e.time() < 1.5) e.step();
      if (*scope) {  // partial refreshes happened: some, not all, grains at a time
        EXPECT_GT(e.phi_grains_refreshed(), 0);
        EXPECT_LT(e.phi_grains_refreshed(), e.phi_refreshes() * 2400);
      }
      return std::make_tuple(e.grains().x, e.grains().v, e.grains().phi, e.threads_in_use(), e.sorts());
    };
    const auto one = state(1), two = state(2);
    EXPECT_EQ(std::get<3>(one), 1);
    EXPECT_EQ(std::get<3>(two), 2);
    EXPECT_GT(std::get<4>(one), 0);  // the stretch includes spatial re-sorts
    EXPECT_TRUE(std::get<0>(one) == std::get<0>(two)) << "positions differ";
    EXPECT_TRUE(std::get<1>(one) == std::get<1>(two)) << "velocities differ";
    EXPECT_TRUE(std::get<2>(one) == std::get<2>(two)) << "packing fractions differ";
  }
}
