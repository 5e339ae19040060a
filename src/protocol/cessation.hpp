// The cessation (mobile → static) protocol of MODEL.md §6 at constant Θ: run from the
// lattice start until the bed stops (max |a_i| < a_thresh and max |v_i| < v_thresh,
// checked every check_interval) or t_max. Reduced units. Under a fluctuating drive
// (fluid.turbulence) a packed bed vibrates without moving; the window-mean verdict asks
// instead that every grain's mean speed over a window be below v_thresh (stop_window.hpp).
#pragma once

#include <atomic>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "core/engine.hpp"
#include "protocol/hops.hpp"
#include "protocol/observables.hpp"
#include "protocol/stop_window.hpp"

namespace sedonset {

/// How a check decides that the bed has stopped (run.stop_verdict, MODEL.md §6).
enum class StopVerdict {
  kInstantaneous,  ///< the study's: max |a_i| < a_thresh and max |v_i| < v_thresh at the check
  kWindowMean,     ///< max |X_i(t) − X_i(t − W)| / W < v_thresh, X continuous (stop_window.hpp)
};

struct CessationSettings {
  double t_max = 1000.0;         ///< t0
  double check_interval = 1.0;   ///< t0 between stop checks
  double output_interval = 1.0;  ///< t0 between samples (time series and profiles)
  double frame_interval = 0.0;   ///< t0 between trajectory frames (hooks.on_frame); 0: none
  double average_window = 0.1;   ///< final fraction of the run averaged for q*, profiles, z_max
  double a_thresh = 0.1;         ///< g'
  double v_thresh = 1e-3;        ///< sqrt(g'D) (absolute; the config gives it in units of v0)
  StopVerdict verdict = StopVerdict::kInstantaneous;
  double stop_window = 0.0;      ///< t0, window of the window-mean verdict; 0: one check interval
  double max_overlap = 0.2;      ///< an overlap fraction above this is a numerical blow-up
  double theta = 0.1;            ///< Θ, to normalise the acceleration profile
  double profile_dz = 0.25;      ///< D
  double profile_height = 12.0;  ///< D
  /// Hop statistics (protocol/hops.hpp): contacts looked at every hop_check t0; a flight
  /// counts as a hop from hop_min t0 on. Numerics of an observable, not of the model.
  double hop_check = 0.05;
  double hop_min = 0.5;
};

enum class RunStatus { kStopped, kMoving, kFailed, kInterrupted };
std::string to_string(RunStatus s);

struct CessationResult {
  RunStatus status = RunStatus::kMoving;
  double t_stop = -1.0;  ///< time of the check that found the bed stopped; < 0 if it did not
  double t_end = 0.0;
  long steps = 0;
  double q_star = 0.0;  ///< mean flux over the final window
  double z_max = 0.0;   ///< highest mobile-grain centre over the final window
  long mobile = 0;      ///< mobile grains at the end
  BedShape bed{0.0, 0.0};
  HopStats hops;  ///< hops that landed in the final window (round grains; asperity clusters: none)
  Profiles profiles;
  std::string message;  ///< why a failed run failed
  double wall_seconds = 0.0;
};

struct CessationHooks {
  std::function<void(const Sample&)> on_sample;                      ///< every output_interval
  std::function<void(const Sample&, double wall_seconds)> on_check;  ///< every check (progress)
  std::function<void()> on_frame;                                    ///< every frame_interval, and at t = 0
  const std::atomic<bool>* interrupt = nullptr;                      ///< set by a signal handler
  const std::atomic<bool>* cancel = nullptr;                         ///< this run alone: stop as interrupted
  /// Checkpoints (run/run.cpp writes them): on_checkpoint is called at a check once
  /// checkpoint_interval t0 of simulated time or checkpoint_wall seconds have passed
  /// since the last one (0: never by that measure), and at an interruption before
  /// anything of it is sampled, so that a resumed run continues the files exactly.
  std::function<void()> on_checkpoint;
  double checkpoint_interval = 0.0;
  double checkpoint_wall = 0.0;
  /// The run acts as interrupted at the first check at or after this simulated time
  /// (a run split over several jobs; the tests of exact restart).
  double stop_at = HUGE_VAL;
};

/// The cessation protocol as a loop that can be saved between two steps and continued:
/// the samples, the profile frames and the flights of the hop tracker travel in a
/// checkpoint with the engine's state. A run loaded from a checkpoint of the same plan
/// returns what the run that never stopped returns, bit for bit (wall time apart).
template <int D>
class CessationRun {
 public:
  CessationRun(Engine<D>& engine, const CessationSettings& s, CessationHooks hooks);

  /// Runs to the end: from the start, or after load() from where the checkpoint was taken.
  CessationResult run();

  /// The loop's state (not the engine's: Engine::save), for a checkpoint taken in on_checkpoint.
  void save(StateWriter& w) const;
  void load(StateReader& r);

 private:
  template <class A>
  void transfer(A& a);
  Sample take_sample();
  /// The window-mean verdict at a check (protocol/stop_window.hpp).
  bool window_stopped();
  CessationResult finish(CessationResult r);

  Engine<D>& e_;
  CessationSettings s_;
  CessationHooks hooks_;
  ProfileAccumulator profiles_;
  HopTracker<D> hops_;
  std::vector<Sample> samples_;
  StopWindow<D> window_;      ///< the window-mean verdict's kept positions
  double wall_before_ = 0.0;  ///< wall seconds of the sessions before the checkpoint
  long next_checkpoint_ = 0;  ///< step from which a checkpoint by simulated time is due
  bool resumed_ = false;
};

/// CessationRun(engine, s, hooks).run().
template <int D>
CessationResult run_cessation(Engine<D>& engine, const CessationSettings& s, const CessationHooks& hooks);

}  // namespace sedonset
