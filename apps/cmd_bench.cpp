// `sedonset bench`: settle a configured bed, then time whole steps (docs/PERFORMANCE.md).
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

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
  bool scalar_phi = false;       // the scalar probe pass instead of the vector one (A/B)
  bool scalar_contacts = false;  // the scalar contact pass, never the vector one (A/B)
  bool vector_contacts = false;  // the vector contact pass, never the scalar one (A/B)
  bool slot_sums = false;        // the partner sums through the slots on one thread too (A/B)
  std::string ab;                // "phi", "contacts" or "sums": two forms, interleaved
};

/// `--ab KERNEL`: the vector and the scalar form of one kernel on the same bed, timed in
/// alternated stretches of 100 steps inside one process, so that the drift of a shared
/// machine between minutes falls on both alike. Both engines run the same bits (the
/// kernels are tested bit for bit), so they stay on the same trajectory. For `sums` the
/// "vector" engine adds the partner sums straight on and the "scalar" one goes through
/// the slots (PartnerSums::kSlots).
template <int D>
int bench_ab(const RunPlan& plan, const BenchArgs& a, std::ostream& out) {
  RunPlan pv = plan, ps = plan;
  for (RunPlan* p : {&pv, &ps}) {  // a pinned contact pass, for both (not with --ab contacts)
    if (a.scalar_contacts) p->engine.contact_kernel = ContactKernel::kScalar;
    if (a.vector_contacts) p->engine.contact_kernel = ContactKernel::kVector;
  }
  if (a.ab == "phi") {
    ps.engine.fluid.phi_kernel = PhiKernel::kScalar;
  } else if (a.ab == "sums") {
    ps.engine.partner_sums = PartnerSums::kSlots;
  } else {
    pv.engine.contact_kernel = ContactKernel::kVector;
    ps.engine.contact_kernel = ContactKernel::kScalar;
  }
  Engine<D> ev = build_engine<D>(pv, a.threads), es = build_engine<D>(ps, a.threads);
  while (ev.time() < a.settle) ev.step(), es.step();
  using clock = std::chrono::steady_clock;
  const auto stretch = [](Engine<D>& e) {
    const auto t0 = clock::now();
    for (int k = 0; k < 100; ++k) e.step();
    return std::chrono::duration<double>(clock::now() - t0).count();
  };
  std::vector<double> ratios;
  double wall_v = 0.0, wall_s = 0.0;
  long steps = 0;
  const auto start = clock::now();
  while (std::chrono::duration<double>(clock::now() - start).count() < a.seconds * a.repeats) {
    const bool vector_first = ratios.size() % 2 == 0;  // neither always runs first
    const double tv1 = vector_first ? stretch(ev) : 0.0;
    const double ts = stretch(es);
    const double tv = vector_first ? tv1 : stretch(ev);
    wall_v += tv, wall_s += ts, steps += 100;
    ratios.push_back(ts / tv);
  }
  std::sort(ratios.begin(), ratios.end());
  const double n = static_cast<double>(plan.n);
  nlohmann::ordered_json j{{"n", plan.n},
                           {"dim", plan.dim},
                           {"ab", a.ab},
                           {"vector_particle_steps_per_second", n * static_cast<double>(steps) / wall_v},
                           {"scalar_particle_steps_per_second", n * static_cast<double>(steps) / wall_s},
                           {"median_speedup", ratios[ratios.size() / 2]},
                           {"speedup_quartiles", {ratios[ratios.size() / 4], ratios[3 * ratios.size() / 4]}},
                           {"stretches", ratios.size()},
                           {"threads", a.threads},
                           {"settle", a.settle},
                           {"target", probe_simd_target()}};
  out << j.dump() << "\n";
  return 0;
}

/// Which contact pass the timed steps ran: "scalar", "vector (TARGET)", or for the timed
/// choice the share of evaluations each took since the choice's counts were `before`.
template <int D>
std::string contact_kernel_name(const Engine<D>& e, const EngineParams& p, std::array<long, 2> before) {
  const std::string vec = fmt::format("vector ({})", probe_simd_target());
  if (p.friction == Friction::kAsperity || p.contact_kernel == ContactKernel::kScalar) return "scalar";
  const bool cs = p.friction == Friction::kCundallStrack;
  if (p.contact_kernel == ContactKernel::kVector) return cs ? vec + ", branch-free" : vec;
  // The timed choice's two: the scalar loop and the vector pass, or for Cundall–Strack the
  // vector pass with its touching test as a branch and without.
  const KernelChoice& c = e.contact_choice();
  const long first = c.runs(0) - before[0], second = c.runs(1) - before[1];
  const double all = static_cast<double>(std::max(1L, first + second));
  return fmt::format("auto: {} in {:.0f} % of evaluations, {} in {:.0f} %", cs ? vec + ", branch-free" : vec,
                     100.0 * static_cast<double>(second) / all, cs ? "with the branch" : "scalar",
                     100.0 * static_cast<double>(first) / all);
}

/// Settles the configured bed, then times whole steps: the number users compare.
template <int D>
int bench_dim(const RunPlan& plan, const BenchArgs& a, std::ostream& out) {
  RunPlan p = plan;
  if (a.scalar_phi) p.engine.fluid.phi_kernel = PhiKernel::kScalar;
  if (a.scalar_contacts) p.engine.contact_kernel = ContactKernel::kScalar;
  if (a.vector_contacts) p.engine.contact_kernel = ContactKernel::kVector;
  if (a.slot_sums) p.engine.partner_sums = PartnerSums::kSlots;
  Engine<D> e = build_engine<D>(p, a.threads);
  while (e.time() < a.settle) e.step();
  std::vector<double> rates;
  const long steps0 = e.steps(), builds0 = e.lists().builds(), takes0 = e.near_rows().takes();
  const long scheduled0 = e.phi_refreshes() + e.phi_skips(), refreshed0 = e.phi_grains_refreshed();
  const std::array<long, 2> choice0{e.contact_choice().runs(0), e.contact_choice().runs(1)};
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
  // How often the near rows were taken again (run.near_skin; each take costs about two
  // contact passes over the whole list).
  const double steps_per_take =
      static_cast<double>(e.steps() - steps0) / static_cast<double>(std::max(1L, e.near_rows().takes() - takes0));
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
      {"contact_kernel", contact_kernel_name(e, p.engine, choice0)},
      // The engine's rule (Engine::prepare_partner_sums), restated here rather than
      // asked of the engine: an accessor for it changed how GCC laid out the force pass
      // (docs/PERFORMANCE.md, "Tried and not kept").
      {"partner_sums", p.engine.friction != Friction::kAsperity && e.threads_in_use() == 1 &&
                               p.engine.partner_sums == PartnerSums::kAuto
                           ? "added on"
                           : "slots"},
      {"steps_per_list_build", steps_per_build},
      {"contact_pairs_per_grain", static_cast<double>(e.lists().contact().pairs()) / static_cast<double>(plan.n)},
      {"steps_per_near_take", steps_per_take},
      {"near_pairs_per_grain",
       static_cast<double>(e.near_rows().whole() ? e.lists().contact().pairs() : e.near_rows().list().pairs()) /
           static_cast<double>(plan.n)},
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
            auto* scalar = c.add_flag("--scalar-contacts", ba->scalar_contacts,
                                      "run the scalar contact pass, never the vector one (same bits; for A/B timing)");
            c.add_flag("--vector-contacts", ba->vector_contacts,
                       "run the vector contact pass, never the scalar one (Cundall-Strack: its branch-free form; "
                       "same bits; for A/B timing)")
                ->excludes(scalar);
            c.add_flag("--slot-sums", ba->slot_sums,
                       "form the contact pass's partner sums through the slots on one thread too, as on several "
                       "(same bits; for A/B timing)");
            c.add_option("--ab", ba->ab,
                         "time two forms of one kernel, alternated every 100 steps in one process: phi and contacts "
                         "vector against scalar, sums added straight on against through the slots (speed-up = "
                         "scalar or slot time / vector or straight time; phi and sums keep a pinned contact pass)")
                ->check(CLI::IsMember({"phi", "contacts", "sums"}))
                ->excludes("--scalar-phi")
                ->excludes("--slot-sums");
          },
          [ba](std::ostream& out, std::ostream& err) {
            const std::optional<RunPlan> plan = load_plan(ba->config, ba->set, err);
            if (!plan) return 2;
            if (!ba->ab.empty()) {
              // Both engines would run the same code: the A/B would time nothing.
              const EngineParams& e = plan->engine;
              if (ba->ab == "contacts" && (ba->scalar_contacts || ba->vector_contacts)) {
                err << "error: --ab contacts runs both contact passes itself: "
                    << (ba->scalar_contacts ? "--scalar-contacts" : "--vector-contacts") << " excludes it\n";
                return 2;
              }
              if (ba->ab == "contacts" && e.friction == Friction::kAsperity) {
                err << "error: --ab contacts: the vector contact pass serves round grains only, and this config "
                       "has contact.friction = \"asperity\"\n";
                return 2;
              }
              if (ba->ab == "sums" && (e.friction == Friction::kAsperity || ba->threads != 1)) {
                err << "error: --ab sums: the partner sums are added straight on only by the contact pass of round "
                       "grains on one thread, and this run has "
                    << (ba->threads != 1 ? fmt::format("--threads {}", ba->threads)
                                         : std::string("contact.friction = \"asperity\""))
                    << "\n";
                return 2;
              }
              if (ba->ab == "phi" && (!e.fluid.enabled || e.fluid.still || e.fluid.lambda != 0.0 ||
                                      e.fluid.phi_mode == PhiMode::kLayer || e.fluid.phi_mode == PhiMode::kCentres)) {
                err << "error: --ab phi: the vector probe pass serves fluid.phi = \"local\" or \"others\" with the "
                       "fluid on and fluid.lift = 0 only, and this config is not that\n";
                return 2;
              }
              return plan->dim == 2 ? bench_ab<2>(*plan, *ba, out) : bench_ab<3>(*plan, *ba, out);
            }
            return plan->dim == 2 ? bench_dim<2>(*plan, *ba, out) : bench_dim<3>(*plan, *ba, out);
          }};
}

}  // namespace sedonset
