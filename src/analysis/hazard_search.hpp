// The hazard-guided threshold search (study.search = "hazard"; MODEL.md §8, SPEC §13). It
// reads all levels at once through the arrest hazard (arrest_hazard.hpp) instead of one
// verdict per level:
//   1. it bisects as ThresholdSearch does (the same first levels) until the hazard of the
//      levels near the estimate can be fitted and its form is not rejected;
//   2. then it places each next level where it narrows the interval of Θc(T) most per
//      expected cost under the current fit, among the levels whose beds arrest by their
//      cap with a chance of 0.1–0.9 (where the law is measured, not extrapolated): at fixed k the information in (A, b)
//      of a member at Θ is k² P(arrest before its cap) (1, Θ)(1, Θ)ᵀ, so a level of M members lowers Var Θc(T) by
//      (gᵀCx)² w / (1 + w xᵀCx) (w = M k² p, C the fit's covariance, g = ∂Θc(T)/∂(A, b)), and it costs M E[min(t_s,
//      cap)];
//   3. it stops when the 68 % interval Θc(T) ± σ has a relative width 2σ/Θc(T) ≤ tol, or
//      when the fit stops being usable and bisection narrows the bracket to tol, or at
//      max_levels.
// Like ThresholdSearch it knows nothing about simulations, and the levels it chooses
// depend only on what it was told, so a study stays reproducible whatever order its runs
// finish in. T is the run length at Θc(T) itself (the observation time of the bisection's
// Θc) unless a time is given.
#pragma once

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "analysis/arrest_hazard.hpp"
#include "analysis/threshold_search.hpp"

namespace sedonset {

struct HazardSearchSettings {
  SearchSettings search;  ///< the bracket's start and limits; tol: the target 2σ/Θc(T)
  int members = 10;       ///< members per level (the information and cost of a level)
  double range = 0.5;     ///< the fit takes levels with |ln(Θ/Θ̂)| ≤ ln(1 + range) (study.hazard_range), or
                          ///< half of it when those reject the law
  double delay = 0.0;     ///< t_d, t0 (study.arrest_delay)
  double time = 0.0;      ///< T, t0; 0: the run length at Θc(T)
  int max_levels = 20;    ///< levels per search at most (study.max_levels)
  int grid = 33;          ///< candidate levels across the fit's range
  /// The design's window: levels whose beds arrest by their cap with a chance in
  /// [p_min, p_max] under the current fit.
  double p_min = 0.1, p_max = 0.9;
  /// When not empty, the only levels the design may choose (a replay of recorded runs).
  std::vector<double> candidates;
};

/// How a hazard-guided search ended; also threshold.csv's `state`.
enum class HazardEnd { kRunning, kTarget, kBisection, kLimit, kBelowRange, kAboveRange };
std::string to_string(HazardEnd e);

class HazardSearch {
 public:
  /// cap(Θ): the run length at Θ, t0 (a member still moving then is censored).
  HazardSearch(const HazardSearchSettings& s, std::function<double(double)> cap);

  /// Θ levels to evaluate now (each once); empty while levels are pending or when done.
  std::vector<double> next();
  /// A level that next() proposed: its verdict and its members' observations.
  void report(double theta, bool mobile, const std::vector<ArrestObservation>& obs);

  bool done() const { return end_ != HazardEnd::kRunning && pending_.empty(); }
  HazardEnd end() const { return end_; }
  /// The bracket's state in ThresholdSearch's terms (bracketed once both bounds exist).
  SearchState state() const;
  double theta_lo() const { return lo_; }
  double theta_hi() const { return hi_; }
  /// Θc(T) of the last usable fit; the bracket's geometric mean without one.
  double theta_c() const;
  /// σ of Θc(T) (NaN without a usable fit), and T.
  double theta_c_err() const { return usable_ ? est_.se : NAN; }
  double time() const { return time_; }
  /// The last fit tried (the usable one when usable(); else the half range's, if that was tried).
  const ArrestHazardFit& fit() const { return fit_; }
  bool usable() const { return usable_; }
  /// The range of the levels the usable fit took (settings.range, or half of it).
  double fit_range() const { return range_; }
  /// Why the last level was chosen ("bisection", "design"), for the log.
  const std::string& last_choice() const { return choice_; }
  int levels_left() const;
  int levels() const { return static_cast<int>(levels_.size()); }

 private:
  struct Level {
    double theta;
    bool mobile;
    std::vector<ArrestObservation> obs;
  };
  void refit();
  bool refit(double range);
  double bisection_level();
  double design_level() const;
  double expected_run(double theta) const;  ///< E[min(t_s, cap(Θ))] under the fit

  HazardSearchSettings s_;
  std::function<double(double)> cap_;
  ThresholdSearch bisect_;
  bool bisecting_ = true;  ///< still in step 1 (bisect_ proposes)
  std::vector<Level> levels_;
  std::vector<double> pending_;
  double lo_ = 0.0, hi_ = 0.0;
  ArrestHazardFit fit_;
  bool usable_ = false;
  double range_ = 0.0;  ///< of the usable fit: s.range, or half of it when the whole range rejects the law
  ThetaAtTime est_{NAN, NAN};
  double time_ = NAN;
  HazardEnd end_ = HazardEnd::kRunning;
  std::string choice_;
};

}  // namespace sedonset
