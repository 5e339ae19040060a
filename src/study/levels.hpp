// One Θ level of an ensemble (MODEL.md §8): its members' outcomes and the verdict. Shared by
// threshold (levels.csv) and sweep (sweep.csv), so both report the same columns.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "study/study_runner.hpp"

namespace sedonset {

/// How a level's members vote (MODEL.md §8): a level is mobile when at least `mobile_fraction`
/// of its voters still move at the end of their run. A member that blew up (contacts too
/// soft for the speed of its grains) is in motion: with `blowup_mobile` it votes "moving"
/// (study.blowup = "mobile", the default); without, it does not vote and a level whose
/// every member blew up has no verdict (study.blowup = "error").
struct VerdictRule {
  double mobile_fraction = 0.5;
  bool blowup_mobile = true;
};

struct LevelSummary {
  double re_star = 0.0, theta = 0.0;
  int members = 0, moving = 0, stopped = 0, failed = 0;
  double fraction_moving = 0.0;                ///< of the voters: moving (and, by the rule, failed) over the voters
  bool decided = false;                        ///< the level has voters (false: every member failed, rule "error")
  bool mobile = false;                         ///< at least mobile_fraction of the voters count as moving
  double mean_t_stop = NAN, sem_t_stop = NAN;  ///< stopped members
  double mean_q = NAN, sem_q = NAN;            ///< q* of the moving members
  /// The arrest rate read as a constant hazard (docs/VALIDATION.md §a): the time the
  /// members that did not blow up were observed (t_stop if stopped, else the run's end),
  /// its arrests (the stopped members) over it, and its ± (rate/√stopped; with no arrest,
  /// 1.14/time_observed, the 68 % upper bound). NaN without time observed.
  double time_observed = 0.0, arrest_rate = NAN, arrest_rate_err = NAN;
};

/// Mean and standard error of the mean of v; left untouched when v is empty (mean) or
/// has fewer than two values (sem), so callers pre-set NaN.
void mean_sem(const std::vector<double>& v, double& mean, double& sem);

/// The level's counts and its verdict by `rule`.
LevelSummary summarise_level(const std::vector<MemberResult>& members, const VerdictRule& rule = {});

/// study.early_verdict: the smallest j such that members 0 … j − 1 of a level of `size`
/// members decide its verdict by `rule` whatever the other members would give (each of
/// them adds 1 − f or −f to "moving − f · voters", or 0 when it blew up and does not
/// vote), with at least one voter among the j; `size` when the whole level is in and
/// no smaller prefix decides; 0 while undecided. `members` may come in any order and hold
/// members past the prefix. Which members decide depends on their outcomes only, never
/// on the order they finished in, so the level is the same for any number of workers.
int deciding_prefix(const std::vector<MemberResult>& members, int size, const VerdictRule& rule);

/// The rule in words, for study.json and the logs.
std::string verdict_text(const VerdictRule& rule);

std::string level_csv_header();
std::string level_csv_row(const LevelSummary& s);

}  // namespace sedonset
