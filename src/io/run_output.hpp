// One `sedonset run`: the run directory and its files (README "Output files").
//   config.toml      resolved configuration (written first: the folder alone says how to reproduce)
//   timeseries.csv   one row per output.interval
//   profiles.csv     time-averaged z profiles
//   final.xyz        extended XYZ of the final state (OVITO, ASE)
//   summary.json     outcome and derived parameters
// Every file is written under a temporary name and renamed when complete.
#pragma once

#include <atomic>
#include <filesystem>
#include <iosfwd>
#include <string>

#include "io/run_plan.hpp"
#include "protocol/cessation.hpp"

namespace sedonset {

struct RunOptions {
  std::filesystem::path out_dir;
  bool progress = false;  ///< progress line on the log stream
  const std::atomic<bool>* interrupt = nullptr;
  int threads = 1;  ///< OpenMP threads of the engine (results do not depend on it)
};

struct RunOutcome {
  CessationResult result;
  int exit_code = 0;  ///< 0 finished (stopped or moving at t_max), 3 blew up, 130 interrupted
};

RunOutcome execute_run(const RunPlan& plan, const RunOptions& opt, std::ostream& log);

/// "0:12", "1:02:03" (m:ss or h:mm:ss); "--:--" when unknown. For progress lines.
std::string format_duration(double seconds);

/// Extended XYZ frame (OVITO/ASE): species H (small) / He (large) since ASE insists on
/// chemical symbols, plus size_class, diameter, radius, velo, id. 2D beds are written in
/// the x–z plane with y = 0.
template <int D>
std::string xyz_frame(const Engine<D>& e);

}  // namespace sedonset
