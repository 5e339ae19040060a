// The stored reference: fixed short beds, one per kind of physics, whose final
// state and output files must hash to the values in reference_hashes.txt, on 1, 2 and 4
// threads. Any refactoring leaves them unchanged; a change of physics updates them on
// purpose, with a sentence why in its commit:
//
//   SEDONSET_UPDATE_REFERENCE=1 build-asan/tests/test_physics --gtest_filter='Reference.*'
//
// (or any build with -DSEDONSET_NATIVE=OFF, as `make test`'s ASan build is). The stored
// values hold for portable x86-64 builds; a -march=native build checks the thread
// independence and prints its hashes, since wider vectors may sum in another order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/state_hash.hpp"
#include "helpers.hpp"
#include "io/files.hpp"
#include "io/run_plan.hpp"
#include "run/run.hpp"

using namespace sedonset;

namespace {

struct Case {
  std::string name, toml;
};

// Each bed runs in well under a second in a release build. Together they pass through
// every force law, both integrators, the fluid with lift and φ, re-sorting, both stencils
// of the list build in 3D and the onset ramp with its preparation.
const std::vector<Case>& cases() {
  static const std::vector<Case> all = {
      {"3d-fluid-lift",
       "[system]\nn = 40\nfill_height = 3.0\n"
       "[fluid]\ntheta = 0.3\nre_star = 10.0\nlift = 0.5\n[run]\nt_max = 5.0\n"},
      // Wide enough for the half stencil of the 3D list build (at least five cells across
      // both periodic axes; the 40-grain 3D beds take the full one, the 2D beds the half
      // one), and dense enough that grains have several contacts: a change of the order
      // of the pairs in a row, which re-associates each grain's sums, changes its bits.
      {"3d-half-stencil",
       "[system]\nn = 200\nfill_height = 3.0\n"
       "[fluid]\ntheta = 0.1\nre_star = 10.0\n[run]\nt_max = 3.0\n"},
      {"3d-cundall-strack",
       "[system]\nn = 40\nfill_height = 3.0\n"
       "[contact]\nfriction = \"cundall-strack\"\nmu = 0.5\nrestitution = 0.5\n"
       "[fluid]\ntheta = 0.2\nre_star = 100.0\n[run]\nt_max = 5.0\n"},
      {"2d-asperity",
       "[system]\ndim = 2\nn = 24\nfill_height = 3.0\n"
       "[contact]\nrestitution = 0.5\nfriction = \"asperity\"\n[grain]\nasperities = 3\na_over_d = 0.4\n"
       "[fluid]\ntheta = 0.15\nre_star = 10.0\ndrag = \"linear\"\n[run]\nt_max = 5.0\n"},
      {"2d-gear6",
       "[system]\ndim = 2\nn = 24\nfill_height = 3.0\n"
       "[contact]\nrestitution = 0.5\nfriction = \"cundall-strack\"\nmu = 0.5\n"
       "[fluid]\ntheta = 0.2\nre_star = 10.0\ndrag = \"linear\"\n[run]\nt_max = 5.0\nintegrator = \"gear6\"\n"},
      {"2d-onset-ramp", testkit::tiny_bed("",
                                          "[run]\nprotocol = \"onset\"\nt_max = 60.0\n"
                                          "[onset]\ntheta_prep = 0.06\ntheta_max = 0.6\ndwell = 2.0\n"
                                          "hold_max = 5.0\n")},
  };
  return all;
}

struct Hashes {
  std::string state, files;
  bool operator==(const Hashes&) const = default;
};

/// `test` names the folder too: ctest runs the two tests below at the same time.
Hashes run_case(const Case& c, int threads, const std::string& test) {
  PlanResult p = plan_from_text(c.toml, c.name, {});
  if (!p.plan) {
    ADD_FAILURE() << c.name << ": " << (p.errors.empty() ? std::string("no plan") : p.errors.front());
    return {"(no plan)", "(no plan)"};
  }
  RunOptions opt;
  opt.out_dir = testkit::temp_dir("reference_" + test + "_" + c.name + "_t" + std::to_string(threads));
  opt.threads = threads;
  std::ostringstream log;
  const RunOutcome out = execute_run(*p.plan, opt, log);
  EXPECT_EQ(out.exit_code, 0) << c.name << ": " << log.str();
  const auto summary = nlohmann::json::parse(read_file(opt.out_dir / "summary.json"));
  return {summary.value("state_hash", std::string("(none)")), hex64(testkit::files_hash(opt.out_dir))};
}

std::filesystem::path stored_file() {
  return std::filesystem::path(SEDONSET_SOURCE_DIR) / "tests" / "physics" / "reference_hashes.txt";
}

std::map<std::string, Hashes> read_stored() {
  std::map<std::string, Hashes> out;
  std::istringstream in(read_file(stored_file()));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    std::string name;
    Hashes h;
    row >> name >> h.state >> h.files;
    out[name] = h;
  }
  return out;
}

}  // namespace

// The same bits on 1, 2 and 4 threads (docs/TESTING.md), in every build.
TEST(Reference, ThreadCountLeavesEveryCaseBitIdentical) {
  for (const Case& c : cases()) {
    const Hashes one = run_case(c, 1, "threads");
    EXPECT_NE(one.state, "(none)") << c.name << ": summary.json lacks state_hash";
    for (int threads : {2, 4})
      EXPECT_EQ(run_case(c, threads, "threads"), one) << c.name << " on " << threads << " threads";
  }
}

TEST(Reference, FinalStatesAndFilesMatchTheStoredHashes) {
  const char* update = std::getenv("SEDONSET_UPDATE_REFERENCE");
  if (update != nullptr && *update != '\0') {
    std::string text =
        "# tests/physics/test_reference.cpp: case, hash of the final state, hash of the output files.\n"
        "# Made by a portable build (-DSEDONSET_NATIVE=OFF); update only for a change of physics or of an output "
        "format,\n"
        "# with a sentence why in the commit.\n";
    for (const Case& c : cases()) {
      const Hashes h = run_case(c, 1, "stored");
      text += c.name + " " + h.state + " " + h.files + "\n";
    }
    write_file_atomic(stored_file(), text);
    GTEST_SKIP() << "wrote " << stored_file();
  }
  const std::map<std::string, Hashes> stored = read_stored();
  std::string seen;
  bool all_equal = true;
  for (const Case& c : cases()) {
    const Hashes h = run_case(c, 1, "stored");
    seen += c.name + " " + h.state + " " + h.files + "\n";
    const auto it = stored.find(c.name);
    all_equal = all_equal && it != stored.end() && it->second == h;
#ifndef SEDONSET_NATIVE_BUILD
    ASSERT_NE(it, stored.end()) << c.name << " is not in " << stored_file();
    EXPECT_EQ(h.state, it->second.state) << c.name << ": the final state changed";
    EXPECT_EQ(h.files, it->second.files) << c.name << ": the output files changed";
#endif
  }
#ifdef SEDONSET_NATIVE_BUILD
  if (!all_equal)
    GTEST_SKIP() << "-march=native build: not compared (stored values are for portable builds). This build gives\n"
                 << seen;
#else
  if (!all_equal) ADD_FAILURE() << "this build gives\n" << seen;
#endif
}
