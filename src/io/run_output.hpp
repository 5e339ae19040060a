// One `sedonset run`: the run directory and its files (README "Output files").
//   config.toml      resolved configuration (written first: the folder alone says how to reproduce)
//   timeseries.csv   one row per output.interval
//   profiles.csv     time-averaged z profiles
//   final.xyz        extended XYZ of the final state (OVITO, ASE)
//   summary.json     outcome and derived parameters
// Every file is written under a temporary name and renamed when complete.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "io/run_plan.hpp"
#include "protocol/cessation.hpp"
#include "protocol/onset.hpp"

namespace sedonset {

struct RunOptions {
  std::filesystem::path out_dir;
  bool progress = false;  ///< progress line on the log stream
  const std::atomic<bool>* interrupt = nullptr;
  int threads = 1;  ///< OpenMP threads of the engine (results do not depend on it)
};

/// What an onset run (run.protocol = "onset") adds: the preparation and the ramp.
struct OnsetOutcome {
  OnsetResult ramp;
  bool bed_from_file = false;   ///< started from onset.bed, no preparation
  int prep_runs = 0;            ///< cessation runs made to get a static bed
  std::uint64_t prep_seed = 0;  ///< seed of the bed that was used
  double prep_t_stop = -1.0;    ///< when that bed stopped
  long steps = 0;               ///< steps of the ramp
  double wall_seconds = 0.0;    ///< preparation and ramp
  std::string state_hash;       ///< of the final state (core/state_hash.hpp); empty without a ramp
};

struct RunOutcome {
  CessationResult result;             ///< cessation runs; onset: the preparation that was used
  std::optional<OnsetOutcome> onset;  ///< onset runs only
  int exit_code = 0;                  ///< 0 finished (stopped, moving, mobilised, static), 3 blew up, 130 interrupted
};

/// One run into opt.out_dir, cessation or onset (plan.protocol).
RunOutcome execute_run(const RunPlan& plan, const RunOptions& opt, std::ostream& log);
/// The onset run (io/onset_output.cpp): config.toml, bed.xyz (the prepared bed),
/// ramp.csv (every motion check), final.xyz, summary.json (Θ_f, t_m, the levels).
RunOutcome execute_onset(const RunPlan& plan, const RunOptions& opt, std::ostream& log);

/// The fields every summary.json shares: Re* and its convention, τ_c, dt, steps, n, dim,
/// lx, ly (3D), seed.
void add_run_fields(nlohmann::ordered_json& j, const RunPlan& plan, long steps);

/// "0:12", "1:02:03" (m:ss or h:mm:ss); "--:--" when unknown. For progress lines.
std::string format_duration(double seconds);

/// Extended XYZ frame (OVITO/ASE): species H (small) / He (large) since ASE insists on
/// chemical symbols, plus size_class, diameter, radius, velo, id. 2D beds are written in
/// the x–z plane with y = 0.
template <int D>
std::string xyz_frame(const Engine<D>& e);

}  // namespace sedonset
