// KernelChoice (core/kernel_choice.hpp): the kernel in use is timed warm, then the other
// after a warm-up; the other takes over only when faster, and the next trial follows a
// change of speed.
#include <gtest/gtest.h>

#include "core/kernel_choice.hpp"

using sedonset::KernelChoice;

namespace {

constexpr KernelChoice::Schedule kShort{5, 7, 10, 20, 80};  // steady, warm, first, period, longest

/// Runs `evaluations` evaluations with kernel k taking cost[k] seconds each.
void run(KernelChoice& c, long evaluations, double cost0, double cost1) {
  for (long k = 0; k < evaluations; ++k) c.record(c.pick() == 0 ? cost0 : cost1);
}

TEST(KernelChoice, TheScheduleTimesTheKernelInUseThenTheOtherAfterItsWarmUp) {
  KernelChoice c(kShort);
  // first = 10: 5 untimed, 5 timed of kernel 0; then 7 untimed and 5 timed of kernel 1.
  for (int k = 0; k < 22; ++k) {
    EXPECT_EQ(c.pick(), k < 10 ? 0 : 1) << k;
    EXPECT_EQ(c.timing(), (k >= 5 && k < 10) || k >= 17) << k;
    c.record(c.pick() == 0 ? 2.0 : 1.0);  // kernel 1 twice as fast
  }
  EXPECT_EQ(c.current(), 1);
  // period = 20 from the trial's end: 15 untimed, 5 timed of kernel 1, then kernel 0.
  for (int k = 0; k < 20; ++k) {
    EXPECT_EQ(c.pick(), 1) << k;
    EXPECT_EQ(c.timing(), k >= 15) << k;
    c.record(1.0);
  }
  EXPECT_EQ(c.pick(), 0);
  EXPECT_FALSE(c.timing());
  EXPECT_EQ(c.runs(0), 10);
  EXPECT_EQ(c.runs(1), 32);
}

TEST(KernelChoice, TheKernelInUseStaysUnlessTheOtherIsFaster) {
  KernelChoice c(kShort);
  run(c, 22, 1.0, 1.0);  // a tie keeps kernel 0; the next wait is the period, 20
  EXPECT_EQ(c.current(), 0);
  run(c, 20 + 12, 1.0, 3.0);  // kept again: the wait doubles to 40
  EXPECT_EQ(c.current(), 0);
  run(c, 40 + 11, 3.0, 1.0);  // the bed changed: kernel 1 is faster, one evaluation short
  EXPECT_EQ(c.current(), 0);
  EXPECT_TRUE(c.timing());
  run(c, 1, 3.0, 1.0);
  EXPECT_EQ(c.current(), 1);
  EXPECT_EQ(c.pick(), 1);
}

TEST(KernelChoice, EachKeepDoublesTheWaitUpToTheLongestAndASwitchResetsIt) {
  KernelChoice c(kShort);
  run(c, 22, 1.0, 2.0);
  const long waits[] = {20, 40, 80, 80};  // from each trial's end to the next trial's end, less 12
  for (const long w : waits) {
    const long before = c.runs(1);
    run(c, w + 12 - 1, 1.0, 2.0);
    EXPECT_EQ(c.runs(1), before + 11) << w;  // the other kernel's trial, all but its last
    EXPECT_TRUE(c.timing()) << w;
    run(c, 1, 1.0, 2.0);
    EXPECT_FALSE(c.timing()) << w;
    EXPECT_EQ(c.pick(), 0) << w;
  }
  run(c, 80 + 12, 2.0, 1.0);  // a switch
  EXPECT_EQ(c.current(), 1);
  run(c, 20 + 12, 1.0, 2.0);  // the wait is the period again: switched back after 32
  EXPECT_EQ(c.current(), 0);
}

TEST(KernelChoice, OnlyTheTimedEvaluationsDecide) {
  KernelChoice c(kShort);
  // Kernel 1 is slow while it warms up and faster once warm; kernel 0's untimed
  // evaluations are cheap. Only the warm, timed ones count.
  for (int k = 0; k < 22; ++k) {
    const bool timed = c.timing();
    c.record(c.pick() == 0 ? (timed ? 1.0 : 0.0) : (timed ? 1.0 - 1e-9 : 100.0));
  }
  EXPECT_EQ(c.current(), 1);
}

}  // namespace
