// Small builders shared by the tests: an engine with chosen physics switched on or off.
#pragma once

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"

#include "core/engine.hpp"
#include "core/rng.hpp"
#include "core/state_hash.hpp"
#include "io/files.hpp"

namespace sedonset::testkit {

/// D_l of the probe tests: the probe adds D_l to the grain radius.
inline constexpr double kDl = 1.2;

/// Contacts only: no gravity, no floor, no fluid.
inline EngineParams bare_params(double e_n, double stiffness = 5000.0, int steps_per_collision = 30) {
  EngineParams p;
  p.normal = NormalLaw::from_restitution(stiffness, e_n);
  p.dt = p.normal.collision_time() / steps_per_collision;
  p.gravity = 0.0;
  p.floor = false;
  p.fluid.enabled = false;
  p.d_large = 1.0;
  return p;
}

template <int D>
Box<D> cube(double L) {
  Box<D> b;
  for (int k = 0; k < D; ++k) b.length[k] = L;
  return b;
}

/// A fresh, empty temporary folder for one test, inside the build folder of the test
/// binary (SEDONSET_TEST_TMP, tests/CMakeLists.txt): the tests of two builds (release
/// and ASan) may run at the same time without wiping each other's files.
inline std::filesystem::path temp_dir(const std::string& name) {
  auto p = std::filesystem::path(SEDONSET_TEST_TMP) / ("sedonset_test_" + name);
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

/// The run's files, each hashed whole, in name order; summary.json without its wall
/// time and speed (the only fields that differ between identical runs).
inline std::uint64_t files_hash(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  for (const auto& f : std::filesystem::directory_iterator(dir)) files.push_back(f.path());
  std::sort(files.begin(), files.end());
  std::uint64_t h = fnv1a("");
  for (const auto& f : files) {
    std::string text = read_file(f);
    if (f.filename() == "summary.json") {
      nlohmann::ordered_json j = nlohmann::ordered_json::parse(text);
      j.erase("wall_seconds");
      j.erase("particle_steps_per_second");
      text = j.dump(2);
    }
    h = fnv1a(f.filename().string(), h);
    h = fnv1a(text, h);
  }
  return h;
}

/// Positions with the periodic wraps undone, indexed by stable grain id: comparable
/// between runs whatever the re-sorts and wraps did to the memory order.
template <int D>
std::vector<Vec<D>> unwrapped_by_id(const Engine<D>& e) {
  std::vector<Vec<D>> x(e.grains().size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    Vec<D> pos = e.grains().x[k];
    for (int a = 0; a < kZ<D>; ++a) pos[a] += e.grains().image[k][a] * e.box().length[a];
    x[e.grains().id[k]] = pos;
  }
  return x;
}

/// The tiny 2D bed of the study tests (24 disks, 3 D fill, linear drag at Re* = 10,
/// e_n = 0.5: a run takes ~0.1 s), followed by `rest` (more TOML: [run], [study], …).
/// With a Θ it is a cessation bed; without, an onset ramp sets Θ itself.
inline std::string tiny_bed(const std::string& theta_line, const std::string& rest) {
  return "[system]\ndim = 2\nn = 24\nfill_height = 3.0\n"
         "[contact]\nrestitution = 0.5\n"
         "[fluid]\n" +
         theta_line + "re_star = 10.0\ndrag = \"linear\"\n" + rest;
}

struct CliResult {
  int code;
  std::string out, err;
};

/// `sedonset ARGS...` in this process, with its output captured.
inline CliResult cli(std::vector<std::string> args) {
  args.insert(args.begin(), "sedonset");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const int code = cli_main(static_cast<int>(argv.size()), argv.data(), out, err);
  return {code, out.str(), err.str()};
}

}  // namespace sedonset::testkit
