#include "study_args.hpp"

#include <fmt/format.h>

namespace sedonset {

std::string ListOption::as_override() const {
  if (reals && !reals->empty()) return fmt::format("{}={}", key, format_value(Value{*reals}));
  if (texts && !texts->empty()) return fmt::format("{}={}", key, format_value(Value{*texts}));
  if (text && !text->empty()) return fmt::format("{}={}", key, format_value(Value{*text}));
  if (real && *real >= 0) return fmt::format("{}={}", key, format_value(Value{*real}));
  if (integer && *integer > 0) return fmt::format("{}={}", key, *integer);
  return "";
}

void ListOption::read_back(const Config& c) const {
  if (!c.has(key)) return;
  if (reals) *reals = c.reals(key);
  if (texts) *texts = c.texts(key);
  if (text) *text = c.text(key);
  if (real) *real = c.real(key);
  if (integer) *integer = static_cast<int>(c.integer(key));
}

std::vector<ListOption> list_options(StudyArgs& a) {
  std::vector<ListOption> l;
  auto reals = [&](const char* k, std::vector<double>& v) { l.push_back({k, &v, nullptr, nullptr, nullptr, nullptr}); };
  auto texts = [&](const char* k, std::vector<std::string>& v) {
    l.push_back({k, nullptr, &v, nullptr, nullptr, nullptr});
  };
  reals("study.re_stars", a.re_star);
  reals("study.thetas", a.theta);
  reals("study.observation_times", a.observation_times);
  reals("study.mu", a.mu);
  texts("study.materials", a.materials);
  texts("study.vary", a.vary);
  reals("study.lambdas", a.lambdas);
  reals("study.restitutions", a.restitutions);
  reals("study.sizes", a.sizes);
  reals("study.onset_sizes", a.onset_sizes);
  texts("study.beds", a.beds);
  texts("study.cessation_set", a.cessation_set);
  l.push_back({"study.reference", nullptr, nullptr, &a.reference, nullptr, nullptr});
  l.push_back({"study.theta_c", nullptr, nullptr, nullptr, &a.theta_c, nullptr});
  l.push_back({"study.onset_members", nullptr, nullptr, nullptr, nullptr, &a.onset_members});
  return l;
}

void add_study_options(CLI::App* cmd, StudyArgs& a, const std::string& kind) {
  const bool sweep = kind == "sweep", onset = kind == "onset";
  if (kind == "plateaus") {
    cmd->add_option("--mu", a.mu, "Cundall–Strack μ values, comma-separated (default 1e-4 … 5)")
        ->delimiter(',')
        ->allow_extra_args(false);
    cmd->add_option("--materials", a.materials,
                    "asperity materials N:A_OVER_D, comma-separated (2D; default MODEL.md §9's)")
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
    cmd->add_option("--cessation-set", a.cessation_set,
                    "KEY=VALUE for the cessation searches alone (repeatable), e.g. system.n=1600 for a large bed's "
                    "cessation Θc against long onset beds")
        ->allow_extra_args(false);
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
    cmd->add_option("--bed", a.beds,
                    "a prepared bed (bed.ckpt or bed.xyz of an earlier onset run) per member, repeatable")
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
    cmd->add_option("--observation-time", a.observation_times,
                    "observation times T in t0, comma-separated: threshold.csv adds Θc(T) under the fitted arrest "
                    "hazard (study.observation_times)")
        ->delimiter(',')
        ->allow_extra_args(false);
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

}  // namespace sedonset
