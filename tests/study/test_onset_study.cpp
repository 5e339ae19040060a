// `sedonset onset` and `sedonset weibull` end to end on a tiny 2D bed (a ramp takes
// ~0.1 s): the same outputs for any number of worker threads, resume, prepared beds
// (--bed, onset.bed), the Weibull analysis from the folder, and clear errors.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "analysis/weibull.hpp"
#include "core/rng.hpp"
#include "helpers.hpp"
#include "io/files.hpp"
#include "study/onset_study.hpp"

using namespace sedonset;
using testkit::cli;

namespace {

// 2D frictionless disks, linear drag at Re* = 10, beds of 3 D fill; the ramp climbs from
// Θ = 0.06 in 5 % steps with 2 t0 dwells and fails in the range 0.1–0.4 (measured).
const std::string kTinyOnset =
    testkit::tiny_bed("",
                      "[run]\nprotocol = \"onset\"\nt_max = 60.0\n"
                      "[onset]\ntheta_prep = 0.06\ntheta_max = 0.6\ndwell = 2.0\nhold_max = 15.0\n"
                      "[study]\nmembers = 4\nsize_min = 6.0\nsize_max = 12.0\nsize_points = 2\nbootstrap = 50\n");

std::filesystem::path tiny_onset_config(const std::filesystem::path& dir, bool sizes = true) {
  std::string text = kTinyOnset;
  if (!sizes) text = text.substr(0, text.find("size_min"));  // the config's own box only
  std::ofstream(dir / "tiny.toml") << text;
  return dir / "tiny.toml";
}

/// The CSV with the wall_seconds column blanked (the one thing that differs between runs).
std::string no_wall(const std::filesystem::path& file) {
  std::vector<OnsetRow> rows = read_onset_csv(file);
  for (OnsetRow& r : rows) r.wall_seconds = 0;
  return onset_csv(rows);
}

}  // namespace

TEST(OnsetStudy, SameForOneAndTwoJobsAndAnalysed) {
  const auto dir = testkit::temp_dir("onset_jobs");
  const auto cfg = tiny_onset_config(dir).string();
  const auto r1 = cli({"onset", cfg, "--jobs", "1", "--out", (dir / "j1").string(), "--quiet", "--no-plot"});
  ASSERT_EQ(r1.code, 0) << r1.err;
  const auto r2 = cli({"onset", cfg, "--jobs", "2", "--out", (dir / "j2").string(), "--quiet", "--no-plot"});
  ASSERT_EQ(r2.code, 0) << r2.err;
  EXPECT_EQ(no_wall(dir / "j1" / "onset.csv"), no_wall(dir / "j2" / "onset.csv"));
  for (const char* f : {"weibull.csv", "weibull_collapse.csv", "tm.csv", "study.json", "config.toml"})
    EXPECT_EQ(read_file(dir / "j1" / f), read_file(dir / "j2" / f)) << f;

  // Two sizes (W = 6, 12: n from the fill), four ramps each, every one mobilised in range.
  const std::vector<OnsetRow> rows = read_onset_csv(dir / "j1" / "onset.csv");
  ASSERT_EQ(rows.size(), 8u);
  for (const OnsetRow& r : rows) {
    EXPECT_EQ(r.status, "mobilised") << r.dir;
    EXPECT_GT(r.theta_f, 0.06) << r.dir;
    EXPECT_LT(r.theta_f, 0.6) << r.dir;
    EXPECT_EQ(r.axis, "length");
    // The member folder holds the prepared bed and the ramp history.
    for (const char* f : {"bed.xyz", "ramp.csv", "final.xyz", "summary.json", "config.toml"})
      EXPECT_TRUE(std::filesystem::exists(dir / "j1" / r.dir / f)) << r.dir << "/" << f;
    const auto j = nlohmann::json::parse(read_file(dir / "j1" / r.dir / "summary.json"));
    EXPECT_NEAR(j.at("theta_f").get<double>(), r.theta_f, 1e-9 * r.theta_f);  // CSV: 10 digits
    EXPECT_EQ(j.at("n").get<std::size_t>(), r.n);
  }
  // n ∝ W at a fixed fill: 0.82 · 3 · W / (mean disk area 0.2·π·(1.1² + ...)) → 2×.
  EXPECT_NEAR(static_cast<double>(rows[4].n) / static_cast<double>(rows[0].n), 2.0, 0.1);
  EXPECT_EQ(rows[0].size, 6.0);
  EXPECT_EQ(rows[4].size, 12.0);

  // `sedonset weibull` on the folder redoes the study's own analysis exactly.
  const auto w =
      cli({"weibull", (dir / "j1").string(), "--out", (dir / "w").string(), "--bootstrap", "50", "--no-plot"});
  ASSERT_EQ(w.code, 0) << w.err;
  EXPECT_EQ(read_file(dir / "w" / "weibull.csv"), read_file(dir / "j1" / "weibull.csv"));
  // With Θc given it is not fitted: the column holds it, and its interval is a point.
  const auto wc = cli({"weibull", (dir / "j1").string(), "--theta-c", "0.05", "--out", (dir / "wc").string(),
                       "--bootstrap", "50", "--no-plot"});
  ASSERT_EQ(wc.code, 0) << wc.err;
  EXPECT_NE(read_file(dir / "wc" / "weibull.csv").find(",0.05,0.05,0.05,true,"), std::string::npos);
}

TEST(OnsetStudy, ResumesAfterAnInterruption) {
  const auto dir = testkit::temp_dir("onset_resume");
  const auto cfg = tiny_onset_config(dir).string();
  const std::vector<std::string> base{"onset", cfg,       "--sizes",   "6",      "--members",
                                      "3",     "--quiet", "--no-plot", "--jobs", "2"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = base;
    a.insert(a.end(), extra.begin(), extra.end());
    return cli(a);
  };
  ASSERT_EQ(with({"--out", (dir / "full").string()}).code, 0);
  const auto cut = with({"--out", (dir / "cut").string(), "--stop-after", "1"});
  ASSERT_EQ(cut.code, 130) << cut.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "cut" / "onset.csv"));
  const auto resumed =
      cli({"onset", cfg, "--sizes", "6", "--members", "3", "--no-plot", "--out", (dir / "cut").string()});
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("3 onset runs ("), std::string::npos) << resumed.out;
  EXPECT_EQ(resumed.out.find("(0 reused)"), std::string::npos) << resumed.out;  // some were kept
  EXPECT_EQ(no_wall(dir / "full" / "onset.csv"), no_wall(dir / "cut" / "onset.csv"));
}

TEST(OnsetStudy, PreparedBedsAreReused) {
  const auto dir = testkit::temp_dir("onset_bed");
  const auto cfg = tiny_onset_config(dir, false).string();
  // One onset run prepares a bed; two members then start from it (no preparation), and
  // being the same bed with the same physics they fail at the same level.
  const auto one = cli({"run", cfg, "--out", (dir / "one").string(), "--quiet"});
  ASSERT_EQ(one.code, 0) << one.err;
  const std::string bed = (dir / "one" / "bed.xyz").string();
  const auto two = cli({"onset", cfg, "--bed", bed, "--bed", bed, "--out", (dir / "beds").string(), "--quiet",
                        "--no-plot", "--jobs", "1"});
  ASSERT_EQ(two.code, 0) << two.err;
  const std::vector<OnsetRow> rows = read_onset_csv(dir / "beds" / "onset.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].theta_f, rows[1].theta_f);
  const auto j = nlohmann::json::parse(read_file(dir / "beds" / rows[0].dir / "summary.json"));
  EXPECT_TRUE(j.at("bed_from_file").get<bool>());
  EXPECT_EQ(j.at("prep_runs").get<int>(), 0);
  // The ramp starts from the file's grains: the first level begins at the bed's own time 0.
  EXPECT_EQ(j.at("levels")[0].at("t_start").get<double>(), 0.0);

  // A bed that does not fit the config is a clear error naming the key and the mismatch.
  const auto bad = cli({"run", cfg, "--set", "system.n=30", "--set", "onset.bed=\"" + bed + "\"", "--out",
                        (dir / "bad").string(), "--quiet"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("onset.bed = " + bed + ": 24 grains, but system.n = 30"), std::string::npos) << bad.err;
}

TEST(OnsetStudy, BadInputIsAClearError) {
  const auto dir = testkit::temp_dir("onset_bad");
  const auto cfg = tiny_onset_config(dir).string();
  const auto small = cli({"onset", cfg, "--sizes", "0.5", "--out", (dir / "a").string(), "--quiet"});
  EXPECT_EQ(small.code, 2);
  EXPECT_NE(small.err.find("study.sizes = [0.5]: must be a non-empty list of numbers, each in [1, "), std::string::npos)
      << small.err;
  const auto beds = cli({"onset", cfg, "--bed", cfg, "--out", (dir / "b").string(), "--quiet"});
  EXPECT_EQ(beds.code, 2);
  EXPECT_NE(beds.err.find("study.beds: prepared beds have one size, but the study has 2"), std::string::npos)
      << beds.err;
  const auto step = cli({"run", cfg, "--set", "onset.step=0.1", "--out", (dir / "c").string(), "--quiet"});
  EXPECT_EQ(step.code, 2);
  EXPECT_NE(step.err.find("onset.step = 0.1: must be in (0, 0.05]"), std::string::npos) << step.err;
  const auto top = cli({"run", cfg, "--set", "onset.theta_max=0.05", "--out", (dir / "d").string(), "--quiet"});
  EXPECT_EQ(top.code, 2);
  EXPECT_NE(top.err.find("onset.theta_max = 0.05: must exceed the ramp's first level 0.06"), std::string::npos)
      << top.err;
  const auto none = cli({"weibull", dir.string(), "--no-plot"});
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.err.find("onset.csv: no such file"), std::string::npos) << none.err;
}

TEST(OnsetStudy, WeibullWarnsWhenThetaCIsNotDetermined) {
  // Θ_f − 0.1 from a Weibull of α = 0.5: the three-parameter likelihood then grows without
  // bound as Θc → min Θ_f, and the analysis must say so instead of reporting Θc silently.
  const auto dir = testkit::temp_dir("onset_weibull_warn");
  std::vector<OnsetRow> rows;
  Rng rng(3);
  for (int k = 0; k < 40; ++k) {
    OnsetRow r;
    r.re_star = 10, r.axis = "box", r.size = 8, r.n = 24, r.member = k, r.status = "mobilised";
    r.theta_f = weibull_quantile(rng.uniform() * 0.999 + 1e-4, 0.1, 0.5, 0.05);
    rows.push_back(r);
  }
  std::ostringstream out, log;
  ASSERT_TRUE(write_weibull(dir, rows, std::nullopt, 20, 1, false, out, log));
  EXPECT_NE(log.str().find("< 1, where the three-parameter likelihood grows without bound"), std::string::npos)
      << log.str();
  std::ostringstream out2, log2;
  ASSERT_TRUE(write_weibull(dir, rows, 0.1, 20, 1, false, out2, log2));  // Θc given: nothing to warn about
  EXPECT_EQ(log2.str().find("without bound"), std::string::npos) << log2.str();
}
