// Throughput of the engine on named scenes: particle-steps per second of full steps,
// and the cost of the parts (neighbor-list build, local packing fraction).
//   build/sedonset_bench --benchmark_filter=Step
// Scenes are beds settled from the presets' conditions, so the numbers describe the
// state a study spends its time in.
#include <benchmark/benchmark.h>

#include <hwy/highway.h>

#include <cmath>
#include <vector>

#include "io/presets.hpp"
#include "io/run_plan.hpp"

using namespace sedonset;

namespace {

/// A 3D S-1 bed (quadratic drag, e_n = 0.9) of n grains at Θ, run for `warm` t0 first.
Engine<3> s1_bed(long n, double theta, bool fluid, double warm) {
  PlanResult p = plan_from_text(find_preset("S-1")->toml, "S-1",
                                {"system.n=" + std::to_string(n), "fluid.theta=" + std::to_string(theta),
                                 std::string("fluid.enabled=") + (fluid ? "true" : "false")});
  Engine<3> e = build_engine<3>(*p.plan);
  while (e.time() < warm) e.step();
  return e;
}

void BM_Step(benchmark::State& state) {
  const long n = state.range(0);
  const bool fluid = state.range(1) != 0;
  Engine<3> e = s1_bed(n, 0.1, fluid, 20.0);
  for (auto _ : state) e.step();
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(static_cast<double>(n) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Step)
    ->Args({400, 1})
    ->Args({4000, 1})
    ->Args({400, 0})
    ->Args({4000, 0})
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(3.0);

/// Args: N, and 1 for both lists (the fluid with local φ), 0 for the contact list alone.
void BM_NeighborBuild(benchmark::State& state) {
  Engine<3> e = s1_bed(state.range(0), 0.1, true, 20.0);
  Grains<3> g = e.grains();
  const double probe_cut = state.range(1) != 0 ? probe_reach(e.params().d_large, false) : 0.0;
  NeighborLists<3> nl(e.params().d_large, probe_cut, e.params().skin);
  for (auto _ : state) nl.build(g, e.box());
  state.counters["grains_per_s"] = benchmark::Counter(
      static_cast<double>(g.size()) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_NeighborBuild)
    ->Args({400, 1})
    ->Args({4000, 1})
    ->Args({400, 0})
    ->Args({4000, 0})
    ->Unit(benchmark::kMicrosecond);

void BM_LocalPacking(benchmark::State& state) {
  Engine<3> e = s1_bed(state.range(0), 0.1, true, 20.0);
  Grains<3> g = e.grains();
  NeighborLists<3> nl(e.params().d_large, probe_reach(e.params().d_large, false), e.params().skin);
  nl.build(g, e.box());
  if (state.range(1)) {  // spatially sorted
    g.reorder(nl.cell_order());
    nl.build(g, e.box());
  }
  PackingScratch scratch;
  const PhiKernel kernel = state.range(2) ? PhiKernel::kScalar : PhiKernel::kVector;
  for (auto _ : state) local_packing(g, nl, e.params().d_large, false, scratch, 1, PhiMode::kLocal, kernel);
  state.counters["grains_per_s"] = benchmark::Counter(
      static_cast<double>(g.size()) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["probe_pairs_per_grain"] = static_cast<double>(nl.probe().pairs()) / static_cast<double>(g.size());
}
// Args: N, spatially sorted, scalar reference (1) or vector kernel (0).
BENCHMARK(BM_LocalPacking)
    ->Args({400, 0, 0})
    ->Args({400, 0, 1})
    ->Args({4000, 1, 0})
    ->Args({4000, 1, 1})
    ->Unit(benchmark::kMicrosecond);

/// This machine's memory bandwidth for the roofline of docs/PERFORMANCE.md: a STREAM
/// triad a = b + s c over three arrays of `bytes` in total (L1, L2, L3 and DRAM sizes).
void BM_Triad(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0)) / (3 * sizeof(double));
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  for (auto _ : state) {
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + 0.5 * c[i];
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * 3 * n * sizeof(double)));
}
BENCHMARK(BM_Triad)->Arg(24 << 10)->Arg(512 << 10)->Arg(16 << 20)->Arg(384 << 20)->Unit(benchmark::kMicrosecond);

/// The root-and-division floor of the roofline: 1/sqrt(x) over an L1-resident array,
/// one lane at a time (arg 0; a compiler barrier per element keeps it scalar) or on whole
/// vectors of the build's static Highway target (arg 1).
void BM_RootDivide(benchmark::State& state) {
  namespace hn = hwy::HWY_NAMESPACE;
  constexpr std::size_t n = 1024;
  std::vector<double> a(n), b(n);
  for (std::size_t i = 0; i < n; ++i) b[i] = 1.0 + static_cast<double>(i);
  const hn::ScalableTag<double> d;
  for (auto _ : state) {
    if (state.range(0) == 0) {
      for (std::size_t i = 0; i < n; ++i) {
        a[i] = 1.0 / std::sqrt(b[i]);
        asm volatile("" ::: "memory");
      }
    } else {
      for (std::size_t i = 0; i < n; i += hn::Lanes(d))
        hn::StoreU(hn::Div(hn::Set(d, 1.0), hn::Sqrt(hn::LoadU(d, b.data() + i))), d, a.data() + i);
    }
    benchmark::DoNotOptimize(a.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));  // roots (and divisions)
}
BENCHMARK(BM_RootDivide)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
