// One run and its configuration: run, config, params, preset, keys, bench.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>

#include "command.hpp"
#include "core/probe_simd.hpp"
#include "io/config.hpp"
#include "io/presets.hpp"
#include "io/run_plan.hpp"
#include "run/run.hpp"

namespace sedonset {

namespace {

struct RunArgs {
  std::string config;
  std::vector<std::string> set;
  std::string out;
  std::int64_t seed = -1;
  bool quiet = false;
  bool force = false;
  bool resume = false;
  double stop_at = HUGE_VAL;
  int threads = 1;
};

int cmd_run(const RunArgs& a, std::ostream& out, std::ostream& err) {
  std::vector<std::string> overrides = a.set;
  if (a.seed >= 0) overrides.push_back(fmt::format("run.seed={}", a.seed));
  std::string stem;
  const std::optional<RunPlan> plan = load_plan(a.config, overrides, err, &stem);
  if (!plan) return 2;
  const std::filesystem::path dir = a.out.empty() ? std::filesystem::path("runs") / stem : std::filesystem::path(a.out);
  const bool resumable = a.resume && std::filesystem::exists(dir / kCheckpointFile);
  if (std::filesystem::exists(dir / "summary.json") && !a.force && !resumable) {
    err << fmt::format(
        "sedonset: {} already holds a finished run; choose another --out or pass --force to overwrite it\n",
        dir.string());
    return 2;
  }
  RunOptions opt;
  opt.out_dir = dir;
  opt.progress = !a.quiet && isatty(STDERR_FILENO);
  opt.interrupt = &g_interrupted;
  opt.threads = a.threads;
  opt.resume = a.resume ? RunOptions::Resume::kRequired : RunOptions::Resume::kNever;
  opt.stop_at = a.stop_at;
  InterruptScope scope;
  RunOutcome o;
  try {
    o = execute_run(*plan, opt, err);
  } catch (const std::exception& e) {
    err << "sedonset: " << e.what() << "\n";
    return 2;
  }
  if (o.onset) {
    const OnsetResult& ramp = o.onset->ramp;
    if (!ramp.message.empty()) err << "sedonset: " << ramp.message << "\n";
    if (!a.quiet) {
      out << fmt::format("{}: {}", dir.string(), to_string(ramp.status));
      if (ramp.status == OnsetStatus::kMobilised)
        out << fmt::format(" at Θ_f = {:.5g}, t_m = {}", ramp.theta_f,
                           std::isfinite(ramp.t_m) ? fmt::format("{:.4g}", ramp.t_m) : "–");
      else if (!ramp.levels.empty())
        out << fmt::format(" up to Θ = {:.5g}", ramp.levels.back().theta);
      out << fmt::format(", {} levels, t = {:.6g}, {:.3g} particle-steps/s of ramp\n", ramp.levels.size(), ramp.t_end,
                         o.onset->wall_seconds > 0 ? static_cast<double>(plan->n) *
                                                         static_cast<double>(o.onset->steps) / o.onset->wall_seconds
                                                   : 0.0);
    }
    return o.exit_code;
  }
  const CessationResult& r = o.result;
  if (!r.message.empty()) err << "sedonset: " << r.message << "\n";
  if (!a.quiet) {
    out << fmt::format("{}: {} ", dir.string(), to_string(r.status));
    if (r.status == RunStatus::kStopped)
      out << fmt::format("at t = {:.6g}", r.t_stop);
    else
      out << fmt::format("at t = {:.6g}", r.t_end);
    out << fmt::format(
        ", q* = {:.4g}, phi_bulk = {:.3f}, {:.3g} particle-steps/s\n", r.q_star, r.bed.phi_bulk,
        r.wall_seconds > 0 ? static_cast<double>(plan->n * static_cast<std::size_t>(r.steps)) / r.wall_seconds : 0.0);
  }
  return o.exit_code;
}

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
  nlohmann::ordered_json j{
      {"n", plan.n},
      {"dim", plan.dim},
      {"median_particle_steps_per_second", rates[rates.size() / 2]},
      {"particle_steps_per_second", rates},
      {"seconds_each", a.seconds},
      {"threads", a.threads},
      {"settle", a.settle},
      {"phi_kernel", a.scalar_phi ? std::string("scalar") : fmt::format("vector ({})", probe_simd_target())},
      {"contact_pairs_per_grain", static_cast<double>(e.lists().contact().pairs()) / static_cast<double>(plan.n)}};
  out << j.dump() << "\n";
  return 0;
}

struct ParamsArgs {
  int dim = 3;
  double theta = 0, re_star = 0, density_ratio = 3.0, lift = 0.0;
  std::string drag = "quadratic", convention = "study";
  bool json = false;
};

int cmd_params(const ParamsArgs& a, std::ostream& out) {
  FluidInputs in;
  in.theta = a.theta;
  in.re_star = a.re_star;
  in.drag = a.drag == "linear" ? Drag::kLinear : Drag::kQuadratic;
  in.density_ratio = a.density_ratio;
  in.lift = a.lift;
  in.convention = a.convention == "stokes" ? ReStarConvention::kStokes : ReStarConvention::kStudy;
  const FluidCoefficients c = derive_coefficients(in);
  const FluidProfile prof{a.dim == 2 ? 0.5 : 0.42, 0.70, 5.0};
  const double u_top = c.v0 * (a.dim == 2 ? prof.f2(0.0) : prof.f3(0.0));
  if (a.json) {
    nlohmann::ordered_json j{{"dim", a.dim},
                             {"theta", a.theta},
                             {"re_star", a.re_star},
                             {"drag", a.drag},
                             {"density_ratio", a.density_ratio},
                             {"lift", a.lift},
                             {"re_star_convention", a.convention}};
    for (const NamedValue& nv : named_values(c)) j[nv.name] = nv.value;
    j["u_clear"] = u_top;
    out << j.dump(2) << "\n";
    return 0;
  }
  out << fmt::format("Θ = {:g}, Re* = {:g} ({} convention), {} drag, s = {:g}, λ = {:g}\n", a.theta, a.re_star,
                     a.convention, a.drag, a.density_ratio, a.lift);
  auto row = [&](const char* k, double v, const std::string& what) {
    out << fmt::format("  {:<15} {:<14.6g} {}\n", k, v, what);
  };
  for (const NamedValue& nv : named_values(c)) row(nv.name, nv.value, nv.meaning);
  row("u_clear", u_top, fmt::format("fluid velocity where φ = 0, v0 f(0) ({}D profile), sqrt(g'D)", a.dim));
  return 0;
}

}  // namespace

std::vector<Command> run_commands() {
  auto ra = std::make_shared<RunArgs>();
  auto ca = std::make_shared<RunArgs>();
  auto pa = std::make_shared<ParamsArgs>();
  auto ba = std::make_shared<BenchArgs>();
  auto preset = std::make_shared<std::pair<std::string, bool>>();  // name, --list
  return {
      {"run", "run one simulation: cessation (mobile → static), or an onset ramp with run.protocol = \"onset\"",
       [ra](CLI::App& c) {
         c.add_option("config", ra->config, "TOML file or preset name (e.g. S-1-quick)")->required();
         c.add_option("--set", ra->set, "override a key: section.key=value (repeatable)")
             ->allow_extra_args(false);  // one key=value per --set, so the config may follow
         c.add_option("--out", ra->out, "output folder (default runs/NAME)");
         c.add_option("--seed", ra->seed, "random seed (overrides run.seed)")->check(CLI::NonNegativeNumber);
         c.add_flag("--quiet", ra->quiet, "no progress line and no summary line");
         c.add_flag("--force", ra->force, "overwrite a finished run in --out");
         c.add_flag("--resume", ra->resume, "continue from --out's checkpoint.ckpt (starts afresh when there is none)");
         c.add_option("--stop-at", ra->stop_at,
                      "stop at this simulated time (t0) as on SIGTERM, writing a checkpoint for --resume")
             ->check(CLI::NonNegativeNumber);
         c.add_option("--threads", ra->threads, "OpenMP threads for this run (same results for any number)")
             ->check(CLI::Range(1, 1024));
       },
       [ra](std::ostream& out, std::ostream& err) { return cmd_run(*ra, out, err); }},
      {"params", "print the fluid coefficients and time scales of (Θ, Re*)",
       [pa](CLI::App& c) {
         c.add_option("--dim", pa->dim, "2 or 3")->check(CLI::IsMember({2, 3}));
         c.add_option("--theta", pa->theta, "Shields number Θ > 0")->required()->check(CLI::PositiveNumber);
         c.add_option("--re-star", pa->re_star, "shear Reynolds number Re* > 0")
             ->required()
             ->check(CLI::PositiveNumber);
         c.add_option("--drag", pa->drag, "linear or quadratic")->check(CLI::IsMember({"linear", "quadratic"}));
         c.add_option("--density-ratio", pa->density_ratio, "s = ρ_g/ρ_f > 1")->check(CLI::Range(1.0 + 1e-12, 1e6));
         c.add_option("--lift", pa->lift, "λ = F_l/F_d ≥ 0")->check(CLI::Range(0.0, 100.0));
         c.add_option("--convention", pa->convention, "Re* convention: study or stokes")
             ->check(CLI::IsMember({"study", "stokes"}));
         c.add_flag("--json", pa->json, "print JSON");
       },
       [pa](std::ostream& out, std::ostream&) { return cmd_params(*pa, out); }},
      {"preset", "print a preset's TOML, or list the presets",
       [preset](CLI::App& c) {
         c.add_option("name", preset->first, "preset name");
         c.add_flag("--list", preset->second, "list the presets");
       },
       [preset](std::ostream& out, std::ostream& err) {
         if (preset->second || preset->first.empty()) {
           for (const Preset& p : presets()) out << p.name << "\n";
           return 0;
         }
         if (const Preset* p = find_preset(preset->first)) {
           out << p->toml;
           return 0;
         }
         err << fmt::format("sedonset: no preset named {} (`sedonset preset --list` lists them)\n", preset->first);
         return 2;
       }},
      {"bench", "settle a bed, then time whole steps (median particle-steps/s, JSON)",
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
       }},
      {"config", "validate a config and print it resolved (defaults, derived values), without running",
       [ca](CLI::App& c) {
         c.add_option("config", ca->config, "TOML file or preset name")->required();
         c.add_option("--set", ca->set, "override a key: section.key=value (repeatable)")->allow_extra_args(false);
       },
       [ca](std::ostream& out, std::ostream& err) {
         const std::optional<RunPlan> plan = load_plan(ca->config, ca->set, err);
         if (!plan) return 2;
         out << resolved_toml(*plan);
         return 0;
       }},
      {"keys", "print the configuration reference (Markdown)", [](CLI::App&) {},
       [](std::ostream& out, std::ostream&) {
         out << schema_markdown();
         return 0;
       }},
  };
}

}  // namespace sedonset
