// One run of a study: what to run (a config text, overrides, a folder) and what came
// out. A RunSpec is self-contained, so any worker (a thread, or an MPI rank on another
// node that sees the same file system) can run it; both travel as JSON between ranks.
#pragma once

#include <atomic>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace sedonset {

struct RunSpec {
  std::size_t id = 0;
  std::string config_text;             ///< the study's base TOML
  std::string source;                  ///< its name, for messages
  std::vector<std::string> overrides;  ///< section.key=value, applied after the study's own
  std::string dir;                     ///< the run's folder (as `sedonset run --out` writes it)
};

struct RunRecord {
  std::size_t id = 0;
  /// stopped, moving (cessation); mobilised, static (onset); failed (blow-up, or no static
  /// bed for an onset); interrupted; error (could not run)
  std::string status;
  double t_stop = -1.0;
  double t_end = 0.0;
  double q_star = 0.0;
  double wall_seconds = 0.0;
  double theta_f = NAN;  ///< onset runs: failure level (NaN if none)
  double t_m = NAN;      ///< onset runs: mobilisation time
  bool reused = false;   ///< read back from a finished folder, not run now
  std::string message;
};

/// A record counts as finished (and is reused on resume) unless it was interrupted or
/// could not run.
inline bool finished(const RunRecord& r) {
  return r.status == "stopped" || r.status == "moving" || r.status == "failed" || r.status == "mobilised" ||
         r.status == "static";
}

/// Runs the spec into its folder with one thread; never throws (errors become status "error").
RunRecord perform_run(const RunSpec& spec, const std::atomic<bool>* interrupt,
                      const std::atomic<bool>* cancel = nullptr);

/// The finished record in spec.dir, if its summary.json is complete and its config.toml is
/// exactly the one this spec would write (any change of physics or seed means a new run).
std::optional<RunRecord> reuse_run(const RunSpec& spec);

std::string to_json(const RunSpec& s);
RunSpec spec_from_json(const std::string& text);
std::string to_json(const RunRecord& r);
RunRecord record_from_json(const std::string& text);

}  // namespace sedonset
