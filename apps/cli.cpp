#include "cli.hpp"
#include "cmd_phi_layers.hpp"

#include <fmt/format.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "core/asperity.hpp"
#include "io/config.hpp"
#include "io/files.hpp"
#include "io/presets.hpp"
#include "run/run.hpp"
#include "io/run_plan.hpp"
#include "study/comparison_studies.hpp"
#include "study/executor.hpp"
#include "study/onset_study.hpp"
#include "study/plots.hpp"
#include "study/threshold_study.hpp"
#include "study/vary.hpp"

namespace sedonset {

namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) { g_interrupted.store(true); }

/// A config argument is a file, or the name of a built-in preset.
bool read_config_source(const std::string& arg, std::string& text, std::string& stem, std::ostream& err) {
  std::error_code ec;
  const auto status = std::filesystem::status(arg, ec);
  // Any readable file: a regular one, or a character device or pipe (/dev/null, <(…)).
  if (!ec && std::filesystem::exists(status) && !std::filesystem::is_directory(status)) {
    try {
      text = read_file(arg);
    } catch (const std::runtime_error& e) {
      err << fmt::format("sedonset: {}: {}\n", arg, e.what());
      return false;
    }
    stem = std::filesystem::path(arg).stem().string();
    if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
      err << fmt::format(
          "sedonset: {}: the config file is empty (it needs at least [fluid] theta and re_star; `sedonset preset "
          "S-1-quick` prints a complete one)\n",
          arg);
      return false;
    }
    return true;
  }
  if (std::filesystem::is_directory(status)) {
    err << fmt::format("sedonset: {}: is a folder, not a config file\n", arg);
    return false;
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

struct StudyArgs {
  std::string config;
  std::vector<std::string> set;
  std::vector<double> re_star, theta, mu;
  std::vector<std::string> materials;
  std::vector<std::string> vary;     // threshold: KEY=v1,v2,… (repeatable; the cartesian product)
  std::vector<double> sizes;         // onset: W or H values (default study.size_*)
  std::vector<std::string> beds;     // onset: prepared beds, one per member
  double theta_c = -1.0;             // onset: Θc of the Weibull excess (< 0: fitted)
  std::vector<double> lambdas;       // lift: λ values
  std::vector<double> restitutions;  // hysteresis: e_n values
  std::string reference;             // hysteresis: a second config (S-1 against S-3)
  int onset_members = 0;             // hysteresis: ramps per (e_n, Re*) (0: study.members)
  std::vector<double> onset_sizes;   // hysteresis: W or H of the onset beds (empty: the config's box)
  int members = 0;                   // 0: study.members
  double tol = 0;                    // 0: study.tol
  int fit_levels = -1;               // < 0: study.fit_levels
  int jobs = 0;                      // 0: every core (one per MPI rank under mpirun)
  std::string out;
  std::int64_t seed = -1;
  bool quiet = false, no_plot = false;
  long stop_after = -1;
};

/// Restores the previous SIGINT/SIGTERM handlers and shuts MPI down on every path out.
struct StudyScope {
  using Handler = void (*)(int);
  Handler old_int, old_term;
  StudyScope() : old_int(std::signal(SIGINT, on_sigint)), old_term(std::signal(SIGTERM, on_sigint)) {
    g_interrupted.store(false);
  }
  ~StudyScope() {
    std::signal(SIGINT, old_int);
    std::signal(SIGTERM, old_term);
  }
};

/// study.mobile_fraction and study.blowup: how a level's members vote.
VerdictRule verdict_rule(const Config& c) {
  return {c.real("study.mobile_fraction"), c.text("study.blowup") == "mobile"};
}

std::vector<double> default_re_stars(const Config& c) {
  const double lo = c.real("study.re_star_min"), hi = c.real("study.re_star_max");
  const auto n = c.integer("study.re_star_points");
  std::vector<double> out;
  for (std::int64_t k = 0; k < n; ++k) {
    const double v = n == 1 ? lo : lo * std::pow(hi / lo, static_cast<double>(k) / static_cast<double>(n - 1));
    out.push_back(std::stod(fmt::format("{:.2g}", v)));  // two digits: readable folder names
  }
  return out;
}

/// One friction setting of the plateau study (SPEC §8): Cundall–Strack at μ, or an
/// asperity material (n, a/d).
struct PlateauSetting {
  std::string label, friction;
  double mu = 0.0;
  int asperities = 0;
  double a_over_d = 0.0, mu_eff = 0.0;
  std::vector<std::string> overrides;
};

std::vector<PlateauSetting> plateau_settings(std::vector<double> mu, std::vector<std::string> materials, int dim,
                                             std::vector<std::string>& errors) {
  if (mu.empty() && materials.empty()) {
    mu = {1e-4, 1e-2, 0.1, 0.3, 1.0, 5.0};  // SPEC §9: μ from 1e-4 to 5
    if (dim == 2)                           // SPEC §9's asperity materials
      materials = {"2:0.1", "2:0.2",  "2:0.4", "3:0.2", "3:0.4", "3:0.5", "3:0.75",
                   "4:0.5", "4:0.75", "4:1",   "5:0.1", "5:0.4", "5:0.6"};
  }
  std::vector<PlateauSetting> out;
  for (double m : mu) {
    if (!(m >= 0.0 && m <= 100.0)) {
      errors.push_back(fmt::format("--mu {:g}: every μ must be in [0, 100]", m));
      continue;
    }
    PlateauSetting p;
    p.label = fmt::format("cs_mu{:g}", m);
    p.friction = "cundall-strack";
    p.mu = m;
    p.overrides = {"contact.friction=\"cundall-strack\"", fmt::format("contact.mu={:.17g}", m)};
    out.push_back(p);
  }
  for (const std::string& mat : materials) {
    const auto colon = mat.find(':');
    try {
      if (colon == std::string::npos) throw std::invalid_argument("expected N:A_OVER_D, e.g. 3:0.4");
      PlateauSetting p;
      p.asperities = std::stoi(mat.substr(0, colon));
      p.a_over_d = std::stod(mat.substr(colon + 1));
      if (dim != 2) throw std::invalid_argument("asperity clusters are 2D only (system.dim = 2)");
      p.mu_eff = mu_eff(p.asperities, p.a_over_d);
      p.label = fmt::format("asp_n{}_ad{:g}", p.asperities, p.a_over_d);
      p.friction = "asperity";
      p.overrides = {"contact.friction=\"asperity\"", fmt::format("grain.asperities={}", p.asperities),
                     fmt::format("grain.a_over_d={:.17g}", p.a_over_d)};
      out.push_back(p);
    } catch (const std::exception& e) {
      errors.push_back(fmt::format("--materials {}: {}", mat, e.what()));
    }
  }
  return out;
}

/// plateaus.csv: threshold.csv's rows joined with their friction settings.
void write_plateaus_csv(const std::filesystem::path& dir, const std::vector<PlateauSetting>& settings) {
  std::istringstream in(read_file(dir / "threshold.csv"));
  std::string line, csv = "group,friction,mu,asperities,a_over_d,mu_eff,re_star,theta_c,theta_lo,theta_hi,state,runs\n";
  std::getline(
      in, line);  // header:
                  // group,re_star,re_star_study,re_star_stokes,theta_c,theta_lo,theta_hi,state,members,levels,runs,...
  while (std::getline(in, line)) {
    std::vector<std::string> c;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) c.push_back(x);
    if (c.size() < 11) continue;
    for (const PlateauSetting& s : settings)
      if (s.label == c[0]) {
        const bool cs = s.friction == "cundall-strack";
        csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", s.label, s.friction,
                           cs ? fmt::format("{:g}", s.mu) : "", cs ? "" : std::to_string(s.asperities),
                           cs ? "" : fmt::format("{:g}", s.a_over_d), cs ? "" : fmt::format("{:.10g}", s.mu_eff), c[1],
                           c[4], c[5], c[6], c[7], c[10]);
      }
  }
  write_file_atomic(dir / "plateaus.csv", csv);
}

/// The onset study's own settings (sizes, beds, Θc) on top of the common ones.
int onset_study(const StudyArgs& a, const Config& c, Executor& ex, StudyInput in, std::ostream& out,
                std::ostream& err) {
  OnsetStudyOptions o;
  o.re_stars = a.re_star.empty() ? std::vector<double>{c.real("fluid.re_star")} : a.re_star;
  std::sort(o.re_stars.begin(), o.re_stars.end());
  o.re_stars.erase(std::unique(o.re_stars.begin(), o.re_stars.end()), o.re_stars.end());
  o.axis = c.text("study.size_axis") == "fill" ? SizeAxis::kFill : SizeAxis::kLength;
  o.members = static_cast<int>(c.integer("study.members"));
  o.base_seed = static_cast<std::uint64_t>(c.integer("run.seed"));
  o.bootstrap = static_cast<int>(c.integer("study.bootstrap"));
  if (a.theta_c >= 0) o.theta_c = a.theta_c;
  std::vector<std::string> errors;
  o.sizes = a.sizes;
  if (o.sizes.empty() && c.has("study.size_min")) {
    const double lo = c.real("study.size_min");
    const double hi = c.has("study.size_max") ? c.real("study.size_max") : lo;
    const auto n = c.integer("study.size_points");
    for (std::int64_t k = 0; k < n; ++k)
      o.sizes.push_back(std::stod(fmt::format(
          "{:.3g}", n == 1 ? lo : lo * std::pow(hi / lo, static_cast<double>(k) / static_cast<double>(n - 1)))));
  }
  std::sort(o.sizes.begin(), o.sizes.end());
  o.sizes.erase(std::unique(o.sizes.begin(), o.sizes.end()), o.sizes.end());
  for (double v : o.sizes)
    if (!(v >= 1.0 && v <= 1e5)) errors.push_back(fmt::format("--sizes {:g}: every size must be in [1, 1e5] D", v));
  for (double v : o.re_stars)
    if (!(v > 0.0 && v <= 1e7)) errors.push_back(fmt::format("--re-star {:g}: every Re* must be in (0, 1e7]", v));
  if (!a.beds.empty()) {
    if (o.sizes.size() > 1)
      errors.push_back(
          fmt::format("--bed: prepared beds have one size, but the study has {} (give --sizes once or "
                      "leave study.size_min out)",
                      o.sizes.size()));
    if (a.members > 0 && a.members != static_cast<int>(a.beds.size()))
      errors.push_back(
          fmt::format("--members {}: with --bed there is one member per bed ({} given)", a.members, a.beds.size()));
    o.members = static_cast<int>(a.beds.size());
    for (const std::string& b : a.beds) {
      if (!std::filesystem::is_regular_file(b))
        errors.push_back(fmt::format("--bed {}: no such file", b));
      else
        o.beds.push_back(std::filesystem::absolute(b).string());
    }
  }
  if (!errors.empty()) {
    print_errors(in.source, errors, err);
    return 2;
  }
  if (!a.quiet)
    err << fmt::format("sedonset onset: {} Re* value{} × {} size{}, {} ramps each, {} → {}\n", o.re_stars.size(),
                       o.re_stars.size() == 1 ? "" : "s", std::max<std::size_t>(1, o.sizes.size()),
                       o.sizes.size() > 1 ? "s" : "", o.members, ex.describe(), in.out.string());
  return run_onset(ex, in, o, &g_interrupted, out, err);
}

/// threshold and sweep: parse → validate → (MPI) executor → study.
int cmd_study(const std::string& kind, StudyArgs a, std::ostream& out, std::ostream& err) {
  StudyScope scope;
  int jobs = a.jobs;
  if (jobs <= 0) jobs = launched_under_mpi() ? 1 : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  ExecutorChoice ec;
  try {
    ec = make_executor(jobs, &g_interrupted);
  } catch (const std::exception& e) {
    err << "sedonset: " << e.what() << "\n";
    return 2;
  }
  struct MpiGuard {
    ExecutorChoice& ec;
    ~MpiGuard() {
      ec.executor.reset();  // tells the other ranks to stop
      finish_mpi();
    }
  } guard{ec};
  if (!ec.is_root) return 0;  // an MPI worker rank: it ran what rank 0 sent

  // The study decides the protocol, whatever the config says (an S-7 preset under
  // `threshold` runs cessation searches; hysteresis switches its onset part back).
  a.set.push_back(kind == "onset" ? "run.protocol=\"onset\"" : "run.protocol=\"cessation\"");
  if (a.members > 0) a.set.push_back(fmt::format("study.members={}", a.members));
  if (a.tol > 0) a.set.push_back(fmt::format("study.tol={:.17g}", a.tol));
  if (a.fit_levels >= 0) a.set.push_back(fmt::format("study.fit_levels={}", a.fit_levels));
  if (a.seed >= 0) a.set.push_back(fmt::format("run.seed={}", a.seed));
  std::string text, stem;
  if (!read_config_source(a.config, text, stem, err)) return 2;
  PlanResult pr = plan_from_text(text, a.config, a.set);
  if (!pr.plan) {
    print_errors(a.config, pr.errors, err);
    return 2;
  }
  const Config& c = pr.plan->config;
  std::vector<std::string> errors;
  for (double v : a.re_star)
    if (!(v > 0.0 && v <= 1e7)) errors.push_back(fmt::format("--re-star {:g}: every Re* must be in (0, 1e7]", v));
  for (double v : a.theta)
    if (!(v > 0.0 && v <= 100.0)) errors.push_back(fmt::format("--theta {:g}: every Θ must be in (0, 100]", v));
  SearchSettings ss;
  ss.theta_lo = c.real("study.theta_lo");
  ss.theta_hi = c.real("study.theta_hi");
  ss.theta_min = c.real("study.theta_min");
  ss.theta_max = c.real("study.theta_max");
  ss.tol = c.real("study.tol");
  ss.fit_levels = static_cast<int>(c.integer("study.fit_levels"));
  if (kind != "sweep" && kind != "onset")
    for (const std::string& e : validate(ss)) errors.push_back(e);
  if (kind == "sweep" && a.theta.empty()) errors.push_back("--theta: the sweep needs a list of Θ values");
  if (!errors.empty()) {
    print_errors(a.config, errors, err);
    return 2;
  }
  std::vector<double> re = !a.re_star.empty()   ? a.re_star
                           : kind == "plateaus" ? std::vector<double>{0.1, 100.0}
                           : kind == "onset"    ? std::vector<double>{c.real("fluid.re_star")}
                                                : default_re_stars(c);
  std::sort(re.begin(), re.end());
  re.erase(std::unique(re.begin(), re.end()), re.end());

  StudyInput in;
  in.config_text = text;
  in.source = a.config;
  in.overrides = a.set;
  in.out = a.out.empty() ? std::filesystem::path("runs") / (stem + "-" + kind) : std::filesystem::path(a.out);
  in.quiet = a.quiet;
  in.progress = !a.quiet && isatty(STDERR_FILENO);
  in.plot = !a.no_plot;
  in.stop_after = a.stop_after;
  if (!a.quiet && kind != "onset")
    err << fmt::format("sedonset {}: {} Re* value{}, {} members per level, {} → {}\n", kind, re.size(),
                       re.size() == 1 ? "" : "s", c.integer("study.members"), ec.executor->describe(), in.out.string());
  const auto base_seed = static_cast<std::uint64_t>(c.integer("run.seed"));
  if (kind == "onset") return onset_study(a, c, *ec.executor, in, out, err);
  if (kind == "threshold" || kind == "plateaus" || kind == "lift" || kind == "hysteresis") {
    ThresholdOptions o;
    o.members = static_cast<int>(c.integer("study.members"));
    o.verdict = verdict_rule(c);
    o.search = ss;
    o.base_seed = base_seed;
    if (kind == "plateaus") {
      // One search per (friction setting, Re*); SPEC §8's low and high Re* plateaus.
      std::vector<PlateauSetting> settings = plateau_settings(a.mu, a.materials, pr.plan->dim, errors);
      if (!errors.empty()) {
        print_errors(a.config, errors, err);
        return 2;
      }
      for (const PlateauSetting& st : settings)
        for (double r : re) {
          o.re_stars.push_back(r);
          o.labels.push_back(st.label);
          o.overrides.push_back(st.overrides);
        }
      in.plot = false;  // the plateau plot replaces the Shields plot
      const int rc = run_threshold(*ec.executor, in, o, &g_interrupted, out, err);
      if (rc != 0) return rc;
      write_plateaus_csv(in.out, settings);
      if (!a.no_plot && draw_plot("plateaus", in.out, "", err))
        out << fmt::format("plot: {}\n", (in.out / "plateaus.png").string());
      return 0;
    }
    if (kind == "lift") {
      std::vector<double> lambdas = a.lambdas.empty() ? std::vector<double>{0.0, 1.0, 2.0, 3.0} : a.lambdas;
      std::sort(lambdas.begin(), lambdas.end());
      lambdas.erase(std::unique(lambdas.begin(), lambdas.end()), lambdas.end());
      for (double l : lambdas)
        if (!(l >= 0.0 && l <= 100.0)) errors.push_back(fmt::format("--lambda {:g}: every λ must be in [0, 100]", l));
      if (lambdas.front() != 0.0) errors.push_back("--lambda: the list must hold 0, the reference of the fit of c");
      if (lambdas.size() < 2) errors.push_back("--lambda: at least one λ > 0 is needed");
      if (!errors.empty()) {
        print_errors(a.config, errors, err);
        return 2;
      }
      for (double l : lambdas)
        for (double r : re) {
          o.re_stars.push_back(r);
          o.labels.push_back(lift_label(l));
          o.overrides.push_back({fmt::format("fluid.lift={:.17g}", l)});
        }
      in.plot = false;
      const int rc = run_threshold(*ec.executor, in, o, &g_interrupted, out, err);
      if (rc != 0) return rc;
      write_lift(in.out, lambdas, static_cast<int>(c.integer("study.bootstrap")), base_seed + 11, !a.no_plot, out, err);
      return 0;
    }
    if (kind == "hysteresis") {
      HysteresisOptions h;
      h.re_stars = re;
      h.restitutions = a.restitutions.empty() ? std::vector<double>{0.1, 0.2, 0.5, 0.8, 0.9} : a.restitutions;
      for (double e : h.restitutions)
        if (!(e > 0.0 && e <= 1.0)) errors.push_back(fmt::format("--restitution {:g}: every e_n must be in (0, 1]", e));
      for (double v : a.onset_sizes)
        if (!(v >= 1.0 && v <= 1e5))
          errors.push_back(fmt::format("--onset-sizes {:g}: every size must be in [1, 1e5] D", v));
      h.threshold = o;
      h.onset_members = a.onset_members > 0 ? a.onset_members : o.members;
      h.onset_sizes = a.onset_sizes;
      std::sort(h.onset_sizes.begin(), h.onset_sizes.end());
      h.onset_sizes.erase(std::unique(h.onset_sizes.begin(), h.onset_sizes.end()), h.onset_sizes.end());
      h.axis = c.text("study.size_axis") == "fill" ? SizeAxis::kFill : SizeAxis::kLength;
      h.bootstrap = static_cast<int>(c.integer("study.bootstrap"));
      if (!a.reference.empty()) {
        StudyInput r = in;
        std::string rstem;
        if (!read_config_source(a.reference, r.config_text, rstem, err)) return 2;
        r.source = a.reference;
        PlanResult rp = plan_from_text(r.config_text, r.source, r.overrides);
        if (!rp.plan) {
          print_errors(a.reference, rp.errors, err);
          return 2;
        }
        h.reference = r;
      }
      if (!errors.empty()) {
        print_errors(a.config, errors, err);
        return 2;
      }
      return run_hysteresis(*ec.executor, in, h, &g_interrupted, out, err);
    }
    if (!a.vary.empty()) {
      // One search per (combination of the varied values, Re*), as groups of one study.
      const std::vector<VaryAxis> axes = parse_vary(a.vary, errors);
      if (errors.empty())
        for (const std::string& e : vary_errors(axes, text, a.config, a.set)) errors.push_back(e);
      if (!errors.empty()) {
        print_errors(a.config, errors, err);
        return 2;
      }
      for (const VaryAxis& ax : axes) o.columns.push_back(ax.key);
      for (const VaryGroup& g : vary_groups(axes))
        for (double r : re) {
          o.re_stars.push_back(r);
          o.labels.push_back(g.label);
          o.overrides.push_back(g.overrides);
          o.column_values.push_back(g.values);
        }
      return run_threshold(*ec.executor, in, o, &g_interrupted, out, err);
    }
    o.re_stars = re;
    return run_threshold(*ec.executor, in, o, &g_interrupted, out, err);
  }
  std::vector<double> th = a.theta;
  std::sort(th.begin(), th.end());
  th.erase(std::unique(th.begin(), th.end()), th.end());
  SweepOptions o{re, th, static_cast<int>(c.integer("study.members")), base_seed, verdict_rule(c)};
  return run_sweep(*ec.executor, in, o, &g_interrupted, out, err);
}

void add_study_options(CLI::App* cmd, StudyArgs& a, const std::string& kind) {
  const bool sweep = kind == "sweep", onset = kind == "onset";
  if (kind == "plateaus") {
    cmd->add_option("--mu", a.mu, "Cundall–Strack μ values, comma-separated (default 1e-4 … 5)")
        ->delimiter(',')
        ->allow_extra_args(false);
    cmd->add_option("--materials", a.materials,
                    "asperity materials N:A_OVER_D, comma-separated (2D; default SPEC §9's)")
        ->delimiter(',')
        ->allow_extra_args(false);
  }
  cmd->add_option("config", a.config, "TOML file or preset name (e.g. S-1-quick)")->required();
  cmd->add_option("--re-star", a.re_star,
                  onset ? "Re* values, comma-separated (default: fluid.re_star)"
                        : "Re* values, comma-separated (default: study.re_star_min … max)")
      ->delimiter(',')
      ->allow_extra_args(false);
  if (kind == "threshold")
    cmd->add_option("--vary", a.vary,
                    "KEY=v1,v2,…: one search per value and Re*, as groups of one study (repeatable: the cartesian "
                    "product); threshold.csv, levels.csv and runs.csv get a column per key, shields.png a curve per "
                    "group")
        ->allow_extra_args(false);
  if (kind == "lift")
    cmd->add_option("--lambda", a.lambdas, "lift/drag ratios λ, comma-separated, with 0 (default 0,1,2,3)")
        ->delimiter(',')
        ->allow_extra_args(false);
  if (kind == "hysteresis") {
    cmd->add_option("--restitution", a.restitutions, "e_n values, comma-separated (default 0.1,0.2,0.5,0.8,0.9)")
        ->delimiter(',')
        ->allow_extra_args(false);
    cmd->add_option("--reference", a.reference,
                    "a second config or preset searched and ramped at its own e_n (e.g. S-1-quick against S-3-quick)");
    cmd->add_option("--onset-members", a.onset_members, "onset ramps per (e_n, Re*) (default study.members)")
        ->check(CLI::Range(1, 10000));
    cmd->add_option("--onset-sizes,--onset-size", a.onset_sizes,
                    "sizes of the onset beds in D, comma-separated (W or fill height per study.size_axis; default "
                    "the config's box); two or more add the joint Weibull fit's Θc, the large-bed limit of onset")
        ->delimiter(',')
        ->allow_extra_args(false);
  }
  if (onset) {
    cmd->add_option("--sizes", a.sizes,
                    "sizes in D, comma-separated: W or fill height per study.size_axis (default study.size_min … max)")
        ->delimiter(',')
        ->allow_extra_args(false);
    cmd->add_option("--bed", a.beds, "a prepared bed (bed.xyz of an earlier run) per member, repeatable")
        ->allow_extra_args(false);
    cmd->add_option("--theta-c", a.theta_c, "Θc for the Weibull excess Θ_f − Θc (default: fitted)")
        ->check(CLI::PositiveNumber);
  }
  if (sweep)
    cmd->add_option("--theta", a.theta, "Θ values, comma-separated")
        ->delimiter(',')
        ->allow_extra_args(false)
        ->required();
  cmd->add_option("--members", a.members,
                  onset ? "ramps per size (default study.members)" : "runs per level (default study.members)")
      ->check(CLI::Range(1, 10000));
  if (!sweep && !onset) {
    cmd->add_option("--tol", a.tol, "relative bracket width to stop at (default study.tol)")
        ->check(CLI::Range(1e-3, 1.0));
    cmd->add_option("--fit-levels", a.fit_levels, "extra levels each side of the bracket for the fits of Θc")
        ->check(CLI::Range(0, 20));
  }
  cmd->add_option("--jobs", a.jobs, "runs at once (default: every core; 1 per rank under mpirun)")
      ->check(CLI::Range(1, 4096));
  cmd->add_option("--out", a.out, "study folder (default runs/NAME-" + kind + "); reused runs are kept");
  cmd->add_option("--set", a.set, "override a key: section.key=value (repeatable)")->allow_extra_args(false);
  cmd->add_option("--seed", a.seed, "base seed (member k runs with seed + k)")->check(CLI::NonNegativeNumber);
  cmd->add_flag("--quiet", a.quiet, "no progress and no level lines");
  cmd->add_flag("--no-plot", a.no_plot, "write the CSV files only");
  cmd->add_option("--stop-after", a.stop_after, "testing: stop as if interrupted after this many new runs")
      ->group("");  // hidden
}

struct MuEffArgs {
  int n = 0;
  double a_over_d = 0.0, mu_eff = 0.0;
  bool forward = true;  ///< --a-over-d given (else --mu-eff)
  bool json = false;
};

/// μ_eff of an asperity cluster from its geometry, or the a/d that gives a wanted μ_eff.
int cmd_mu_eff(const MuEffArgs& a, std::ostream& out, std::ostream& err) {
  try {
    const bool forward = a.forward;
    const double ad = forward ? a.a_over_d : a_over_d_for_mu_eff(a.n, a.mu_eff);
    const double mu = forward ? mu_eff(a.n, ad) : a.mu_eff;
    const ClusterShape c = cluster_shape(a.n, ad);
    if (a.json) {
      nlohmann::ordered_json j{{"n", a.n},
                               {"a_over_d", ad},
                               {"mu_eff", mu},
                               {"d_over_D", c.d},
                               {"a_over_D", c.a},
                               {"inertia_per_mass", c.inertia_per_mass},
                               {"max_a_over_d", max_a_over_d(a.n)}};
      out << j.dump(2) << "\n";
    } else {
      out << fmt::format(
          "n = {}, a/d = {:.6g}: μ_eff = {:.6g}\n  for effective diameter D = 1: asperity diameter d = {:.6g} D, "
          "ring radius a = {:.6g} D, I/m = {:.6g} D² (a disk: 0.125)\n  a/d may range over (0, {:.6g})\n",
          a.n, ad, mu, c.d, c.a, c.inertia_per_mass, max_a_over_d(a.n));
    }
    return 0;
  } catch (const std::invalid_argument& e) {
    err << "sedonset: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

int cli_main(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"sedonset: discrete-element simulations of the threshold of sediment motion"};
  app.require_subcommand(1);

  RunArgs ra;
  auto* run = app.add_subcommand(
      "run", "run one simulation: cessation (mobile → static), or an onset ramp with run.protocol = \"onset\"");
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

  std::string phi_dir;
  double phi_dz = 0.5;
  auto* phil = app.add_subcommand(
      "phi-layers", "φ seen by a run's grains per layer: slab, local probe, without self, layer average (CSV)");
  phil->add_option("run_dir", phi_dir, "a run folder (config.toml and final.xyz)")->required();
  phil->add_option("--dz", phi_dz, "layer height, D (default 0.5)")->check(CLI::Range(0.01, 10.0));
  auto* keys = app.add_subcommand("keys", "print the configuration reference (Markdown)");
  MuEffArgs ma;
  auto* mueff =
      app.add_subcommand("mu-eff", "geometric friction μ_eff of an asperity cluster (SPEC §3), or its inverse");
  mueff->add_option("--n", ma.n, "asperities per grain, 2 … 5")->required()->check(CLI::Range(2, 5));
  auto* ad_opt = mueff->add_option("--a-over-d", ma.a_over_d, "ring radius over asperity diameter, a/d > 0");
  auto* mu_opt = mueff->add_option("--mu-eff", ma.mu_eff, "wanted μ_eff > 0: prints the a/d that gives it");
  ad_opt->excludes(mu_opt);
  mu_opt->excludes(ad_opt);
  mueff->add_flag("--json", ma.json, "print JSON (keys n, a_over_d, mu_eff, …)");
  StudyArgs ta;
  auto* threshold =
      app.add_subcommand("threshold", "map Θc(Re*): bracket and bisect on the ensemble majority at each Re* (SPEC §8)");
  add_study_options(threshold, ta, "threshold");
  StudyArgs pl;
  auto* plateaus = app.add_subcommand(
      "plateaus", "Θc at a low and a high Re* for each friction setting: μ (Cundall–Strack) and μ_eff (asperities)");
  add_study_options(plateaus, pl, "plateaus");
  StudyArgs sa;
  auto* sweep = app.add_subcommand("sweep", "grid of (Θ, Re*): fraction moving, mean t_s, mean q (SPEC §8)");
  add_study_options(sweep, sa, "sweep");
  StudyArgs la;
  auto* lift = app.add_subcommand("lift", "Θc(Re*) for each λ = F_l/F_d and the fit of c (SPEC §8)");
  add_study_options(lift, la, "lift");
  StudyArgs ha;
  auto* hysteresis =
      app.add_subcommand("hysteresis", "per e_n and Re*: Θc from cessation against the onset level of ramps (SPEC §8)");
  add_study_options(hysteresis, ha, "hysteresis");
  std::string profiles_dir, profiles_out;
  bool profiles_no_plot = false;
  auto* profiles = app.add_subcommand(
      "profiles", "bed profiles at Θ ≈ Θc from a finished threshold study: φ, v_x, a_x and mobile-layer figures");
  profiles->add_option("dir", profiles_dir, "the threshold study folder")->required()->check(CLI::ExistingDirectory);
  profiles->add_option("--out", profiles_out, "folder for the outputs (default: the study folder)");
  profiles->add_flag("--no-plot", profiles_no_plot, "write the CSV files only");
  StudyArgs oa;
  auto* onset = app.add_subcommand(
      "onset", "ensembles of onset ramps (static → mobile, SPEC §6) per Re* and size, then the Weibull analysis");
  add_study_options(onset, oa, "onset");
  std::vector<std::string> weibull_dirs;
  std::string weibull_out;
  double weibull_theta_c = -1.0;
  int weibull_bootstrap = 200;
  bool weibull_no_plot = false;
  auto* weibull = app.add_subcommand(
      "weibull", "weakest-link analysis of finished onset studies: Weibull fit, collapse, size scaling, t_m");
  weibull->add_option("dirs", weibull_dirs, "onset study folders (each holds onset.csv)")
      ->required()
      ->check(CLI::ExistingDirectory);
  weibull->add_option("--theta-c", weibull_theta_c, "Θc of the excess Θ_f − Θc (default: fitted as a parameter)")
      ->check(CLI::PositiveNumber);
  weibull->add_option("--out", weibull_out,
                      "folder for weibull.csv and weibull.png (default: the one folder given, "
                      "else runs/weibull)");
  weibull->add_option("--bootstrap", weibull_bootstrap, "bootstrap resamples")->check(CLI::Range(10, 100000));
  weibull->add_flag("--no-plot", weibull_no_plot, "write the CSV files only");

  std::string plot_kind, plot_dir, plot_convention = "study";
  auto* plot = app.add_subcommand("plot", "redraw a study's plot from its CSV files");
  plot->add_option(
          "kind", plot_kind,
          "shields, sweep, plateaus, weibull, lift, hysteresis, profiles (a study folder) or bed (a final.xyz)")
      ->required()
      ->check(CLI::IsMember({"shields", "sweep", "bed", "plateaus", "weibull", "lift", "hysteresis", "profiles"}));
  plot->add_option("dir", plot_dir, "the study folder, or for bed the .xyz file (writes bed.png beside it)")
      ->required()
      ->check(CLI::ExistingPath);
  plot->add_option("--convention", plot_convention, "Re* axis: study or stokes")
      ->check(CLI::IsMember({"study", "stokes"}));
  std::vector<std::string> plot_compare;
  plot->add_option("--compare", plot_compare,
                   "shields: more threshold study folders on the same axes (repeatable); writes shields-compare.png")
      ->check(CLI::ExistingDirectory)
      ->allow_extra_args(false);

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
    if (mueff->parsed()) {
      if (ad_opt->count() == 0 && mu_opt->count() == 0) {
        err << "sedonset: mu-eff needs --a-over-d X or --mu-eff Y\n";
        return 2;
      }
      ma.forward = ad_opt->count() > 0;
      return cmd_mu_eff(ma, out, err);
    }
    if (threshold->parsed()) return cmd_study("threshold", ta, out, err);
    if (phil->parsed()) return cmd_phi_layers(phi_dir, phi_dz, out, err);
    if (sweep->parsed()) return cmd_study("sweep", sa, out, err);
    if (plateaus->parsed()) return cmd_study("plateaus", pl, out, err);
    if (onset->parsed()) return cmd_study("onset", oa, out, err);
    if (lift->parsed()) return cmd_study("lift", la, out, err);
    if (hysteresis->parsed()) return cmd_study("hysteresis", ha, out, err);
    if (profiles->parsed())
      return write_profiles(profiles_dir, profiles_out.empty() ? profiles_dir : profiles_out, !profiles_no_plot, out,
                            err)
                 ? 0
                 : 1;
    if (weibull->parsed()) {
      std::vector<OnsetRow> rows;
      for (const std::string& d : weibull_dirs) {
        std::vector<OnsetRow> r = read_onset_csv(std::filesystem::path(d) / "onset.csv");
        rows.insert(rows.end(), r.begin(), r.end());
      }
      const std::filesystem::path dir = !weibull_out.empty()       ? std::filesystem::path(weibull_out)
                                        : weibull_dirs.size() == 1 ? std::filesystem::path(weibull_dirs[0])
                                                                   : std::filesystem::path("runs") / "weibull";
      std::optional<double> tc;
      if (weibull_theta_c > 0) tc = weibull_theta_c;
      return write_weibull(dir, rows, tc, weibull_bootstrap, 8, !weibull_no_plot, out, err) ? 0 : 1;
    }
    if (plot->parsed()) {
      std::string extra = plot_kind == "shields" ? "--convention " + plot_convention : "";
      if (!plot_compare.empty() && plot_kind != "shields") {
        err << "sedonset: plot --compare: only the shields plot compares studies\n";
        return 2;
      }
      for (const std::string& c : plot_compare) extra += " --compare " + shell_quote(c);
      if (plot_kind == "bed") extra = "'" + (std::filesystem::path(plot_dir).parent_path() / "bed").string() + "'";
      return draw_plot(plot_kind, plot_dir, extra, err) ? 0 : 1;
    }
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
