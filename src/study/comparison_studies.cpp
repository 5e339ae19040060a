#include "study/comparison_studies.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <stdexcept>

#include "analysis/bed_profiles.hpp"
#include "analysis/lift_fit.hpp"
#include "io/files.hpp"
#include "io/run_plan.hpp"
#include "study/levels.hpp"
#include "study/plots.hpp"

namespace sedonset {

namespace {

using Row = std::map<std::string, std::string>;

double number(const Row& r, const char* key) {
  const auto it = r.find(key);
  return it == r.end() || it->second.empty() ? NAN : std::stod(it->second);
}
std::string text(const Row& r, const char* key) {
  const auto it = r.find(key);
  return it == r.end() ? "" : it->second;
}

std::vector<Row> table(const std::filesystem::path& file, const char* what) {
  if (!std::filesystem::is_regular_file(file))
    throw std::runtime_error(fmt::format("{}: no such file ({})", file.string(), what));
  return read_csv_table(file);
}

std::string restitution_label(double e) { return fmt::format("e_{:g}", e); }

/// Mean, standard error and minimum of the mobilised members' Θ_f.
struct OnsetStats {
  int members = 0, mobilised = 0, censored = 0, failed = 0;
  double mean = NAN, sem = NAN, min = NAN;
};

OnsetStats onset_stats(const std::vector<OnsetRow>& rows, const std::string& group, double re) {
  OnsetStats s;
  std::vector<double> v;
  for (const OnsetRow& r : rows) {
    if (r.group != group || std::abs(r.re_star - re) > 1e-9 * re) continue;
    ++s.members;
    s.censored += r.status == "static";
    s.failed += r.status == "failed";
    if (r.status == "mobilised" && std::isfinite(r.theta_f)) v.push_back(r.theta_f);
  }
  s.mobilised = static_cast<int>(v.size());
  if (v.empty()) return s;
  mean_sem(v, s.mean, s.sem);
  s.min = *std::min_element(v.begin(), v.end());
  return s;
}

}  // namespace

std::string lift_label(double lambda) { return fmt::format("lambda_{:g}", lambda); }

bool write_lift(const std::filesystem::path& dir, const std::vector<double>& lambdas, int bootstrap, std::uint64_t seed,
                bool plot, std::ostream& out, std::ostream& log) {
  std::map<std::string, double> lambda_of;
  for (double l : lambdas) lambda_of[lift_label(l)] = l;
  std::vector<LiftPoint> pts;
  std::vector<std::string> states;
  for (const Row& r : table(dir / "threshold.csv", "a lift study folder holds threshold.csv")) {
    const auto it = lambda_of.find(text(r, "group"));
    if (it == lambda_of.end()) continue;
    const std::string state = text(r, "state");
    const double tc = number(r, "theta_c");
    const double lo = number(r, "theta_lo"), hi = number(r, "theta_hi");
    pts.push_back({number(r, "re_star"), it->second, state == "bracketed" ? tc : 0.0, std::isfinite(lo) ? lo : 0.0,
                   std::isfinite(hi) ? hi : 0.0});
    states.push_back(state);
  }
  const LiftFit f = fit_lift(pts, bootstrap, seed);
  if (!f.ok) {
    log << "sedonset lift: no Re* has a bracketed Θc at λ = 0 and at some λ > 0; c cannot be fitted\n";
    return false;
  }
  std::map<double, double> zero;
  for (const LiftPoint& p : pts)
    if (p.lambda == 0.0 && p.theta_c > 0) zero[p.re_star] = p.theta_c;
  std::string csv = "re_star,lambda,theta_c,theta_lo,theta_hi,state,theta_c_model,c,c_lo,c_hi\n";
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const LiftPoint& p = pts[k];
    const auto z = zero.find(p.re_star);
    const double model = z == zero.end() ? NAN : lift_model(z->second, f.c, p.lambda);
    csv += fmt::format("{:.10g},{:g},{},{},{},{},{},{:.10g},{:.10g},{:.10g}\n", p.re_star, p.lambda,
                       p.theta_c > 0 ? csv_number(p.theta_c) : "", p.lo > 0 ? csv_number(p.lo) : "",
                       p.hi > 0 ? csv_number(p.hi) : "", states[k], csv_number(model), f.c, f.c_lo, f.c_hi);
  }
  write_file_atomic(dir / "lift.csv", csv);
  out << fmt::format("lift: c = {:.4g} [{:.4g}, {:.4g}] (95 %), from {} Re* values and {} lifted thresholds\n", f.c,
                     f.c_lo, f.c_hi, f.re_values, f.points);
  if (plot && draw_plot("lift", dir, "", log)) out << fmt::format("plot: {}\n", (dir / "lift.png").string());
  return true;
}

int run_hysteresis(Executor& ex, const StudyInput& in, const HysteresisOptions& opt, std::atomic<bool>* interrupt,
                   std::ostream& out, std::ostream& log) {
  struct Set {
    std::string name;
    StudyInput input;
    std::vector<double> restitutions;  ///< empty: the config's own e_n
  };
  std::vector<Set> sets{{"main", in, opt.restitutions}};
  if (opt.reference) sets.push_back({"reference", *opt.reference, {}});
  std::string csv =
      "set,config,drag,e_n,re_star,theta_c,theta_c_lo,theta_c_hi,state,onset_members,onset_mobilised,"
      "onset_censored,onset_failed,onset_theta_f_mean,onset_theta_f_sem,onset_theta_f_min,onset_over_cessation,"
      "onset_sizes,onset_theta_c,onset_theta_c_lo,onset_theta_c_hi,onset_theta_c_over_cessation,cessation_set\n";
  // The cessation-only overrides, as one CSV field (quoted when a value holds a comma).
  std::string cset;
  for (const std::string& o : opt.cessation_overrides) cset += (cset.empty() ? "" : ";") + o;
  if (cset.find_first_of(",\"") != std::string::npos) {
    std::string q = "\"";
    for (char ch : cset) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    cset = q + "\"";
  }
  std::filesystem::create_directories(in.out);
  for (const Set& set : sets) {
    const std::filesystem::path base = set.name == "main" ? in.out : in.out / "reference";
    PlanResult pr = plan_from_text(set.input.config_text, set.input.source, set.input.overrides);
    if (!pr.plan) {
      for (const std::string& e : pr.errors) log << "sedonset: " << set.input.source << ": " << e << "\n";
      return 2;
    }
    const std::string drag = to_string(pr.plan->fluid_inputs.drag);
    struct Entry {
      std::string label;
      double e_n;
      std::vector<std::string> overrides;
    };
    std::vector<Entry> entries;
    if (set.restitutions.empty())
      entries.push_back({"e_" + fmt::format("{:g}", pr.plan->config.real("contact.restitution")),
                         pr.plan->config.real("contact.restitution"),
                         {}});
    for (double e : set.restitutions)
      entries.push_back({restitution_label(e), e, {fmt::format("contact.restitution={:.17g}", e)}});

    // 1. Cessation: one threshold search per (e_n, Re*).
    StudyInput ci = set.input;
    ci.out = base / "cessation";
    ci.plot = false;
    ci.overrides.insert(ci.overrides.end(), opt.cessation_overrides.begin(), opt.cessation_overrides.end());
    ThresholdOptions to = opt.threshold;
    to.re_stars.clear(), to.labels.clear(), to.overrides.clear();
    for (const Entry& en : entries)
      for (double re : opt.re_stars)
        to.re_stars.push_back(re), to.labels.push_back(en.label), to.overrides.push_back(en.overrides);
    if (!in.quiet)
      log << fmt::format("sedonset hysteresis: {} ({}): cessation, {} searches\n", set.name, set.input.source,
                         to.re_stars.size());
    if (const int rc = run_threshold(ex, ci, to, interrupt, out, log); rc != 0) return rc;
    std::map<std::pair<std::string, std::string>, Row> tc;  // (label, re_star text) → threshold row
    for (const Row& r : table(ci.out / "threshold.csv", "written by the cessation step"))
      tc[{text(r, "group"), text(r, "re_star")}] = r;

    // 2. Onset: ramps from beds prepared at half the bracket's lower end.
    OnsetStudyOptions oo;
    oo.members = opt.onset_members;
    oo.base_seed = opt.threshold.base_seed;
    oo.sizes = opt.onset_sizes;
    oo.axis = opt.axis;
    oo.bootstrap = opt.bootstrap;
    for (const Entry& en : entries)
      for (double re : opt.re_stars) {
        const Row& r = tc[{en.label, fmt::format("{:.10g}", re)}];
        const double lo = number(r, "theta_lo");
        if (text(r, "state") != "bracketed" || !(lo > 0)) continue;  // no Θc: nothing to prepare below
        std::vector<std::string> o = en.overrides;
        o.push_back(fmt::format("onset.theta_prep={:.17g}", 0.5 * lo));
        oo.re_stars.push_back(re), oo.labels.push_back(en.label), oo.overrides.push_back(o);
      }
    std::vector<OnsetRow> rows;
    std::map<std::pair<std::string, std::string>, Row> weibull;  // (label, re_star text) → joint-fit row
    if (!oo.re_stars.empty()) {
      StudyInput oi = set.input;
      oi.out = base / "onset";
      oi.plot = false;
      oi.overrides.push_back("run.protocol=\"onset\"");
      if (!in.quiet)
        log << fmt::format("sedonset hysteresis: {} ({}): onset, {} ensembles of {} ramps\n", set.name,
                           set.input.source, oo.re_stars.size(), oo.members);
      if (const int rc = run_onset(ex, oi, oo, interrupt, out, log); rc != 0) return rc;
      rows = read_onset_csv(oi.out / "onset.csv");
      // The large-bed limit of onset (MODEL.md §8): the Θc of the joint Weibull fit over the
      // sizes, which run_onset wrote (one row per size, the fit's Θc on each).
      if (std::filesystem::exists(oi.out / "weibull.csv"))
        for (const Row& w : table(oi.out / "weibull.csv", "written by the onset step"))
          weibull[{text(w, "group"), text(w, "re_star")}] = w;
    }
    for (const Entry& en : entries)
      for (double re : opt.re_stars) {
        const Row& r = tc[{en.label, fmt::format("{:.10g}", re)}];
        const OnsetStats s = onset_stats(rows, en.label, re);
        const double theta_c = text(r, "state") == "bracketed" ? number(r, "theta_c") : NAN;
        const std::size_t sizes = opt.onset_sizes.empty() ? 1 : opt.onset_sizes.size();
        const auto w = weibull.find({en.label, fmt::format("{:.10g}", re)});
        // The joint fit's Θc is a limit over sizes: with one size it is a three-parameter
        // fit of one bed, not that limit, so it is reported only for two sizes or more.
        const bool joint = w != weibull.end() && sizes >= 2;
        const double wc = joint ? number(w->second, "theta_c") : NAN;
        csv += fmt::format("{},{},{},{:g},{:.10g},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", set.name,
                           set.input.source, drag, en.e_n, re, csv_number(theta_c), text(r, "theta_lo"),
                           text(r, "theta_hi"), text(r, "state"), s.members, s.mobilised, s.censored, s.failed,
                           csv_number(s.mean), csv_number(s.sem), csv_number(s.min), csv_number(s.mean / theta_c),
                           sizes, csv_number(wc), joint ? text(w->second, "theta_c_lo") : "",
                           joint ? text(w->second, "theta_c_hi") : "", csv_number(wc / theta_c), cset);
      }
  }
  write_file_atomic(in.out / "hysteresis.csv", csv);
  out << fmt::format("hysteresis: {}\n", (in.out / "hysteresis.csv").string());
  if (in.plot && draw_plot("hysteresis", in.out, "", log))
    out << fmt::format("plot: {}\n", (in.out / "hysteresis.png").string());
  return 0;
}

bool write_profiles(const std::filesystem::path& study_dir, const std::filesystem::path& out_dir, bool plot,
                    std::ostream& out, std::ostream& log) {
  const std::vector<Row> thresholds = table(study_dir / "threshold.csv", "a threshold study folder holds it");
  const std::vector<Row> runs = table(study_dir / "runs.csv", "a threshold study folder holds it");
  std::string by_re =
      "group,re_star,theta,members_moving,z_max,z_max_sem,bed_surface,layer_lo,layer_hi,velocity_ratio,"
      "ax_mobile,hops,hop_rate,hop_duration,hop_length,hop_height,vx_depth1,vx_depth2\n";
  std::string at = "group,re_star,theta,z,phi,vx_grain,vx_fluid,ax_over_theta_g\n";
  int written = 0;
  for (const Row& t : thresholds) {
    const std::string group = text(t, "group"), re = text(t, "re_star"), theta = text(t, "theta_hi");
    if (theta.empty()) {
      log << fmt::format("sedonset profiles: {}Re* = {}: no mobile level, no profile\n",
                         group.empty() ? "" : group + ", ", re);
      continue;
    }
    std::vector<ProfileTable> members;
    std::vector<double> zmax, surface, rate;
    double hops = 0, dur = 0, len = 0, hgt = 0;  // pooled over the members' hops
    for (const Row& r : runs) {
      if (text(r, "group") != group || text(r, "re_star") != re || text(r, "theta") != theta ||
          text(r, "status") != "moving")
        continue;
      const std::filesystem::path d = study_dir / text(r, "dir");
      ProfileTable p;
      for (const Row& b : table(d / "profiles.csv", "a run folder holds it")) {
        p.z.push_back(number(b, "z"));
        p.phi.push_back(number(b, "phi"));
        p.vx_grain.push_back(number(b, "vx_grain"));
        p.vx_fluid.push_back(number(b, "vx_fluid"));
        p.ax_over_theta_g.push_back(number(b, "ax_over_theta_g"));
      }
      members.push_back(std::move(p));
      const nlohmann::json j = nlohmann::json::parse(read_file(d / "summary.json"));
      zmax.push_back(j.at("z_max").get<double>());
      surface.push_back(j.at("bed_surface").get<double>());
      if (j.contains("hops")) {  // runs of sedonset before 2026-12-15 have none
        const double h = j.at("hops").get<double>();
        rate.push_back(j.at("hop_rate").get<double>());
        if (h > 0) {
          hops += h;
          dur += h * j.at("hop_duration").get<double>();
          len += h * j.at("hop_length").get<double>();
          hgt += h * j.at("hop_height").get<double>();
        }
      }
    }
    if (members.empty()) continue;
    const ProfileTable m = mean_profiles(members);
    const MobileLayer l = mobile_layer(m);
    double zm = NAN, sem = NAN, sf = NAN, unused = NAN;
    mean_sem(zmax, zm, sem);
    mean_sem(surface, sf, unused);
    double hop_rate = NAN;
    mean_sem(rate, hop_rate, unused);
    const double inv = hops > 0 ? 1.0 / hops : NAN;
    // Creep: the mean grain v_x one and two diameters below the bed surface.
    auto vx_at = [&](double z) -> double {
      for (std::size_t b = 0; b + 1 < m.z.size(); ++b)
        if (m.z[b] <= z && z < m.z[b + 1])
          return m.vx_grain[b] + (m.vx_grain[b + 1] - m.vx_grain[b]) * (z - m.z[b]) / (m.z[b + 1] - m.z[b]);
      return NAN;
    };
    by_re += fmt::format("{},{},{},{},{:.10g},{},{:.10g},{},{},{},{},{},{},{},{},{},{},{}\n", group, re, theta,
                         members.size(), zm, csv_number(sem), sf, l.ok ? csv_number(l.lo) : "",
                         l.ok ? csv_number(l.hi) : "", l.ok ? csv_number(l.velocity_ratio) : "",
                         l.ok ? csv_number(l.ax_mean) : "", rate.empty() ? "" : fmt::format("{:g}", hops),
                         csv_number(hop_rate), csv_number(dur * inv), csv_number(len * inv), csv_number(hgt * inv),
                         csv_number(vx_at(sf - 1.0)), csv_number(vx_at(sf - 2.0)));
    for (std::size_t b = 0; b < m.z.size(); ++b)
      at += fmt::format("{},{},{},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}\n", group, re, theta, m.z[b], m.phi[b],
                        m.vx_grain[b], m.vx_fluid[b], m.ax_over_theta_g[b]);
    ++written;
  }
  if (written == 0) {
    log << "sedonset profiles: no Re* has moving members at a mobile level\n";
    return false;
  }
  std::filesystem::create_directories(out_dir);
  write_file_atomic(out_dir / "profiles_by_re.csv", by_re);
  write_file_atomic(out_dir / "profiles_at_threshold.csv", at);
  out << fmt::format("profiles of {} Re* value{}: {}\n", written, written == 1 ? "" : "s",
                     (out_dir / "profiles_by_re.csv").string());
  if (plot && draw_plot("profiles", out_dir, "", log))
    out << fmt::format("plot: {}\n", (out_dir / "profiles.png").string());
  return true;
}

}  // namespace sedonset
