#include "study/threshold_study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>

#include "analysis/power_fits.hpp"
#include "analysis/shields_fits.hpp"
#include "io/files.hpp"
#include "io/run_plan.hpp"
#include "study/levels.hpp"
#include "study/plots.hpp"

namespace sedonset {

namespace {

struct Level {
  double theta = 0.0;
  std::vector<MemberResult> members;
  bool reported = false;  ///< its verdict is known and given to the search
  bool complete = false;  ///< every member it keeps is in, and summary is final
  LevelSummary summary;
};

/// The search at one Re*: bisection on the levels' verdicts (the default), or the
/// hazard-guided search (study.search = "hazard", analysis/hazard_search.hpp).
struct Search {
  ThresholdSearch bisection;
  std::optional<HazardSearch> hazard;

  std::vector<double> next() { return hazard ? hazard->next() : bisection.next(); }
  bool done() const { return hazard ? hazard->done() : bisection.done(); }
  double theta_lo() const { return hazard ? hazard->theta_lo() : bisection.theta_lo(); }
  double theta_hi() const { return hazard ? hazard->theta_hi() : bisection.theta_hi(); }
  double theta_c() const { return hazard ? hazard->theta_c() : bisection.theta_c(); }
  int levels_left() const { return hazard ? hazard->levels_left() : bisection.levels_left(); }
  /// threshold.csv's `state`: the bracket's, or how the hazard-guided search ended.
  std::string state() const { return hazard ? to_string(hazard->end()) : to_string(bisection.state()); }
};

}  // namespace

int run_threshold(Executor& ex, const StudyInput& in, const ThresholdOptions& opt, std::atomic<bool>* interrupt,
                  std::ostream& out, std::ostream& log) {
  const SearchSettings& ss = opt.search;
  nlohmann::ordered_json settings = {{"study", "threshold"},
                                     {"source", in.source},
                                     {"overrides", in.overrides},
                                     {"re_star", opt.re_stars},
                                     {"members", opt.members},
                                     {"base_seed", opt.base_seed},
                                     {"tol", ss.tol},
                                     {"theta_lo", ss.theta_lo},
                                     {"theta_hi", ss.theta_hi},
                                     {"theta_min", ss.theta_min},
                                     {"theta_max", ss.theta_max},
                                     {"fit_levels", ss.fit_levels},
                                     {"mobile_fraction", opt.verdict.mobile_fraction},
                                     {"blowup", opt.verdict.blowup_mobile ? "mobile" : "error"},
                                     {"rule", verdict_text(opt.verdict)}};
  if (opt.early_verdict) settings["early_verdict"] = true;  // absent when off: older study.json files unchanged
  if (opt.hazard_search) {                                  // absent with bisection, likewise
    settings["search"] = "hazard";
    settings["max_levels"] = opt.max_levels;
    settings["search_time"] = opt.search_time;
  }
  write_study_header(in, settings);

  struct Group {
    double re_star;
    Search search;
    std::vector<Level> levels;  // in the order the search chose them
  };
  std::vector<Group> groups;
  const bool grouped = !opt.labels.empty();
  for (std::size_t gi = 0; gi < opt.re_stars.size(); ++gi) {
    groups.push_back({opt.re_stars[gi], {ThresholdSearch(ss), std::nullopt}, {}});
    if (!opt.hazard_search) continue;
    HazardSearchSettings hs;
    hs.search = ss;
    hs.members = opt.members;
    hs.range = opt.hazard.range;
    hs.delay = opt.hazard.delay;
    hs.time = opt.search_time;
    hs.max_levels = opt.max_levels;
    std::vector<std::string> here = in.overrides;
    if (grouped) here.insert(here.end(), opt.overrides[gi].begin(), opt.overrides[gi].end());
    here.push_back(fmt::format("fluid.re_star={:.17g}", opt.re_stars[gi]));
    groups.back().search.hazard.emplace(hs, run_length_at(in.config_text, in.source, std::move(here)));
  }

  StudyRunner runner(ex, in, interrupt, log);
  if (grouped) runner.set_groups(opt.labels, opt.overrides, opt.columns, opt.column_values);
  runner.set_remaining_estimate([&] {
    std::size_t n = 0;
    for (const Group& g : groups) n += static_cast<std::size_t>(g.search.levels_left()) * opt.members;
    return n;
  });
  auto launch = [&](std::size_t gi) {
    Group& g = groups[gi];
    for (double theta : g.search.next()) {
      g.levels.push_back({theta, {}, false, false, {}});
      for (int m = 0; m < opt.members; ++m)
        runner.submit({gi, g.levels.size() - 1, m, g.re_star, theta, member_seed(opt.base_seed, m), {}});
    }
  };
  for (std::size_t gi = 0; gi < groups.size(); ++gi) launch(gi);

  auto all_done = [&] {
    return std::all_of(groups.begin(), groups.end(), [](const Group& g) {
      return g.search.done() &&
             std::all_of(g.levels.begin(), g.levels.end(), [](const Level& l) { return l.complete; });
    });
  };
  while (!all_done()) {
    if (runner.interrupted()) return interrupted_exit(runner, in, log);
    const std::vector<MemberResult> got = runner.wait();
    if (const std::string e = error_of(got); !e.empty()) return error_exit(runner, e, log);
    for (const MemberResult& m : got) {
      Group& g = groups[m.key.group];
      const std::size_t seq = m.key.sequence;
      if (g.levels[seq].complete) {  // study.early_verdict: a member past the prefix that decided its level
        runner.forget(m.key);
        continue;
      }
      g.levels[seq].members.push_back(m);
      // The verdict is known once members 0 … j − 1 fix it (levels.hpp): the search goes on
      // at once, while a full level (study.early_verdict off) still waits for the rest of
      // its members for its statistics. The verdicts, and so the levels the search
      // chooses, are the same as if it waited for whole levels.
      const int deciding = deciding_prefix(g.levels[seq].members, opt.members, opt.verdict);
      if (deciding == 0) continue;
      {
        Level& l = g.levels[seq];
        // Members arrive in whatever order the workers finish; the fits' bootstrap draws
        // by position, so put them in member order first (or the error bars would depend
        // on the number of jobs).
        std::sort(l.members.begin(), l.members.end(),
                  [](const MemberResult& a, const MemberResult& b) { return a.key.member < b.key.member; });
        if (opt.early_verdict && deciding < opt.members) {  // the level is the deciding prefix
          runner.withdraw_level(m.key.group, seq);
          for (std::size_t k = static_cast<std::size_t>(deciding); k < l.members.size(); ++k)
            runner.forget(l.members[k].key);
          l.members.resize(static_cast<std::size_t>(deciding));
        }
        if (static_cast<int>(l.members.size()) == (opt.early_verdict ? deciding : opt.members)) {
          l.complete = true;
          l.summary = summarise_level(l.members, opt.verdict);
        }
        if (l.reported) continue;
        // The hazard-guided search reads every member of a level: it waits for the whole level.
        if (opt.hazard_search && !l.complete) continue;
      }
      const Level& l = g.levels[seq];
      const std::vector<MemberResult> prefix(l.members.begin(), l.members.begin() + deciding);
      const LevelSummary s = summarise_level(prefix, opt.verdict);  // launch() may grow g.levels and move l
      const int members_in = static_cast<int>(l.members.size());
      if (!s.decided) {
        interrupt->store(true);
        return error_exit(runner,
                          fmt::format("every run at {}Re* = {:g}, Θ = {:g} blew up (status failed) and study.blowup = "
                                      "\"error\" leaves such a level without a verdict; count blown-up runs as moving "
                                      "(study.blowup = \"mobile\"), or use stiffer contacts (contact.stiffness, or "
                                      "\"auto\"), a smaller time step (run.steps_per_collision) or a smaller Θ range "
                                      "(study.theta_hi, study.theta_max)",
                                      grouped ? opt.labels[m.key.group] + ", " : "", g.re_star, l.theta),
                          log);
      }
      g.levels[seq].reported = true;
      if (g.search.hazard)
        g.search.hazard->report(s.theta, s.mobile, arrest_observations(l.theta, l.members));
      else
        g.search.bisection.report(s.theta, s.mobile);
      launch(m.key.group);
      runner.note(fmt::format(
          "{}Re* = {:<8g} Θ = {:<10.5g} {} ({}/{} moving{}{})  bracket [{}, {}]{}",
          grouped ? opt.labels[m.key.group] + ": " : "", g.re_star, s.theta, s.mobile ? "mobile" : "static", s.moving,
          s.moving + s.stopped,
          s.failed ? fmt::format(", {} blew up{}", s.failed, opt.verdict.blowup_mobile ? ", counted as moving" : "")
                   : "",
          !opt.early_verdict && deciding < opt.members
              ? fmt::format("; decided by members 0–{}, {} of {} in", deciding - 1, members_in, opt.members)
              : "",
          g.search.theta_lo() > 0 ? fmt::format("{:.5g}", g.search.theta_lo()) : "–",
          g.search.theta_hi() > 0 ? fmt::format("{:.5g}", g.search.theta_hi()) : "–",
          g.search.hazard && g.search.hazard->usable()
              ? fmt::format("  Θc(T = {:.4g} t0) = {:.4g} ± {:.2g}{}", g.search.hazard->time(), g.search.theta_c(),
                            g.search.hazard->theta_c_err(),
                            g.search.done() ? fmt::format(" ({})", g.search.state()) : "")
          : g.search.done() ? fmt::format("  → Θc = {:.4g}", g.search.theta_c())
                            : ""));
    }
    runner.append_runs_csv();
    if (runner.in_flight() == 0 && !all_done() && !runner.interrupted()) {
      log << "sedonset: internal error: the search is waiting for no run\n";
      return 2;
    }
  }
  runner.write_runs_csv();
  runner.finish_progress();

  // levels.csv: every level, per Re* in the order the search chose them.
  std::string levels_csv = runner.group_header() + level_csv_header();
  for (std::size_t gi = 0; gi < groups.size(); ++gi)
    for (const Level& l : groups[gi].levels) levels_csv += runner.group_cells(gi) + level_csv_row(l.summary);
  write_file_atomic(in.out / "levels.csv", levels_csv);

  std::string csv = runner.group_header() +
                    "re_star,re_star_study,re_star_stokes,theta_c,theta_lo,theta_hi,state,members,levels,runs,"
                    "theta_c_flux,theta_c_flux_err,beta_flux,theta_c_tstop,theta_c_tstop_err,gamma_tstop,t_stop0,"
                    "failed_lo,failed_hi" +
                    hazard_csv_header(opt.hazard.times) + "\n";
  // Each Θc is the threshold at an observation time, the runs' length at Θc (MODEL.md §8):
  // the table says which.
  out << fmt::format("{}{:>9} {:>9} {:>21} {:>11} {:>5} {:>22} {:>18} {:>18} {:>9}\n",
                     grouped ? fmt::format("{:<18}", "group") : "", "Re*", "Θc", "bracket", "state", "runs",
                     "observed for (at Θc)", "Θc (q → 0 fit)", "Θc (t_s fit)", "blown up");
  std::string hazard_table;
  int bracket_failed = 0;
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    const Group& g = groups[gi];
    std::vector<LevelValue> flux, tstop;
    std::size_t runs = 0;
    for (const Level& l : g.levels) {
      runs += l.members.size();
      for (const MemberResult& m : l.members) {
        if (l.summary.mobile && m.record.status == "moving") flux.push_back({l.theta, m.record.q_star});
        if (!l.summary.mobile && m.record.status == "stopped") tstop.push_back({l.theta, m.record.t_stop});
      }
    }
    const PowerFit fq = fit_flux_vanishing(flux, 200, opt.base_seed + 1000 * gi);
    const PowerFit ft = fit_stopping_divergence(tstop, 200, opt.base_seed + 1000 * gi + 1);
    // Both Re* conventions of MODEL.md §4 at this Re* (their ratio does not depend on Θ).
    double re_study = NAN, re_stokes = NAN;
    std::vector<std::string> here = in.overrides;  // this group's config at this Re*
    if (grouped) here.insert(here.end(), opt.overrides[gi].begin(), opt.overrides[gi].end());
    here.push_back(fmt::format("fluid.re_star={:.17g}", g.re_star));
    PlanResult pr = plan_from_text(in.config_text, in.source, here);
    if (pr.plan) re_study = pr.plan->coeffs.re_star_study, re_stokes = pr.plan->coeffs.re_star_stokes;
    const double lo = g.search.theta_lo(), hi = g.search.theta_hi();
    // The run length at Θc: the observation time the study's Θc belongs to.
    double cap = NAN, cap_advective = NAN;
    if (const double tc = g.search.theta_c(); pr.plan && tc > 0.0) {
      here.push_back(fmt::format("fluid.theta={:.17g}", tc));
      if (PlanResult at = plan_from_text(in.config_text, in.source, here); at.plan) {
        cap = at.plan->cessation.t_max;
        if (at.plan->engine.fluid.enabled && at.plan->coeffs.v0 > 0.0) cap_advective = cap * at.plan->coeffs.v0;
      }
    }
    std::vector<HazardLevel> hl;
    for (const Level& l : g.levels) hl.push_back({l.theta, &l.members});
    HazardSettings hazard = opt.hazard;  // the hazard-guided search's Θc: the levels of its own fit
    if (g.search.hazard && g.search.hazard->usable()) hazard.range = g.search.hazard->fit_range();
    const ThresholdHazard hz = threshold_hazard(hl, g.search.theta_c(), cap, cap_advective, hazard);
    // Blown-up members of the two levels of the final bracket: Θc rests on these levels,
    // so a blown-up member there means the verdict leaned on contacts too soft for the
    // impacts (none is the goal; VALIDATION.md and docs/USAGE.md "Blow-ups").
    auto failed_at = [&](double theta) -> std::string {
      if (!(theta > 0)) return "";
      for (const Level& l : g.levels)
        if (l.theta == theta) return std::to_string(l.summary.failed);
      return "";
    };
    const std::string failed_lo = failed_at(lo), failed_hi = failed_at(hi);
    for (const std::string& f : {failed_lo, failed_hi})
      if (!f.empty()) bracket_failed += std::stoi(f);
    csv += runner.group_cells(gi);
    csv += fmt::format("{:.10g},{},{},{:.10g},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}", g.re_star,
                       csv_number(re_study), csv_number(re_stokes), g.search.theta_c(), lo > 0 ? csv_number(lo) : "",
                       hi > 0 ? csv_number(hi) : "", g.search.state(), opt.members, g.levels.size(), runs,
                       fq.ok ? csv_number(fq.theta_c) : "", fq.ok ? csv_number(fq.theta_c_err) : "",
                       fq.ok ? csv_number(fq.exponent) : "", ft.ok ? csv_number(ft.theta_c) : "",
                       ft.ok ? csv_number(ft.theta_c_err) : "", ft.ok ? csv_number(ft.exponent) : "",
                       ft.ok ? csv_number(ft.offset) : "", failed_lo, failed_hi);
    csv += hazard_csv_cells(hz);
    csv += '\n';
    auto fit_text = [](const PowerFit& f) {
      return f.ok ? fmt::format("{:.4g} ± {:.2g}", f.theta_c, f.theta_c_err) : std::string("–");
    };
    if (grouped) out << fmt::format("{:<18}", opt.labels[gi]);
    const std::string observed = !std::isfinite(cap) ? "–"
                                 : std::isfinite(cap_advective)
                                     ? fmt::format("{:.4g} t0 = {:.3g} D/v0", cap, cap_advective)
                                     : fmt::format("{:.4g} t0", cap);
    out << fmt::format(
        "{:>9.4g} {:>9.4g} {:>21} {:>11} {:>5} {:>22} {:>18} {:>18} {:>9}\n", g.re_star, g.search.theta_c(),
        fmt::format("[{}, {}]", lo > 0 ? fmt::format("{:.4g}", lo) : "–", hi > 0 ? fmt::format("{:.4g}", hi) : "–"),
        g.search.state(), runs, observed, fit_text(fq), fit_text(ft),
        fmt::format("{}/{}", failed_lo.empty() ? "–" : failed_lo, failed_hi.empty() ? "–" : failed_hi));
    hazard_table += hazard_line(grouped ? opt.labels[gi] : "", g.re_star, hz, opt.hazard.times);
  }
  out << hazard_table;
  if (bracket_failed > 0)
    out << fmt::format(
        "note: {} member{} of the final brackets' levels blew up (column \"blown up\", lower/upper level; counted "
        "as {}): raise contact.stiffness or set it to \"auto\" to remove them\n",
        bracket_failed, bracket_failed == 1 ? "" : "s", opt.verdict.blowup_mobile ? "moving" : "not voting");
  write_file_atomic(in.out / "threshold.csv", csv);

  // Comparison curves over the plot's Re* range (at least a decade either side of the data).
  double re_lo = 1e300, re_hi = 0;
  for (const Group& g : groups) re_lo = std::min(re_lo, g.re_star), re_hi = std::max(re_hi, g.re_star);
  write_file_atomic(in.out / "shields_fits.csv",
                    shields_fits_csv(std::max(0.01, re_lo / 3.0), std::min(1e4, std::max(re_hi * 3.0, 10.0))));
  out << fmt::format("{} runs ({} reused); outputs in {}\n", runner.results().size(), runner.reused(), in.out.string());
  // The plateau and lift studies draw their own figures; a --vary study draws one
  // Shields curve per group.
  if (in.plot && (!grouped || !opt.columns.empty())) {
    const std::string conv = [&] {
      PlanResult pr = plan_from_text(in.config_text, in.source, in.overrides);
      return pr.plan && pr.plan->fluid_inputs.convention == ReStarConvention::kStokes ? "stokes" : "study";
    }();
    if (draw_plot("shields", in.out, "--convention " + conv, log))
      out << fmt::format("plot: {}\n", (in.out / "shields.png").string());
    if (!grouped && draw_plot("hazard", in.out, "", log))
      out << fmt::format("plot: {}\n", (in.out / "hazard.png").string());
  }
  return 0;
}

int run_sweep(Executor& ex, const StudyInput& in, const SweepOptions& opt, std::atomic<bool>* interrupt,
              std::ostream& out, std::ostream& log) {
  write_study_header(in, {{"study", "sweep"},
                          {"source", in.source},
                          {"overrides", in.overrides},
                          {"re_star", opt.re_stars},
                          {"theta", opt.thetas},
                          {"members", opt.members},
                          {"base_seed", opt.base_seed},
                          {"blowup", opt.verdict.blowup_mobile ? "mobile" : "error"},
                          {"rule", verdict_text(opt.verdict)}});
  StudyRunner runner(ex, in, interrupt, log);
  std::map<std::pair<std::size_t, std::size_t>, std::vector<MemberResult>> cells;
  for (std::size_t gi = 0; gi < opt.re_stars.size(); ++gi)
    for (std::size_t ti = 0; ti < opt.thetas.size(); ++ti)
      for (int m = 0; m < opt.members; ++m)
        runner.submit({gi, ti, m, opt.re_stars[gi], opt.thetas[ti], member_seed(opt.base_seed, m), {}});
  runner.set_remaining_estimate([] { return std::size_t{0}; });
  while (runner.in_flight() > 0) {
    if (runner.interrupted()) return interrupted_exit(runner, in, log);
    const std::vector<MemberResult> got = runner.wait();
    if (const std::string e = error_of(got); !e.empty()) return error_exit(runner, e, log);
    for (const MemberResult& m : got) {
      auto& c = cells[{m.key.group, m.key.sequence}];
      c.push_back(m);
      std::sort(c.begin(), c.end(),
                [](const MemberResult& a, const MemberResult& b) { return a.key.member < b.key.member; });
      if (static_cast<int>(c.size()) == opt.members) {
        const LevelSummary s = summarise_level(c, opt.verdict);
        runner.note(
            fmt::format("Re* = {:<8g} Θ = {:<10.5g} {}/{} moving", s.re_star, s.theta, s.moving, s.moving + s.stopped));
      }
    }
    runner.append_runs_csv();
  }
  if (runner.interrupted()) return interrupted_exit(runner, in, log);
  runner.write_runs_csv();
  runner.finish_progress();
  std::string csv = level_csv_header();
  out << fmt::format("{:>9} {:>9} {:>8} {:>12} {:>12}\n", "Re*", "Θ", "moving", "mean t_s", "mean q*");
  for (const auto& [k, c] : cells) {
    const LevelSummary s = summarise_level(c, opt.verdict);
    csv += level_csv_row(s);
    out << fmt::format("{:>9.4g} {:>9.4g} {:>8} {:>12} {:>12}\n", s.re_star, s.theta,
                       fmt::format("{}/{}", s.moving, s.moving + s.stopped),
                       std::isfinite(s.mean_t_stop) ? fmt::format("{:.4g}", s.mean_t_stop) : "–",
                       std::isfinite(s.mean_q) ? fmt::format("{:.4g}", s.mean_q) : "–");
  }
  write_file_atomic(in.out / "sweep.csv", csv);
  out << fmt::format("{} runs ({} reused); outputs in {}\n", runner.results().size(), runner.reused(), in.out.string());
  if (in.plot && draw_plot("sweep", in.out, "", log)) out << fmt::format("plot: {}\n", (in.out / "sweep.png").string());
  return 0;
}

}  // namespace sedonset
