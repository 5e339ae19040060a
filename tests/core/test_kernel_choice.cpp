// KernelChoice (core/kernel_choice.hpp): trials alternate the two kernels, the faster by
// total time runs until the next trial, and a change of speed is seen at that trial.
#include <gtest/gtest.h>

#include "core/kernel_choice.hpp"

using sedonset::KernelChoice;

namespace {

/// Runs `evaluations` evaluations with kernel k taking cost[k] seconds each.
void run(KernelChoice& c, long evaluations, double cost0, double cost1) {
  for (long k = 0; k < evaluations; ++k) c.record(c.pick() == 0 ? cost0 : cost1);
}

TEST(KernelChoice, ATrialAlternatesTheKernelsThenTheFasterRuns) {
  KernelChoice c;
  for (int k = 0; k < 2 * KernelChoice::kTrial; ++k) {
    ASSERT_TRUE(c.timing());
    EXPECT_EQ(c.pick(), k % 2);
    c.record(c.pick() == 0 ? 2.0 : 1.0);  // kernel 1 twice as fast
  }
  EXPECT_FALSE(c.timing());
  EXPECT_EQ(c.pick(), 1);
  run(c, KernelChoice::kPeriod - 1, 2.0, 1.0);
  EXPECT_FALSE(c.timing());
  EXPECT_EQ(c.runs(0), KernelChoice::kTrial);  // only in the trial
  EXPECT_EQ(c.runs(1), KernelChoice::kTrial + KernelChoice::kPeriod - 1);
}

TEST(KernelChoice, ThePeriodEndsInANewTrialThatFollowsAChangeOfSpeed) {
  KernelChoice c;
  run(c, 2 * KernelChoice::kTrial, 1.0, 3.0);
  EXPECT_EQ(c.pick(), 0);
  run(c, KernelChoice::kPeriod, 1.0, 3.0);
  EXPECT_TRUE(c.timing());                     // the next trial starts
  run(c, 2 * KernelChoice::kTrial, 3.0, 1.0);  // the bed changed: kernel 1 is faster now
  EXPECT_FALSE(c.timing());
  EXPECT_EQ(c.pick(), 1);
}

TEST(KernelChoice, TimesOutsideATrialAreIgnoredAndATieKeepsKernelZero) {
  KernelChoice c;
  run(c, 2 * KernelChoice::kTrial, 1.0, 1.0);
  EXPECT_EQ(c.pick(), 0);
  run(c, KernelChoice::kPeriod, 1.0, 0.0);  // kernel 0 runs; its times are not trials
  run(c, 2 * KernelChoice::kTrial, 1.0, 1.0 - 1e-9);
  EXPECT_EQ(c.pick(), 1);  // only the trial's sums decide
}

}  // namespace
