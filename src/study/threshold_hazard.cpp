#include "study/threshold_hazard.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <map>
#include <memory>

#include "io/run_plan.hpp"

namespace sedonset {

namespace {
/// A state for the CSV: the fit's reason without commas (the column is one cell).
std::string cell_text(std::string s) {
  for (char& c : s)
    if (c == ',') c = ';';
  return s;
}

std::string time_label(double t) { return fmt::format("{:g}", t); }
}  // namespace

std::string ThresholdHazard::state() const {
  if (!fit.ok) return fit.why;
  return fit.rejected ? "rejected" : "fitted";
}

std::function<double(double)> run_length_at(std::string config_text, std::string source,
                                            std::vector<std::string> overrides) {
  auto memo = std::make_shared<std::map<double, double>>();
  return
      [text = std::move(config_text), src = std::move(source), overrides = std::move(overrides), memo](double theta) {
        if (auto it = memo->find(theta); it != memo->end()) return it->second;
        std::vector<std::string> here = overrides;
        here.push_back(fmt::format("fluid.theta={:.17g}", theta));
        const PlanResult pr = plan_from_text(text, src, here);
        return (*memo)[theta] = pr.plan ? pr.plan->cessation.t_max : std::numeric_limits<double>::quiet_NaN();
      };
}

std::vector<ArrestObservation> arrest_observations(double theta, const std::vector<MemberResult>& members) {
  std::vector<ArrestObservation> obs;
  for (const MemberResult& m : members) {
    const RunRecord& r = m.record;
    if (r.status == "stopped") obs.push_back({theta, r.t_stop, true});
    if (r.status == "moving") obs.push_back({theta, r.t_end, false});
  }
  return obs;
}

ThresholdHazard threshold_hazard(const std::vector<HazardLevel>& levels, double theta_c, double cap,
                                 double cap_advective, const HazardSettings& s) {
  ThresholdHazard h;
  h.cap = cap;
  h.cap_advective = cap_advective;
  std::vector<ArrestObservation> obs;
  const double reach = std::log1p(s.range);
  if (theta_c > 0.0)
    for (const HazardLevel& l : levels) {
      if (!(std::abs(std::log(l.theta / theta_c)) <= reach + 1e-12)) continue;
      const std::vector<ArrestObservation> o = arrest_observations(l.theta, *l.members);
      obs.insert(obs.end(), o.begin(), o.end());
    }
  if (obs.empty()) {
    h.fit.why = "no finished member near Θc";
  } else {
    h.fit = fit_arrest_hazard(obs, s.delay);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  h.at_cap = h.fit.ok ? theta_at_time(h.fit, cap) : ThetaAtTime{nan, nan};
  for (double t : s.times) h.at.push_back(h.fit.ok ? theta_at_time(h.fit, t) : ThetaAtTime{nan, nan});
  return h;
}

std::string hazard_line(const std::string& label, double re_star, const ThresholdHazard& h,
                        const std::vector<double>& times) {
  const ArrestHazardFit& f = h.fit;
  std::string line = fmt::format("arrest hazard, {}Re* = {:g}: ", label.empty() ? "" : label + ", ", re_star);
  if (!f.ok) return fmt::format("{}not fitted: {}\n", line, f.why);
  line += fmt::format(
      "λ = exp(A + bΘ), b = {:.3g} ± {:.2g}, k = {:.3g} ± {:.2g} ({} levels, {} arrests; form {}, p = {:.2g})", f.b,
      f.se_b, f.k, f.se_k, f.levels, f.arrests, f.rejected ? "rejected" : "not rejected", f.p_value);
  auto at = [](double t, const ThetaAtTime& a) {
    return std::isfinite(a.theta) ? fmt::format("Θc({:.4g} t0) = {:.4g} ± {:.2g}", t, a.theta, a.se)
                                  : fmt::format("Θc({:.4g} t0): –", t);
  };
  if (std::isfinite(h.cap)) line += fmt::format("; {} (the cap)", at(h.cap, h.at_cap));
  // Beyond the runs' length Θc(T) extrapolates the law in time: it held on the viscous
  // plateau and failed on the turbulent one (MODEL.md §8), so the line says which.
  for (std::size_t j = 0; j < times.size() && j < h.at.size(); ++j)
    line += fmt::format(", {}{}", at(times[j], h.at[j]), times[j] > h.cap ? " (extrapolated)" : "");
  line += '\n';
  return line;
}

std::string hazard_csv_header(const std::vector<double>& times) {
  std::string h =
      ",t_cap,t_cap_advective,hazard,hazard_levels,hazard_members,hazard_arrests,hazard_A,hazard_A_err,hazard_b,"
      "hazard_b_err,hazard_k,hazard_k_err,hazard_delay,hazard_deviance,hazard_dof,hazard_p,theta_c_cap,"
      "theta_c_cap_err";
  for (double t : times) h += fmt::format(",theta_c_at_{0}t0,theta_c_at_{0}t0_err", time_label(t));
  return h;
}

std::string hazard_csv_cells(const ThresholdHazard& h) {
  const ArrestHazardFit& f = h.fit;
  const auto cell = [&](double v) { return f.ok ? csv_number(v) : std::string(); };
  std::string c = fmt::format(",{},{},{},{},{},{}", csv_number(h.cap), csv_number(h.cap_advective),
                              cell_text(h.state()), f.levels, f.members, f.arrests);
  for (double v : {f.A, f.se_A, f.b, f.se_b, f.k, f.se_k}) c += fmt::format(",{}", cell(v));
  c += fmt::format(",{},{},{},{},{},{}", csv_number(f.delay), cell(f.deviance), f.ok ? std::to_string(f.dof) : "",
                   cell(f.p_value), csv_number(h.at_cap.theta), csv_number(h.at_cap.se));
  for (const ThetaAtTime& a : h.at) c += fmt::format(",{},{}", csv_number(a.theta), csv_number(a.se));
  return c;
}

}  // namespace sedonset
