// One run, driven: `execute_run` builds the engine of a RunPlan, runs its protocol
// (cessation, or the onset ramp with its bed preparation) and writes the run directory
// (docs/OUTPUTS.md):
//   config.toml      resolved configuration (written first: the folder alone says how to reproduce)
//   timeseries.csv   one row per output.interval (cessation); ramp.csv (onset)
//   profiles.csv     time-averaged z profiles (cessation)
//   bed.xyz          the prepared bed (onset)
//   final.xyz        extended XYZ of the final state (OVITO, ASE)
//   summary.json     outcome and derived parameters
//   checkpoint.ckpt  while a run is unfinished: where --resume continues
// Every file is written under a temporary name and renamed when complete.
#pragma once

#include <atomic>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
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
  /// This run alone (a study's early verdict, study.early_verdict): set, the cessation run
  /// stops at its next check as if interrupted, with a checkpoint to resume from.
  const std::atomic<bool>* cancel = nullptr;
  int threads = 1;  ///< OpenMP threads of the engine (results do not depend on it)
  /// Continue from out_dir/checkpoint.ckpt when there is one (cessation runs, onset ramps): kNever
  /// starts afresh (and removes a stale checkpoint); kIfValid resumes from a checkpoint of
  /// this very configuration and starts afresh otherwise, saying why on the log (studies);
  /// kRequired (`--resume`) makes a damaged or foreign checkpoint an error, and starts
  /// afresh only when there is none.
  enum class Resume { kNever, kIfValid, kRequired } resume = Resume::kNever;
  /// Act as interrupted at the first check at or after this simulated time, t0 (a
  /// checkpoint is written, except during an onset run's preparation: the run is split
  /// over jobs).
  double stop_at = HUGE_VAL;
};

/// The checkpoint file of a run folder (io/checkpoint.hpp). It exists while a run is
/// unfinished and is removed when the run ends.
inline constexpr const char* kCheckpointFile = "checkpoint.ckpt";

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
  std::string note;             ///< what the user should know about the start (summary.json "note")
};

struct RunOutcome {
  CessationResult result;             ///< cessation runs; onset: the preparation that was used
  std::optional<OnsetOutcome> onset;  ///< onset runs only
  int exit_code = 0;                  ///< 0 finished (stopped, moving, mobilised, static), 3 blew up, 130 interrupted
};

/// One run into opt.out_dir, cessation or onset (plan.protocol).
RunOutcome execute_run(const RunPlan& plan, const RunOptions& opt, std::ostream& log);
/// The onset run (run/onset_run.cpp): config.toml, bed.xyz (the prepared bed),
/// ramp.csv (every motion check), final.xyz, summary.json (Θ_f, t_m, the levels).
RunOutcome execute_onset(const RunPlan& plan, const RunOptions& opt, std::ostream& log);

}  // namespace sedonset
