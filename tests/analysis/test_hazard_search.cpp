// The hazard-guided search (analysis/hazard_search.hpp) on beds whose stopping times are
// drawn from a known law: λ(Θ) = exp(A + bΘ), Weibull of shape k, censored at a cap that
// falls with Θ as the quick presets' 100 D/v0 does. The true Θc(T) at T = cap(Θc) is then
// known, and the search must end at its target width with an interval that covers it as
// often as a 68 % interval should; while no hazard can be fitted it must choose exactly
// the levels of ThresholdSearch, and the levels it chooses must not depend on the order
// in which a step's levels were reported.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "analysis/hazard_search.hpp"
#include "core/rng.hpp"

using namespace sedonset;

namespace {

constexpr double kA = 13.8, kB = -80.0, kK = 1.5;  // e-fold per 0.0125 in Θ, λ(0.23) ≈ 0.01/t0
constexpr int kMembers = 10;

double cap_of(double theta) { return 500.0 * std::sqrt(0.23 / theta); }

/// The true Θc(T = cap(Θc)): the root of A + bΘ + ln cap(Θ) = ln(ln 2)/k.
double true_theta_c() {
  double t = 0.23;
  for (int i = 0; i < 100; ++i) t = (std::log(std::log(2.0)) / kK - std::log(cap_of(t)) - kA) / kB;
  return t;
}

struct Outcome {
  std::vector<double> levels;
  std::vector<std::string> choices;  ///< why each level was chosen (last_choice)
  double cost = 0.0;                 ///< Σ min(t_s, cap) over every member, t0
};

/// Runs a search to its end: each level's members draw their arrest from the law (one
/// stream per seed and level, so a level's draws depend on its Θ's rank only).
Outcome drive(HazardSearch& s, std::uint64_t seed, bool swap_first_pair = false) {
  Outcome o;
  for (int step = 0; step < 100 && !s.done(); ++step) {
    std::vector<double> next = s.next();
    if (next.empty()) break;
    if (swap_first_pair && next.size() == 2) std::swap(next[0], next[1]);
    for (double theta : next) {
      Rng rng(seed * 1000003ULL + static_cast<std::uint64_t>(std::llround(theta * 1e6)));
      const double lambda = std::exp(kA + kB * theta), cap = cap_of(theta);
      std::vector<ArrestObservation> obs;
      int moving = 0;
      for (int m = 0; m < kMembers; ++m) {
        const double t = std::pow(-std::log(1.0 - rng.uniform()), 1.0 / kK) / lambda;
        obs.push_back(t < cap ? ArrestObservation{theta, t, true} : ArrestObservation{theta, cap, false});
        moving += t < cap ? 0 : 1;
        o.cost += std::min(t, cap);
      }
      o.levels.push_back(theta);
      o.choices.push_back(s.last_choice());
      s.report(theta, 2 * moving >= kMembers, obs);
    }
  }
  return o;
}

HazardSearchSettings settings(double tol) {
  HazardSearchSettings h;
  h.search.theta_lo = 0.05, h.search.theta_hi = 0.5, h.search.tol = tol;
  h.members = kMembers;
  h.max_levels = 30;
  return h;
}

}  // namespace

TEST(HazardSearch, EndsAtItsTargetWithAnIntervalThatCoversTheTruth) {
  const double truth = true_theta_c();
  ASSERT_NEAR(truth, 0.25265, 5e-5);  // (λ cap)^k = ln 2 at the law's own numbers, by hand
  // 20 drawn studies: each ends "fitted" with 2σ/Θc ≤ tol, and |Θ̂ − Θc|/σ ≤ 1 in about
  // 68 % of them (binomial σ of the fraction over 20: 0.10; accepted 0.40–0.95), never
  // beyond 3.5 σ.
  int inside = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    HazardSearch s(settings(0.04), cap_of);
    drive(s, seed);
    ASSERT_TRUE(s.done());
    ASSERT_EQ(s.end(), HazardEnd::kTarget) << "seed " << seed << ": " << to_string(s.end());
    EXPECT_LE(2.0 * s.theta_c_err() / s.theta_c(), 0.04);
    EXPECT_NEAR(s.time(), cap_of(s.theta_c()), 1e-6 * s.time());  // T is the cap at Θc(T)
    const double z = (s.theta_c() - truth) / s.theta_c_err();
    EXPECT_LT(std::abs(z), 3.5) << "seed " << seed;
    inside += std::abs(z) <= 1.0 ? 1 : 0;
  }
  EXPECT_GE(inside, 8);
  EXPECT_LE(inside, 19);
}

TEST(HazardSearch, WithoutAFitItChoosesTheBisectionsLevels) {
  // Every member stops within the settling delay, so no hazard can be fitted: fed the
  // same verdicts, the search proposes ThresholdSearch's levels step for step and ends
  // with its bracket.
  HazardSearchSettings h = settings(0.1);
  h.delay = 1e9;
  HazardSearch s(h, cap_of);
  ThresholdSearch b(h.search);
  int steps = 0;
  for (; steps < 100 && !b.done(); ++steps) {
    const std::vector<double> nb = b.next(), ns = s.next();
    ASSERT_EQ(nb, ns) << "step " << steps;
    for (double theta : nb) {
      const bool mobile = theta > 0.25265;
      b.report(theta, mobile);
      s.report(theta, mobile, {{theta, 1.0, true}, {theta, 2.0, true}});
    }
  }
  EXPECT_GE(steps, 5);
  EXPECT_TRUE(s.next().empty());
  EXPECT_TRUE(s.done());
  EXPECT_EQ(s.end(), HazardEnd::kBisection);
  EXPECT_EQ(s.state(), SearchState::kBracketed);
  EXPECT_EQ(s.theta_lo(), b.theta_lo());
  EXPECT_EQ(s.theta_hi(), b.theta_hi());
  EXPECT_DOUBLE_EQ(s.theta_c(), b.theta_c());
  EXPECT_FALSE(s.usable());
  EXPECT_FALSE(s.fit().ok);
}

TEST(HazardSearch, LevelsDoNotDependOnTheOrderOfReports) {
  HazardSearch a(settings(0.04), cap_of), b(settings(0.04), cap_of);
  const Outcome oa = drive(a, 3), ob = drive(b, 3, true);
  EXPECT_EQ(oa.levels.size(), ob.levels.size());
  ASSERT_GE(oa.levels.size(), 3u);
  // The first pair comes back in swapped order; every level after it is the same.
  for (std::size_t i = 2; i < std::min(oa.levels.size(), ob.levels.size()); ++i) EXPECT_EQ(oa.levels[i], ob.levels[i]);
  EXPECT_EQ(a.theta_c(), b.theta_c());
  EXPECT_EQ(a.theta_c_err(), b.theta_c_err());
}

TEST(HazardSearch, DesignedLevelsLieInTheFitsRangeOrAmongTheCandidates) {
  HazardSearchSettings h = settings(0.03);
  HazardSearch s(h, cap_of);
  const Outcome o = drive(s, 5);
  ASSERT_EQ(s.end(), HazardEnd::kTarget);
  // After the bisection's first levels, each level is within a factor 1 + range of Θc,
  // and no level is used twice (a repeated Θ would repeat the same seeds' runs).
  for (std::size_t i = 0; i < o.levels.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) EXPECT_GT(std::abs(o.levels[i] / o.levels[j] - 1.0), 1e-3);
  EXPECT_LT(std::abs(std::log(o.levels.back() / s.theta_c())), std::log(1.5) + 1e-9);
  // The designed levels lie where the law's beds arrest by their cap with a chance of
  // 0.1–0.9, [0.243, 0.268], give or take the fit's error (σ ≈ 0.004–0.007 at the first
  // usable fits): none outside [0.23, 0.28].
  int designed_levels = 0;
  for (std::size_t i = 0; i < o.levels.size(); ++i) {
    if (o.choices[i] != "design") continue;
    ++designed_levels;
    EXPECT_GT(o.levels[i], 0.23);
    EXPECT_LT(o.levels[i], 0.28);
  }
  EXPECT_GE(designed_levels, 1);

  // With a list of candidates (a replay of recorded levels) it chooses only from it, and
  // says "unconverged" when the list runs out before the target.
  h.candidates = {0.245, 0.25, 0.255, 0.26, 0.265};  // inside the law's window p = 0.1–0.9: [0.243, 0.268]
  h.search.tol = 1e-3;
  HazardSearch c(h, cap_of);
  const Outcome oc = drive(c, 5);
  EXPECT_EQ(c.end(), HazardEnd::kLimit);
  int designed = 0;
  for (double t : oc.levels)
    for (double k : h.candidates) designed += t == k ? 1 : 0;
  EXPECT_GE(designed, 1);
  for (double t : oc.levels) {
    const bool bisection_grid = std::abs(std::log(t / 0.05) / std::log(10.0) * 4096.0 -
                                         std::round(std::log(t / 0.05) / std::log(10.0) * 4096.0)) < 1e-6;
    const bool candidate = std::find(h.candidates.begin(), h.candidates.end(), t) != h.candidates.end();
    EXPECT_TRUE(bisection_grid || candidate) << t;
  }
}
