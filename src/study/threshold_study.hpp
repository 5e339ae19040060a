// `sedonset threshold` (MODEL.md §8): at each Re*, bracket Θc and bisect on the ensemble
// majority; `sedonset sweep`: the grid form. Both write into one folder (docs/USAGE.md "Study
// outputs"): runs.csv, levels.csv or sweep.csv, threshold.csv, shields_fits.csv,
// study.json, config.toml, the plots, and every run's folder under runs/.
#pragma once

#include <atomic>
#include <cstdint>
#include <iosfwd>
#include <vector>

#include "analysis/hazard_search.hpp"
#include "analysis/threshold_search.hpp"
#include "study/executor.hpp"
#include "study/levels.hpp"
#include "study/study_runner.hpp"
#include "study/threshold_hazard.hpp"

namespace sedonset {

struct ThresholdOptions {
  std::vector<double> re_stars;  ///< one search per entry
  /// Optional, parallel to re_stars: a label and extra overrides per search (the plateau
  /// study: one friction setting and Re* per entry). threshold.csv then starts with a
  /// `group` column.
  std::vector<std::string> labels;
  std::vector<std::vector<std::string>> overrides;
  /// Optional, with labels (--vary): named columns after `group` in threshold.csv,
  /// levels.csv and runs.csv, and each entry's values for them.
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> column_values;
  int members = 10;
  VerdictRule verdict;  ///< study.mobile_fraction, study.blowup
  /// study.early_verdict: a level ends as soon as its first members decide the verdict
  /// (levels.hpp, deciding_prefix); its other members are not run, or stopped and not
  /// counted. (Off, the search still goes on from that moment; the level waits for all.)
  bool early_verdict = false;
  SearchSettings search;
  std::uint64_t base_seed = 1;
  HazardSettings hazard;  ///< threshold.csv's arrest-hazard columns (study.observation_times, …)
  /// study.search = "hazard": the hazard-guided search (analysis/hazard_search.hpp) with
  /// study.max_levels and study.search_time; off, bisection.
  bool hazard_search = false;
  int max_levels = 20;
  double search_time = 0.0;
};

struct SweepOptions {
  std::vector<double> re_stars;
  std::vector<double> thetas;
  int members = 10;
  std::uint64_t base_seed = 1;
  VerdictRule verdict;  ///< study.mobile_fraction, study.blowup (sweep.csv's `mobile` column)
};

/// Exit codes: 0 done, 2 a run could not run (bad input found late), 130 interrupted
/// (every finished run is kept; the same command resumes).
int run_threshold(Executor& ex, const StudyInput& in, const ThresholdOptions& opt, std::atomic<bool>* interrupt,
                  std::ostream& out, std::ostream& log);
int run_sweep(Executor& ex, const StudyInput& in, const SweepOptions& opt, std::atomic<bool>* interrupt,
              std::ostream& out, std::ostream& log);

}  // namespace sedonset
