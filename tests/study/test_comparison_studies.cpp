// `sedonset lift`, `hysteresis` and `profiles` end to end on a tiny 2D bed (24 grains,
// runs of ~0.1 s): the files, their consistency with the threshold searches they are
// built on, the physics they must show, and clear errors.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <set>

#include "helpers.hpp"
#include "io/files.hpp"

using namespace sedonset;
using testkit::cli;

namespace {

const std::string kTinyComparison = testkit::tiny_bed(
    "theta = 0.1\n",
    "[run]\nt_max = 40.0\n"
    "[onset]\ndwell = 2.0\nhold_max = 15.0\ntheta_max = 0.8\n"
    "[study]\nmembers = 3\ntol = 0.3\ntheta_lo = 0.06\ntheta_hi = 0.3\ntheta_max = 1.0\nbootstrap = 50\n");

std::filesystem::path write_config(const std::filesystem::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name) << text;
  return dir / name;
}

using Table = std::vector<std::map<std::string, std::string>>;
double num(const std::map<std::string, std::string>& r, const char* k) { return std::stod(r.at(k)); }

}  // namespace

TEST(LiftStudy, LiftLowersTheThresholdAndGivesAPositiveConstant) {
  const auto dir = testkit::temp_dir("lift_study");
  const auto cfg = write_config(dir, "tiny.toml", kTinyComparison).string();
  const auto r = cli({"lift", cfg, "--re-star", "1,10", "--lambda", "0,2", "--out", (dir / "l").string(), "--quiet",
                      "--no-plot", "--jobs", "2"});
  ASSERT_EQ(r.code, 0) << r.err;
  const Table lift = read_csv_table(dir / "l" / "lift.csv");
  ASSERT_EQ(lift.size(), 4u);
  std::map<std::pair<double, double>, double> tc;
  for (const auto& row : lift) tc[{num(row, "re_star"), num(row, "lambda")}] = num(row, "theta_c");
  // Lift pushes surface grains up, so the bed moves at a lower Θ at both Re*.
  auto at_ = [&](double re, double lam) { return tc[std::make_pair(re, lam)]; };
  EXPECT_LT(at_(1.0, 2.0), at_(1.0, 0.0));
  EXPECT_LT(at_(10.0, 2.0), at_(10.0, 0.0));
  // c is the least-squares slope of 1/Θc(λ) − 1/Θc(0) against λ, recomputed here.
  double sxy = 0, sxx = 0;
  for (double re : {1.0, 10.0}) sxy += 2.0 * (1 / at_(re, 2.0) - 1 / at_(re, 0.0)), sxx += 4.0;
  EXPECT_NEAR(num(lift[0], "c"), sxy / sxx, 1e-8 * sxy / sxx);
  EXPECT_GT(num(lift[0], "c"), 0.0);
  EXPECT_LE(num(lift[0], "c_lo"), num(lift[0], "c"));
  EXPECT_GE(num(lift[0], "c_hi"), num(lift[0], "c"));
  // The thresholds are those of the searches (threshold.csv, one group per λ).
  const Table th = read_csv_table(dir / "l" / "threshold.csv");
  for (const auto& row : th)
    EXPECT_EQ(at_(num(row, "re_star"), row.at("group") == "lambda_2" ? 2.0 : 0.0), num(row, "theta_c"));

  // Profiles of the same study: the moving members at each search's lowest mobile level.
  const auto p = cli({"profiles", (dir / "l").string(), "--no-plot"});
  ASSERT_EQ(p.code, 0) << p.err;
  const Table by = read_csv_table(dir / "l" / "profiles_by_re.csv");
  ASSERT_EQ(by.size(), 4u);
  for (std::size_t k = 0; k < by.size(); ++k) {
    EXPECT_EQ(by[k].at("theta"), th[k].at("theta_hi"));
    EXPECT_GE(num(by[k], "members_moving"), 2);  // a mobile level: a majority of 3 moves
    EXPECT_GT(num(by[k], "z_max"), 0.5 * num(by[k], "bed_surface"));
    EXPECT_GT(num(by[k], "velocity_ratio"), 0.0);
    EXPECT_LT(num(by[k], "velocity_ratio"), 1.0);  // grains lag the fluid that drags them
    // Hops: every counted flight lasts at least hop_min = 0.5 t0; creep below the surface.
    EXPECT_GE(num(by[k], "hops"), 0);
    if (num(by[k], "hops") > 0) {
      EXPECT_GE(num(by[k], "hop_duration"), 0.5);
    }
    EXPECT_TRUE(std::isfinite(num(by[k], "vx_depth1")));
  }
  // A hop's length is reported exactly when there are hops, and is then positive. (This
  // bed of 24 grains with two or three moving members cannot carry a physics claim about
  // hop lengths: whether its lowest mobile level at Re* = 10 hops at all depends on the
  // last bit of its trajectories. VALIDATION.md §f measures hops at both plateaus.)
  for (const auto& row : by) {
    EXPECT_EQ(row.at("hop_length").empty(), num(row, "hops") == 0) << row.at("re_star");
    if (num(row, "hops") > 0) {
      EXPECT_GT(num(row, "hop_length"), 0.0);
    }
  }
  const Table at = read_csv_table(dir / "l" / "profiles_at_threshold.csv");
  EXPECT_EQ(at.size() % 4, 0u);
  EXPECT_GT(at.size(), 4u * 10u);

  const auto bad = cli({"lift", cfg, "--lambda", "1,2", "--out", (dir / "b").string(), "--quiet"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("study.lambdas = [1.0, 2.0]: must hold 0, the reference of the fit of c (--lambda)"),
            std::string::npos)
      << bad.err;
}

TEST(HysteresisStudy, OnsetAboveCessationForBothConfigs) {
  const auto dir = testkit::temp_dir("hysteresis_study");
  const auto cfg = write_config(dir, "tiny.toml", kTinyComparison).string();
  std::string quad = kTinyComparison;
  quad.replace(quad.find("\"linear\""), 8, "\"quadratic\"");
  quad.replace(quad.find("restitution = 0.5"), 17, "restitution = 0.9");
  // Bouncier grains settle more slowly: at Θ_prep a 24-grain bed with e_n = 0.9 can still
  // move at t = 40 in each of five preparations (a member then fails, seen for seed 3).
  quad.replace(quad.find("t_max = 40.0"), 12, "t_max = 80.0");
  const auto ref = write_config(dir, "quad.toml", quad).string();
  const auto r = cli({"hysteresis", cfg, "--re-star", "10", "--restitution", "0.5", "--reference", ref,
                      "--onset-members", "3", "--out", (dir / "h").string(), "--quiet", "--no-plot", "--jobs", "2"});
  ASSERT_EQ(r.code, 0) << r.err;
  const Table h = read_csv_table(dir / "h" / "hysteresis.csv");
  ASSERT_EQ(h.size(), 2u);
  EXPECT_EQ(h[0].at("set"), "main");
  EXPECT_EQ(h[0].at("drag"), "linear");
  EXPECT_EQ(num(h[0], "e_n"), 0.5);
  EXPECT_EQ(h[1].at("set"), "reference");
  EXPECT_EQ(h[1].at("drag"), "quadratic");
  EXPECT_EQ(num(h[1], "e_n"), 0.9);
  for (const auto& row : h) {
    ASSERT_EQ(row.at("state"), "bracketed");
    EXPECT_EQ(num(row, "onset_members"), 3);
    EXPECT_EQ(num(row, "onset_mobilised"), 3);
    // Static beds resist more than mobile beds can be kept moving: the onset level lies
    // above the cessation threshold (the hysteresis of MODEL.md §8): for these seeds by 65 %
    // (linear drag, e_n = 0.5) and 8 % (quadratic, e_n = 0.9).
    EXPECT_GT(num(row, "onset_over_cessation"), 1.0) << row.at("set");
    EXPECT_NEAR(num(row, "onset_over_cessation"), num(row, "onset_theta_f_mean") / num(row, "theta_c"), 1e-8);
  }
  // Each part keeps its own study folders, and the ramps started below Θc: Θ_prep = Θc_lo / 2.
  for (const char* f :
       {"cessation/threshold.csv", "onset/onset.csv", "reference/cessation/threshold.csv", "reference/onset/onset.csv"})
    EXPECT_TRUE(std::filesystem::exists(dir / "h" / f)) << f;
  const std::string member =
      read_file(dir / "h" / "onset" / "runs" / "e_0.5" / "box" / "re_10" / "m00" / "config.toml");
  EXPECT_NE(member.find(fmt::format("theta_prep = {}", 0.5 * num(h[0], "theta_c_lo"))), std::string::npos) << member;
}

TEST(HysteresisStudy, SeveralOnsetSizesGiveTheJointWeibullThreshold) {
  // --onset-sizes W1,W2: the onset part ramps beds of both lengths, and hysteresis.csv
  // carries the joint Weibull fit's Θc over them (the large-bed limit of onset, MODEL.md §8),
  // the same number as the onset step's own weibull.csv; with one size it stays empty.
  const auto dir = testkit::temp_dir("hysteresis_sizes");
  const auto cfg = write_config(dir, "tiny.toml", kTinyComparison).string();
  const auto r = cli({"hysteresis", cfg, "--re-star", "10", "--restitution", "0.5", "--onset-members", "4",
                      "--onset-sizes", "6,12", "--out", (dir / "h").string(), "--quiet", "--no-plot", "--jobs", "2"});
  ASSERT_EQ(r.code, 0) << r.err;
  const Table h = read_csv_table(dir / "h" / "hysteresis.csv");
  ASSERT_EQ(h.size(), 1u);
  EXPECT_EQ(num(h[0], "onset_sizes"), 2);
  EXPECT_EQ(num(h[0], "onset_members"), 8);  // 4 per size
  const Table w = read_csv_table(dir / "h" / "onset" / "weibull.csv");
  ASSERT_FALSE(w.empty());
  EXPECT_EQ(h[0].at("onset_theta_c"), w[0].at("theta_c"));
  EXPECT_GT(num(h[0], "onset_theta_c"), 0.0);
  EXPECT_LE(num(h[0], "onset_theta_c"), num(h[0], "onset_theta_f_min"));  // Θc lies below every Θ_f
  EXPECT_NEAR(num(h[0], "onset_theta_c_over_cessation"), num(h[0], "onset_theta_c") / num(h[0], "theta_c"), 1e-8);
}

TEST(HysteresisStudy, CessationSetChangesTheCessationSearchesAlone) {
  // --cessation-set KEY=VALUE: the cessation searches run with it (here a shorter run cap),
  // the onset ramps without it; hysteresis.csv and both parts' config.toml record it.
  const auto dir = testkit::temp_dir("hysteresis_cessation_set");
  const auto cfg = write_config(dir, "tiny.toml", kTinyComparison).string();
  const auto r =
      cli({"hysteresis", cfg, "--re-star", "10", "--restitution", "0.5", "--onset-members", "2", "--tol", "0.6",
           "--cessation-set", "run.t_max=30", "--out", (dir / "h").string(), "--quiet", "--no-plot", "--jobs", "2"});
  ASSERT_EQ(r.code, 0) << r.err;
  const Table h = read_csv_table(dir / "h" / "hysteresis.csv");
  ASSERT_EQ(h.size(), 1u);
  EXPECT_EQ(h[0].at("cessation_set"), "run.t_max=30");
  const Table cess = read_csv_table(dir / "h" / "cessation" / "runs.csv");
  const Table ramps = read_csv_table(dir / "h" / "onset" / "runs.csv");
  ASSERT_FALSE(cess.empty());
  ASSERT_FALSE(ramps.empty());
  for (const auto& row : cess)
    EXPECT_NE(read_file(dir / "h" / "cessation" / row.at("dir") / "config.toml").find("t_max = 30.0"),
              std::string::npos)
        << row.at("dir");
  for (const auto& row : ramps)
    EXPECT_NE(read_file(dir / "h" / "onset" / row.at("dir") / "config.toml").find("t_max = 40.0"), std::string::npos)
        << row.at("dir");
  for (const char* part : {"cessation", "onset"})  // each part's config.toml holds the whole study
    EXPECT_NE(read_file(dir / "h" / part / "config.toml").find("cessation_set = [\"run.t_max=30\"]"), std::string::npos)
        << part;

  // Keys the study sets, values out of range and a malformed argument are config errors.
  for (const auto& [arg, says] : std::vector<std::pair<std::string, std::string>>{
           {"run.seed=3", "--cessation-set run.seed=3: run.seed is set by the study itself"},
           {"contact.restitution=0.2", "--cessation-set contact.restitution=0.2: contact.restitution is set per entry"},
           {"system.n=0", "--cessation-set system.n=0: system.n = 0"},
           {"system.n", "--cessation-set system.n: expected KEY=VALUE"}}) {
    const auto bad = cli({"hysteresis", cfg, "--re-star", "10", "--restitution", "0.5", "--cessation-set", arg, "--out",
                          (dir / "bad").string(), "--quiet", "--no-plot"});
    EXPECT_EQ(bad.code, 2) << arg;
    EXPECT_NE(bad.err.find(says), std::string::npos) << bad.err;
  }
  // Values valid one by one but not together (a stop check every 0.005 t0 is shorter than
  // the time step of 5 steps per collision) are refused before anything runs, and so is a
  // value the --reference config rejects though the main one takes it: the reference's
  // searches run with the same overrides.
  const auto both =
      cli({"hysteresis", cfg, "--re-star", "10", "--restitution", "0.5", "--cessation-set", "run.check_interval=0.005",
           "--cessation-set", "run.steps_per_collision=5", "--out", (dir / "bad").string(), "--quiet", "--no-plot"});
  EXPECT_EQ(both.code, 2);
  EXPECT_NE(both.err.find("--cessation-set (all 2 together): run.check_interval = 0.005: must be at least one time "
                          "step dt = 0.00643"),
            std::string::npos)
      << both.err;
  std::string coarse = kTinyComparison;
  coarse.replace(coarse.find("t_max = 40.0\n"), 13, "t_max = 40.0\nsteps_per_collision = 5.0\n");
  const auto ref = write_config(dir, "coarse.toml", coarse).string();
  const auto in_ref =
      cli({"hysteresis", cfg, "--re-star", "10", "--restitution", "0.5", "--reference", ref, "--cessation-set",
           "run.check_interval=0.005", "--out", (dir / "bad").string(), "--quiet", "--no-plot"});
  EXPECT_EQ(in_ref.code, 2);
  EXPECT_NE(in_ref.err.find("coarse.toml"), std::string::npos) << in_ref.err;
  EXPECT_NE(in_ref.err.find("--cessation-set run.check_interval=0.005: run.check_interval = 0.005: must be at least "
                            "one time step dt = 0.00643"),
            std::string::npos)
      << in_ref.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "bad" / "cessation" / "runs.csv"));
}

TEST(StudyPlots, TheNewStudiesDrawTheirFigures) {
  // Every plot kind of the onset, lift, hysteresis and profiles studies renders from the
  // files its study wrote (the study tests above run with --no-plot).
  if (std::string(SEDONSET_PYTHON).empty()) GTEST_SKIP() << "no python3 with matplotlib";
  const auto dir = testkit::temp_dir("study_plots_new");
  const auto cfg = write_config(dir, "tiny.toml", kTinyComparison).string();
  ASSERT_EQ(
      cli({"lift", cfg, "--re-star", "10", "--lambda", "0,2", "--tol", "0.6", "--out", (dir / "l").string(), "--quiet"})
          .code,
      0);
  EXPECT_GT(std::filesystem::file_size(dir / "l" / "lift.png"), 1000u);
  ASSERT_EQ(cli({"profiles", (dir / "l").string()}).code, 0);
  EXPECT_GT(std::filesystem::file_size(dir / "l" / "profiles.png"), 1000u);
  ASSERT_EQ(cli({"hysteresis", cfg, "--re-star", "10", "--restitution", "0.5", "--tol", "0.6", "--onset-members", "3",
                 "--out", (dir / "h").string(), "--quiet"})
                .code,
            0);
  EXPECT_GT(std::filesystem::file_size(dir / "h" / "hysteresis.png"), 1000u);
  ASSERT_EQ(cli({"weibull", (dir / "h" / "onset").string()}).code, 0);
  EXPECT_GT(std::filesystem::file_size(dir / "h" / "onset" / "weibull.png"), 1000u);
  for (const char* kind : {"lift", "profiles"}) EXPECT_EQ(cli({"plot", kind, (dir / "l").string()}).code, 0) << kind;
}

TEST(VaryStudy, EachGroupIsTheStudyWithThatSetting) {
  // threshold --vary: the cartesian product of two keys' values, each (combination, Re*)
  // searched as one group of one study. A group must give what a plain threshold study
  // with the same keys --set gives (same seeds, same verdicts), and every CSV must carry
  // a column per varied key.
  const auto dir = testkit::temp_dir("vary_study");
  const auto cfg = write_config(dir, "tiny.toml", kTinyComparison).string();
  const auto r = cli({"threshold", cfg, "--re-star", "10", "--vary", "contact.restitution=0.2,0.8", "--vary",
                      "fluid.phi=local,layer", "--out", (dir / "v").string(), "--quiet", "--no-plot", "--jobs", "2"});
  ASSERT_EQ(r.code, 0) << r.err;
  const Table th = read_csv_table(dir / "v" / "threshold.csv");
  ASSERT_EQ(th.size(), 4u);
  const std::vector<std::string> labels = {
      "contact.restitution=0.2_fluid.phi=local", "contact.restitution=0.2_fluid.phi=layer",
      "contact.restitution=0.8_fluid.phi=local", "contact.restitution=0.8_fluid.phi=layer"};
  for (std::size_t k = 0; k < th.size(); ++k) {
    EXPECT_EQ(th[k].at("group"), labels[k]);  // the first axis varies slowest
    EXPECT_EQ(th[k].at("contact.restitution"), k < 2 ? "0.2" : "0.8");
    EXPECT_EQ(th[k].at("fluid.phi"), k % 2 ? "layer" : "local");
  }
  for (const char* f : {"levels.csv", "runs.csv"}) {
    const Table t = read_csv_table(dir / "v" / f);
    ASSERT_FALSE(t.empty()) << f;
    EXPECT_TRUE(t.front().count("contact.restitution") && t.front().count("fluid.phi")) << f;
  }
  const auto plain = cli({"threshold", cfg, "--re-star", "10", "--set", "contact.restitution=0.8", "--set",
                          "fluid.phi=\"layer\"", "--out", (dir / "p").string(), "--quiet", "--no-plot"});
  ASSERT_EQ(plain.code, 0) << plain.err;
  const Table one = read_csv_table(dir / "p" / "threshold.csv");
  ASSERT_EQ(one.size(), 1u);
  for (const char* k : {"theta_c", "theta_lo", "theta_hi", "state", "levels", "runs"})
    EXPECT_EQ(th[3].at(k), one[0].at(k)) << k;
  // The layer φ and e_n change the physics: not every group can share one bracket.
  std::set<std::string> brackets;
  for (const auto& row : th) brackets.insert(row.at("theta_lo") + "," + row.at("theta_hi"));
  EXPECT_GT(brackets.size(), 1u);
  // A second start reuses every run.
  const auto again = cli({"threshold", cfg, "--re-star", "10", "--vary", "contact.restitution=0.2,0.8", "--vary",
                          "fluid.phi=local,layer", "--out", (dir / "v").string(), "--quiet", "--no-plot"});
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("reused"), std::string::npos);
  const Table th2 = read_csv_table(dir / "v" / "threshold.csv");
  EXPECT_EQ(th2, th);
  // One Shields curve per group.
  if (!std::string(SEDONSET_PYTHON).empty()) {
    EXPECT_EQ(cli({"plot", "shields", (dir / "v").string()}).code, 0);
    EXPECT_TRUE(std::filesystem::exists(dir / "v" / "shields.png"));
    // Two studies on one figure (S-1 against S-2 in VALIDATION.md).
    EXPECT_EQ(cli({"plot", "shields", (dir / "v").string(), "--compare", (dir / "p").string()}).code, 0);
    EXPECT_TRUE(std::filesystem::exists(dir / "v" / "shields-compare.png"));
  }
}

TEST(VaryStudy, BadVaryArgumentsReadLikeConfigErrors) {
  const auto dir = testkit::temp_dir("vary_bad");
  const auto cfg = write_config(dir, "tiny.toml", kTinyComparison).string();
  auto err_of = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = {"threshold", cfg, "--out", (dir / "x").string(), "--quiet", "--no-plot"};
    a.insert(a.end(), extra.begin(), extra.end());
    const auto r = cli(a);
    EXPECT_EQ(r.code, 2);
    return r.err;
  };
  EXPECT_NE(err_of({"--vary", "contact.restitution=0.5,1.5"})
                .find("--vary contact.restitution=1.5: contact.restitution = 1.5: must be in (0, 1]"),
            std::string::npos);
  EXPECT_NE(err_of({"--vary", "contact.restitutio=0.5"}).find("did you mean contact.restitution?"), std::string::npos);
  EXPECT_NE(err_of({"--vary", "fluid.re_star=1,10"}).find("use --re-star"), std::string::npos);
  EXPECT_NE(err_of({"--vary", "study.members=3,5"}).find("set by the study itself"), std::string::npos);
  EXPECT_NE(err_of({"--vary", "fluid.b"}).find("expected KEY=v1,v2"), std::string::npos);
  EXPECT_NE(err_of({"--vary", "fluid.b=2,2"}).find("value 2 given twice"), std::string::npos);
  EXPECT_NE(err_of({"--vary", "fluid.b=2", "--vary", "fluid.b=3"}).find("varied twice"), std::string::npos);
  EXPECT_NE(err_of({"--vary", "fluid.b=2,3", "--set", "fluid.b=4"}).find("also given with --set"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "x" / "runs"));  // nothing started
}
