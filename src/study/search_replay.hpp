// Replays of threshold searches on recorded runs (#47 item 4, docs/STUDIES.md "The
// hazard-guided search"): every member of a finished study is a row of its runs.csv, so a
// search can be run again without simulating, taking each level it proposes from the
// records. Bisection replayed on its own study's records gives that study's levels and Θc
// exactly; the hazard-guided search chooses among the recorded levels of several studies
// of the same bed (other seeds), and a level it proposes that no study recorded ends the
// replay ("missing"). The cost of a replay is the recorded wall time of the runs it used.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "analysis/hazard_search.hpp"
#include "study/levels.hpp"
#include "study/threshold_hazard.hpp"

namespace sedonset {

/// The recorded members of one Re* across several studies of the same config and bed.
struct ReplayPool {
  double re_star = 0.0;
  std::map<double, std::map<std::uint64_t, RunRecord>> levels;  ///< Θ → seed → record
  std::string config_text;                                      ///< the first study's config.toml
  std::vector<std::string> overrides;                           ///< and its Re*, for the run length at Θ
};

/// Reads runs.csv (and config.toml) of each study folder; throws std::runtime_error that
/// names the folder and what is wrong.
ReplayPool read_replay_pool(const std::vector<std::filesystem::path>& studies, double re_star);

/// The run length at Θ (t0) of the pool's config.
std::function<double(double)> pool_cap(const ReplayPool& pool);

struct ReplayOutcome {
  std::vector<double> levels;  ///< in the order the search chose them
  int runs = 0;
  double core_seconds = 0.0;  ///< Σ recorded wall_seconds of the runs it used
  std::string state;          ///< as threshold.csv's, or "missing" (a proposed level was not recorded)
  double missing_theta = 0.0;
  double theta_c = 0.0, theta_lo = 0.0, theta_hi = 0.0;
  /// Θc(T) ± σ of the hazard at T: the search's own (hazard), or the fit of the
  /// bisection's levels as threshold.csv reports it (theta_c_cap).
  double hazard_theta = 0.0, sigma = 0.0, time = 0.0;
  std::string hazard_state;
};

/// Bisection as `sedonset threshold` runs it, members seeds base … base + M − 1 (or, where
/// those were not recorded at a level, the first recorded block of M consecutive seeds).
ReplayOutcome replay_bisection(const ReplayPool& pool, const SearchSettings& s, int members, std::uint64_t base,
                               const VerdictRule& rule, const HazardSettings& hazard);

/// The hazard-guided search, choosing among the pool's levels (s.candidates is set to them).
ReplayOutcome replay_hazard(const ReplayPool& pool, HazardSearchSettings s, std::uint64_t base,
                            const VerdictRule& rule);

}  // namespace sedonset
