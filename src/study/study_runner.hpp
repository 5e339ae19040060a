// The machinery every study command shares (threshold, sweep; onset later): member runs
// keyed by (Re*, Θ, member), their folders under OUT/runs/, reuse of finished folders
// on resume, the executor, the progress bar, interruption, and runs.csv.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/executor.hpp"

namespace sedonset {

struct StudyInput {
  std::string config_text;             ///< the base TOML (file or preset)
  std::string source;                  ///< its name
  std::vector<std::string> overrides;  ///< the user's --set, applied before each run's own keys
  std::filesystem::path out;
  bool progress = false;  ///< progress bar on the log stream (a terminal)
  bool quiet = false;     ///< no level lines either
  bool plot = true;
  long stop_after = -1;  ///< testing: behave as if interrupted once this many new runs finished
};

/// A member run's place in the study. Rows of runs.csv are sorted by (group, sequence,
/// member): group = Re* index, sequence = the order in which that Re*'s levels were
/// chosen (threshold) or the Θ index (sweep). Both are fixed by the inputs and the
/// verdicts, never by the order runs finish.
struct MemberKey {
  std::size_t group = 0;
  std::size_t sequence = 0;
  int member = 0;
  double re_star = 0.0;
  double theta = 0.0;  ///< cessation: the run's Θ; onset: unused (0)
  std::uint64_t seed = 0;
  std::string bed;  ///< onset: a prepared bed to start from (onset.bed), empty: prepare one
};

struct MemberResult {
  MemberKey key;
  RunRecord record;
};

class StudyRunner {
 public:
  StudyRunner(Executor& executor, const StudyInput& input, std::atomic<bool>* interrupt, std::ostream& log);

  /// Submits one member (or takes its finished folder, if the same run is already there).
  void submit(const MemberKey& key);
  /// Waits until at least one run has finished, or the study is interrupted.
  std::vector<MemberResult> wait();
  bool interrupted() const { return interrupt_->load(); }
  /// study.early_verdict, once a level is decided: takes back its members that no worker
  /// has started (they never run) and stops those running at their next check (they come
  /// back interrupted, with a checkpoint, and wait() drops them); one that finishes before
  /// it sees the request comes back from wait() as a result, for the caller to forget().
  void withdraw_level(std::size_t group, std::size_t sequence);
  /// Leaves a finished member out of runs.csv and results() (a member past the prefix
  /// that decided its level). Its folder stays, for a later study to reuse.
  void forget(const MemberKey& key);
  std::size_t in_flight() const { return executor_.in_flight() + ready_.size(); }
  /// Estimated runs still to be submitted, for the ETA.
  void set_remaining_estimate(std::function<std::size_t()> f) { remaining_ = std::move(f); }
  /// A line above the progress bar (a level's verdict, say).
  void note(const std::string& line);
  void finish_progress();

  /// Every finished run so far, sorted by key.
  std::vector<MemberResult> results() const;
  /// runs.csv brought up to date at a cost that does not grow with the study: the first
  /// call writes the header and every run finished so far (atomically), later calls
  /// append the rows of the runs finished since, in the order they finished.
  void append_runs_csv();
  /// runs.csv of results(), sorted by key and written atomically: the study's end, or
  /// when it stops (interrupted, error). Its content does not depend on the finishing order.
  void write_runs_csv();
  /// Bytes this runner has written to runs.csv so far (tests: O(runs) in total).
  std::size_t runs_csv_bytes() const { return runs_csv_bytes_; }
  std::size_t reused() const { return reused_; }
  std::size_t fresh() const { return fresh_; }

  std::filesystem::path run_dir(const MemberKey& key) const;

  /// Named groups (e.g. friction settings of the plateau study): group g's runs get
  /// overrides[g] after the study's own and live under runs/labels[g]/.
  /// `columns` (optional) name extra runs.csv columns after `group`, with each group's
  /// values in `values` (--vary: one column per varied key).
  void set_groups(std::vector<std::string> labels, std::vector<std::vector<std::string>> overrides,
                  std::vector<std::string> columns = {}, std::vector<std::vector<std::string>> values = {}) {
    labels_ = std::move(labels);
    group_overrides_ = std::move(overrides);
    columns_ = std::move(columns);
    column_values_ = std::move(values);
  }
  /// "group,col1,col2," for a grouped study ("" otherwise), and group g's cells.
  std::string group_header() const;
  std::string group_cells(std::size_t g) const;
  /// Onset members: run.protocol = "onset", no fluid.theta, folders runs/[label/]re_R/mNN.
  void set_onset() { onset_ = true; }

 private:
  void draw_progress();
  std::string runs_header() const;
  std::string runs_row(const MemberResult& m) const;

  Executor& executor_;
  const StudyInput& input_;
  std::atomic<bool>* interrupt_;
  std::ostream& log_;
  std::size_t next_id_ = 0;
  std::map<std::size_t, MemberKey> keys_;  ///< id → key, for runs not yet finished
  std::vector<RunRecord> ready_;           ///< reused records not yet handed out
  std::map<std::tuple<std::size_t, std::size_t, int>, MemberResult> done_;
  std::vector<std::tuple<std::size_t, std::size_t, int>> unwritten_;  ///< finished, not yet in runs.csv
  bool runs_csv_started_ = false;
  std::size_t runs_csv_bytes_ = 0;
  std::size_t reused_ = 0, fresh_ = 0;
  double fresh_wall_ = 0.0;
  std::function<std::size_t()> remaining_;
  std::vector<std::string> labels_;
  std::vector<std::vector<std::string>> group_overrides_;
  std::vector<std::string> columns_;
  std::vector<std::vector<std::string>> column_values_;
  double started_ = 0.0;
  bool drawn_ = false;
  bool onset_ = false;
};

// Steps every study command shares.

/// Folder, resolved config.toml and study.json, before any run starts.
void write_study_header(const StudyInput& in, const nlohmann::ordered_json& settings);
/// Drains the runs in flight after an interruption (finished ones are kept).
void drain(StudyRunner& runner);
/// The message of the first run in `got` that could not run ("" if none).
std::string error_of(const std::vector<MemberResult>& got);
/// Interrupted: drain, write runs.csv, say how to resume; exit code 130.
int interrupted_exit(StudyRunner& runner, const StudyInput& in, std::ostream& log);
/// A run that could not run (or a level where all blew up) ends the study: exit 2, the
/// finished runs kept.
int error_exit(StudyRunner& runner, const std::string& message, std::ostream& log);
/// A CSV number: 10 significant digits, empty if not finite.
std::string csv_number(double v);

/// The member's seed: the study's base seed + member index (run.seed of the study's "one base
/// seed and their index"; Rng seeds through splitmix64, so neighbouring seeds give
/// unrelated beds). The same seeds at every Θ and Re*: common random numbers make
/// neighbouring levels comparable.
inline std::uint64_t member_seed(std::uint64_t base, int member) { return base + static_cast<std::uint64_t>(member); }

}  // namespace sedonset
