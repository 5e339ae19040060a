// threshold.csv's arrest hazard (study/threshold_hazard.hpp): from the levels of a search
// it fits the law of analysis/arrest_hazard.hpp to the members of the levels near Θc
// only (blown-up ones left out, stopped ones arrests at t_s, moving ones censored at
// t_end), gives Θc(T) at the cap and at each observation time as theta_at_time does,
// says why when there is no fit, and its CSV cells match its header.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "study/threshold_hazard.hpp"

using namespace sedonset;

namespace {

double level_theta(std::size_t l) { return 0.17 + 0.01 * static_cast<double>(l); }

// Levels Θ = 0.17 … 0.29 (13 levels), 40 members each, arrest times from the Weibull law
// S = exp(−(λ t)^k), λ = exp(A + b Θ), censored at the cap; every fifth member blew up.
std::vector<std::vector<MemberResult>> draw(double cap) {
  Rng rng(7);
  std::vector<std::vector<MemberResult>> levels;
  for (std::size_t l = 0; l < 13; ++l) {
    const double theta = level_theta(l);
    const double lambda = std::exp(13.8 - 80.0 * theta);
    std::vector<MemberResult> ms;
    for (int m = 0; m < 40; ++m) {
      MemberResult r;
      r.key.member = m;
      const double t = std::pow(-std::log(1.0 - rng.uniform()), 1.0 / 1.5) / lambda;
      if (m % 5 == 4) {
        r.record.status = "failed", r.record.t_end = 0.5 * t;
      } else if (t < cap) {
        r.record.status = "stopped", r.record.t_stop = t, r.record.t_end = t;
      } else {
        r.record.status = "moving", r.record.t_end = cap;
      }
      ms.push_back(r);
    }
    levels.push_back(ms);
  }
  return levels;
}

int cells(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), ',')); }

}  // namespace

TEST(ThresholdHazard, FitsTheLevelsNearThetaCAndGivesThetaCAtEachTime) {
  const double cap = 500.0, theta_c = 0.23;
  const auto members = draw(cap);
  std::vector<HazardLevel> levels;
  for (std::size_t l = 0; l < members.size(); ++l) levels.push_back({level_theta(l), &members[l]});
  HazardSettings s;
  s.range = 0.1;  // Θ within [0.23/1.1, 0.23 · 1.1] = [0.209, 0.253]: 0.21 … 0.25
  s.times = {200.0, 2000.0};
  const ThresholdHazard h = threshold_hazard(levels, theta_c, cap, 120.0, s);
  ASSERT_TRUE(h.fit.ok) << h.fit.why;
  EXPECT_EQ(h.fit.levels, 5);
  EXPECT_EQ(h.fit.members, 5 * 32);  // the blown-up members are not observations
  // The same fit by hand from those members.
  std::vector<ArrestObservation> obs;
  for (std::size_t l = 4; l <= 8; ++l)
    for (const MemberResult& m : members[l]) {
      if (m.record.status == "stopped") obs.push_back({level_theta(l), m.record.t_stop, true});
      if (m.record.status == "moving") obs.push_back({level_theta(l), m.record.t_end, false});
    }
  const ArrestHazardFit f = fit_arrest_hazard(obs, 0.0);
  EXPECT_EQ(h.fit.b, f.b);
  EXPECT_EQ(h.fit.k, f.k);
  EXPECT_NEAR(h.fit.b, -80.0, 4.0 * h.fit.se_b);  // and it is the law's
  EXPECT_EQ(h.at_cap.theta, theta_at_time(f, cap).theta);
  ASSERT_EQ(h.at.size(), 2u);
  EXPECT_EQ(h.at[1].theta, theta_at_time(f, 2000.0).theta);
  EXPECT_LT(h.at[0].theta, h.at_cap.theta);  // a longer look, a higher Θc: b < 0
  EXPECT_GT(h.at[1].theta, h.at_cap.theta);
  // The law's own Θc(500): (λ 500)^1.5 = ln 2 → Θ = (13.8 + ln 500 − ln(ln 2)/1.5)/80.
  const double exact = (13.8 + std::log(500.0) - std::log(std::log(2.0)) / 1.5) / 80.0;
  EXPECT_NEAR(h.at_cap.theta, exact, 4.0 * h.at_cap.se);
  EXPECT_EQ(h.state(), h.fit.rejected ? "rejected" : "fitted");
  // The printed line marks the times beyond the runs' length as extrapolated.
  const std::string line = hazard_line("", 3.0, h, s.times);
  EXPECT_NE(line.find("Θc(200 t0) = "), std::string::npos) << line;
  EXPECT_EQ(line.find("Θc(200 t0) = " + fmt::format("{:.4g}", h.at[0].theta) + " ± " +
                      fmt::format("{:.2g}", h.at[0].se) + " (extrapolated)"),
            std::string::npos)
      << line;
  EXPECT_NE(line.find(fmt::format("Θc(2000 t0) = {:.4g} ± {:.2g} (extrapolated)", h.at[1].theta, h.at[1].se)),
            std::string::npos)
      << line;
  const std::string header = hazard_csv_header(s.times), row = hazard_csv_cells(h);
  EXPECT_NE(header.find(",theta_c_at_200t0,theta_c_at_200t0_err,theta_c_at_2000t0,"), std::string::npos) << header;
  EXPECT_EQ(cells(row), cells(header));
  EXPECT_EQ(row.rfind(",120,", 20), std::string(",500").size());  // t_cap, then t_cap_advective
}

TEST(ThresholdHazard, SaysWhyWhenThereIsNoFit) {
  // One level only near Θc (range 0.01): too few arrests; no Θc anywhere (censored study):
  // nothing near Θc. The cells stay as many as the header's, the reason without commas.
  const auto members = draw(500.0);
  std::vector<HazardLevel> levels;
  for (std::size_t l = 0; l < members.size(); ++l) levels.push_back({level_theta(l), &members[l]});
  HazardSettings s;
  s.range = 0.01;
  s.times = {1000.0};
  const ThresholdHazard one = threshold_hazard(levels, 0.23, 500.0, NAN, s);
  EXPECT_FALSE(one.fit.ok);
  EXPECT_NE(one.state().find("too few arrests"), std::string::npos) << one.state();
  EXPECT_TRUE(std::isnan(one.at[0].theta));
  const std::string row = hazard_csv_cells(one);
  EXPECT_EQ(cells(row), cells(hazard_csv_header(s.times)));
  EXPECT_NE(row.find("too few arrests to fit a rate (fewer than 5; or all on one level)"), std::string::npos) << row;
  const ThresholdHazard none = threshold_hazard(levels, 0.0, NAN, NAN, s);
  EXPECT_EQ(none.state(), "no finished member near Θc");
}
