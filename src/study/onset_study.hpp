// `sedonset onset` (MODEL.md §6, §8): ensembles of onset ramps, per Re* and system size, with
// the executor, resume and progress of every study; then the weakest-link analysis
// (`sedonset weibull` runs the same analysis on finished onset folders).
//
// Outputs in the study folder (docs/STUDIES.md "`sedonset onset`: ensembles per size"):
//   onset.csv            one row per member: Θ_f, t_m, the bed, its folder
//   weibull.csv          per (Re*, size): the joint Weibull fit, intervals, KS test, slope
//   weibull_collapse.csv excess Θ_f − Θc over its mean, with the empirical CDF
//   tm.csv               t_m against Θ_f, binned means
//   weibull.png          the collapse with the fitted curve, mean excess against size, t_m
//   runs/SIZE/re_R/mNN/  each member's run folder (bed.xyz, ramp.csv, summary.json, …)
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "study/executor.hpp"
#include "study/study_runner.hpp"

namespace sedonset {

/// The size a member bed is built at: the stream-wise length W (n from the fill height)
/// or the fill height H (n from the box), in D.
enum class SizeAxis { kLength, kFill };
std::string to_string(SizeAxis a);

struct OnsetStudyOptions {
  std::vector<double> re_stars;
  /// Optional, parallel to re_stars (as ThresholdOptions'): a label and extra overrides
  /// per entry (the hysteresis study: one e_n and Θ_prep per entry). Every size is run
  /// for each entry; folders runs/LABEL/SIZE/re_R/mNN; a `group` column names the label.
  std::vector<std::string> labels;
  std::vector<std::vector<std::string>> overrides;
  SizeAxis axis = SizeAxis::kLength;
  std::vector<double> sizes;  ///< empty: the config's own box only
  int members = 10;
  std::uint64_t base_seed = 1;
  std::vector<std::string> beds;  ///< one prepared bed per member (then one size, one Re*)
  std::optional<double> theta_c;  ///< Θc for the Weibull excess; fitted when absent
  int bootstrap = 200;
};

/// One member's outcome, as onset.csv holds it.
struct OnsetRow {
  std::string group;  ///< the entry's label (empty for a plain onset study)
  double re_star = 0.0;
  std::string axis;   ///< "length", "fill" or "box"
  double size = 0.0;  ///< W or H (D); box: lx
  std::size_t n = 0;
  int member = 0;
  std::uint64_t seed = 0;
  std::string status;
  double theta_f = NAN, t_m = NAN, q_steady = NAN, t_end = NAN, wall_seconds = NAN;
  std::string dir;
};

std::string onset_csv(const std::vector<OnsetRow>& rows);
/// Reads onset.csv (throws std::runtime_error naming the file and line on bad input).
std::vector<OnsetRow> read_onset_csv(const std::filesystem::path& file);

/// The weakest-link analysis of onset rows into out_dir: weibull.csv,
/// weibull_collapse.csv, tm.csv and (plot) weibull.png. Prints a table on `out`.
/// Returns false (saying why on `log`) if no Re* has a size with 3 mobilised members.
bool write_weibull(const std::filesystem::path& out_dir, const std::vector<OnsetRow>& rows,
                   std::optional<double> theta_c, int bootstrap, std::uint64_t seed, bool plot, std::ostream& out,
                   std::ostream& log);

/// Exit codes as run_threshold's (0, 2, 130).
int run_onset(Executor& ex, const StudyInput& in, const OnsetStudyOptions& opt, std::atomic<bool>* interrupt,
              std::ostream& out, std::ostream& log);

}  // namespace sedonset
