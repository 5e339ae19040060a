// Replays of threshold searches on recorded runs (study/search_replay.hpp), on a stored
// study: S-1-quick at Re* = 0.3, seeds 1–5, tol 0.1 (tests/study/data/replay_re_0.3, the
// records of `make demo`'s Re* = 0.3 runs). Replayed, bisection must give that study's
// levels, Θc and bracket exactly, and the hazard of its levels must be what the demo's
// threshold.csv says (theta_c_cap ± err, t_cap); with no hazard to fit, the hazard-guided
// search must be the bisection, run for run and second for second.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "study/search_replay.hpp"

using namespace sedonset;

namespace {
const std::filesystem::path kStudy = std::filesystem::path(SEDONSET_SOURCE_DIR) / "tests/study/data/replay_re_0.3";
}

TEST(SearchReplay, BisectionOnItsOwnRecordsIsThatStudy) {
  const ReplayPool pool = read_replay_pool({kStudy}, 0.3);
  EXPECT_EQ(pool.levels.size(), 7u);
  SearchSettings s;
  s.tol = 0.1;
  const ReplayOutcome b = replay_bisection(pool, s, 5, 1, {}, {});
  EXPECT_EQ(b.state, "bracketed");
  EXPECT_EQ(b.runs, 35);
  EXPECT_EQ(b.levels.size(), 7u);
  // threshold.csv of the study (and of make demo, 2026-12-25): Θc 0.2524032858 in
  // [0.2434837626, 0.2616495573]; hazard fitted, theta_c_cap 0.2478347602 ± 0.005565174458
  // at t_cap 769.5589179 t0 (10 digits written).
  EXPECT_NEAR(b.theta_c, 0.2524032858, 1e-9);
  EXPECT_NEAR(b.theta_lo, 0.2434837626, 1e-9);
  EXPECT_NEAR(b.theta_hi, 0.2616495573, 1e-9);
  EXPECT_EQ(b.hazard_state, "fitted");
  EXPECT_NEAR(b.hazard_theta, 0.2478347602, 1e-8);
  EXPECT_NEAR(b.sigma, 0.005565174458, 1e-8);
  EXPECT_NEAR(b.time, 769.5589179, 1e-6);
  // The cost is the recorded wall time of the 35 runs (runs.csv, summed by hand).
  EXPECT_NEAR(b.core_seconds, 162.94, 0.005);
}

TEST(SearchReplay, WithoutAHazardTheGuidedSearchIsTheBisection) {
  const ReplayPool pool = read_replay_pool({kStudy}, 0.3);
  SearchSettings s;
  s.tol = 0.1;
  HazardSearchSettings h;
  h.search = s, h.members = 5;
  h.delay = 1e9;  // no member is ever at risk: no fit
  const ReplayOutcome b = replay_bisection(pool, s, 5, 1, {}, {});
  const ReplayOutcome g = replay_hazard(pool, h, 1, {});
  EXPECT_EQ(g.state, "bracketed");
  EXPECT_EQ(g.levels, b.levels);
  EXPECT_EQ(g.runs, b.runs);
  EXPECT_DOUBLE_EQ(g.core_seconds, b.core_seconds);
  EXPECT_DOUBLE_EQ(g.theta_c, b.theta_c);
}

TEST(SearchReplay, ALevelNotRecordedEndsTheReplayAndBadFoldersAreNamed) {
  const ReplayPool pool = read_replay_pool({kStudy}, 0.3);
  SearchSettings s;
  s.tol = 0.02;  // bisection goes one level past the record
  const ReplayOutcome b = replay_bisection(pool, s, 5, 1, {}, {});
  EXPECT_EQ(b.state, "missing");
  EXPECT_GT(b.missing_theta, 0.2434837626);
  EXPECT_LT(b.missing_theta, 0.2616495573);
  EXPECT_EQ(b.runs, 35);
  try {
    read_replay_pool({kStudy}, 190.0);
    FAIL() << "no run at Re* = 190";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no finished run at Re* = 190"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_replay_pool({kStudy / "no_such_folder"}, 0.3), std::runtime_error);
}
