// How a fluid-off bed's step rate follows its settling, and how the scalar contact pass
// recovers after the vector one ran (the measurements behind core/kernel_choice.hpp's
// warm-up; docs/PERFORMANCE.md). The bed is `sedonset bench S-1 --set fluid.flow=still
// --set fluid.drag=linear --set fluid.theta=0.1 --set fluid.re_star=10 --set system.n=N`.
//
//   build/sedonset_settling settle N UNTIL EVERY   # every EVERY t0 up to UNTIL: rate,
//       kinetic energy per grain, fastest grain, share of listed pairs that change
//       touching state in one step, steps per list build (scalar contact pass)
//   build/sedonset_settling warm N SETTLE STEPS    # settle on the scalar pass, then µs
//       per step in chunks of 500: scalar, after STEPS steps of the vector pass
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "io/presets.hpp"
#include "io/run_plan.hpp"

using namespace sedonset;

namespace {

Engine<3> bed(long n) {
  PlanResult p = plan_from_text(find_preset("S-1")->toml, "S-1",
                                {"system.n=" + std::to_string(n), "fluid.flow=still", "fluid.drag=linear",
                                 "fluid.theta=0.1", "fluid.re_star=10"});
  p.plan->engine.contact_kernel = ContactKernel::kScalar;
  return build_engine<3>(*p.plan);
}

/// Whether each listed contact pair touches now.
std::vector<char> touching(const Engine<3>& e) {
  const Grains<3>& g = e.grains();
  const PairList& l = e.lists().contact();
  std::vector<char> t(l.pairs());
  for (std::size_t i = 0; i + 1 < l.start.size(); ++i)
    for (std::uint32_t q = l.start[i]; q < l.start[i + 1]; ++q) {
      const std::uint32_t j = l.j[q];
      const double dij = 0.5 * (g.diameter[i] + g.diameter[j]);
      t[q] = norm2(g.x[i] - (g.x[j] + e.lists().shift(l.image[q]))) < dij * dij;
    }
  return t;
}

/// Mean wall time per step of `steps` steps, µs.
double us_per_step(Engine<3>& e, long steps) {
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) e.step();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / static_cast<double>(steps) *
         1e6;
}

int settle(long n, double until, double every) {
  Engine<3> e = bed(n);
  for (double next = every; next <= until + 1e-9; next += every) {
    const long s0 = e.steps(), b0 = e.lists().builds();
    const auto t0 = std::chrono::steady_clock::now();
    while (e.time() < next) e.step();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const long steps = e.steps() - s0, builds = e.lists().builds() - b0;
    const std::vector<char> a = touching(e);
    e.step();
    const std::vector<char> b = touching(e);
    long flips = 0;
    if (a.size() == b.size())
      for (std::size_t q = 0; q < a.size(); ++q) flips += a[q] != b[q];
    const Grains<3>& g = e.grains();
    double ke = 0.0, v2max = 0.0;
    for (std::size_t i = 0; i < g.size(); ++i) {
      ke += 0.5 * g.mass[i] * norm2(g.v[i]);
      v2max = std::max(v2max, norm2(g.v[i]));
    }
    std::printf("t=%.0f rate=%.3e ke_per_grain=%.2e vmax=%.2e flips_per_pair_step=%.1e steps_per_build=%.0f\n",
                e.time(), static_cast<double>(n * steps) / wall, ke / static_cast<double>(n), std::sqrt(v2max),
                static_cast<double>(flips) / static_cast<double>(std::max<std::size_t>(1, b.size())),
                builds > 0 ? static_cast<double>(steps) / static_cast<double>(builds) : 0.0);
    std::fflush(stdout);
  }
  return 0;
}

int warm(long n, double settle_time, long vector_steps) {
  Engine<3> e = bed(n);
  while (e.time() < settle_time) e.step();
  std::printf("scalar, chunks of 500 steps (us/step):");
  for (int k = 0; k < 6; ++k) std::printf(" %.0f", us_per_step(e, 500));
  e.set_contact_kernel(ContactKernel::kVector);
  std::printf("\nvector, %ld steps: %.0f\n", vector_steps, us_per_step(e, vector_steps));
  e.set_contact_kernel(ContactKernel::kScalar);
  std::printf("scalar after it, chunks of 500 steps:");
  for (int k = 0; k < 12; ++k) std::printf(" %.0f", us_per_step(e, 500));
  std::printf("\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (argc == 5 && mode == "settle") return settle(std::stol(argv[2]), std::stod(argv[3]), std::stod(argv[4]));
  if (argc == 5 && mode == "warm") return warm(std::stol(argv[2]), std::stod(argv[3]), std::stol(argv[4]));
  std::fprintf(stderr, "usage: sedonset_settling settle N UNTIL EVERY | warm N SETTLE STEPS\n");
  return 2;
}
