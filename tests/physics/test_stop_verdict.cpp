// run.stop_verdict (MODEL.md §6): under a fluctuating drive (fluid.turbulence = "stress")
// a settled bed vibrates above the study's instantaneous |v| threshold for as long as
// it runs, while every grain's mean speed over a window of 10 D/v0 falls below it; the
// window-mean verdict stops exactly at the first check where that holds. Resuming it
// from a checkpoint is checked with the beds of checkpoint_beds.hpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "core/state_hash.hpp"
#include "helpers.hpp"
#include "high_grain.hpp"
#include "io/checkpoint.hpp"
#include "io/run_plan.hpp"
#include "protocol/cessation.hpp"
#include "run/run.hpp"

using namespace sedonset;

using testkit::plan_errors;

namespace {

// 40 grains at Θ = 0.005, far below any threshold: without turbulence they settle and
// stop under either verdict within about 100 t0.
const std::string kRestingBed =
    "[system]\nn = 40\nfill_height = 3.0\n[fluid]\ntheta = 0.005\nre_star = 100.0\nturbulence = \"stress\"\n"
    "[run]\nt_max = 150.0\n";

struct Check {
  double t, v_max;
  std::vector<Vec<3>> x;  ///< continuous positions by grain id
};

// The run, with each check's max |v_i| and positions recorded here, independently of the
// protocol's own bookkeeping; checks[0] is the start.
CessationResult run_and_watch(const RunPlan& p, std::vector<Check>& checks) {
  Engine<3> e = build_engine<3>(p, 1);
  auto record = [&](double t, double v_max) {
    std::vector<Vec<3>> x(e.grains().size());
    for (std::size_t i = 0; i < x.size(); ++i) x[e.grains().id[i]] = e.continuous_position(i);
    checks.push_back({t, v_max, std::move(x)});
  };
  record(0.0, 0.0);
  CessationHooks hooks;
  hooks.on_check = [&](const Sample& s, double) { record(s.t, s.v_max); };
  return run_cessation(e, p.cessation, hooks);
}

double max_displacement(const Check& a, const Check& b) {
  double d = 0.0;
  for (std::size_t k = 0; k < a.x.size(); ++k) d = std::max(d, norm(a.x[k] - b.x[k]));
  return d;
}

RunOutcome run_into(const RunPlan& p, const std::filesystem::path& dir, RunOptions::Resume resume, double stop_at) {
  RunOptions opt;
  opt.out_dir = dir;
  opt.threads = 1;
  opt.resume = resume;
  opt.stop_at = stop_at;
  std::ostringstream log;
  return execute_run(p, opt, log);
}

}  // namespace

TEST(StopVerdict, AVibratingBedStopsByItsMeanSpeedOnly) {
  const RunPlan instant = testkit::plan_with(kRestingBed);
  const RunPlan window = testkit::plan_with(kRestingBed, {"run.stop_verdict=\"window-mean\"", "run.stop_window=10"});
  const double v_thresh = window.cessation.v_thresh, dt = window.engine.dt;
  ASSERT_EQ(v_thresh, instant.cessation.v_thresh);  // the same threshold, read two ways
  const double W = window.cessation.stop_window;
  EXPECT_NEAR(W, 10.0 / window.coeffs.v0, 1e-12 * W);  // 10 D/v0, in t0
  const double check = window.cessation.check_interval;
  const long stride = static_cast<long>(std::ceil(W / check / 31.0));  // stop_window.hpp's rule

  std::vector<Check> a, b;
  const CessationResult ra = run_and_watch(instant, a);
  const CessationResult rb = run_and_watch(window, b);
  // The study's verdict: still "moving" at 150 t0, because the settled bed vibrates: over
  // the last 50 t0 every check sees some |v_i| above the threshold, while over the last
  // window no grain moved even half of what the window-mean verdict allows.
  EXPECT_EQ(ra.status, RunStatus::kMoving);
  int late = 0;
  for (const Check& c : a) {
    if (c.t <= 100.0) continue;
    ++late;
    EXPECT_GT(c.v_max, v_thresh) << c.t;
  }
  EXPECT_GE(late, 45);
  const Check& last = a.back();
  const Check& before = *std::find_if(a.rbegin(), a.rend(), [&](const Check& c) { return c.t <= last.t - W; });
  EXPECT_LT(max_displacement(last, before), 0.5 * v_thresh * (last.t - before.t));

  // The window-mean verdict stops at the first check whose window, from the newest kept
  // check (every stride-th, the start included) at least W earlier, saw no grain move
  // v_thresh × its length. Up to there it is the same run: the verdict only reads.
  ASSERT_EQ(rb.status, RunStatus::kStopped);
  EXPECT_LT(rb.t_stop, 100.0);
  EXPECT_EQ(rb.t_stop, b.back().t);
  auto passes = [&](std::size_t k) {
    for (std::size_t j = k; j-- > 0;)
      if (j % stride == 0 && b[k].t - b[j].t >= W - 0.5 * dt)
        return max_displacement(b[k], b[j]) < v_thresh * (b[k].t - b[j].t);
    return false;
  };
  for (std::size_t k = 1; k + 1 < b.size(); ++k) {
    EXPECT_FALSE(passes(k)) << b[k].t;
    EXPECT_EQ(b[k].v_max, a[k].v_max) << b[k].t;
  }
  EXPECT_TRUE(passes(b.size() - 1));
}

TEST(StopVerdict, TheKeyIsCheckedAndSilentAtItsDefault) {
  const std::string errors = plan_errors(kRestingBed + "stop_verdict = \"mean\"\n");
  EXPECT_NE(errors.find("run.stop_verdict"), std::string::npos) << errors;
  EXPECT_NE(errors.find("\"mean\""), std::string::npos) << errors;
  EXPECT_NE(errors.find("window-mean"), std::string::npos) << errors;
  // A window without the verdict that reads it is a mistake, said with the key and value.
  const std::string stray = plan_errors(kRestingBed + "stop_window = 10.0\n");
  EXPECT_NE(stray.find("run.stop_window = 10: only with run.stop_verdict = \"window-mean\""), std::string::npos)
      << stray;
  const RunPlan p = testkit::plan_with(kRestingBed, {"run.stop_verdict=\"instantaneous\""});
  EXPECT_EQ(p.cessation.verdict, StopVerdict::kInstantaneous);
  EXPECT_EQ(resolved_toml(p).find("stop_verdict"), std::string::npos);  // the study's configs do not change
}

TEST(StopVerdict, ARunResumedAtTheCheckBeforeItsStopStopsThere) {
  // The window that ends at the stop began at the check where the run was interrupted:
  // its positions must come from the checkpoint (a resumed run that had none would see
  // no window there, and stop one check later, with other files).
  using R = RunOptions::Resume;
  const RunPlan p = testkit::plan_with(kRestingBed, {"run.stop_verdict=\"window-mean\"", "run.stop_window=10"});
  const auto straight = testkit::temp_dir("stop_verdict_straight");
  const auto split = testkit::temp_dir("stop_verdict_split");
  const RunOutcome whole = run_into(p, straight, R::kNever, HUGE_VAL);
  ASSERT_EQ(whole.result.status, RunStatus::kStopped);
  const double t_stop = whole.result.t_stop, check = p.cessation.check_interval;
  ASSERT_GT(t_stop, 3.0 * check);
  EXPECT_EQ(run_into(p, split, R::kNever, t_stop - 1.5 * check).exit_code, 130);
  ASSERT_TRUE(std::filesystem::exists(split / kCheckpointFile));
  const RunOutcome rest = run_into(p, split, R::kRequired, HUGE_VAL);
  EXPECT_EQ(rest.result.status, RunStatus::kStopped);
  EXPECT_EQ(rest.result.t_stop, t_stop);
  EXPECT_EQ(hex64(testkit::files_hash(split)), hex64(testkit::files_hash(straight)));
}
