// The studies: threshold, plateaus, sweep, lift, hysteresis, onset.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <thread>

#include "command.hpp"
#include "io/config.hpp"
#include "io/files.hpp"
#include "io/run_plan.hpp"
#include "study/comparison_studies.hpp"
#include "study/executor.hpp"
#include "study/onset_study.hpp"
#include "study/plateau_study.hpp"
#include "study/plots.hpp"
#include "study/study_setup.hpp"
#include "study/threshold_study.hpp"
#include "study/vary.hpp"
#include "study_args.hpp"

namespace sedonset {

namespace {

/// Parse → plan the config → the study's setup (src/study/study_setup) → (MPI) executor →
/// the study. Every study option is a [study] key by now; only --members against --bed is
/// a command-line matter.
int cmd_study(const std::string& name, StudyArgs a, std::ostream& out, std::ostream& err) {
  const StudyKind kind = *study_kind(name);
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
  a.set.push_back(kind == StudyKind::kOnset ? "run.protocol=\"onset\"" : "run.protocol=\"cessation\"");
  if (a.members > 0) a.set.push_back(fmt::format("study.members={}", a.members));
  if (a.tol > 0) a.set.push_back(fmt::format("study.tol={:.17g}", a.tol));
  if (a.fit_levels >= 0) a.set.push_back(fmt::format("study.fit_levels={}", a.fit_levels));
  if (a.seed >= 0) a.set.push_back(fmt::format("run.seed={}", a.seed));
  // The command line's lists are shorthand for [study] keys: checked like config values,
  // and the study folder's config.toml holds them.
  for (const ListOption& l : list_options(a))
    if (const std::string o = l.as_override(); !o.empty()) a.set.push_back(o);
  std::string text, stem;
  if (!read_config_source(a.config, text, stem, err)) return 2;
  PlanResult pr = plan_from_text(text, a.config, a.set);
  if (!pr.plan) {
    print_errors(a.config, pr.errors, err);
    return 2;
  }
  const Config& c = pr.plan->config;
  std::vector<std::string> errors;
  StudySetup st = setup_study(kind, c, {text, a.config, a.set}, errors);
  if (kind == StudyKind::kOnset && !a.beds.empty() && a.members > 0 && a.members != static_cast<int>(a.beds.size()))
    errors.push_back(
        fmt::format("--members {}: with --bed there is one member per bed ({} given)", a.members, a.beds.size()));
  StudyInput in;
  in.config_text = text;
  in.source = a.config;
  in.overrides = a.set;
  if (kind == StudyKind::kHysteresis && c.has("study.reference")) {
    const std::string& ref = c.text("study.reference");
    StudyInput r = in;
    std::string rstem;
    if (!read_config_source(ref, r.config_text, rstem, err)) return 2;
    r.source = ref;
    if (PlanResult rp = plan_from_text(r.config_text, r.source, r.overrides); !rp.plan) {
      print_errors(ref, rp.errors, err);
      return 2;
    }
    // --cessation-set applies to the reference's searches too: checked on its config here,
    // before the main set runs, not when its turn comes.
    if (const std::vector<std::string> e =
            step_override_errors("--cessation-set", st.hysteresis.cessation_overrides, {"contact.restitution"},
                                 r.config_text, r.source, r.overrides);
        !e.empty()) {
      print_errors(ref, e, err);
      return 2;
    }
    st.hysteresis.reference = r;
  }
  if (!errors.empty()) {
    print_errors(a.config, errors, err);
    return 2;
  }

  in.out = a.out.empty() ? std::filesystem::path("runs") / (stem + "-" + name) : std::filesystem::path(a.out);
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
  Executor& ex = *ec.executor;
  if (!a.quiet && kind != StudyKind::kOnset)
    err << fmt::format("sedonset {}: {} Re* value{}, {} members per level, {} → {}\n", name, st.re_stars.size(),
                       st.re_stars.size() == 1 ? "" : "s", c.integer("study.members"), ex.describe(), in.out.string());
  switch (kind) {
    case StudyKind::kOnset: {
      const OnsetStudyOptions& o = st.onset;
      if (!a.quiet)
        err << fmt::format("sedonset onset: {} Re* value{} × {} size{}, {} ramps each, {} → {}\n", o.re_stars.size(),
                           o.re_stars.size() == 1 ? "" : "s", std::max<std::size_t>(1, o.sizes.size()),
                           o.sizes.size() > 1 ? "s" : "", o.members, ex.describe(), in.out.string());
      return run_onset(ex, in, o, &g_interrupted, out, err);
    }
    case StudyKind::kSweep:
      return run_sweep(ex, in, st.sweep, &g_interrupted, out, err);
    case StudyKind::kHysteresis:
      return run_hysteresis(ex, in, st.hysteresis, &g_interrupted, out, err);
    case StudyKind::kPlateaus: {
      in.plot = false;  // the plateau plot replaces the Shields plot
      if (const int rc = run_threshold(ex, in, st.threshold, &g_interrupted, out, err); rc != 0) return rc;
      write_plateaus_csv(in.out, st.plateaus);
      if (!a.no_plot && draw_plot("plateaus", in.out, "", err))
        out << fmt::format("plot: {}\n", (in.out / "plateaus.png").string());
      return 0;
    }
    case StudyKind::kLift: {
      in.plot = false;
      if (const int rc = run_threshold(ex, in, st.threshold, &g_interrupted, out, err); rc != 0) return rc;
      write_lift(in.out, st.lambdas, static_cast<int>(c.integer("study.bootstrap")), st.threshold.base_seed + 11,
                 !a.no_plot, out, err);
      return 0;
    }
    case StudyKind::kThreshold:
      return run_threshold(ex, in, st.threshold, &g_interrupted, out, err);
  }
  return 2;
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
