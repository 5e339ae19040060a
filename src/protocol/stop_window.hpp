// The window-mean stop verdict (run.stop_verdict = "window-mean", MODEL.md §6): the bed
// has stopped at a check when no grain's continuous position X_i has moved by v_thresh ·
// (t − t_w) or more since t_w, the newest kept check at least `window` before t. A bed
// that vibrates with amplitude A about fixed places passes once v_thresh · window > 2A,
// while the study's instantaneous verdict (max |v_i|) never does; a bed that creeps at a
// mean speed above v_thresh never passes. Positions are kept by grain id (re-sorts do
// not matter), every `stride` checks, so at most kSlots snapshots are held whatever the
// window: t − t_w lies between window and window + stride check intervals.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/vec.hpp"

namespace sedonset {

template <int D>
class StopWindow {
 public:
  static constexpr long kSlots = 32;

  StopWindow() = default;
  /// window and check_interval in the same time unit; window ≥ check_interval.
  StopWindow(double window, double check_interval)
      : window_(window),
        stride_(std::max(1L, static_cast<long>(std::ceil(window / check_interval / (kSlots - 1) - 1e-9)))) {}

  /// The verdict at a check at time t, for n grains: position(i) is X of the grain at
  /// index i, id(i) its id (< n). tolerance (half a time step) absorbs the rounding of
  /// check times. This check's positions are kept after the verdict, every stride checks.
  template <class Id, class Position>
  bool check(double t, std::size_t n, double v_thresh, double tolerance, Id&& id, Position&& position) {
    long from = -1;  // the newest kept check with t − t_w ≥ window
    for (long s = 0; s < std::min<long>(kept_, kSlots); ++s)
      if (t - times_[s] >= window_ - tolerance && (from < 0 || times_[s] > times_[from])) from = s;
    bool stopped = false;
    if (from >= 0 && positions_.size() == n * kSlots) {
      const double reach = v_thresh * (t - times_[from]);
      double d2_max = 0.0;
      const Vec<D>* old = positions_.data() + from * n;
      for (std::size_t i = 0; i < n && d2_max < reach * reach; ++i)
        d2_max = std::max(d2_max, norm2(position(i) - old[id(i)]));
      stopped = d2_max < reach * reach;
    }
    if (checks_++ % stride_ == 0) keep(t, n, id, position);
    return stopped;
  }

  template <class A>
  void transfer(A& a) {
    a.field("cessation.window_positions", positions_);
    a.field("cessation.window_times", times_);
    a.field("cessation.window_checks", checks_);
    a.field("cessation.window_kept", kept_);
    if constexpr (A::kLoading)
      if (times_.size() != static_cast<std::size_t>(kSlots) && !times_.empty())
        a.invalid("a stop window of another size");
  }

  long stride() const { return stride_; }

 private:
  template <class Id, class Position>
  void keep(double t, std::size_t n, Id&& id, Position&& position) {
    positions_.resize(n * kSlots);
    times_.resize(kSlots);
    const long slot = kept_++ % kSlots;
    times_[slot] = t;
    for (std::size_t i = 0; i < n; ++i) positions_[slot * n + id(i)] = position(i);
  }

  double window_ = 0.0;
  long stride_ = 1;
  std::vector<Vec<D>> positions_;  ///< kSlots × n, by slot then grain id
  std::vector<double> times_;      ///< when each slot was kept
  long checks_ = 0;                ///< checks seen
  long kept_ = 0;                  ///< snapshots kept
};

}  // namespace sedonset
