// One Θ level of an ensemble (SPEC §8): its members' outcomes and the verdict. Shared by
// threshold (levels.csv) and sweep (sweep.csv), so both report the same columns.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "study/study_runner.hpp"

namespace sedonset {

struct LevelSummary {
  double re_star = 0.0, theta = 0.0;
  int members = 0, moving = 0, stopped = 0, failed = 0;
  double fraction_moving = 0.0;                ///< of the members that did not fail
  bool mobile = false;                         ///< at least mobile_fraction of them still moving at t_max
  double mean_t_stop = NAN, sem_t_stop = NAN;  ///< stopped members
  double mean_q = NAN, sem_q = NAN;            ///< q* of the moving members
};

/// Mean and standard error of the mean of v; left untouched when v is empty (mean) or
/// has fewer than two values (sem), so callers pre-set NaN.
void mean_sem(const std::vector<double>& v, double& mean, double& sem);

/// The level's counts and verdict: mobile when at least `mobile_fraction` of the members
/// that did not blow up still move at t_max (study.mobile_fraction; SPEC §8: one half).
LevelSummary summarise_level(const std::vector<MemberResult>& members, double mobile_fraction = 0.5);

std::string level_csv_header();
std::string level_csv_row(const LevelSummary& s);

}  // namespace sedonset
