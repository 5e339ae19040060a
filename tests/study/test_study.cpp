// Study commands end to end on a tiny 2D bed (a run takes ~0.1 s): the same outputs for
// any number of worker threads, resume after an interruption equal to an uninterrupted
// study, reuse of finished runs, clear errors, and the plot files.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <thread>

#include "helpers.hpp"
#include "io/files.hpp"
#include "run/run.hpp"
#include "study/executor.hpp"
#include "study/levels.hpp"
#include "study/threshold_study.hpp"

using namespace sedonset;
using testkit::cli;

namespace {

// 2D, 24 grains, linear drag: Θc ≈ 0.22 at Re* = 10 with t_max = 40 (measured), inside [0.06, 0.3].
const std::string kTiny = testkit::tiny_bed("theta = 0.1\n",
                                            "[run]\nt_max = 40.0\n"
                                            "[study]\nmembers = 3\ntol = 0.3\ntheta_lo = 0.06\ntheta_hi = 0.3\n");

std::filesystem::path tiny_config(const std::filesystem::path& dir) {
  std::ofstream(dir / "tiny.toml") << kTiny;
  return dir / "tiny.toml";
}

/// A CSV without one column (wall_seconds differs between runs of the same study).
std::string without_column(const std::string& csv, const std::string& column) {
  std::istringstream in(csv);
  std::string line, out;
  int drop = -1;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    if (drop < 0)
      for (std::size_t k = 0; k < cells.size(); ++k)
        if (cells[k] == column) drop = static_cast<int>(k);
    for (std::size_t k = 0; k < cells.size(); ++k)
      if (static_cast<int>(k) != drop) out += cells[k] + ",";
    out += "\n";
  }
  return out;
}

void expect_same_study(const std::filesystem::path& a, const std::filesystem::path& b) {
  for (const char* f : {"threshold.csv", "levels.csv", "shields_fits.csv", "study.json", "config.toml"})
    EXPECT_EQ(read_file(a / f), read_file(b / f)) << f;
  EXPECT_EQ(without_column(read_file(a / "runs.csv"), "wall_seconds"),
            without_column(read_file(b / "runs.csv"), "wall_seconds"));
}

}  // namespace

TEST(Study, ThresholdIsTheSameForOneAndTwoJobs) {
  const auto dir = testkit::temp_dir("study_jobs");
  const auto cfg = tiny_config(dir).string();
  // --fit-levels 2 gives the flux fit enough levels, so its bootstrap errors (which draw
  // members by position, whatever order they finished in) are compared too.
  const auto r1 = cli({"threshold", cfg, "--re-star", "10", "--jobs", "1", "--fit-levels", "2", "--out",
                       (dir / "j1").string(), "--quiet", "--no-plot"});
  ASSERT_EQ(r1.code, 0) << r1.err;
  const auto r2 = cli({"threshold", cfg, "--re-star", "10", "--jobs", "2", "--fit-levels", "2", "--out",
                       (dir / "j2").string(), "--quiet", "--no-plot"});
  ASSERT_EQ(r2.code, 0) << r2.err;
  expect_same_study(dir / "j1", dir / "j2");
  // A real bracket: the tiny bed is static at 0.06 and mobile at 0.3, so Θc lies between.
  const std::string t = read_file(dir / "j1" / "threshold.csv");
  EXPECT_NE(t.find(",bracketed,3,"), std::string::npos) << t;
}

TEST(Study, ResumeAfterAnInterruptionEqualsAnUninterruptedStudy) {
  const auto dir = testkit::temp_dir("study_resume");
  const auto cfg = tiny_config(dir).string();
  const std::vector<std::string> args{"threshold", cfg, "--re-star", "10", "--jobs", "2", "--quiet", "--no-plot"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = args;
    a.insert(a.end(), extra.begin(), extra.end());
    return cli(a);
  };
  ASSERT_EQ(with({"--out", (dir / "full").string()}).code, 0);
  // Interrupted after 4 new runs (as if by Ctrl-C): exit 130, the finished runs kept.
  const auto cut = with({"--out", (dir / "cut").string(), "--stop-after", "4"});
  ASSERT_EQ(cut.code, 130) << cut.err;
  EXPECT_NE(cut.err.find("Run the same command again to resume"), std::string::npos) << cut.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "cut" / "threshold.csv"));
  // A run folder left half-written by a killed process (config, no summary) is redone.
  std::filesystem::create_directories(dir / "cut" / "runs" / "re_10" / "theta_0.3" / "m02");
  std::ofstream(dir / "cut" / "runs" / "re_10" / "theta_0.3" / "m02" / "config.toml") << "# half-written\n";
  // Runs in flight at the interruption wrote checkpoints (docs/USAGE.md "Checkpoints"); the
  // resumed study continues them, and a finished run keeps none.
  auto checkpoints = [&] {
    long n = 0;
    for (const auto& f : std::filesystem::recursive_directory_iterator(dir / "cut"))
      n += f.path().filename() == kCheckpointFile;
    return n;
  };
  const long left = checkpoints();
  const auto resumed = with({"--out", (dir / "cut").string()});
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  expect_same_study(dir / "full", dir / "cut");
  EXPECT_EQ(checkpoints(), 0) << left << " checkpoints were left by the interruption";
  // The second start reused what the first had finished.
  const auto again = cli({"threshold", cfg, "--re-star", "10", "--out", (dir / "cut").string(), "--no-plot"});
  ASSERT_EQ(again.code, 0);
  EXPECT_NE(again.out.find("("), std::string::npos);
  const std::string runs = read_file(dir / "cut" / "runs.csv");
  const auto n_runs = std::count(runs.begin(), runs.end(), '\n') - 1;
  EXPECT_NE(again.out.find(fmt::format("{} runs ({} reused)", n_runs, n_runs)), std::string::npos) << again.out;
}

TEST(Study, SweepWritesTheGridAndItsPlot) {
  const auto dir = testkit::temp_dir("study_sweep");
  const auto cfg = tiny_config(dir).string();
  const auto r = cli({"sweep", cfg, "--theta", "0.05,0.4", "--re-star", "10", "--members", "2", "--out",
                      (dir / "s").string(), "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = read_file(dir / "s" / "sweep.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3) << csv;              // header + 2 levels
  EXPECT_NE(csv.find("10,0.05,2,0,2,0,0,false,"), std::string::npos) << csv;  // static: both stop
  EXPECT_NE(csv.find("10,0.4,2,2,0,0,1,true,"), std::string::npos) << csv;    // mobile: both move
#ifdef SEDONSET_PYTHON
  if (std::string(SEDONSET_PYTHON).empty()) GTEST_SKIP() << "no python3 with matplotlib";
  for (const char* f : {"sweep.png", "sweep.svg"}) EXPECT_GT(std::filesystem::file_size(dir / "s" / f), 1000u) << f;
#endif
}

TEST(Study, ThresholdPlotFilesAreProduced) {
#ifdef SEDONSET_PYTHON
  if (std::string(SEDONSET_PYTHON).empty()) GTEST_SKIP() << "no python3 with matplotlib";
#endif
  const auto dir = testkit::temp_dir("study_plot");
  const auto cfg = tiny_config(dir).string();
  const auto r = cli({"threshold", cfg, "--re-star", "10", "--tol", "0.6", "--out", (dir / "t").string(), "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"shields.png", "shields.svg", "hazard.png", "hazard.svg"})
    EXPECT_GT(std::filesystem::file_size(dir / "t" / f), 1000u) << f;
  // Redrawing from the CSV files alone works too.
  for (const char* kind : {"shields", "hazard"}) {
    const auto png = dir / "t" / (std::string(kind) + ".png");
    std::filesystem::remove(png);
    EXPECT_EQ(cli({"plot", kind, (dir / "t").string()}).code, 0) << kind;
    EXPECT_GT(std::filesystem::file_size(png), 1000u) << kind;
  }
}

TEST(Study, BadStudyInputIsAClearError) {
  const auto dir = testkit::temp_dir("study_bad");
  const auto cfg = tiny_config(dir).string();
  auto r = cli({"threshold", cfg, "--re-star", "10,-1", "--out", (dir / "x").string()});
  EXPECT_EQ(r.code, 2);
  // --re-star is shorthand for study.re_stars, checked like any config value.
  EXPECT_NE(r.err.find("study.re_stars = [10.0, -1.0]: must be a non-empty list of numbers, each in (0, 1e+07]"),
            std::string::npos)
      << r.err;
  r = cli(
      {"threshold", cfg, "--set", "study.theta_lo=0.5", "--set", "study.theta_hi=0.2", "--out", (dir / "x").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("study.theta_lo = 0.5: must be below study.theta_hi = 0.2"), std::string::npos) << r.err;
  r = cli({"threshold", cfg, "--set", "study.members=0", "--out", (dir / "x").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("study.members = 0"), std::string::npos) << r.err;
  r = cli({"sweep", cfg, "--out", (dir / "x").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--theta"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x" / "runs.csv"));  // nothing started
}

TEST(Study, PlateausRunOneSearchPerFrictionSettingAndReStar) {
  const auto dir = testkit::temp_dir("study_plateaus");
  const auto cfg = tiny_config(dir).string();
  const auto r = cli({"plateaus", cfg, "--mu", "1", "--materials", "3:0.4", "--re-star", "10", "--tol", "0.5", "--set",
                      "study.theta_hi=0.25", "--out", (dir / "p").string(), "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = read_file(dir / "p" / "plateaus.csv");
  EXPECT_NE(csv.find("cs_mu1,cundall-strack,1,,,,10,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("asp_n3_ad0.4,asperity,,3,0.4,0.6945595801,10,"), std::string::npos) << csv;
  EXPECT_TRUE(std::filesystem::exists(dir / "p" / "runs" / "cs_mu1" / "re_10"));  // one folder tree per setting
  // The runs really had friction: the resolved config of a member says so.
  EXPECT_NE(read_file(dir / "p" / "runs" / "asp_n3_ad0.4" / "re_10" / "theta_0.25" / "m00" / "config.toml")
                .find("friction = \"asperity\""),
            std::string::npos);
#ifdef SEDONSET_PYTHON
  if (!std::string(SEDONSET_PYTHON).empty()) {
    EXPECT_GT(std::filesystem::file_size(dir / "p" / "plateaus.png"), 1000u);
  }
#endif
  const auto bad = cli({"plateaus", cfg, "--materials", "3:2.5", "--out", (dir / "q").string()});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--materials 3:2.5: --a-over-d 2.5: for n = 3"), std::string::npos) << bad.err;
}

// A level of `moving`, `stopped` and `failed` members, in member order.
static std::vector<MemberResult> level(int moving, int stopped, int failed) {
  std::vector<MemberResult> m;
  for (int k = 0; k < moving + stopped + failed; ++k) {
    MemberResult r;
    r.key.member = k;
    r.record.status = k < moving ? "moving" : k < moving + stopped ? "stopped" : "failed";
    m.push_back(r);
  }
  return m;
}

TEST(Study, MobileFractionSetsTheVerdict) {
  // study.mobile_fraction: a level is mobile when moving ≥ f (moving + stopped), with
  // study.blowup = "error": blown-up members are left out of the count.
  const VerdictRule half{0.5, false}, four_in_five{0.8, false};
  EXPECT_TRUE(summarise_level(level(3, 2, 0), half).mobile);
  EXPECT_FALSE(summarise_level(level(2, 3, 0), half).mobile);
  EXPECT_FALSE(summarise_level(level(3, 2, 0), four_in_five).mobile);
  EXPECT_TRUE(summarise_level(level(4, 1, 0), four_in_five).mobile);
  EXPECT_TRUE(summarise_level(level(4, 1, 3), four_in_five).mobile);  // failed members do not vote
  EXPECT_TRUE(summarise_level(level(2, 2, 0), half).mobile);          // a tie is mobile (the study: "at least half")
  EXPECT_FALSE(summarise_level(level(0, 0, 5), half).mobile);
  EXPECT_FALSE(summarise_level(level(0, 0, 5), half).decided);  // no voter: the study stops
  EXPECT_DOUBLE_EQ(summarise_level(level(1, 3, 1), half).fraction_moving, 0.25);
}

TEST(Study, ArrestRateIsArrestsOverTheTimeObserved) {
  // Two members stop at 100 and 300 t0, two still move at their run's end, 500 t0, and
  // one blows up at 50 t0 (not observed: its end is no arrest and no time at risk):
  // E = 100 + 300 + 500 + 500 = 1400 t0, λ = 2/1400, ± λ/√2.
  std::vector<MemberResult> m = level(2, 2, 1);
  for (MemberResult& r : m) r.record.t_end = r.record.status == "failed" ? 50.0 : 500.0;
  m[2].record.t_stop = m[2].record.t_end = 100.0;
  m[3].record.t_stop = m[3].record.t_end = 300.0;
  const LevelSummary s = summarise_level(m);
  EXPECT_DOUBLE_EQ(s.time_observed, 1400.0);
  EXPECT_DOUBLE_EQ(s.arrest_rate, 2.0 / 1400.0);
  EXPECT_DOUBLE_EQ(s.arrest_rate_err, 2.0 / 1400.0 / std::sqrt(2.0));
  // No arrest in 3 × 500 t0: rate 0, and the 68 % upper bound −ln 0.32 / E = 1.14/1500.
  std::vector<MemberResult> none = level(3, 0, 0);
  for (MemberResult& r : none) r.record.t_end = 500.0;
  EXPECT_DOUBLE_EQ(summarise_level(none).arrest_rate, 0.0);
  EXPECT_DOUBLE_EQ(summarise_level(none).arrest_rate_err, 1.14 / 1500.0);
  // Every member blew up: no time observed, no rate.
  EXPECT_TRUE(std::isnan(summarise_level(level(0, 0, 3)).arrest_rate));
}

// Members given by outcome letters in member order: m moving, s stopped, f blew up,
// . not in yet.
static std::vector<MemberResult> members_of(const std::string& outcomes) {
  std::vector<MemberResult> m;
  for (std::size_t k = 0; k < outcomes.size(); ++k) {
    if (outcomes[k] == '.') continue;
    MemberResult r;
    r.key.member = static_cast<int>(k);
    r.record.status = outcomes[k] == 'm' ? "moving" : outcomes[k] == 's' ? "stopped" : "failed";
    m.push_back(r);
  }
  return m;
}

TEST(Study, EarlyVerdictEndsALevelAtTheFirstPrefixThatDecidesIt) {
  // Derived by hand from "mobile iff moving ≥ f · voters" over every outcome of the rest.
  const VerdictRule half{0.5, true}, half_error{0.5, false}, four_in_five{0.8, true};
  EXPECT_EQ(deciding_prefix(members_of("mmm"), 5, half), 3);         // 3 of 5 move whatever follows
  EXPECT_EQ(deciding_prefix(members_of("mm"), 5, half), 0);          // 2 of 5: the rest may stop
  EXPECT_EQ(deciding_prefix(members_of("sss"), 5, half), 3);         // at most 2 of 5 can move
  EXPECT_EQ(deciding_prefix(members_of("mmsm"), 5, half), 4);        // 3 of 5 after four
  EXPECT_EQ(deciding_prefix(members_of("msmsm"), 5, half), 5);       // only the whole level decides
  EXPECT_EQ(deciding_prefix(members_of("m.mm"), 5, half), 0);        // member 1 not in: wait
  EXPECT_EQ(deciding_prefix(members_of("mmm.s"), 5, half), 3);       // members past the prefix do not count
  EXPECT_EQ(deciding_prefix(members_of("smmms"), 5, half), 4);       // the order finished in is irrelevant
  EXPECT_EQ(deciding_prefix(members_of("mm"), 4, half), 2);          // a tie is mobile: 2 of 4 suffice
  EXPECT_EQ(deciding_prefix(members_of("s"), 5, four_in_five), 0);   // 4 of 5 could still move
  EXPECT_EQ(deciding_prefix(members_of("ss"), 5, four_in_five), 2);  // at most 3 of 5 < 0.8
  EXPECT_EQ(deciding_prefix(members_of("fff"), 5, half), 3);         // blown up counts as moving
  // Rule "error": a blown-up member does not vote, and a prefix without a voter decides
  // nothing (the rest might all blow up too).
  EXPECT_EQ(deciding_prefix(members_of("fff"), 5, half_error), 0);
  EXPECT_EQ(deciding_prefix(members_of("fffff"), 5, half_error), 5);  // no verdict: the study stops
  EXPECT_EQ(deciding_prefix(members_of("fmmm"), 5, half_error), 3);   // 2 of at most 4 voters: a tie at worst
  // Each verdict is the one the whole level would give: the prefix's own summary agrees.
  for (const std::string o : {"mmm", "sss", "mmsm", "ss"}) {
    const VerdictRule rule = o == "ss" ? four_in_five : half;
    const auto prefix = members_of(o);
    EXPECT_EQ(summarise_level(prefix, rule).mobile, o == "mmm" || o == "mmsm") << o;
  }
}

TEST(Study, EarlyVerdictGivesTheSameBracketWithFewerRunsForAnyJobs) {
  const auto dir = testkit::temp_dir("study_early");
  const auto cfg = tiny_config(dir).string();
  auto study = [&](const std::string& name, const std::string& jobs, bool early) {
    std::vector<std::string> a{"threshold", cfg,     "--re-star",           "10",      "--members", "5", "--jobs",
                               jobs,        "--out", (dir / name).string(), "--quiet", "--no-plot"};
    if (early) a.insert(a.end(), {"--set", "study.early_verdict=true"});
    const auto r = cli(a);
    EXPECT_EQ(r.code, 0) << r.err;
  };
  study("full", "2", false);
  study("early1", "1", true);
  study("early2", "2", true);
  expect_same_study(dir / "early1", dir / "early2");
  // threshold.csv's first seven columns (Re*, Θc, bracket, state) agree with the full
  // study's; the runs column (the tenth) is smaller.
  auto cells = [&](const std::string& name) {
    std::istringstream in(read_file(dir / name / "threshold.csv"));
    std::string line;
    std::getline(in, line);
    std::getline(in, line);
    std::vector<std::string> c;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) c.push_back(x);
    return c;
  };
  const auto full = cells("full"), early = cells("early1");
  ASSERT_GE(full.size(), 10u);
  ASSERT_GE(early.size(), 10u);
  for (std::size_t k = 0; k < 7; ++k) EXPECT_EQ(full[k], early[k]) << "column " << k;
  EXPECT_EQ(full[6], "bracketed");
  EXPECT_LT(std::stoi(early[9]), std::stoi(full[9])) << "runs";
  const std::string runs = read_file(dir / "early1" / "runs.csv");
  EXPECT_EQ(std::count(runs.begin(), runs.end(), '\n') - 1, std::stoi(early[9])) << runs;
  EXPECT_NE(read_file(dir / "early1" / "study.json").find("\"early_verdict\": true"), std::string::npos);
}

TEST(Study, ALocalExecutorWithdrawsQueuedRunsAndCancelsARunningOne) {
  // One worker: run 0 (20 000 t0 of a mobile bed, minutes) starts, run 1 waits behind it.
  // (The stiffness is set for Θ = 0.5's impacts: at K = 5000 the bed may blow up first.)
  const auto dir = testkit::temp_dir("executor_cancel");
  std::atomic<bool> stop{false};
  LocalExecutor ex(1, &stop);
  for (std::size_t id = 0; id < 2; ++id)
    ex.submit({id,
               kTiny,
               "tiny",
               {"run.t_max=20000", "fluid.theta=0.5", "contact.stiffness=auto"},
               (dir / fmt::format("r{}", id)).string()});
  EXPECT_EQ(ex.withdraw({1, 7}), std::vector<std::size_t>{1});  // queued: taken back; 7 is no run
  EXPECT_EQ(ex.in_flight(), 1u);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // run 0 is under way
  EXPECT_TRUE(ex.withdraw({0}).empty());                        // started: not taken back
  const auto t0 = std::chrono::steady_clock::now();
  ex.cancel({0});
  std::vector<RunRecord> got;
  while (got.empty() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) got = ex.collect(0.5);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].id, 0u);
  EXPECT_EQ(got[0].status, "interrupted");  // stopped at its next check, not after 20 000 t0
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 30.0);
  EXPECT_TRUE(std::filesystem::exists(dir / "r0" / kCheckpointFile));  // resumable
  EXPECT_FALSE(std::filesystem::exists(dir / "r1"));                   // never ran
  EXPECT_EQ(ex.in_flight(), 0u);
  EXPECT_FALSE(stop.load());  // the study itself was not interrupted
}

namespace {
// Returns one run at a time, oldest first, without running it: moving when its Θ is
// above 0.2, stopped otherwise. Remembers, at each submit, the Θ values still pending.
class OneAtATimeExecutor final : public Executor {
 public:
  void submit(RunSpec spec) override {
    // A level submitted while one submitted before the last collect still has members
    // pending: the search went on before that level was whole.
    for (std::size_t k = 0; k < pending_.size(); ++k)
      if (stamp_[k] < collects_ && theta_of(pending_[k]) != theta_of(spec)) went_on_early = true;
    pending_.push_back(spec);
    stamp_.push_back(collects_);
  }
  std::vector<RunRecord> collect(double) override {
    if (pending_.empty()) return {};
    const RunSpec spec = pending_.front();
    pending_.erase(pending_.begin());
    stamp_.erase(stamp_.begin());
    ++collects_;
    RunRecord r;
    r.id = spec.id;
    const bool moving = theta_of(spec) > 0.2;
    r.status = moving ? "moving" : "stopped";
    r.t_stop = moving ? -1.0 : 1.0;
    r.t_end = 1.0;
    return {r};
  }
  std::size_t in_flight() const override { return pending_.size(); }
  std::vector<std::size_t> withdraw(const std::vector<std::size_t>&) override { return {}; }
  void cancel(const std::vector<std::size_t>&) override {}
  int slots() const override { return 1; }
  std::string describe() const override { return "one at a time"; }
  bool went_on_early = false;

 private:
  static double theta_of(const RunSpec& s) {
    for (const std::string& o : s.overrides)
      if (o.rfind("fluid.theta=", 0) == 0) return std::stod(o.substr(12));
    return 0.0;
  }
  std::vector<RunSpec> pending_;
  std::vector<int> stamp_;  ///< collects_ when each pending spec was submitted
  int collects_ = 0;
};
}  // namespace

TEST(Study, TheSearchGoesOnOnceALevelsVerdictIsFixedAndStillKeepsWholeLevels) {
  // Full levels (study.early_verdict off): three of five members decide each level here,
  // so the next level is submitted while its last two members are still pending, yet
  // every level keeps all five members and the search ends where the whole levels put it.
  const auto dir = testkit::temp_dir("study_goes_on");
  StudyInput in;
  in.config_text = kTiny;
  in.source = "tiny";
  in.out = dir / "s";
  in.quiet = true;
  in.plot = false;
  ThresholdOptions opt;
  opt.re_stars = {10.0};
  opt.members = 5;
  opt.search.theta_lo = 0.05;
  opt.search.theta_hi = 0.5;
  opt.search.tol = 0.1;
  std::atomic<bool> stop{false};
  std::ostringstream out, log;
  OneAtATimeExecutor ex;
  ASSERT_EQ(run_threshold(ex, in, opt, &stop, out, log), 0) << log.str();
  EXPECT_TRUE(ex.went_on_early);  // a new level while the last one's members were pending
  // Θ above 0.2 moves: 0.05 and 0.5, then bisection down to [0.196, 0.211], each level
  // with all five members in its counts.
  const std::string levels = read_file(in.out / "levels.csv");
  EXPECT_EQ(levels,
            "re_star,theta,members,moving,stopped,failed,fraction_moving,mobile,mean_t_stop,sem_t_stop,"
            "mean_q_moving,sem_q_moving,time_observed,arrest_rate,arrest_rate_err\n"
            "10,0.05,5,0,5,0,0,false,1,0,,,5,1,0.4472135955\n10,0.5,5,5,0,0,1,true,,,0,0,5,0,0.228\n"
            "10,0.158113883,5,0,5,0,0,false,1,0,,,5,1,0.4472135955\n"
            "10,0.2811706626,5,5,0,0,1,true,,,0,0,5,0,0.228\n10,0.2108482517,5,5,0,0,1,true,,,0,0,5,0,0.228\n"
            "10,0.1825870636,5,0,5,0,0,false,1,0,,,5,1,0.4472135955\n"
            "10,0.1962094879,5,0,5,0,0,false,1,0,,,5,1,0.4472135955\n");
  const std::string t = read_file(in.out / "threshold.csv");
  EXPECT_NE(t.find(",bracketed,5,7,35,"), std::string::npos) << t;  // 7 levels × 5 members
}

TEST(Study, BlownUpMembersVoteMovingByDefault) {
  // study.blowup = "mobile" (the default): a member that blew up is in motion.
  const VerdictRule rule;  // the default
  EXPECT_TRUE(rule.blowup_mobile);
  EXPECT_DOUBLE_EQ(rule.mobile_fraction, 0.5);
  const LevelSummary all = summarise_level(level(0, 0, 5), rule);
  EXPECT_TRUE(all.decided);
  EXPECT_TRUE(all.mobile);
  EXPECT_EQ(all.failed, 5);
  // 1 moving + 2 blown up against 2 stopped: 3 of 5 in motion, mobile; without the rule
  // 1 of 3 voters moves, static.
  EXPECT_TRUE(summarise_level(level(1, 2, 2), rule).mobile);
  EXPECT_DOUBLE_EQ(summarise_level(level(1, 2, 2), rule).fraction_moving, 0.6);
  EXPECT_FALSE(summarise_level(level(1, 2, 2), VerdictRule{0.5, false}).mobile);
  EXPECT_FALSE(summarise_level(level(0, 4, 1), rule).mobile);  // one in five is not half
}

TEST(Study, BlownUpRunsCountAsMovingAndTheBracketSaysSo) {
  // K = 100 m g': the tiny bed's grains at Θ = 0.3 overlap past 0.2 D (every member blows
  // up), and one member at Θ = 0.134 does (measured). By default they vote "moving" and
  // the search goes on below; threshold.csv counts them at the final bracket's levels.
  // (Measured with every scheduled φ refresh made, fluid.phi_skip = 0.)
  const auto dir = testkit::temp_dir("study_blowup");
  const auto cfg = tiny_config(dir);
  const auto r = cli({"threshold", cfg.string(), "--re-star", "10", "--set", "contact.stiffness=100", "--set",
                      "fluid.phi_skip=0", "--out", (dir / "mobile").string(), "--no-plot", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string levels = read_file(dir / "mobile" / "levels.csv");
  // re_star,theta,members,moving,stopped,failed,fraction_moving,mobile: Θ = 0.3 all blew up, mobile.
  EXPECT_NE(levels.find("10,0.3,3,0,0,3,1,true"), std::string::npos) << levels;
  const std::string th = read_file(dir / "mobile" / "threshold.csv");
  EXPECT_NE(th.find(",failed_lo,failed_hi,t_cap,"), std::string::npos) << th;
  EXPECT_NE(th.find(",bracketed,3,5,15,,,,,,,,0,1,"), std::string::npos) << th;
  EXPECT_NE(r.out.find("1 member of the final brackets' levels blew up"), std::string::npos) << r.out;
  EXPECT_NE(read_file(dir / "mobile" / "study.json").find("\"blowup\": \"mobile\""), std::string::npos);
  // A blown-up run's summary says where, how fast, and what K would hold the impact.
  bool said_why = false;
  for (const auto& f : std::filesystem::recursive_directory_iterator(dir / "mobile" / "runs"))
    if (f.path().filename() == "summary.json") {
      const std::string s = read_file(f.path());
      if (s.find("\"failed\"") == std::string::npos) continue;
      said_why = true;
      EXPECT_NE(s.find("meeting at about"), std::string::npos) << s;
      EXPECT_NE(s.find("such an impact needs K ≥"), std::string::npos) << s;
    }
  EXPECT_TRUE(said_why);
  // study.blowup = "error": a level whose every member blew up stops the study, clearly.
  const auto e = cli({"threshold", cfg.string(), "--re-star", "10", "--set", "contact.stiffness=100", "--set",
                      "study.blowup=error", "--out", (dir / "error").string(), "--no-plot", "--quiet"});
  EXPECT_EQ(e.code, 2);
  EXPECT_NE(e.err.find("every run at Re* = 10, Θ = 0.3 blew up"), std::string::npos) << e.err;
  EXPECT_NE(e.err.find("study.blowup = \"mobile\""), std::string::npos) << e.err;
}

TEST(Study, ThresholdSaysWhatObservationTimeItsValuesBelongTo) {
  // Θc is the threshold at the runs' length (MODEL.md §8): the table and threshold.csv
  // give it (t_max = 40 t0 here, above the advective floor's 0), the arrest hazard's
  // state, and Θc(T) for each --observation-time, which lands in config.toml.
  const auto dir = testkit::temp_dir("study_observation_time");
  const auto cfg = tiny_config(dir);
  const auto r = cli({"threshold", cfg.string(), "--re-star", "10", "--observation-time", "80,20", "--out",
                      (dir / "s").string(), "--no-plot", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("observed for (at Θc)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" 40 t0 = "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("arrest hazard, Re* = 10: "), std::string::npos) << r.out;
  std::istringstream th(read_file(dir / "s" / "threshold.csv"));
  std::string header, row;
  std::getline(th, header), std::getline(th, row);
  EXPECT_NE(header.find(",theta_c_cap,theta_c_cap_err,theta_c_at_20t0,theta_c_at_20t0_err,theta_c_at_80t0,"),
            std::string::npos)
      << header;
  EXPECT_EQ(std::count(row.begin(), row.end(), ','), std::count(header.begin(), header.end(), ','));
  EXPECT_NE(row.find(",40,"), std::string::npos) << row;  // t_cap
  EXPECT_NE(read_file(dir / "s" / "config.toml").find("observation_times = [80.0, 20.0]"), std::string::npos);
  const auto bad = cli({"threshold", cfg.string(), "--re-star", "10", "--observation-time", "0", "--out",
                        (dir / "bad").string(), "--no-plot", "--quiet"});
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.err.find("study.observation_times"), std::string::npos) << bad.err;
}

TEST(Study, TheStudyFoldersConfigReproducesTheStudy) {
  // Every study option is a [study] key: the lists given on the command line land in the
  // study folder's config.toml, and running that file alone gives the same study.
  const auto dir = testkit::temp_dir("study_reproduce");
  const auto cfg = tiny_config(dir);
  const auto a = cli({"threshold", cfg.string(), "--re-star", "10,3", "--members", "2", "--vary",
                      "contact.restitution=0.5,0.9", "--out", (dir / "a").string(), "--no-plot", "--quiet"});
  ASSERT_EQ(a.code, 0) << a.err;
  const std::string toml = read_file(dir / "a" / "config.toml");
  EXPECT_NE(toml.find("re_stars = [10.0, 3.0]"), std::string::npos) << toml;  // as given; the study sorts them
  EXPECT_NE(toml.find("vary = [\"contact.restitution=0.5,0.9\"]"), std::string::npos) << toml;
  EXPECT_NE(toml.find("members = 2"), std::string::npos) << toml;
  const auto b =
      cli({"threshold", (dir / "a" / "config.toml").string(), "--out", (dir / "b").string(), "--no-plot", "--quiet"});
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(read_file(dir / "a" / "threshold.csv"), read_file(dir / "b" / "threshold.csv"));
  EXPECT_EQ(read_file(dir / "a" / "levels.csv"), read_file(dir / "b" / "levels.csv"));
  EXPECT_EQ(read_file(dir / "a" / "config.toml"), read_file(dir / "b" / "config.toml"));
}

namespace {
// Finishes every run the moment it is submitted, without running it: the study's
// bookkeeping alone. Records come back in reverse order, as a pool of workers may.
class InstantExecutor final : public Executor {
 public:
  void submit(RunSpec spec) override {
    RunRecord r;
    r.id = spec.id;
    r.status = "stopped";
    r.t_stop = 1.0;
    r.t_end = 1.0;
    r.wall_seconds = 0.01;
    done_.insert(done_.begin(), r);
  }
  std::vector<RunRecord> collect(double) override { return std::exchange(done_, {}); }
  std::size_t in_flight() const override { return done_.size(); }
  std::vector<std::size_t> withdraw(const std::vector<std::size_t>&) override { return {}; }  // none waits
  void cancel(const std::vector<std::size_t>&) override {}                                    // none runs
  int slots() const override { return 1; }
  std::string describe() const override { return "instant"; }

 private:
  std::vector<RunRecord> done_;
};
}  // namespace

TEST(Study, RunsCsvCostsLinearlyInTheRuns) {
  // 10^4 synthetic runs reported a level (10 members) at a time, as a study does. Each
  // row goes to runs.csv about twice (appended, then in the final sorted rewrite):
  // rewriting the whole table after every level, as before, wrote about 500 times the
  // final file here. Counted in bytes, not timed.
  const auto dir = testkit::temp_dir("study_runs_csv");
  StudyInput in;
  in.config_text = kTiny;
  in.source = "tiny";
  in.out = dir / "s";
  in.quiet = true;
  std::filesystem::create_directories(in.out);
  std::atomic<bool> stop{false};
  std::ostringstream log;
  InstantExecutor ex;
  StudyRunner runner(ex, in, &stop, log);
  const int n = 10000;
  for (int k = 0; k < n; ++k) {
    runner.submit({0, static_cast<std::size_t>(k / 10), k % 10, 10.0, 0.1, member_seed(1, k % 10), {}});
    if (k % 10 == 9) {
      EXPECT_EQ(runner.wait().size(), 10u);
      runner.append_runs_csv();
    }
  }
  auto lines = [&] {
    const std::string t = read_file(in.out / "runs.csv");
    return std::count(t.begin(), t.end(), '\n');
  };
  EXPECT_EQ(lines(), n + 1);  // every run is in the appended file, in the order it finished
  runner.write_runs_csv();
  EXPECT_EQ(lines(), n + 1);
  const auto size = static_cast<double>(std::filesystem::file_size(in.out / "runs.csv"));
  EXPECT_LT(static_cast<double>(runner.runs_csv_bytes()), 2.05 * size);
  EXPECT_GT(static_cast<double>(runner.runs_csv_bytes()), 1.95 * size);
  // The final file is sorted by key: level k's rows come in member order.
  const std::string t = read_file(in.out / "runs.csv");
  EXPECT_NE(t.find("\n10,0.1,0,1,stopped,true,1,1,0,0.010,runs/re_10/theta_0.1/m00\n"), std::string::npos)
      << t.substr(0, 400);
  EXPECT_LT(t.find("runs/re_10/theta_0.1/m00\n"), t.find("runs/re_10/theta_0.1/m01\n"));
}

TEST(Study, ASecondStudyOnTheSameFolderStopsClearly) {
  const auto dir = testkit::temp_dir("study_lock");
  const auto cfg = tiny_config(dir).string();
  const auto out = (dir / "s").string();
  {
    const FolderLock first(dir / "s");  // as a study running in another process holds it
    ASSERT_TRUE(first.ok()) << first.error();
    const auto r = cli({"threshold", cfg, "--re-star", "10", "--out", out, "--quiet", "--no-plot"});
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("another study is running in " + out), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "s" / "threshold.csv"));  // and it wrote nothing
  }
  // Once the first ends, the folder is free.
  const auto r = cli({"threshold", cfg, "--re-star", "10", "--out", out, "--quiet", "--no-plot"});
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST(Study, AFileSizeLimitIsAClearErrorAndFinishedRunsStayReusable) {
  // `ulimit -f 20` (20 KiB per file) lets the runs' own files through but not the
  // study's larger tables: the study must stop with a message naming the file and the
  // reason (exit 2), not die of SIGXFSZ, and a rerun without the limit reuses every run
  // that had finished.
  const auto dir = testkit::temp_dir("study_fsize");
  const auto cfg = tiny_config(dir).string();
  const std::string out = (dir / "s").string(), err = (dir / "err.txt").string();
  const std::string cmd = fmt::format(
      "bash -c 'ulimit -f 20; exec \"{}\" threshold \"{}\" --re-star 10 --out \"{}\" "
      "--quiet --no-plot --jobs 1' 2> \"{}\"",
      SEDONSET_BINARY, cfg, out, err);
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << "killed by a signal: " << status;
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const std::string msg = read_file(err);
  EXPECT_NE(msg.find("File too large"), std::string::npos) << msg;
  for (const auto& f : std::filesystem::recursive_directory_iterator(dir / "s"))
    EXPECT_NE(f.path().extension(), ".part") << f.path();  // nothing half-written is left
  const auto again = cli({"threshold", cfg, "--re-star", "10", "--out", out, "--no-plot"});
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("15 runs (15 reused)"), std::string::npos) << again.out;
}

TEST(Study, TheHazardGuidedSearchIsReproducibleAndSaysHowItEnded) {
  // study.search = "hazard" (analysis/hazard_search.hpp) on the tiny bed: the same
  // study for one and two jobs; threshold.csv's state says how it ended, and when it
  // reached its target ("fitted"), Θc is the hazard's Θc(T) at the cap, whose 68 %
  // interval is no wider than study.tol. study.json and config.toml name the mode;
  // bisection's do not.
  const auto dir = testkit::temp_dir("study_hazard_search");
  const auto cfg = tiny_config(dir);
  std::vector<std::string> args = {"threshold", cfg.string(),          "--re-star", "10",
                                   "--set",     "study.search=hazard", "--set",     "study.members=6",
                                   "--set",     "study.tol=0.2",       "--no-plot", "--quiet"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = args;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  const auto one = cli(with({"--jobs", "1", "--out", (dir / "one").string()}));
  ASSERT_EQ(one.code, 0) << one.err;
  const auto two = cli(with({"--jobs", "2", "--out", (dir / "two").string()}));
  ASSERT_EQ(two.code, 0) << two.err;
  expect_same_study(dir / "one", dir / "two");
  const auto rows = read_csv_table(dir / "one" / "threshold.csv");
  ASSERT_EQ(rows.size(), 1u);
  const auto& r = rows[0];
  // Measured: it ends "fitted" after 6 levels (36 runs), Θc(40 t0) = 0.2069 ± 0.0045, its
  // bracket [0.2006, 0.2219].
  ASSERT_EQ(r.at("state"), "fitted");
  EXPECT_EQ(r.at("hazard"), "fitted");
  EXPECT_NEAR(std::stod(r.at("theta_c")), std::stod(r.at("theta_c_cap")), 1e-6 * std::stod(r.at("theta_c")));
  EXPECT_LE(2.0 * std::stod(r.at("theta_c_cap_err")) / std::stod(r.at("theta_c")), 0.2 + 1e-6);
  EXPECT_NE(one.out.find(" fitted "), std::string::npos) << one.out;
  EXPECT_NE(read_file(dir / "one" / "study.json").find("\"search\": \"hazard\""), std::string::npos);
  const auto bis = cli(
      {"threshold", cfg.string(), "--re-star", "10", "--no-plot", "--quiet", "--out", (dir / "bisection").string()});
  ASSERT_EQ(bis.code, 0) << bis.err;
  EXPECT_EQ(read_file(dir / "bisection" / "study.json").find("\"search\""), std::string::npos);
  // The keys are written only when set, so bisection's config.toml is what it was.
  EXPECT_NE(read_file(dir / "one" / "config.toml").find("\nsearch = \"hazard\""), std::string::npos);
  EXPECT_EQ(read_file(dir / "bisection" / "config.toml").find("search"), std::string::npos);
  // The power-law fits' extra levels belong to bisection: asking for both is an error.
  const auto bad = cli(with({"--set", "study.fit_levels=1", "--out", (dir / "bad").string()}));
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.err.find("study.fit_levels = 1"), std::string::npos) << bad.err;
}
