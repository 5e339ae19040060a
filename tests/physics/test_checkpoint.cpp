// Exact restart (issue #16): an engine saved after n steps and loaded into a fresh engine
// of the same plan makes, over n more steps, bit for bit the steps of the run that never
// stopped, for both integrators, every contact law and any thread count; a damaged,
// truncated or foreign checkpoint is a clear StateError, never a wrong start.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "core/state_hash.hpp"
#include "helpers.hpp"
#include "io/bed_file.hpp"
#include "io/checkpoint.hpp"
#include "io/files.hpp"
#include "io/run_output.hpp"
#include "io/run_plan.hpp"
#include "run/run.hpp"

using namespace sedonset;

namespace {

struct Bed {
  std::string name, toml;
};

// Beds whose first 2 × 600 steps pass through list rebuilds and re-sorts (checked below),
// with the fluid on: every carried array and the springs are exercised.
const std::vector<Bed>& beds() {
  static const std::vector<Bed> all = {
      {"3d-frictionless-lift",
       "[system]\nn = 40\nfill_height = 3.0\n[fluid]\ntheta = 0.5\nre_star = 10.0\nlift = 0.5\n"},
      {"3d-cundall-strack",
       "[system]\nn = 40\nfill_height = 3.0\n[contact]\nfriction = \"cundall-strack\"\nmu = 0.5\n"
       "restitution = 0.5\n[fluid]\ntheta = 0.3\nre_star = 100.0\n"},
      {"2d-asperity",
       "[system]\ndim = 2\nn = 24\nfill_height = 3.0\n[contact]\nrestitution = 0.5\nfriction = \"asperity\"\n"
       "[grain]\nasperities = 3\na_over_d = 0.4\n[fluid]\ntheta = 0.3\nre_star = 10.0\ndrag = \"linear\"\n"},
      {"2d-gear6-cundall-strack",
       "[system]\ndim = 2\nn = 24\nfill_height = 3.0\n[contact]\nrestitution = 0.5\nfriction = \"cundall-strack\"\n"
       "mu = 0.5\n[fluid]\ntheta = 0.3\nre_star = 10.0\ndrag = \"linear\"\n[run]\nintegrator = \"gear6\"\n"},
      {"3d-phi-skip",  // the φ-skip reference positions travel in the checkpoint too
       "[system]\nn = 40\nfill_height = 3.0\n[fluid]\ntheta = 0.05\nre_star = 10.0\nphi_skip = 0.01\n"},
      {"3d-gear6-frictionless",
       "[system]\nn = 40\nfill_height = 3.0\n[fluid]\ntheta = 0.5\nre_star = 10.0\n[run]\nintegrator = \"gear6\"\n"},
  };
  return all;
}

RunPlan plan_of(const Bed& b) {
  PlanResult p = plan_from_text(b.toml, b.name, {});
  if (!p.plan) throw std::runtime_error(b.name + ": " + (p.errors.empty() ? "no plan" : p.errors.front()));
  return *p.plan;
}

/// Every bit of the dynamic state that state_hash does not cover, in id order too: the
/// forces and torques of the last evaluation and φ (the next step starts from them).
template <int D>
std::uint64_t full_hash(const Engine<D>& e) {
  const Grains<D>& g = e.grains();
  std::uint64_t h = state_hash(g);
  std::vector<std::size_t> slot(g.size());
  for (std::size_t k = 0; k < g.size(); ++k) slot[g.id[k]] = k;
  for (std::size_t k : slot) {
    h = fnv1a(&g.f[k], sizeof g.f[k], h);
    h = fnv1a(&g.torque[k], sizeof g.torque[k], h);
    h = fnv1a(&g.phi[k], sizeof g.phi[k], h);
  }
  const double t = e.time();
  return fnv1a(&t, sizeof t, h);
}

template <int D>
void check_restart(const Bed& b, int threads_before, int threads_after) {
  const RunPlan plan = plan_of(b);
  constexpr long kSteps = 600;
  Engine<D> straight = build_engine<D>(plan, 1);
  for (long k = 0; k < 2 * kSteps; ++k) straight.step();

  Engine<D> first = build_engine<D>(plan, threads_before);
  for (long k = 0; k < kSteps; ++k) first.step();
  const auto file = testkit::temp_dir("checkpoint_engine_" + b.name) / "state.ckpt";
  StateWriter w;
  first.save(w);
  write_checkpoint(file, w);

  Engine<D> resumed = build_engine<D>(plan, threads_after);
  StateReader r = read_checkpoint(file);
  resumed.load(r);
  r.finish();
  EXPECT_EQ(resumed.steps(), kSteps);
  for (long k = 0; k < kSteps; ++k) resumed.step();
  EXPECT_EQ(hex64(full_hash(resumed)), hex64(full_hash(straight))) << b.name;
  EXPECT_EQ(resumed.lists().builds(), straight.lists().builds()) << b.name;
  EXPECT_EQ(resumed.sorts(), straight.sorts()) << b.name;
  // The restart must have had something to carry: lists rebuilt on both sides of it.
  EXPECT_GT(first.lists().builds(), 1) << b.name;
  EXPECT_GT(straight.lists().builds(), first.lists().builds()) << b.name;
}

void check_restart(const Bed& b, int before, int after) {
  if (plan_of(b).dim == 2)
    check_restart<2>(b, before, after);
  else
    check_restart<3>(b, before, after);
}

std::string valid_checkpoint_bytes(const std::filesystem::path& dir) {
  Engine<2> e = build_engine<2>(plan_of(beds()[2]), 1);
  for (int k = 0; k < 10; ++k) e.step();
  StateWriter w;
  e.save(w);
  write_checkpoint(dir / "ok.ckpt", w);
  return read_file(dir / "ok.ckpt");
}

/// The StateError message of loading `bytes` into the asperity bed's engine ("" if none).
std::string load_error(const std::string& bytes) {
  try {
    Engine<2> e = build_engine<2>(plan_of(beds()[2]), 1);
    StateReader r = parse_checkpoint(bytes, "x.ckpt");
    e.load(r);
    r.finish();
  } catch (const StateError& err) {
    return err.what();
  }
  return "";
}

}  // namespace

TEST(Checkpoint, EngineResumesBitIdenticallyOnOneThread) {
  for (const Bed& b : beds()) check_restart(b, 1, 1);
}

TEST(Checkpoint, EngineResumesBitIdenticallyOnOtherThreadCounts) {
  for (const Bed& b : beds()) {
    check_restart(b, 2, 1);
    check_restart(b, 1, 2);
  }
}

TEST(Checkpoint, DamagedFilesAreClearErrors) {
  const std::string ok = valid_checkpoint_bytes(testkit::temp_dir("checkpoint_damaged"));
  EXPECT_EQ(load_error(ok), "");
  EXPECT_NE(load_error("").find("not a sedonset checkpoint"), std::string::npos);
  EXPECT_NE(load_error(ok.substr(0, 30)).find("truncated"), std::string::npos);
  EXPECT_NE(load_error(ok.substr(0, ok.size() - 1)).find("truncated"), std::string::npos);
  EXPECT_NE(load_error(ok + "x").find("extra bytes"), std::string::npos);
  // A flipped bit in the state, at several places: the checksum finds each.
  for (std::size_t at : {std::size_t{40}, ok.size() / 2, ok.size() - 1}) {
    std::string bad = ok;
    bad[at] = static_cast<char>(bad[at] ^ 0x10);
    EXPECT_NE(load_error(bad).find("damaged"), std::string::npos) << "bit flipped at byte " << at;
  }
  std::string version = ok;
  version[20] = 9;  // the format version's low byte
  EXPECT_NE(load_error(version).find("format version 9"), std::string::npos);
}

TEST(Checkpoint, AStateOfAnotherBedIsRefused) {
  // A valid file of the 3D bed loaded into the 2D asperity bed: named, not misread.
  Engine<3> e3 = build_engine<3>(plan_of(beds()[0]), 1);
  StateWriter w;
  e3.save(w);
  const auto dir = testkit::temp_dir("checkpoint_foreign");
  write_checkpoint(dir / "3d.ckpt", w);
  const std::string err = load_error(read_file(dir / "3d.ckpt"));
  EXPECT_NE(err.find("40 grains in 3D"), std::string::npos) << err;
}

// The run around the engine: a cessation run stopped at t = 2 (as SIGTERM stops it, with a
// checkpoint) and resumed on another thread count writes the very files of the run that
// never stopped: timeseries.csv, profiles.csv, trajectory.xyz, final.xyz, summary.json
// (wall time apart), for every contact law and both integrators.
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

// Bed files keep contact history (issue #16, item 2): the ramp from the bed.ckpt that an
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

// The fuzz target's engine-state seeds (fuzz/corpus) must be valid states of the current
// layout, or the fuzzer never gets past the first field: after a layout change,
// fuzz/make_state_corpus.sh rewrites them.
TEST(Checkpoint, TheFuzzCorpusStatesAreOfTheCurrentLayout) {
  const std::string dir = std::string(SEDONSET_SOURCE_DIR) + "/fuzz/corpus/";
  auto plan = [](int dim) {
    return *plan_from_text(fmt::format("[system]\ndim = {}\nn = 8\n[fluid]\ntheta = 0.1\nre_star = 10.0\n", dim), "p",
                           {})
                .plan;
  };
  auto load = [&](auto& engine, const std::string& file, bool whole) {
    const std::string bytes = read_file(dir + file).substr(1);  // the fuzzer's selector byte
    StateReader r = whole ? parse_checkpoint(bytes, file) : StateReader(bytes, file);
    engine.load(r);
    r.finish();
  };
  Engine<2> e2 = build_engine<2>(plan(2), 1);
  Engine<3> e3 = build_engine<3>(plan(3), 1);
  EXPECT_NO_THROW(load(e2, "engine-state-2d.bin", false)) << "run fuzz/make_state_corpus.sh";
  EXPECT_NO_THROW(load(e2, "checkpoint-2d.ckpt", true)) << "run fuzz/make_state_corpus.sh";
  EXPECT_NO_THROW(load(e3, "engine-state-3d.bin", false)) << "run fuzz/make_state_corpus.sh";
}

// A state whose fields are well formed but lack an array a step reads (here the Gear-6
// spin derivatives of a started Cundall–Strack bed) is refused by the loader, not read
// out of range by the next step.
TEST(Checkpoint, AStateWithoutAnArrayTheStepReadsIsRefused) {
  const RunPlan plan = plan_of(beds()[3]);  // 2D Gear-6 Cundall–Strack
  Engine<2> e = build_engine<2>(plan, 1);
  for (int k = 0; k < 20; ++k) e.step();
  StateWriter w;
  e.save(w);
  // Rewrite the fields (u16 name length, name, u32 size, u64 count, bytes) with one emptied.
  const std::string& in = w.bytes();
  std::string out;
  std::size_t at = 0;
  int emptied = 0;
  while (at < in.size()) {
    std::uint16_t len;
    std::memcpy(&len, in.data() + at, 2);
    const std::string name = in.substr(at + 2, len);
    std::uint32_t size;
    std::uint64_t count;
    std::memcpy(&size, in.data() + at + 2 + len, 4);
    std::memcpy(&count, in.data() + at + 6 + len, 8);
    const std::size_t end = at + 14 + len + size * count;
    if (name == "carried.9") {  // gear_spin[0] (CarriedArrays::for_each_array order)
      ASSERT_EQ(count, plan.n) << "the field is not the started spin derivative";
      const std::uint64_t zero = 0;
      out += in.substr(at, 6 + len);
      out.append(reinterpret_cast<const char*>(&zero), 8);
      ++emptied;
    } else {
      out += in.substr(at, end - at);
    }
    at = end;
  }
  ASSERT_EQ(emptied, 1);
  Engine<2> fresh = build_engine<2>(plan, 1);
  StateReader r(out, "crafted");
  try {
    fresh.load(r);
    ADD_FAILURE() << "a state without the Gear-6 spin derivatives was loaded";
  } catch (const StateError& err) {
    EXPECT_NE(std::string(err.what()).find("Gear-6 spin derivatives missing"), std::string::npos) << err.what();
  }
}
