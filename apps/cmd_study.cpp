// The studies: threshold, plateaus, sweep, lift, hysteresis, onset.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "command.hpp"
#include "core/asperity.hpp"
#include "io/config.hpp"
#include "io/files.hpp"
#include "io/run_plan.hpp"
#include "study/comparison_studies.hpp"
#include "study/executor.hpp"
#include "study/onset_study.hpp"
#include "study/plateau_study.hpp"
#include "study/plots.hpp"
#include "study/threshold_study.hpp"
#include "study/vary.hpp"
#include "study_args.hpp"

namespace sedonset {

namespace {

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
  InterruptScope scope;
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
  // Every study option is a [study] key: the command line's lists are shorthand for them,
  // checked like config values, and the study folder's config.toml holds them.
  const std::vector<ListOption> lists = list_options(a);
  for (const ListOption& l : lists)
    if (const std::string o = l.as_override(); !o.empty()) a.set.push_back(o);
  std::string text, stem;
  if (!read_config_source(a.config, text, stem, err)) return 2;
  PlanResult pr = plan_from_text(text, a.config, a.set);
  if (!pr.plan) {
    print_errors(a.config, pr.errors, err);
    return 2;
  }
  const Config& c = pr.plan->config;
  for (const ListOption& l : lists) l.read_back(c);
  std::vector<std::string> errors;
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
  // One study per folder at a time: a second one on the same --out would interleave its
  // runs and tables with the first's.
  const FolderLock lock(in.out);
  if (!lock.ok()) {
    err << "sedonset: " << lock.error() << "\n";
    return 2;
  }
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
      // One search per (friction setting, Re*); MODEL.md §8's low and high Re* plateaus.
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

}  // namespace

std::vector<Command> study_commands() {
  std::vector<Command> out;
  auto add = [&](const char* name, const char* help) {
    auto a = std::make_shared<StudyArgs>();
    const std::string kind = name;
    out.push_back({name, help, [a, kind](CLI::App& c) { add_study_options(&c, *a, kind); },
                   [a, kind](std::ostream& o, std::ostream& e) { return cmd_study(kind, *a, o, e); }});
  };
  add("threshold", "map Θc(Re*): bracket and bisect on the ensemble majority at each Re* (MODEL.md §8)");
  add("plateaus", "Θc at a low and a high Re* for each friction setting: μ (Cundall–Strack) and μ_eff (asperities)");
  add("sweep", "grid of (Θ, Re*): fraction moving, mean t_s, mean q (MODEL.md §8)");
  add("lift", "Θc(Re*) for each λ = F_l/F_d and the fit of c (MODEL.md §8)");
  add("hysteresis", "per e_n and Re*: Θc from cessation against the onset level of ramps (MODEL.md §8)");
  add("onset", "ensembles of onset ramps (static → mobile, MODEL.md §6) per Re* and size, then the Weibull analysis");
  return out;
}

}  // namespace sedonset
