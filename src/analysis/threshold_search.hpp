// Bracketing and bisection of the critical Shields number at one Re* (MODEL.md §8). The
// search knows nothing about simulations: it proposes Θ levels, is told for each whether
// the ensemble there is mobile (at least half of the members still moving at t_max), and
// narrows the bracket [Θ_lo, Θ_hi] (Θ_lo static, Θ_hi mobile) until Θ_hi/Θ_lo − 1 ≤ tol.
// Θ spans decades over the Shields curve, so levels are geometric means. Because the
// levels it proposes depend only on the verdicts it was given, a study is reproducible
// whatever order the runs finish in.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace sedonset {

struct SearchSettings {
  double theta_lo = 0.05;   ///< first guess of a static level
  double theta_hi = 0.5;    ///< first guess of a mobile level
  double theta_min = 1e-3;  ///< the bracket is not extended below this
  double theta_max = 10.0;  ///< ... nor above this
  double tol = 0.05;        ///< relative bracket width Θ_hi/Θ_lo − 1 to stop at
  double expand = 2.0;      ///< factor by which a one-sided bracket is extended
  int fit_levels = 0;       ///< extra levels on each side after bisection, for the fits of Θc
};

/// Validates the settings; every error names the key (study.*), the value and the range.
std::vector<std::string> validate(const SearchSettings& s);

/// The bracket of a set of verdicts (θ, mobile): Θ_hi the smallest mobile level, Θ_lo the
/// largest static level below it (0 when there is none). With noisy verdicts a static level
/// above Θ_hi is possible and is simply not a bound.
void bracket_of(const std::vector<std::pair<double, bool>>& verdicts, double& lo, double& hi);

enum class SearchState { kRunning, kBracketed, kBelowRange, kAboveRange };
std::string to_string(SearchState s);

class ThresholdSearch {
 public:
  explicit ThresholdSearch(const SearchSettings& s);

  /// Θ levels to evaluate now (each once); empty while verdicts are pending or when done.
  std::vector<double> next();
  /// The verdict at a level that next() proposed.
  void report(double theta, bool mobile);

  bool done() const { return state_ != SearchState::kRunning && pending_.empty() && fit_done_; }
  SearchState state() const { return state_; }
  /// Largest static level below the smallest mobile one (0 if none), smallest mobile level
  /// (0 if none).
  double theta_lo() const { return lo_; }
  double theta_hi() const { return hi_; }
  /// Geometric mean of the bracket, or the one bound that exists (out of range).
  double theta_c() const;
  /// Levels still to come before the bracket is narrow enough, for progress estimates.
  int levels_left() const;

 private:
  void update_bracket();

  SearchSettings s_;
  struct Verdict {
    double theta;
    bool mobile;
  };
  std::vector<Verdict> verdicts_;
  std::vector<double> pending_;
  double lo_ = 0.0, hi_ = 0.0;
  SearchState state_ = SearchState::kRunning;
  bool started_ = false;
  bool fit_done_ = false;
};

}  // namespace sedonset
