// Exact restart: an engine saved after n steps and loaded into a fresh engine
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

#include "checkpoint_beds.hpp"
#include "core/state_hash.hpp"
#include "helpers.hpp"
#include "io/bed_file.hpp"
#include "io/checkpoint.hpp"
#include "io/files.hpp"
#include "io/run_output.hpp"
#include "io/run_plan.hpp"
#include "protocol/hops.hpp"
#include "protocol/onset.hpp"
#include "run/run.hpp"

using namespace sedonset;
using testkit::Bed;
using testkit::beds;
using testkit::plan_of;

namespace {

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

TEST(Checkpoint, AFlagThatIsNeitherZeroNorOneIsRefused) {
  // Found by the fuzzer: a flag's byte flipped to 64 was copied into a bool (undefined
  // behaviour, reported by UBSan) instead of being refused as damage.
  const RunPlan plan = plan_of(beds()[3]);
  Engine<2> e = build_engine<2>(plan, 1);
  for (int k = 0; k < 5; ++k) e.step();
  StateWriter w;
  e.save(w);
  std::string bytes = w.bytes();
  // Fields are (u16 name length, name, u32 size, u64 count, bytes).
  const std::string name = "engine.phi_terms_valid";
  const std::size_t at = bytes.find(name);
  ASSERT_NE(at, std::string::npos);
  std::uint32_t size;
  std::uint64_t count;
  std::memcpy(&size, bytes.data() + at + name.size(), 4);
  std::memcpy(&count, bytes.data() + at + name.size() + 4, 8);
  ASSERT_EQ(size, 1u);
  ASSERT_EQ(count, 1u);
  for (const int flag : {0, 1, 2, 64, 255}) {
    bytes[at + name.size() + 12] = static_cast<char>(flag);
    Engine<2> fresh = build_engine<2>(plan, 1);
    StateReader r(bytes, "crafted");
    if (flag <= 1) {
      EXPECT_NO_THROW(fresh.load(r)) << "flag " << flag;
      continue;
    }
    try {
      fresh.load(r);
      ADD_FAILURE() << "a flag of " << flag << " was loaded";
    } catch (const StateError& err) {
      const std::string what = err.what();
      EXPECT_NE(what.find("field 'engine.phi_terms_valid' holds " + std::to_string(flag) + ", not a flag (0 or 1)"),
                std::string::npos)
          << what;
    }
  }
}

TEST(Checkpoint, FlagsInsideSavedStructsAreCheckedToo) {
  // Arrays of structs with a bool member (ramp levels and rows, hop flights) are copied
  // whole; a damaged byte in a flag is refused after the copy, by is_flag.
  auto patched = [](std::string bytes, const std::string& name, std::size_t offset, char value) {
    const std::size_t at = bytes.find(name);
    EXPECT_NE(at, std::string::npos) << name;
    bytes[at + name.size() + 12 + offset] = value;  // past the u32 size and the u64 count
    return bytes;
  };
  auto error = [](auto& object, const std::string& bytes, auto&&... args) {
    StateReader r(bytes, "crafted");
    try {
      object.transfer(r, args...);
    } catch (const StateError& err) {
      return std::string(err.what());
    }
    return std::string();
  };
  RampState ramp;
  ramp.level = 0;
  ramp.r.levels.push_back(RampLevel{0.1, 0.0, 1.0, true, 0.5, false});
  ramp.r.history.push_back(RampRow{0.5, 0.1, 0, true, 0.2, 0.0, 0.0, 3});
  StateWriter w;
  ramp.transfer(w);
  const std::string good = w.bytes();
  RampState back;
  EXPECT_EQ(error(back, good), "");
  EXPECT_TRUE(back.r.levels[0].moved);
  EXPECT_TRUE(back.r.history[0].hold);
  for (char flag : {'\x00', '\x01'}) {
    RampState ok;
    EXPECT_EQ(error(ok, patched(good, "ramp.levels", offsetof(RampLevel, failed), flag)), "");
  }
  RampState bad;
  EXPECT_EQ(error(bad, patched(good, "ramp.levels", offsetof(RampLevel, moved), '\x40')),
            "crafted: ramp.levels: a flag is neither 0 nor 1");
  EXPECT_EQ(error(bad, patched(good, "ramp.levels", offsetof(RampLevel, failed), '\x02')),
            "crafted: ramp.levels: a flag is neither 0 nor 1");
  EXPECT_EQ(error(bad, patched(good, "ramp.history", offsetof(RampRow, hold), '\xff')),
            "crafted: ramp.history: a flag is neither 0 nor 1");

  // Hop flights: a grain on the floor at the first look has a flight record whose first
  // member is its airborne flag.
  Grains<3> g;
  Vec<3> x{};
  x[0] = x[1] = 1.0;
  x[2] = 0.5;
  g.add(x, 1.0, Species::kSmall);
  EngineParams p;
  Engine<3> e(std::move(g), testkit::cube<3>(4.0), p);
  HopTracker<3> hops(0.5);
  hops.update(e);
  StateWriter hw;
  hops.transfer(hw, 1);
  HopTracker<3> fine(0.5), damaged(0.5);
  EXPECT_EQ(error(fine, hw.bytes(), std::size_t{1}), "");
  EXPECT_EQ(error(damaged, patched(hw.bytes(), "hops.flights", 0, '\x07'), std::size_t{1}),
            "crafted: hops.flights: a flag is neither 0 nor 1");
}
