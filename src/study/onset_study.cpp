#include "study/onset_study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <ostream>
#include <stdexcept>

#include "analysis/weibull.hpp"
#include "fluid/geometry.hpp"
#include "io/files.hpp"
#include "io/run_plan.hpp"
#include "study/levels.hpp"
#include "study/plots.hpp"

namespace sedonset {

std::string to_string(SizeAxis a) { return a == SizeAxis::kLength ? "length" : "fill"; }

namespace {

/// One (Re*, size) ensemble.
struct Group {
  std::string entry;  ///< OnsetStudyOptions::labels[i], or empty
  double re_star = 0.0;
  double size = 0.0;
  std::size_t n = 0;
  std::string label;
  std::vector<std::string> overrides;
};

/// Grains that fill a box lx × ly (3D) to height `fill` at the nominal packing phi_bed.
std::size_t grains_for(const RunPlan& p, double lx, double fill) {
  const double r_s = 0.5 * p.sizes.small, r_l = 0.5 * p.sizes.large;
  const double mean = p.dim == 2 ? 0.5 * (geometry::measure<2>(r_s) + geometry::measure<2>(r_l))
                                 : 0.5 * (geometry::measure<3>(r_s) + geometry::measure<3>(r_l));
  const double area = p.dim == 2 ? lx : lx * p.ly;
  return static_cast<std::size_t>(std::max(2.0, std::round(p.config.real("system.phi_bed") * fill * area / mean)));
}

std::string size_label(SizeAxis axis, double size) {
  return fmt::format("{}_{:g}", axis == SizeAxis::kLength ? "W" : "H", size);
}

double value_or_nan(const std::string& s) { return s.empty() ? NAN : std::stod(s); }

}  // namespace

std::string onset_csv(const std::vector<OnsetRow>& rows) {
  std::string csv = "group,re_star,size_axis,size,n,member,seed,status,theta_f,t_m,q_steady,t_end,wall_seconds,dir\n";
  for (const OnsetRow& r : rows)
    csv += fmt::format("{},{:.10g},{},{:.10g},{},{},{},{},{},{},{},{},{:.3f},{}\n", r.group, r.re_star, r.axis, r.size,
                       r.n, r.member, r.seed, r.status, csv_number(r.theta_f), csv_number(r.t_m),
                       csv_number(r.q_steady), csv_number(r.t_end), r.wall_seconds, r.dir);
  return csv;
}

std::vector<OnsetRow> read_onset_csv(const std::filesystem::path& file) {
  if (!std::filesystem::is_regular_file(file))
    throw std::runtime_error(fmt::format("{}: no such file (an onset study folder holds onset.csv)", file.string()));
  std::vector<OnsetRow> rows;
  std::size_t line_no = 1;
  for (const auto& f : read_csv_table(file)) {
    ++line_no;
    auto at = [&](const char* name) -> const std::string& {
      const auto it = f.find(name);
      if (it == f.end()) throw std::runtime_error(fmt::format("{}: no column {}", file.string(), name));
      return it->second;
    };
    OnsetRow r;
    try {
      if (f.count("group")) r.group = f.at("group");
      r.re_star = std::stod(at("re_star"));
      r.axis = at("size_axis");
      r.size = std::stod(at("size"));
      r.n = static_cast<std::size_t>(std::stoul(at("n")));
      r.member = std::stoi(at("member"));
      r.seed = std::stoull(at("seed"));
      r.status = at("status");
      r.theta_f = value_or_nan(at("theta_f"));
      r.t_m = value_or_nan(at("t_m"));
      r.q_steady = value_or_nan(at("q_steady"));
      r.t_end = value_or_nan(at("t_end"));
      r.wall_seconds = value_or_nan(at("wall_seconds"));
      r.dir = at("dir");
    } catch (const std::logic_error&) {  // std::stod and friends
      throw std::runtime_error(fmt::format("{}:{}: not a number where onset.csv has one", file.string(), line_no));
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

bool write_weibull(const std::filesystem::path& out_dir, const std::vector<OnsetRow>& rows,
                   std::optional<double> theta_c, int bootstrap, std::uint64_t seed, bool plot, std::ostream& out,
                   std::ostream& log) {
  // Per Re*, per size: the mobilised members' Θ_f (sizes sorted).
  std::map<std::pair<std::string, double>, std::map<double, std::vector<const OnsetRow*>>> by;
  for (const OnsetRow& r : rows) by[{r.group, r.re_star}][r.size].push_back(&r);
  std::string csv =
      "group,re_star,size_axis,size,n,members,mobilised,censored,failed,mean_theta_f,theta_c,theta_c_lo,theta_c_hi,"
      "theta_c_given,alpha,alpha_lo,alpha_hi,beta,beta_lo,beta_hi,mean_excess,ks_d,ks_p,slope,slope_lo,slope_hi,"
      "minus_inv_alpha,minus_inv_alpha_lo,minus_inv_alpha_hi\n";
  std::string collapse = "group,re_star,size,excess_over_mean,cdf\n";
  std::string tm = "group,re_star,theta_lo,theta_hi,theta_mid,t_m_mean,t_m_sem,count\n";
  bool any = false;
  out << fmt::format("{:>9} {:>8} {:>5} {:>9} {:>10} {:>22} {:>20} {:>9} {:>7} {:>24}\n", "Re*", "size", "fits",
                     "⟨Θ_f⟩", "Θc", "α [95 %]", "β [95 %]", "KS p", "", "slope [95 %] vs −1/α");
  for (const auto& [key, sizes] : by) {
    const std::string& grp = key.first;
    const double re = key.second;
    const std::string gp = grp.empty() ? "" : grp + ", ";
    std::vector<std::vector<double>> samples;
    std::vector<double> used_sizes;
    struct Counts {
      std::size_t n = 0;
      std::string axis;
      int members = 0, mobilised = 0, censored = 0, failed = 0;
      double mean = NAN;
    };
    std::vector<Counts> counts;
    std::vector<double> all_theta, all_tm;
    for (const auto& [size, members] : sizes) {
      Counts c;
      std::vector<double> tf;
      for (const OnsetRow* r : members) {
        c.n = r->n, c.axis = r->axis, ++c.members;
        if (r->status == "mobilised" && std::isfinite(r->theta_f)) {
          tf.push_back(r->theta_f);
          if (std::isfinite(r->t_m)) all_theta.push_back(r->theta_f), all_tm.push_back(r->t_m);
        }
        c.censored += r->status == "static";
        c.failed += r->status == "failed";
      }
      c.mobilised = static_cast<int>(tf.size());
      if (tf.size() < 3) {
        log << fmt::format(
            "sedonset weibull: {}Re* = {:g}, size {:g}: {} mobilised members, too few to fit (3 needed)\n", gp, re,
            size, tf.size());
        continue;
      }
      double s = 0;
      for (double v : tf) s += v;
      c.mean = s / static_cast<double>(tf.size());
      samples.push_back(std::move(tf));
      used_sizes.push_back(size);
      counts.push_back(c);
    }
    if (samples.empty()) continue;
    const WeibullAnalysis a = analyse_weibull(samples, used_sizes, theta_c, bootstrap, seed);
    if (!a.fit.ok) {
      log << fmt::format("sedonset weibull: {}Re* = {:g}: the fit failed (Θ_f all equal, or not above --theta-c)\n", gp,
                         re);
      continue;
    }
    any = true;
    const WeibullModel& f = a.fit;
    const double inv = -1.0 / f.alpha;
    if (!theta_c && f.alpha < 1.0)
      log << fmt::format(
          "sedonset weibull: {}Re* = {:g}: α = {:.3g} < 1, where the three-parameter likelihood grows without bound "
          "as Θc approaches the smallest Θ_f; Θc is then not determined by these data (more ramps, or give "
          "--theta-c, e.g. the cessation Θc)\n",
          gp, re, f.alpha);
    for (std::size_t g = 0; g < samples.size(); ++g) {
      const Counts& c = counts[g];
      csv += fmt::format(
          "{},{:.10g},{},{:.10g},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", grp, re,
          c.axis, used_sizes[g], c.n, c.members, c.mobilised, c.censored, c.failed, csv_number(c.mean),
          csv_number(f.theta_c), csv_number(a.theta_c.lo), csv_number(a.theta_c.hi), theta_c ? "true" : "false",
          csv_number(f.alpha), csv_number(a.alpha.lo), csv_number(a.alpha.hi), csv_number(f.beta[g]),
          csv_number(a.beta[g].lo), csv_number(a.beta[g].hi), csv_number(a.mean_excess[g]), csv_number(a.ks[g]),
          csv_number(a.ks_p[g]), csv_number(a.slope), csv_number(a.slope_ci.lo), csv_number(a.slope_ci.hi),
          csv_number(inv), csv_number(-1.0 / a.alpha.lo), csv_number(-1.0 / a.alpha.hi));
      std::vector<double> y = samples[g];
      std::sort(y.begin(), y.end());
      for (std::size_t i = 0; i < y.size(); ++i)
        collapse += fmt::format("{},{:.10g},{:.10g},{:.10g},{:.10g}\n", grp, re, used_sizes[g],
                                (y[i] - f.theta_c) / a.mean_excess[g],
                                (static_cast<double>(i) + 0.5) / static_cast<double>(y.size()));
      out << fmt::format("{}{:>9.4g} {:>8g} {:>5} {:>9.4g} {:>10.4g} {:>22} {:>20} {:>9.3g} {:>7} {:>24}\n",
                         grp.empty() ? "" : fmt::format("{:<12}", grp), re, used_sizes[g], c.mobilised, c.mean,
                         f.theta_c, fmt::format("{:.3g} [{:.3g}, {:.3g}]", f.alpha, a.alpha.lo, a.alpha.hi),
                         fmt::format("{:.3g} [{:.3g}, {:.3g}]", f.beta[g], a.beta[g].lo, a.beta[g].hi), a.ks_p[g],
                         c.censored ? fmt::format("{} cens", c.censored) : "",
                         std::isfinite(a.slope) ? fmt::format("{:.3g} [{:.3g}, {:.3g}] vs {:.3g}", a.slope,
                                                              a.slope_ci.lo, a.slope_ci.hi, inv)
                                                : "–");
    }
    // t_m against Θ_f (all sizes): means in up to 8 bins of equal width in ln Θ_f.
    if (!all_theta.empty()) {
      const double lo = *std::min_element(all_theta.begin(), all_theta.end());
      const double hi = *std::max_element(all_theta.begin(), all_theta.end());
      const int bins = hi > lo ? std::min<int>(8, std::max<int>(1, static_cast<int>(all_theta.size()) / 5)) : 1;
      const double w = bins > 1 ? std::log(hi / lo) / bins : 0.0;
      std::vector<std::vector<double>> in(static_cast<std::size_t>(bins));
      for (std::size_t k = 0; k < all_theta.size(); ++k) {
        const int b = w > 0 ? std::min(bins - 1, static_cast<int>(std::log(all_theta[k] / lo) / w)) : 0;
        in[static_cast<std::size_t>(b)].push_back(all_tm[k]);
      }
      for (int b = 0; b < bins; ++b) {
        const auto& v = in[static_cast<std::size_t>(b)];
        if (v.empty()) continue;
        double m = NAN, sem = NAN;
        mean_sem(v, m, sem);
        const double t_lo = lo * std::exp(w * b), t_hi = w > 0 ? lo * std::exp(w * (b + 1)) : hi;
        tm += fmt::format("{},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{},{}\n", grp, re, t_lo, t_hi,
                          std::sqrt(t_lo * t_hi), m, csv_number(sem), v.size());
      }
    }
  }
  if (!any) {
    log << "sedonset weibull: nothing to fit (each Re* needs a size with at least 3 mobilised members)\n";
    return false;
  }
  std::filesystem::create_directories(out_dir);
  write_file_atomic(out_dir / "weibull.csv", csv);
  write_file_atomic(out_dir / "weibull_collapse.csv", collapse);
  write_file_atomic(out_dir / "tm.csv", tm);
  if (plot && draw_plot("weibull", out_dir, "", log))
    out << fmt::format("plot: {}\n", (out_dir / "weibull.png").string());
  return true;
}

int run_onset(Executor& ex, const StudyInput& in, const OnsetStudyOptions& opt, std::atomic<bool>* interrupt,
              std::ostream& out, std::ostream& log) {
  PlanResult base = plan_from_text(in.config_text, in.source, in.overrides);
  if (!base.plan) {
    for (const std::string& e : base.errors) log << "sedonset: " << e << "\n";
    return 2;
  }
  const RunPlan& bp = *base.plan;
  const double fill = bp.config.real("system.fill_height");
  std::vector<Group> groups;
  for (std::size_t ei = 0; ei < opt.re_stars.size(); ++ei) {
    const double re = opt.re_stars[ei];
    const std::string entry = ei < opt.labels.size() ? opt.labels[ei] : "";
    const std::vector<std::string> extra = ei < opt.overrides.size() ? opt.overrides[ei] : std::vector<std::string>{};
    const std::string prefix = entry.empty() ? "" : entry + "/";
    if (opt.sizes.empty()) {
      groups.push_back({entry, re, bp.lx, bp.n, prefix + "box", extra});
      continue;
    }
    for (double s : opt.sizes) {
      Group g{entry, re, s, 0, prefix + size_label(opt.axis, s), extra};
      const double lx = opt.axis == SizeAxis::kLength ? s : bp.lx;
      g.n = grains_for(bp, lx, opt.axis == SizeAxis::kLength ? fill : s);
      g.overrides.push_back(fmt::format("system.lx={:.17g}", lx));
      g.overrides.push_back(fmt::format("system.n={}", g.n));
      if (bp.dim == 3) g.overrides.push_back(fmt::format("system.ly={:.17g}", bp.ly));
      if (opt.axis == SizeAxis::kFill) g.overrides.push_back(fmt::format("system.fill_height={:.17g}", s));
      groups.push_back(std::move(g));
    }
  }
  write_study_header(in, {{"study", "onset"},
                          {"source", in.source},
                          {"overrides", in.overrides},
                          {"re_star", opt.re_stars},
                          {"labels", opt.labels},
                          {"group_overrides", opt.overrides},
                          {"size_axis", opt.sizes.empty() ? "box" : to_string(opt.axis)},
                          {"sizes", opt.sizes},
                          {"members", opt.members},
                          {"base_seed", opt.base_seed},
                          {"beds", opt.beds},
                          {"theta_c", opt.theta_c ? nlohmann::ordered_json(*opt.theta_c) : nlohmann::ordered_json()},
                          {"bootstrap", opt.bootstrap}});

  StudyRunner runner(ex, in, interrupt, log);
  runner.set_onset();
  std::vector<std::string> labels;
  std::vector<std::vector<std::string>> overrides;
  for (const Group& g : groups) labels.push_back(g.label), overrides.push_back(g.overrides);
  runner.set_groups(labels, overrides);
  runner.set_remaining_estimate([] { return std::size_t{0}; });
  for (std::size_t gi = 0; gi < groups.size(); ++gi)
    for (int m = 0; m < opt.members; ++m)
      runner.submit({gi, 0, m, groups[gi].re_star, 0.0, member_seed(opt.base_seed, m),
                     opt.beds.empty() ? std::string() : opt.beds[static_cast<std::size_t>(m)]});

  while (runner.in_flight() > 0) {
    if (runner.interrupted()) return interrupted_exit(runner, in, log);
    const std::vector<MemberResult> got = runner.wait();
    if (const std::string e = error_of(got); !e.empty()) return error_exit(runner, e, log);
    for (const MemberResult& m : got) {
      const Group& g = groups[m.key.group];
      const RunRecord& r = m.record;
      runner.note(fmt::format("Re* = {:<8g} {:<8} m{:02}  {}{}", g.re_star, g.label, m.key.member, r.status,
                              r.status == "mobilised"
                                  ? fmt::format(" at Θ_f = {:.4g}, t_m = {}", r.theta_f,
                                                std::isfinite(r.t_m) ? fmt::format("{:.3g}", r.t_m) : "–")
                              : r.message.empty() ? ""
                                                  : ": " + r.message));
    }
    runner.append_runs_csv();
  }
  if (runner.interrupted()) return interrupted_exit(runner, in, log);
  runner.write_runs_csv();
  runner.finish_progress();

  std::vector<OnsetRow> rows;
  for (const MemberResult& m : runner.results()) {
    const Group& g = groups[m.key.group];
    const RunRecord& r = m.record;
    OnsetRow row;
    row.group = g.entry;
    row.re_star = g.re_star;
    row.axis = opt.sizes.empty() ? "box" : to_string(opt.axis);
    row.size = g.size;
    row.n = g.n;
    row.member = m.key.member;
    row.seed = m.key.seed;
    row.status = r.status;
    row.theta_f = r.theta_f;
    row.t_m = r.t_m;
    row.q_steady = r.status == "mobilised" ? r.q_star : NAN;
    row.t_end = r.t_end;
    row.wall_seconds = r.wall_seconds;
    row.dir = std::filesystem::relative(runner.run_dir(m.key), in.out).string();
    rows.push_back(std::move(row));
  }
  write_file_atomic(in.out / "onset.csv", onset_csv(rows));
  out << fmt::format("{} onset runs ({} reused); outputs in {}\n", rows.size(), runner.reused(), in.out.string());
  // The analysis reads the rows back, so `sedonset weibull` on this folder gives the same numbers.
  write_weibull(in.out, read_onset_csv(in.out / "onset.csv"), opt.theta_c, opt.bootstrap, 8, in.plot, out, log);
  return 0;
}

}  // namespace sedonset
