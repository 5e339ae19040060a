// Exact resume of whole runs: a run stopped and resumed, once or twice, on
// other thread counts, writes the files of the run that never stopped; onset ramps from a
// bed state are the ramps of the prepared bed; foreign or damaged bed states and
// checkpoints of another configuration are refused or restarted, never resumed wrongly.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "checkpoint_beds.hpp"
#include "core/state_hash.hpp"
#include "helpers.hpp"
#include "io/bed_file.hpp"
#include "io/checkpoint.hpp"
#include "io/files.hpp"
#include "io/run_output.hpp"
#include "io/run_plan.hpp"
#include "run/run.hpp"

using namespace sedonset;

using testkit::Bed;
using testkit::beds;
using testkit::plan_of;

namespace {

std::string run_toml(const Bed& b) {
  return b.toml + (b.toml.find("[run]") == std::string::npos ? "[run]\n" : "") +
         "t_max = 5.0\n[output]\ninterval = 0.5\ntrajectory_interval = 1.0\naverage_window = 0.8\n";
}

RunOutcome run_into(const std::string& toml, const std::filesystem::path& dir, int threads,
                    RunOptions::Resume resume = RunOptions::Resume::kNever, double stop_at = HUGE_VAL) {
  PlanResult p = plan_from_text(toml, "bed", {});
  if (!p.plan) throw std::runtime_error(p.errors.empty() ? "no plan" : p.errors.front());
  RunOptions opt;
  opt.out_dir = dir;
  opt.threads = threads;
  opt.resume = resume;
  opt.stop_at = stop_at;
  std::ostringstream log;
  return execute_run(*p.plan, opt, log);
}

}  // namespace

TEST(Checkpoint, AResumedRunWritesTheFilesOfTheRunThatNeverStopped) {
  using R = RunOptions::Resume;
  for (const Bed& b : beds()) {
    const std::string toml = run_toml(b);
    const auto straight = testkit::temp_dir("checkpoint_run_straight_" + b.name);
    const auto split = testkit::temp_dir("checkpoint_run_split_" + b.name);
    EXPECT_EQ(run_into(toml, straight, 1).exit_code, 0) << b.name;
    const RunOutcome first = run_into(toml, split, 1, R::kNever, 2.0);
    EXPECT_EQ(first.exit_code, 130) << b.name;
    EXPECT_TRUE(std::filesystem::exists(split / kCheckpointFile)) << b.name;
    EXPECT_NE(testkit::files_hash(split), testkit::files_hash(straight)) << b.name << ": stopped early, yet the same";
    const RunOutcome second = run_into(toml, split, 2, R::kRequired);
    EXPECT_EQ(second.exit_code, 0) << b.name << ": " << second.result.message;
    EXPECT_FALSE(std::filesystem::exists(split / kCheckpointFile)) << b.name << ": a finished run keeps no checkpoint";
    EXPECT_EQ(hex64(testkit::files_hash(split)), hex64(testkit::files_hash(straight))) << b.name;
  }
}

TEST(Checkpoint, ARunIsSplitOverThreeJobs) {
  using R = RunOptions::Resume;
  const std::string toml = run_toml(beds()[1]);
  const auto straight = testkit::temp_dir("checkpoint_three_straight");
  const auto split = testkit::temp_dir("checkpoint_three_split");
  run_into(toml, straight, 1);
  EXPECT_EQ(run_into(toml, split, 1, R::kRequired, 1.5).exit_code, 130);  // no checkpoint yet: starts afresh
  EXPECT_EQ(run_into(toml, split, 1, R::kRequired, 3.5).exit_code, 130);
  EXPECT_EQ(run_into(toml, split, 2, R::kRequired).exit_code, 0);
  EXPECT_EQ(hex64(testkit::files_hash(split)), hex64(testkit::files_hash(straight)));
}

TEST(Checkpoint, ACheckpointOfAnotherConfigurationIsNotResumed) {
  using R = RunOptions::Resume;
  const std::string toml = run_toml(beds()[2]);
  const auto dir = testkit::temp_dir("checkpoint_other_config");
  ASSERT_EQ(run_into(toml, dir, 1, R::kNever, 2.0).exit_code, 130);
  std::string other = toml;
  other.replace(other.find("restitution = 0.5"), 17, "restitution = 0.6");
  // --resume: an error that says why; a study (kIfValid): a fresh start, as a fresh run.
  try {
    run_into(other, dir, 1, R::kRequired);
    ADD_FAILURE() << "resumed a checkpoint of another configuration";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("another configuration"), std::string::npos) << e.what();
  }
  const auto fresh = testkit::temp_dir("checkpoint_other_config_fresh");
  ASSERT_EQ(run_into(other, fresh, 1).exit_code, 0);
  ASSERT_EQ(run_into(other, dir, 1, R::kIfValid).exit_code, 0);
  EXPECT_EQ(hex64(testkit::files_hash(dir)), hex64(testkit::files_hash(fresh)));
}

// Bed files keep contact history: the ramp from the bed.ckpt that an
// onset run writes is the ramp of the bed it prepared, bit for bit, springs included; a
// Cundall–Strack bed read from bed.xyz says that its springs start unloaded.
TEST(Checkpoint, AnOnsetRampFromBedCkptIsTheRampOfThePreparedBed) {
  const std::string toml =
      "[system]\ndim = 2\nn = 24\nfill_height = 3.0\n"
      "[contact]\nrestitution = 0.5\nfriction = \"cundall-strack\"\nmu = 0.5\n"
      "[fluid]\nre_star = 10.0\ndrag = \"linear\"\n"
      "[run]\nprotocol = \"onset\"\nt_max = 60.0\n"
      "[onset]\ntheta_prep = 0.06\ntheta_max = 0.6\ndwell = 2.0\nhold_max = 5.0\n";
  const auto prepared = testkit::temp_dir("checkpoint_bed_prepared");
  const auto from_state = testkit::temp_dir("checkpoint_bed_from_state");
  const auto from_xyz = testkit::temp_dir("checkpoint_bed_from_xyz");
  ASSERT_EQ(run_into(toml, prepared, 1).exit_code, 0);
  ASSERT_TRUE(std::filesystem::exists(prepared / "bed.ckpt"));
  auto with_bed = [&](const std::filesystem::path& bed) {
    std::string t = toml;
    return t + "bed = \"" + bed.string() + "\"\n";  // the last table is [onset]
  };
  ASSERT_EQ(run_into(with_bed(prepared / "bed.ckpt"), from_state, 2).exit_code, 0);
  for (const char* f : {"ramp.csv", "final.xyz", "bed.xyz"})
    EXPECT_EQ(read_file(from_state / f), read_file(prepared / f)) << f;
  const auto sa = nlohmann::json::parse(read_file(prepared / "summary.json"));
  const auto sb = nlohmann::json::parse(read_file(from_state / "summary.json"));
  EXPECT_EQ(sb.at("state_hash"), sa.at("state_hash"));
  EXPECT_EQ(sb.at("theta_f"), sa.at("theta_f"));
  EXPECT_FALSE(sb.contains("note"));
  ASSERT_EQ(run_into(with_bed(prepared / "bed.xyz"), from_xyz, 1).exit_code, 0);
  const auto sc = nlohmann::json::parse(read_file(from_xyz / "summary.json"));
  EXPECT_NE(sc.value("note", std::string()).find("springs start unloaded"), std::string::npos);
}

TEST(Checkpoint, ABedStateOfAnotherBedOrDamagedIsAClearError) {
  const std::string toml =
      "[system]\ndim = 2\nn = 24\nfill_height = 3.0\n[contact]\nrestitution = 0.5\n"
      "[fluid]\nre_star = 10.0\ndrag = \"linear\"\n[run]\nprotocol = \"onset\"\nt_max = 60.0\n"
      "[onset]\ntheta_prep = 0.06\ntheta_max = 0.2\ndwell = 2.0\nhold_max = 5.0\n";
  const auto prepared = testkit::temp_dir("checkpoint_bed_other");
  ASSERT_EQ(run_into(toml, prepared, 1).exit_code, 0);
  auto error_of = [&](const std::string& t) {
    try {
      run_into(t, testkit::temp_dir("checkpoint_bed_other_run"), 1);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string bed = "bed = \"" + (prepared / "bed.ckpt").string() + "\"\n";
  std::string wider = toml + bed;
  wider.replace(wider.find("fill_height = 3.0"), 17, "fill_height = 3.0\nlx = 12.0");
  EXPECT_NE(error_of(wider).find("box of another size"), std::string::npos) << error_of(wider);
  std::string rough = toml + bed;
  rough.replace(rough.find("restitution = 0.5"), 17, "restitution = 0.5\nfriction = \"cundall-strack\"");
  EXPECT_NE(error_of(rough).find("another contact law"), std::string::npos) << error_of(rough);
  std::string bytes = read_file(prepared / "bed.ckpt");
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 1);
  write_file_atomic(prepared / "bed.ckpt", bytes);
  const std::string damaged = error_of(toml + bed);
  EXPECT_NE(damaged.find("onset.bed = "), std::string::npos) << damaged;
  EXPECT_NE(damaged.find("damaged"), std::string::npos) << damaged;
}

// bed.xyz carries a checksum of its rows in the comment line: one changed digit is found,
// and a file from before the key (no checksum) still reads.
TEST(Checkpoint, ABitFlipInBedXyzIsFoundAndOldFilesStillRead) {
  const RunPlan plan = plan_of(beds()[2]);
  Engine<2> e = build_engine<2>(plan, 1);
  for (int k = 0; k < 50; ++k) e.step();
  const std::string ok = xyz_frame(e);
  ASSERT_NE(ok.find(" checksum=fnv1a-"), std::string::npos);
  EXPECT_EQ(parse_bed_xyz<2>(ok, "bed.xyz", plan).size(), plan.n);
  std::string flipped = ok;
  const std::size_t digit = flipped.find_first_of("123456789", flipped.find('\n', flipped.find('\n') + 1) + 5);
  flipped[digit] = flipped[digit] == '9' ? '8' : static_cast<char>(flipped[digit] + 1);
  try {
    (void)parse_bed_xyz<2>(flipped, "bed.xyz", plan);
    ADD_FAILURE() << "a changed digit was not found";
  } catch (const std::runtime_error& err) {
    EXPECT_NE(std::string(err.what()).find("damaged"), std::string::npos) << err.what();
  }
  std::string old = ok;
  const std::size_t key = old.find(" checksum=");
  old.erase(key, old.find('\n', key) - key);
  EXPECT_EQ(parse_bed_xyz<2>(old, "bed.xyz", plan).size(), plan.n);
  try {
    (void)parse_bed_xyz<2>(ok.substr(0, ok.size() - 40), "bed.xyz", plan);
    ADD_FAILURE() << "a truncated file was read";
  } catch (const std::runtime_error& err) {
    EXPECT_NE(std::string(err.what()).find("truncated"), std::string::npos) << err.what();
  }
}

// Onset runs checkpoint their preparation and their ramp: stopped half-way through each
// and resumed (the last time on another thread count), the run writes the files of the
// one that never stopped, with frictionless, Cundall–Strack and asperity beds.
TEST(Checkpoint, AResumedOnsetRampWritesTheFilesOfTheRampThatNeverStopped) {
  using R = RunOptions::Resume;
  const std::vector<std::string> laws = {"", "friction = \"cundall-strack\"\nmu = 0.5\n",
                                         "friction = \"asperity\"\n[grain]\nasperities = 3\na_over_d = 0.4\n"};
  for (const std::string& law : laws) {
    const std::string toml = "[system]\ndim = 2\nn = 24\nfill_height = 3.0\n[contact]\nrestitution = 0.5\n" + law +
                             "[fluid]\nre_star = 10.0\ndrag = \"linear\"\n"
                             "[run]\nprotocol = \"onset\"\nt_max = 60.0\n"
                             "[output]\ntrajectory_interval = 1.5\n"
                             "[onset]\ntheta_prep = 0.06\ntheta_max = 0.6\ndwell = 2.0\nhold_max = 5.0\n";
    const auto straight = testkit::temp_dir("checkpoint_onset_straight");
    const auto split = testkit::temp_dir("checkpoint_onset_split");
    ASSERT_EQ(run_into(toml, straight, 1).exit_code, 0);
    const auto s = nlohmann::json::parse(read_file(straight / "summary.json"));
    const double t_prep = s.at("prep_t_stop").get<double>(), t_end = s.at("t_end").get<double>();
    ASSERT_GT(t_end, t_prep + 4.0) << "a ramp too short to stop in";
    EXPECT_EQ(run_into(toml, split, 1, R::kNever, 0.5 * t_prep).exit_code, 130);  // in the preparation
    EXPECT_TRUE(std::filesystem::exists(split / kCheckpointFile));
    EXPECT_EQ(run_into(toml, split, 1, R::kRequired, 0.5 * (t_prep + t_end)).exit_code, 130);  // in the ramp
    EXPECT_TRUE(std::filesystem::exists(split / kCheckpointFile));
    EXPECT_NE(testkit::files_hash(split), testkit::files_hash(straight));
    const RunOutcome last = run_into(toml, split, 2, R::kRequired);
    EXPECT_EQ(last.exit_code, 0) << (last.onset ? last.onset->ramp.message : "");
    EXPECT_FALSE(std::filesystem::exists(split / kCheckpointFile));
    EXPECT_EQ(hex64(testkit::files_hash(split)), hex64(testkit::files_hash(straight))) << law;
  }
}
