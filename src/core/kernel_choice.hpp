// A choice between two kernels that give the same bits, by their measured time on this
// machine and this bed (docs/PERFORMANCE.md, "Which frictionless contact pass is
// faster"). Neither wins everywhere: the scalar frictionless pass branches on whether
// each pair touches, which the predictor learns in a small settled bed and cannot in a
// large or moving one, where the branch-free vector pass wins. As both give the same
// bits, the choice changes only the speed: results stay reproducible whatever it picks.
#pragma once

#include <array>

namespace sedonset {

/// Trials alternate the two kernels for kTrial evaluations each, then the one with the
/// smaller total time runs for kPeriod evaluations, then the next trial. The caller asks
/// which kernel to run (`pick`), and, when `timing()`, reports how long it took.
class KernelChoice {
 public:
  static constexpr int kTrial = 8;       ///< evaluations of each kernel per trial
  static constexpr long kPeriod = 4000;  ///< evaluations between trials

  /// The kernel for this evaluation: 0 or 1.
  int pick() const { return trial_ < 2 * kTrial ? trial_ % 2 : choice_; }
  /// Whether this evaluation is part of a trial (then report its time).
  bool timing() const { return trial_ < 2 * kTrial; }

  /// Ends an evaluation: `seconds` is its time when timing(), else ignored.
  void record(double seconds) {
    ++runs_[pick()];
    if (timing()) {
      sum_[pick()] += seconds;
      if (++trial_ == 2 * kTrial) {  // decided: the faster, kernel 0 on a tie
        choice_ = sum_[1] < sum_[0] ? 1 : 0;
        sum_ = {0.0, 0.0};
        since_ = 0;
      }
    } else if (++since_ == kPeriod) {
      trial_ = 0;
    }
  }

  /// Evaluations run with each kernel so far.
  long runs(int kernel) const { return runs_[kernel]; }

 private:
  int trial_ = 0;  // evaluations into the current trial; 2 kTrial: none running
  int choice_ = 0;
  long since_ = 0;  // evaluations since the last trial
  std::array<double, 2> sum_{0.0, 0.0};
  std::array<long, 2> runs_{0, 0};
};

}  // namespace sedonset
