// protocol/stop_window.hpp, the window-mean stop verdict, on positions given exactly: a
// bounded vibration passes once v_thresh · W exceeds its peak-to-peak 2A; a drift
// passes only below v_thresh; a jump is forgotten exactly when the window's start
// (the newest kept check at least W old, kept every stride checks) has passed it; and
// the grains' order does not matter, only their ids.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

#include "fluid/geometry.hpp"  // kPi
#include "protocol/stop_window.hpp"

using namespace sedonset;

namespace {

// Checks at t = 0, 1, 2, …, until the verdict says stopped or t_end; returns the time of
// the first stopped check, or −1. x(k, t) is grain id k's x; the grains are handed over
// in the order `order(t)` (index i holds id order[i]).
template <class X, class Order>
double first_stop(StopWindow<3>& w, std::size_t n, double v_thresh, int t_end, X&& x, Order&& order) {
  for (int t = 0; t <= t_end; ++t) {
    const std::vector<std::uint32_t> ids = order(t);
    auto id = [&](std::size_t i) { return ids[i]; };
    auto pos = [&](std::size_t i) { return Vec<3>{x(ids[i], t), 0.0, 0.5}; };
    if (w.check(t, n, v_thresh, 1e-9, id, pos)) return t;
  }
  return -1.0;
}

std::vector<std::uint32_t> in_order(std::size_t n) {
  std::vector<std::uint32_t> ids(n);
  std::iota(ids.begin(), ids.end(), 0u);
  return ids;
}

}  // namespace

TEST(StopWindow, AVibrationPassesOnceTheWindowOutlastsItsAmplitude) {
  // x = A sin(2π t/2.5 + φ_k), so |Δx| ≤ 2A over any window. With v_thresh = 1e-3 and
  // A = 5e-3, a window of 11 checks allows 1.1e-2 > 2A: the first check with a whole window
  // behind it stops. A window of 2 checks sees every grain move 2A |sin(0.8π)| = 5.9e-3,
  // above the 2e-3 it allows, at every check: never.
  const double A = 5e-3, v = 1e-3;
  auto x = [&](std::uint32_t k, double t) { return A * std::sin(2.0 * kPi * t / 2.5 + 0.7 * k); };
  auto order = [](int) { return in_order(3); };
  StopWindow<3> long_window(11.0, 1.0), short_window(2.0, 1.0);
  EXPECT_EQ(first_stop(long_window, 3, v, 200, x, order), 11.0);  // the first check with a window behind it
  EXPECT_EQ(first_stop(short_window, 3, v, 200, x, order), -1.0);
}

TEST(StopWindow, ADriftPassesOnlyBelowTheThreshold) {
  const double v = 1e-3;
  auto order = [](int) { return in_order(4); };
  for (const double u : {0.9 * v, 1.1 * v}) {
    // Grain 2 drifts at u; the others sit still.
    auto x = [&](std::uint32_t k, double t) { return k == 2 ? u * t : 0.1 * k; };
    StopWindow<3> w(5.0, 1.0);
    EXPECT_EQ(first_stop(w, 4, v, 300, x, order), u < v ? 5.0 : -1.0) << u / v;
  }
}

TEST(StopWindow, AJumpIsForgottenWhenTheWindowsStartHasPassedIt) {
  // Grain 1 drifts at 2 v_thresh up to check t_j, jumps to x = 0.5 before the next check
  // and then sits still. With W = 5
  // checks (stride 1) the first stop is at t_j + 1 + 5. With W = 100 checks, stride
  // ceil(100/31) = 4: kept checks 0, 4, 8, …; the window must start at the first kept check
  // after the jump, and be at least 100 long.
  const double v = 1e-3;
  auto order = [](int) { return in_order(3); };
  for (const int tj : {10, 12}) {
    auto x = [&](std::uint32_t k, double t) { return k != 1 ? 0.0 : t > tj ? 0.5 : 2.0 * v * t; };
    StopWindow<3> short_w(5.0, 1.0), long_w(100.0, 1.0);
    EXPECT_EQ(short_w.stride(), 1);
    EXPECT_EQ(long_w.stride(), 4);
    EXPECT_EQ(first_stop(short_w, 3, v, 300, x, order), tj + 6.0) << tj;
    const int kept_after = (tj + 1 + 3) / 4 * 4;  // the first multiple of 4 after the jump
    EXPECT_EQ(first_stop(long_w, 3, v, 300, x, order), kept_after + 100.0) << tj;
  }
}

TEST(StopWindow, OnlyTheIdsMatterNotTheOrder) {
  // The same motion handed over in a new order at every check (as after re-sorts): the
  // same verdicts. Grain 0 drifts at 2 v_thresh until t = 20, then stops: a window of 7
  // from t_w sees it move 2e-3 (20 − t_w), below 7e-3 from t_w = 17 on, so at t = 24.
  const double v = 1e-3;
  auto x = [&](std::uint32_t k, double t) { return k == 0 ? 2e-3 * std::min(t, 20.0) : 0.3 * k; };
  auto shuffled = [](int t) {
    std::vector<std::uint32_t> ids = in_order(5);
    std::rotate(ids.begin(), ids.begin() + t % 5, ids.end());
    if (t % 2) std::reverse(ids.begin(), ids.end());
    return ids;
  };
  StopWindow<3> a(7.0, 1.0), b(7.0, 1.0);
  const double ta = first_stop(a, 5, v, 100, x, [](int) { return in_order(5); });
  EXPECT_EQ(ta, 24.0);
  EXPECT_EQ(first_stop(b, 5, v, 100, x, shuffled), ta);
}
