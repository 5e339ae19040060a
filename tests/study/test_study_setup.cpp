// The study setup read from [study] keys (src/study/study_setup): defaults per kind, the
// log-spaced grids, and errors that name the key, its value and the rule.
#include <gtest/gtest.h>

#include <algorithm>

#include "io/presets.hpp"
#include "io/run_plan.hpp"
#include "study/study_setup.hpp"

using namespace sedonset;

namespace {

struct Planned {
  StudySetup setup;
  std::vector<std::string> errors;  ///< the plan's, else the setup's
};

Planned setup_of(StudyKind k, const std::vector<std::string>& over) {
  const std::string text = find_preset("S-1-quick")->toml;
  const PlanResult pr = plan_from_text(text, "S-1-quick", over);
  if (!pr.plan) return {{}, pr.errors};
  Planned s;
  s.setup = setup_study(k, pr.plan->config, {text, "S-1-quick", over}, s.errors);
  return s;
}

bool any_is(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

}  // namespace

TEST(StudySetup, KindNamesRoundTrip) {
  for (const char* n : {"threshold", "plateaus", "sweep", "lift", "hysteresis", "onset"})
    EXPECT_EQ(study_name(*study_kind(n)), n);
  EXPECT_FALSE(study_kind("thresholds"));
}

TEST(StudySetup, LogGridIsGeometricAndRounded) {
  // 0.05 … 1000 in 8 points: ratio (2e4)^(1/7) = 4.117; two digits each.
  const std::vector<double> g = log_grid(0.05, 1000.0, 8, 2);
  const std::vector<double> want{0.05, 0.21, 0.85, 3.5, 14, 59, 240, 1000};
  EXPECT_EQ(g, want);
  EXPECT_EQ(log_grid(3.0, 50.0, 1, 3), std::vector<double>{3.0});
  EXPECT_EQ(log_grid(5.0, 20.0, 3, 3), (std::vector<double>{5.0, 10.0, 20.0}));
}

TEST(StudySetup, ReStarDefaultsPerKind) {
  EXPECT_EQ(setup_of(StudyKind::kPlateaus, {}).setup.re_stars, (std::vector<double>{0.1, 100.0}));
  EXPECT_EQ(setup_of(StudyKind::kOnset, {"fluid.re_star=7"}).setup.re_stars, std::vector<double>{7.0});
  // Given lists are sorted and lose repeats, whatever the kind.
  const Planned t = setup_of(StudyKind::kThreshold, {"study.re_stars=[10, 0.3, 10]"});
  EXPECT_EQ(t.setup.re_stars, (std::vector<double>{0.3, 10.0}));
  EXPECT_EQ(t.setup.threshold.re_stars, (std::vector<double>{0.3, 10.0}));
  EXPECT_TRUE(t.setup.threshold.labels.empty());
}

TEST(StudySetup, LiftNeedsZeroAndOneMore) {
  const Planned d = setup_of(StudyKind::kLift, {"study.re_stars=[1, 10]"});
  ASSERT_TRUE(d.errors.empty());
  EXPECT_EQ(d.setup.lambdas, (std::vector<double>{0, 1, 2, 3}));
  EXPECT_EQ(d.setup.threshold.re_stars.size(), 8u);  // 4 λ × 2 Re*
  EXPECT_EQ(d.setup.threshold.overrides[2], std::vector<std::string>{"fluid.lift=1"});
  EXPECT_TRUE(any_is(setup_of(StudyKind::kLift, {"study.lambdas=[2, 1]"}).errors,
                     "study.lambdas = [1.0, 2.0]: must hold 0, the reference of the fit of c (--lambda)"));
  EXPECT_TRUE(any_is(setup_of(StudyKind::kLift, {"study.lambdas=[0]"}).errors,
                     "study.lambdas = [0.0]: needs at least one λ > 0 besides 0 (--lambda)"));
}

TEST(StudySetup, OnsetSizesFromTheGridAndTheirRangeFromTheSchema) {
  const Planned o = setup_of(StudyKind::kOnset, {"study.size_min=5", "study.size_max=20", "study.size_points=3"});
  ASSERT_TRUE(o.errors.empty());
  EXPECT_EQ(o.setup.onset.sizes, (std::vector<double>{5, 10, 20}));
  EXPECT_FALSE(o.setup.onset.theta_c);
  EXPECT_EQ(*setup_of(StudyKind::kOnset, {"study.theta_c=0.04"}).setup.onset.theta_c, 0.04);
  // The range is the schema's: one rule, one message, for --sizes and the key alike.
  const Planned small = setup_of(StudyKind::kOnset, {"study.sizes=[0.5]"});
  ASSERT_EQ(small.errors.size(), 1u);
  EXPECT_NE(small.errors[0].find("study.sizes = [0.5]: must be a non-empty list of numbers, each in [1, "),
            std::string::npos)
      << small.errors[0];
  const Planned beds = setup_of(StudyKind::kOnset, {"study.sizes=[5, 10]", "study.beds=[\"/no/such.ckpt\"]"});
  EXPECT_TRUE(any_is(beds.errors, "study.beds: /no/such.ckpt: no such file (--bed)"));
  EXPECT_TRUE(any_is(beds.errors,
                     "study.beds: prepared beds have one size, but the study has 2 ([5.0, 10.0]; give --sizes once "
                     "or leave study.size_min out)"));
  EXPECT_EQ(beds.setup.onset.members, 1);  // one member per bed
}

TEST(StudySetup, SweepNeedsThetasAndHysteresisItsDefaults) {
  EXPECT_TRUE(
      any_is(setup_of(StudyKind::kSweep, {}).errors, "study.thetas: the sweep needs a list of Θ values (--theta)"));
  const Planned sw = setup_of(StudyKind::kSweep, {"study.thetas=[0.2, 0.1, 0.2]"});
  EXPECT_EQ(sw.setup.sweep.thetas, (std::vector<double>{0.1, 0.2}));
  const Planned h = setup_of(StudyKind::kHysteresis, {"study.members=4"});
  ASSERT_TRUE(h.errors.empty());
  EXPECT_EQ(h.setup.hysteresis.restitutions, (std::vector<double>{0.1, 0.2, 0.5, 0.8, 0.9}));
  EXPECT_EQ(h.setup.hysteresis.onset_members, 4);  // study.onset_members = 0: study.members
  EXPECT_EQ(setup_of(StudyKind::kHysteresis, {"study.onset_members=12"}).setup.hysteresis.onset_members, 12);
}

TEST(StudySetup, VaryMakesOneGroupPerCombinationAndReStar) {
  const Planned v = setup_of(StudyKind::kThreshold, {"study.re_stars=[1, 10]",
                                                     "study.vary=[\"contact.restitution=0.5,0.9\", \"fluid.b=2,5\"]"});
  ASSERT_TRUE(v.errors.empty()) << v.errors.front();
  const ThresholdOptions& o = v.setup.threshold;
  EXPECT_EQ(o.columns, (std::vector<std::string>{"contact.restitution", "fluid.b"}));
  ASSERT_EQ(o.re_stars.size(), 8u);
  EXPECT_EQ(o.column_values.size(), 8u);
  EXPECT_EQ(o.column_values[7], (std::vector<std::string>{"0.9", "5"}));
  // A value out of its key's range reads as a config error under its --vary argument.
  const Planned bad = setup_of(StudyKind::kThreshold, {"study.vary=[\"contact.restitution=0.5,2\"]"});
  ASSERT_FALSE(bad.errors.empty());
  EXPECT_NE(bad.errors[0].find("contact.restitution"), std::string::npos) << bad.errors[0];
}
