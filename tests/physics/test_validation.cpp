// Validation tier (minutes, opt-in: ctest -L validation): statistical statements about
// ensembles of runs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/rng.hpp"
#include "helpers.hpp"
#include "io/files.hpp"
#include "io/presets.hpp"
#include "io/run_plan.hpp"
#include "run/run.hpp"

using namespace sedonset;

namespace {
struct Stats {
  double mean, se;
};
Stats ensemble_flux(int interval, int members) {
  std::vector<double> q;
  for (int s = 1; s <= members; ++s) {
    PlanResult p = plan_from_text(find_preset("S-1-quick")->toml, "S-1-quick",
                                  {"fluid.theta=0.3", "run.t_max=100", "fluid.phi_interval=" + std::to_string(interval),
                                   "run.seed=" + std::to_string(s)});
    std::ostringstream log;
    RunOptions opt;
    opt.out_dir = testkit::temp_dir("val_k" + std::to_string(interval) + "_s" + std::to_string(s));
    q.push_back(execute_run(*p.plan, opt, log).result.q_star);
  }
  double m = 0, v = 0;
  for (double x : q) m += x;
  m /= members;
  for (double x : q) v += (x - m) * (x - m);
  v /= (members - 1);
  return {m, std::sqrt(v / members)};
}
}  // namespace

TEST(Validation, MeanFluxDoesNotDependOnThePhiRefreshInterval) {
  // S-1-quick at Θ = 0.3 (a moving bed): the flux averaged over the last 10 % of the run,
  // 8 seeds each, with φ refreshed every step and every 5 steps. The difference of the
  // means must lie within 3 combined standard errors.
  const Stats a = ensemble_flux(1, 8), b = ensemble_flux(5, 8);
  const double se = std::sqrt(a.se * a.se + b.se * b.se);
  EXPECT_LT(std::abs(a.mean - b.mean), 3.0 * se) << a.mean << " ± " << a.se << " vs " << b.mean << " ± " << b.se;
  EXPECT_LT(se / a.mean, 0.05);  // the comparison has teeth: errors of a few per cent
}

TEST(Validation, HighReStarPlateauRowOfValidationMd) {
  // docs/VALIDATION.md §a, row "base" at Re* = 190 (S-1-quick, 5 members, tol 0.1): the
  // threshold study is re-run and its Θc must lie inside the bracket the document
  // records (the same seeds give the same verdicts, so on the same code it is equal; the
  // bracket is the resolution of the study, the tolerance a legitimate change may use).
  std::ifstream doc(std::string(SEDONSET_SOURCE_DIR) + "/docs/VALIDATION.md");
  ASSERT_TRUE(doc) << "docs/VALIDATION.md";
  std::string line, row;
  while (std::getline(doc, line))
    if (line.rfind("| base | 190 |", 0) == 0) {
      row = line;
      break;
    }
  ASSERT_FALSE(row.empty()) << "VALIDATION.md has no row '| base | 190 | …'";
  double tc = 0, lo = 0, hi = 0;
  ASSERT_EQ(std::sscanf(row.c_str(), "| base | 190 | %lf | [%lf, %lf]", &tc, &lo, &hi), 3) << row;
  const auto dir = testkit::temp_dir("validation_row");
  const auto r = testkit::cli(
      {"threshold", "S-1-quick", "--re-star", "190", "--out", (dir / "t").string(), "--quiet", "--no-plot"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = read_csv_table(dir / "t" / "threshold.csv");
  ASSERT_EQ(rows.size(), 1u);
  const double got = std::stod(rows[0].at("theta_c"));
  EXPECT_GE(got, lo) << "recorded " << tc;
  EXPECT_LE(got, hi) << "recorded " << tc;
}
