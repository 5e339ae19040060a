// The onset ramp of MODEL.md §6 on scripted fake beds (no engine): the steps, the hold on
// motion, the resume when the bed stops again, failure, censoring, blow-up, and t_m.
#include <gtest/gtest.h>

#include <cmath>

#include "protocol/onset.hpp"

using namespace sedonset;

namespace {

/// A bed of strength theta_s: at each new level below it the grains twitch (v above the
/// threshold) for `twitch` t0 and settle; at Θ ≥ theta_s it flows, q(t) = Q (1 − e^(−t/τ))
/// from the moment the level was set.
struct ScriptedBed {
  double theta_s = 0.1, twitch = 3.0, Q = 2.0, tau = 4.0;
  double t = 0.0, theta = 0.0, t_level = 0.0;
  int blow_up_at_level = -1, level = -1;
  std::vector<double> levels_seen;

  void set_theta(double th) {
    theta = th;
    t_level = t;
    ++level;
    levels_seen.push_back(th);
  }
  OnsetCheck advance(double dt) {
    t += dt;
    OnsetCheck c;
    c.t = t;
    c.v_thresh = 1e-3;
    const double since = t - t_level;
    if (theta >= theta_s) {
      c.q_star = Q * (1.0 - std::exp(-since / tau));
      c.v_max = 0.5;
      c.a_max = 1.0;
    } else if (since <= twitch + 1e-12) {
      c.v_max = 2e-3;  // above v_thresh, below anything that moves
    }
    if (level == blow_up_at_level) {
      c.ok = false;
      c.message = "blew up";
    }
    return c;
  }
  double time() const { return t; }
};

OnsetSettings settings() {
  OnsetSettings s;
  s.theta_prep = 0.05;
  s.theta_max = 0.5;
  s.step = 0.05;
  s.dwell = 10.0;
  s.hold_max = 60.0;
  s.check_interval = 1.0;
  return s;
}

}  // namespace

TEST(OnsetRamp, LevelsStepByAtMostFivePercent) {
  const std::vector<double> th = ramp_levels(settings());
  ASSERT_GT(th.size(), 40u);
  EXPECT_DOUBLE_EQ(th.front(), 0.05);
  for (std::size_t k = 1; k < th.size(); ++k) EXPECT_LE(th[k] / th[k - 1] - 1.0, 0.05 + 1e-12) << k;
  EXPECT_LE(th.back(), 0.5);
  EXPECT_GT(th.back() * 1.05, 0.5);  // the last level that fits
}

TEST(OnsetRamp, HoldsOnMotionResumesWhenStaticAndFailsAtTheFirstLevelAboveTheStrength) {
  ScriptedBed bed;
  const OnsetSettings s = settings();
  const OnsetResult r = run_ramp(bed, s);
  ASSERT_EQ(r.status, OnsetStatus::kMobilised);
  // Θ_f is the first level at or above the strength 0.1: 0.05·1.05^k ≥ 0.1 → k = 15.
  EXPECT_DOUBLE_EQ(r.theta_f, 0.05 * std::pow(1.05, 15));
  ASSERT_EQ(r.levels.size(), 16u);
  for (std::size_t k = 0; k + 1 < r.levels.size(); ++k) {
    const RampLevel& l = r.levels[k];
    EXPECT_TRUE(l.moved) << k;  // every new level twitches first ...
    EXPECT_FALSE(l.failed) << k;
    // ... is detected at the first check (t = 1), held until static (the check at t = 4,
    // the twitch lasting 3), and the ramp moves on: a hold of 3 t0, a level of 4 t0.
    EXPECT_NEAR(l.hold, 3.0, 1e-9) << k;
    EXPECT_NEAR(l.t_end - l.t_start, 4.0, 1e-9) << k;
  }
  EXPECT_TRUE(r.levels.back().failed);
  EXPECT_GE(r.levels.back().hold, s.hold_max - 1e-9);
  // t_m: q = Q(1 − e^(−t/τ)) from the level's start; motion is seen at t = 1, and q
  // reaches 90 % of its later mean (≈ Q) at τ ln 10 = 9.21, i.e. at the check t = 10:
  // t_m = 10 − 1 = 9 (checks every 1 t0: resolution 1).
  EXPECT_NEAR(r.t_m, 9.0, 1e-9);
  EXPECT_NEAR(r.q_steady, bed.Q, 0.01 * bed.Q);
  // The history has one row per check, holds marked.
  std::size_t holds = 0;
  for (const RampRow& h : r.history) holds += h.hold;
  EXPECT_EQ(r.history.size(), 15u * 4u + 1u + 60u);
  EXPECT_EQ(holds, 15u * 3u + 60u);
}

TEST(OnsetRamp, AStrongBedIsCensoredAtTheTopOfTheRamp) {
  ScriptedBed bed;
  bed.theta_s = 10.0;
  bed.twitch = 0.0;  // never moves
  const OnsetSettings s = settings();
  const OnsetResult r = run_ramp(bed, s);
  EXPECT_EQ(r.status, OnsetStatus::kStatic);
  EXPECT_TRUE(std::isnan(r.theta_f));
  EXPECT_EQ(r.levels.size(), ramp_levels(s).size());
  for (const RampLevel& l : r.levels) {
    EXPECT_FALSE(l.moved);
    EXPECT_NEAR(l.t_end - l.t_start, s.dwell, 1e-9);  // a full dwell at every level
  }
}

TEST(OnsetRamp, ABlowUpEndsTheRampAsFailed) {
  ScriptedBed bed;
  bed.blow_up_at_level = 3;
  const OnsetResult r = run_ramp(bed, settings());
  EXPECT_EQ(r.status, OnsetStatus::kFailed);
  EXPECT_EQ(r.message, "blew up");
  EXPECT_EQ(r.levels.size(), 4u);
}

TEST(OnsetRamp, AnInterruptStopsAtTheNextCheck) {
  ScriptedBed bed;
  std::atomic<bool> stop{true};
  const OnsetResult r = run_ramp(bed, settings(), &stop);
  EXPECT_EQ(r.status, OnsetStatus::kInterrupted);
  EXPECT_EQ(r.history.size(), 1u);
}

TEST(MobilisationTime, FromASyntheticFluxHistory) {
  // q(t) = 3 (1 − e^(−(t − 20)/5)) after a hold starting at t = 20, sampled every 0.01:
  // 90 % of the steady mean (taken over t ≥ 60, where q = 3 to 3·e^-8) is reached at
  // 5 ln 10 = 11.513 after the start, to the sampling step.
  std::vector<double> t, q;
  for (int k = 0; k <= 10000; ++k) {
    const double tk = 20.0 + 0.01 * k;
    t.push_back(tk);
    q.push_back(3.0 * (1.0 - std::exp(-(tk - 20.0) / 5.0)));
  }
  double mean = 0.0;
  const double tm = mobilisation_time(t, q, 20.0, 60.0, 0.9, &mean);
  EXPECT_NEAR(mean, 3.0, 3.0 * std::exp(-8.0));
  EXPECT_NEAR(tm, 5.0 * std::log(10.0), 0.011);
  // No transport: no t_m.
  EXPECT_TRUE(std::isnan(mobilisation_time(t, std::vector<double>(t.size(), 0.0), 20.0, 60.0, 0.9)));
}
