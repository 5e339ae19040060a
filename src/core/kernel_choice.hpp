// A choice between two kernels that give the same bits, by their measured time on this
// machine and this bed (docs/PERFORMANCE.md, "Where the time goes"). Neither wins everywhere: the scalar frictionless
// pass branches on whether each pair touches, which the predictor learns in a small settled bed and cannot in a large
// or moving one, where the branch-free vector pass wins. As both give the same bits, the choice changes only the speed:
// results stay reproducible whatever it picks.
#pragma once

#include <algorithm>
#include <array>

namespace sedonset {

/// KernelChoice's trial schedule, in evaluations (the defaults are the engine's; tests
/// shorten it).
struct KernelSchedule {
  long steady = 500;     ///< timed evaluations of each kernel per trial
  long warm = 1000;      ///< untimed evaluations of the other kernel first
  long first = 2000;     ///< evaluations before the first trial (≥ steady)
  long period = 4000;    ///< evaluations from a trial's end to the next (≥ steady) …
  long longest = 64000;  ///< … doubled after each trial that keeps the kernel, up to this
};

/// The kernel in use runs; its last `steady` evaluations before a trial are timed. The
/// trial then runs the other kernel for `warm` + `steady` evaluations and times the last
/// `steady`; the other becomes the one in use if its total is smaller. The next trial
/// comes `period` evaluations later (the first after `first`); each trial that keeps the
/// kernel doubles that wait, up to `longest`, and a switch resets it, so a bed that stays
/// as it is pays for few trials, and one that changes is tried again soon.
///
/// The warm-up is long because the scalar frictionless pass is fast in a settled bed only
/// once the branch predictor has learnt it: a few dozen evaluations of the vector pass
/// are enough to unlearn it for the next thousands (docs/PERFORMANCE.md), so alternating
/// the two every evaluation would judge the scalar pass by its unlearnt speed. The
/// caller asks which kernel to run (`pick`), and, when `timing()`, reports how long it
/// took.
class KernelChoice {
 public:
  using Schedule = KernelSchedule;

  KernelChoice() : KernelChoice(Schedule{}) {}
  explicit KernelChoice(Schedule s) : s_(s), left_(s.first - s.steady), wait_(s.period / 2) {}

  /// The kernel for this evaluation: 0 or 1.
  int pick() const { return phase_ >= kTrying ? 1 - current_ : current_; }
  /// Whether this evaluation is timed (then report its time).
  bool timing() const { return phase_ == kTimingCurrent || phase_ == kTimingOther; }
  /// The kernel in use between trials.
  int current() const { return current_; }

  /// Ends an evaluation: `seconds` is its time when timing(), else ignored.
  void record(double seconds) {
    ++runs_[pick()];
    if (timing()) sum_[phase_ == kTimingOther ? 1 : 0] += seconds;
    if (--left_ > 0) return;
    switch (phase_) {
      case kRunning:
        phase_ = kTimingCurrent, left_ = s_.steady;
        break;
      case kTimingCurrent:
        phase_ = kTrying, left_ = s_.warm;
        break;
      case kTrying:
        phase_ = kTimingOther, left_ = s_.steady;
        break;
      case kTimingOther:  // decided: the other only if it was faster
        if (sum_[1] < sum_[0]) {
          current_ = 1 - current_;
          wait_ = s_.period;
        } else {
          wait_ = std::min(2 * wait_, s_.longest);
        }
        sum_ = {0.0, 0.0};
        phase_ = kRunning, left_ = wait_ - s_.steady;
        break;
    }
  }

  /// Evaluations run with each kernel so far.
  long runs(int kernel) const { return runs_[kernel]; }

 private:
  enum Phase { kRunning, kTimingCurrent, kTrying, kTimingOther };
  Schedule s_;
  Phase phase_ = kRunning;
  long left_;  // evaluations left in this phase (a phase of 0 evaluations lasts one)
  long wait_;  // the wait before the next trial: period after a switch, doubled after a keep
  int current_ = 0;
  std::array<double, 2> sum_{0.0, 0.0};  // timed totals: the kernel in use, the other
  std::array<long, 2> runs_{0, 0};
};

}  // namespace sedonset
