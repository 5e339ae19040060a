#include "cli.hpp"

#include <fmt/format.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "io/config.hpp"
#include "io/files.hpp"
#include "io/presets.hpp"
#include "io/run_output.hpp"
#include "io/run_plan.hpp"

namespace sedonset {

namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) { g_interrupted.store(true); }

/// A config argument is a file, or the name of a built-in preset.
bool read_config_source(const std::string& arg, std::string& text, std::string& stem, std::ostream& err) {
  if (std::filesystem::is_regular_file(arg)) {
    text = read_file(arg);
    stem = std::filesystem::path(arg).stem().string();
    return true;
  }
  if (const Preset* p = find_preset(arg)) {
    text = p->toml;
    stem = p->name;
    return true;
  }
  err << fmt::format("sedonset: {}: no such file, and not a preset (`sedonset preset --list` lists them)\n", arg);
  return false;
}

void print_errors(const std::string& source, const std::vector<std::string>& errors, std::ostream& err) {
  err << fmt::format("sedonset: {} error{} in {}:\n", errors.size(), errors.size() == 1 ? "" : "s", source);
  for (const auto& e : errors) err << "  " << e << "\n";
}

/// Reads a config file or preset, applies overrides, validates and plans; prints every
/// error and returns nothing when the input is bad.
std::optional<RunPlan> load_plan(const std::string& source, const std::vector<std::string>& overrides,
                                 std::ostream& err, std::string* stem_out = nullptr) {
  std::string text, stem;
  if (!read_config_source(source, text, stem, err)) return std::nullopt;
  PlanResult pr = plan_from_text(text, source, overrides);
  if (!pr.plan) {
    print_errors(source, pr.errors, err);
    return std::nullopt;
  }
  if (stem_out) *stem_out = stem;
  return std::move(pr.plan);
}

struct RunArgs {
  std::string config;
  std::vector<std::string> set;
  std::string out;
  std::int64_t seed = -1;
  bool quiet = false;
  bool force = false;
  int threads = 1;
};

int cmd_run(const RunArgs& a, std::ostream& out, std::ostream& err) {
  std::vector<std::string> overrides = a.set;
  if (a.seed >= 0) overrides.push_back(fmt::format("run.seed={}", a.seed));
  std::string stem;
  const std::optional<RunPlan> plan = load_plan(a.config, overrides, err, &stem);
  if (!plan) return 2;
  const std::filesystem::path dir = a.out.empty() ? std::filesystem::path("runs") / stem : std::filesystem::path(a.out);
  if (std::filesystem::exists(dir / "summary.json") && !a.force) {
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
  g_interrupted.store(false);
  auto old = std::signal(SIGINT, on_sigint);
  RunOutcome o;
  try {
    o = execute_run(*plan, opt, err);
  } catch (const std::exception& e) {
    std::signal(SIGINT, old);
    err << "sedonset: " << e.what() << "\n";
    return 2;
  }
  std::signal(SIGINT, old);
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
};

/// Settles the configured bed, then times whole steps: the number users compare.
template <int D>
int bench_dim(const RunPlan& plan, const BenchArgs& a, std::ostream& out) {
  Engine<D> e = build_engine<D>(plan, a.threads);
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

int cli_main(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"sedonset: discrete-element simulations of the threshold of sediment motion"};
  app.require_subcommand(1);

  RunArgs ra;
  auto* run = app.add_subcommand("run", "run one cessation (mobile → static) simulation");
  run->add_option("config", ra.config, "TOML file or preset name (e.g. S-1-quick)")->required();
  run->add_option("--set", ra.set, "override a key: section.key=value (repeatable)")
      ->allow_extra_args(false);  // one key=value per --set, so the config may follow
  run->add_option("--out", ra.out, "output folder (default runs/NAME)");
  run->add_option("--seed", ra.seed, "random seed (overrides run.seed)")->check(CLI::NonNegativeNumber);
  run->add_flag("--quiet", ra.quiet, "no progress line and no summary line");
  run->add_flag("--force", ra.force, "overwrite a finished run in --out");
  run->add_option("--threads", ra.threads, "OpenMP threads for this run (same results for any number)")
      ->check(CLI::Range(1, 1024));

  ParamsArgs pa;
  auto* params = app.add_subcommand("params", "print the fluid coefficients and time scales of (Θ, Re*)");
  params->add_option("--dim", pa.dim, "2 or 3")->check(CLI::IsMember({2, 3}));
  params->add_option("--theta", pa.theta, "Shields number Θ > 0")->required()->check(CLI::PositiveNumber);
  params->add_option("--re-star", pa.re_star, "shear Reynolds number Re* > 0")->required()->check(CLI::PositiveNumber);
  params->add_option("--drag", pa.drag, "linear or quadratic")->check(CLI::IsMember({"linear", "quadratic"}));
  params->add_option("--density-ratio", pa.density_ratio, "s = ρ_g/ρ_f > 1")->check(CLI::Range(1.0 + 1e-12, 1e6));
  params->add_option("--lift", pa.lift, "λ = F_l/F_d ≥ 0")->check(CLI::Range(0.0, 100.0));
  params->add_option("--convention", pa.convention, "Re* convention: study or stokes")
      ->check(CLI::IsMember({"study", "stokes"}));
  params->add_flag("--json", pa.json, "print JSON");

  std::string preset_name;
  bool preset_list = false;
  auto* preset = app.add_subcommand("preset", "print a preset's TOML, or list the presets");
  preset->add_option("name", preset_name, "preset name");
  preset->add_flag("--list", preset_list, "list the presets");

  BenchArgs ba;
  auto* bench = app.add_subcommand("bench", "settle a bed, then time whole steps (median particle-steps/s, JSON)");
  bench->add_option("config", ba.config, "TOML file or preset name")->required();
  bench->add_option("--set", ba.set, "override a key: section.key=value (repeatable)")->allow_extra_args(false);
  bench->add_option("--settle", ba.settle, "time to run before timing, t0")->check(CLI::NonNegativeNumber);
  bench->add_option("--seconds", ba.seconds, "wall seconds per repetition")->check(CLI::PositiveNumber);
  bench->add_option("--repeats", ba.repeats, "repetitions (the median is reported)")->check(CLI::Range(1, 100));
  bench->add_option("--threads", ba.threads, "OpenMP threads")->check(CLI::Range(1, 1024));

  RunArgs ca;
  auto* config = app.add_subcommand(
      "config", "validate a config and print it resolved (defaults, derived values), without running");
  config->add_option("config", ca.config, "TOML file or preset name")->required();
  config->add_option("--set", ca.set, "override a key: section.key=value (repeatable)")->allow_extra_args(false);

  auto* keys = app.add_subcommand("keys", "print the configuration reference (Markdown)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e, out, err);  // --help
    err << "sedonset: " << e.what() << "\n";
    err << "run `sedonset --help` for usage\n";
    return 2;
  }

  try {
    if (run->parsed()) return cmd_run(ra, out, err);
    if (params->parsed()) return cmd_params(pa, out);
    if (bench->parsed()) {
      const std::optional<RunPlan> plan = load_plan(ba.config, ba.set, err);
      if (!plan) return 2;
      return plan->dim == 2 ? bench_dim<2>(*plan, ba, out) : bench_dim<3>(*plan, ba, out);
    }
    if (config->parsed()) {
      const std::optional<RunPlan> plan = load_plan(ca.config, ca.set, err);
      if (!plan) return 2;
      out << resolved_toml(*plan);
      return 0;
    }
    if (keys->parsed()) {
      out << schema_markdown();
      return 0;
    }
    if (preset->parsed()) {
      if (preset_list || preset_name.empty()) {
        for (const Preset& p : presets()) out << p.name << "\n";
        return 0;
      }
      if (const Preset* p = find_preset(preset_name)) {
        out << p->toml;
        return 0;
      }
      err << fmt::format("sedonset: no preset named {} (`sedonset preset --list` lists them)\n", preset_name);
      return 2;
    }
  } catch (const std::exception& e) {
    err << "sedonset: " << e.what() << "\n";
    return 2;
  }
  return 2;
}

}  // namespace sedonset
