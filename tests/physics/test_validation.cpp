// Validation tier (minutes, opt-in: ctest -L validation): statistical statements about
// ensembles of runs.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "core/rng.hpp"
#include "helpers.hpp"
#include "io/presets.hpp"
#include "io/run_output.hpp"
#include "io/run_plan.hpp"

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
