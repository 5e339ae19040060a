// `sedonset bench`: settle a configured bed, then time whole steps (docs/PERFORMANCE.md).
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>

#include "command.hpp"
#include "core/probe_simd.hpp"
#include "io/run_plan.hpp"
#include "run/run.hpp"

namespace sedonset {

namespace {

struct BenchArgs {
  std::string config;
  std::vector<std::string> set;
  double settle = 50.0;  // t0 run before timing
  double seconds = 5.0;  // wall time timed
  int repeats = 3;
  int threads = 1;
  bool scalar_phi = false;  // the scalar probe pass instead of the vector one (A/B)
};

/// Settles the configured bed, then times whole steps: the number users compare.
template <int D>
int bench_dim(const RunPlan& plan, const BenchArgs& a, std::ostream& out) {
  RunPlan p = plan;
  if (a.scalar_phi) p.engine.fluid.phi_kernel = PhiKernel::kScalar;
  Engine<D> e = build_engine<D>(p, a.threads);
  while (e.time() < a.settle) e.step();
  std::vector<double> rates;
  const long steps0 = e.steps(), builds0 = e.lists().builds();
  const long scheduled0 = e.phi_refreshes() + e.phi_skips(), refreshed0 = e.phi_grains_refreshed();
  for (int r = 0; r < a.repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const long s0 = e.steps();
    double wall = 0.0;
    do {
      for (int k = 0; k < 100; ++k) e.step();
      wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    } while (wall < a.seconds);
    rates.push_back(static_cast<double>(plan.n) * static_cast<double>(e.steps() - s0) / wall);
  }
  std::sort(rates.begin(), rates.end());
  // How often the timed steps rebuilt the lists: a bed that still creeps rebuilds, and a
  // rebuild costs about as much as tens of steps (docs/PERFORMANCE.md).
  const double steps_per_build =
      static_cast<double>(e.steps() - steps0) / static_cast<double>(std::max(1L, e.lists().builds() - builds0));
  // The share of the scheduled φ work done: grains refreshed over grains × scheduled
  // refreshes (1 without fluid.phi_skip; below 1 where refreshes or grains are skipped).
  const long scheduled = e.phi_refreshes() + e.phi_skips() - scheduled0;
  const double phi_work = scheduled == 0 ? 0.0
                                         : static_cast<double>(e.phi_grains_refreshed() - refreshed0) /
                                               (static_cast<double>(scheduled) * static_cast<double>(plan.n));
  nlohmann::ordered_json j{
      {"n", plan.n},
      {"dim", plan.dim},
      {"median_particle_steps_per_second", rates[rates.size() / 2]},
      {"particle_steps_per_second", rates},
      {"seconds_each", a.seconds},
      {"threads", a.threads},
      {"settle", a.settle},
      {"phi_kernel", a.scalar_phi ? std::string("scalar") : fmt::format("vector ({})", probe_simd_target())},
      {"steps_per_list_build", steps_per_build},
      {"contact_pairs_per_grain", static_cast<double>(e.lists().contact().pairs()) / static_cast<double>(plan.n)},
      {"phi_work_fraction", phi_work}};
  out << j.dump() << "\n";
  return 0;
}

}  // namespace

Command bench_command() {
  auto ba = std::make_shared<BenchArgs>();
  return {"bench", "settle a bed, then time whole steps (median particle-steps/s, JSON)",
          [ba](CLI::App& c) {
            c.add_option("config", ba->config, "TOML file or preset name")->required();
            c.add_option("--set", ba->set, "override a key: section.key=value (repeatable)")->allow_extra_args(false);
            c.add_option("--settle", ba->settle, "time to run before timing, t0")->check(CLI::NonNegativeNumber);
            c.add_option("--seconds", ba->seconds, "wall seconds per repetition")->check(CLI::PositiveNumber);
            c.add_option("--repeats", ba->repeats, "repetitions (the median is reported)")->check(CLI::Range(1, 100));
            c.add_option("--threads", ba->threads, "OpenMP threads")->check(CLI::Range(1, 1024));
            c.add_flag("--scalar-phi", ba->scalar_phi,
                       "run the scalar probe pass instead of the vector one (same bits; for A/B timing)");
          },
          [ba](std::ostream& out, std::ostream& err) {
            const std::optional<RunPlan> plan = load_plan(ba->config, ba->set, err);
            if (!plan) return 2;
            return plan->dim == 2 ? bench_dim<2>(*plan, *ba, out) : bench_dim<3>(*plan, *ba, out);
          }};
}

}  // namespace sedonset
