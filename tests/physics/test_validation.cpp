// Validation tier (minutes, opt-in: ctest -L validation): statistical statements about
// ensembles of runs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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
                                   "fluid.phi_skip=0", "run.seed=" + std::to_string(s)});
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

namespace {

/// docs/VALIDATION.md §a, the row "base" at `re_star` (S-1-quick, 5 members, tol 0.1,
/// every scheduled φ refresh made): the threshold study is re-run with `extra` settings
/// and its Θc must lie inside the bracket the document records (the same seeds give the
/// same verdicts, so on the same code it is equal; the bracket is the resolution of the
/// study, the tolerance a legitimate change may use).
void expect_inside_the_recorded_base_row(const std::string& re_star, const std::vector<std::string>& extra) {
  std::ifstream doc(std::string(SEDONSET_SOURCE_DIR) + "/docs/VALIDATION.md");
  ASSERT_TRUE(doc) << "docs/VALIDATION.md";
  const std::string head = "| base | " + re_star + " |";
  std::string line, row;
  while (std::getline(doc, line))
    if (line.rfind(head, 0) == 0) {
      row = line;
      break;
    }
  ASSERT_FALSE(row.empty()) << "VALIDATION.md has no row '" << head << " …'";
  double tc = 0, lo = 0, hi = 0;
  ASSERT_EQ(std::sscanf(row.c_str() + head.size(), " %lf | [%lf, %lf]", &tc, &lo, &hi), 3) << row;
  const auto dir = testkit::temp_dir("validation_row_" + re_star);
  std::vector<std::string> args = {"threshold", "S-1-quick", "--re-star", re_star};
  for (const auto& kv : extra) args.insert(args.end(), {"--set", kv});
  args.insert(args.end(), {"--out", (dir / "t").string(), "--quiet", "--no-plot"});
  const auto r = testkit::cli(args);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = read_csv_table(dir / "t" / "threshold.csv");
  ASSERT_EQ(rows.size(), 1u);
  const double got = std::stod(rows[0].at("theta_c"));
  EXPECT_GE(got, lo) << "recorded " << tc;
  EXPECT_LE(got, hi) << "recorded " << tc;
}

}  // namespace

TEST(Validation, HighReStarPlateauRowOfValidationMd) {
  // Re-run as recorded, with fluid.phi_skip = 0: at Re* = 190 the runs near Θc keep
  // moving, where a five-member verdict flips one step on any change of the last bits
  // (the skip's 10-member check is VALIDATION.md "fluid.phi_skip").
  expect_inside_the_recorded_base_row("190", {"fluid.phi_skip=0"});
}

TEST(Validation, LowReStarRowOfValidationMdHoldsWithThePhiSkip) {
  // The default fluid.phi_skip = 0.01 against the row recorded with every refresh made,
  // at Re* = 0.3, where beds near Θc creep and the skip acts most (the search costs 2.3×
  // less with it). Measured on 2026-12-22: δ = 0.001, 0.01 and 0.1 give the recorded
  // bracket, δ = 0.3 one step lower (so this test fails for a skip 30× too lax).
  expect_inside_the_recorded_base_row("0.3", {});
}
