// The bracketing and bisection of Θc against synthetic oracles with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "analysis/threshold_search.hpp"
#include "core/rng.hpp"

using namespace sedonset;

namespace {
/// Runs the search to the end against `mobile(Θ)`; returns the number of levels evaluated.
int drive(ThresholdSearch& s, const std::function<bool(double)>& mobile) {
  int levels = 0;
  for (int guard = 0; guard < 200 && !s.done(); ++guard) {
    const std::vector<double> next = s.next();
    for (double t : next) s.report(t, mobile(t)), ++levels;
    if (next.empty() && !s.done()) ADD_FAILURE() << "search waits for nothing";
  }
  EXPECT_TRUE(s.done());
  return levels;
}
}  // namespace

TEST(ThresholdSearch, BracketsASharpThresholdToTheTolerance) {
  for (double tc : {0.07, 0.12, 0.3, 0.0501, 0.4999}) {
    SearchSettings ss;
    ss.tol = 0.05;
    ThresholdSearch s(ss);
    const int levels = drive(s, [&](double t) { return t >= tc; });
    EXPECT_EQ(s.state(), SearchState::kBracketed);
    EXPECT_LT(s.theta_lo(), tc);
    EXPECT_GE(s.theta_hi(), tc);
    EXPECT_LE(s.theta_hi() / s.theta_lo() - 1.0, ss.tol);
    // Geometric bisection of [0.05, 0.5]: log2(ln 10 / ln 1.05) = 5.56 → 6 steps, + 2 ends.
    EXPECT_EQ(levels, 8) << tc;
    EXPECT_NEAR(s.theta_c(), std::sqrt(s.theta_lo() * s.theta_hi()), 1e-15);
  }
}

TEST(ThresholdSearch, ExtendsAOneSidedBracketAndReportsOutOfRange) {
  SearchSettings ss;
  ss.tol = 0.1;
  {
    ThresholdSearch s(ss);  // Θc = 0.011: below the first guess, found by halving
    drive(s, [](double t) { return t >= 0.011; });
    EXPECT_EQ(s.state(), SearchState::kBracketed);
    EXPECT_LT(s.theta_lo(), 0.011);
    EXPECT_GE(s.theta_hi(), 0.011);
  }
  {
    ThresholdSearch s(ss);  // Θc = 3: above, found by doubling
    drive(s, [](double t) { return t >= 3.0; });
    EXPECT_EQ(s.state(), SearchState::kBracketed);
    EXPECT_LT(s.theta_lo(), 3.0);
    EXPECT_GE(s.theta_hi(), 3.0);
  }
  {
    ThresholdSearch s(ss);  // always mobile: stops at theta_min
    drive(s, [](double) { return true; });
    EXPECT_EQ(s.state(), SearchState::kBelowRange);
    EXPECT_EQ(s.theta_lo(), 0.0);
    EXPECT_GE(s.theta_hi(), ss.theta_min);
    EXPECT_LT(s.theta_hi() / ss.expand, ss.theta_min);
  }
  {
    ThresholdSearch s(ss);  // never mobile: stops at theta_max
    drive(s, [](double) { return false; });
    EXPECT_EQ(s.state(), SearchState::kAboveRange);
    EXPECT_LE(s.theta_lo(), ss.theta_max);
    EXPECT_GT(s.theta_lo() * ss.expand, ss.theta_max);
  }
}

TEST(ThresholdSearch, MajorityOfANoisyEnsembleFindsTheMedianThreshold) {
  // Each member is mobile with probability P(Θ) = logistic((Θ − 0.1)/0.004): the majority
  // of 101 members switches sharply at 0.1, so the bracket must hold 0.1 (a tie of
  // P = 0.5 sits exactly there).
  Rng rng(5);
  SearchSettings ss;
  ss.tol = 0.03;
  ThresholdSearch s(ss);
  drive(s, [&](double t) {
    const double p = 1.0 / (1.0 + std::exp(-(t - 0.1) / 0.004));
    int moving = 0;
    for (int m = 0; m < 101; ++m) moving += rng.uniform() < p;
    return 2 * moving >= 101;
  });
  EXPECT_LT(s.theta_lo(), 0.1 * 1.01);
  EXPECT_GT(s.theta_hi(), 0.1 / 1.01);
}

TEST(ThresholdSearch, FitLevelsAddSpacedLevelsOnBothSides) {
  SearchSettings ss;
  ss.tol = 0.1;
  ss.fit_levels = 3;
  ThresholdSearch s(ss);
  std::vector<double> all;
  drive(s, [&](double t) {
    all.push_back(t);
    return t >= 0.2;
  });
  const double r = 1.0 + 2.0 * ss.tol;
  for (int k = 1; k <= 3; ++k) {
    auto has = [&](double t) {
      for (double a : all)
        if (std::abs(a / t - 1.0) < 1e-12) return true;
      return false;
    };
    EXPECT_TRUE(has(s.theta_lo() * std::pow(r, -k))) << k;
    EXPECT_TRUE(has(s.theta_hi() * std::pow(r, k))) << k;
  }
  EXPECT_LE(s.theta_hi() / s.theta_lo() - 1.0, ss.tol);  // the extra levels do not move the bracket
}

TEST(ThresholdSearch, ValidationNamesTheKey) {
  SearchSettings ss;
  ss.theta_lo = 0.6;
  const auto e = validate(ss);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].find("study.theta_lo = 0.6"), std::string::npos) << e[0];
  ss = {};
  ss.tol = 0;
  ASSERT_FALSE(validate(ss).empty());
  EXPECT_NE(validate(ss)[0].find("study.tol = 0: must be in [0.001, 1]"), std::string::npos);
}
