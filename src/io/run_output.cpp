#include "io/run_output.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/state_hash.hpp"
#include "io/files.hpp"

namespace sedonset {

template <int D>
std::string xyz_frame(const Engine<D>& e) {
  const Grains<D>& g = e.grains();
  const Box<D>& box = e.box();
  double top = 1.0;
  for (std::size_t i = 0; i < g.size(); ++i) top = std::max(top, g.x[i][kZ<D>] + g.diameter[i]);
  const double ly = D == 3 ? box.length[D == 3 ? 1 : 0] : 1.0;
  // Asperity clusters: the shape in the header (units of each grain's D_i) and each
  // grain's orientation, so that a viewer can draw the asperities at
  // x + a D_i (cos(θ + 2πk/n), 0, sin(θ + 2πk/n)).
  const AsperityModel& am = e.params().asperity;
  const bool clusters = e.params().friction == Friction::kAsperity;
  const std::string shape =
      clusters ? fmt::format(" asperities={} asperity_diameter={:.10g} asperity_ring={:.10g}", am.n, am.d, am.a) : "";
  std::string out = fmt::format(
      "{}\nLattice=\"{:.10g} 0 0 0 {:.10g} 0 0 0 {:.10g}\" "
      "Properties=species:S:1:pos:R:3:velo:R:3:diameter:R:1:radius:R:1:size_class:S:1:id:I:1{} "
      "pbc=\"T {} F\" Time={:.10g} dim={}{}\n",
      g.size(), box.length[0], ly, top, clusters ? ":orientation:R:1" : "", D == 3 ? "T" : "F", e.time(), D, shape);
  // Rows in id order, whatever the current (spatially sorted) memory order.
  std::vector<std::size_t> by_id(g.size());
  for (std::size_t k = 0; k < g.size(); ++k) by_id[g.id[k]] = k;
  for (const std::size_t i : by_id) {
    Vec<D> x = g.x[i];
    box.wrap(x);
    const double y = D == 3 ? x[1] : 0.0;
    const double vy = D == 3 ? g.v[i][1] : 0.0;
    const bool small = g.species[i] == Species::kSmall;
    out += fmt::format("{} {:.10g} {:.10g} {:.10g} {:.10g} {:.10g} {:.10g} {:.10g} {:.10g} {} {}", small ? "H" : "He",
                       x[0], y, x[kZ<D>], g.v[i][0], vy, g.v[i][kZ<D>], g.diameter[i], 0.5 * g.diameter[i],
                       small ? "small" : "large", g.id[i]);
    out += clusters ? fmt::format(" {:.10g}\n", g.orientation[i]) : std::string("\n");
  }
  return out;
}

void add_run_fields(nlohmann::ordered_json& j, const RunPlan& plan, long steps) {
  j["re_star"] = plan.fluid_inputs.re_star;
  j["re_star_convention"] = to_string(plan.fluid_inputs.convention);
  j["tau_c"] = plan.tau_c;
  j["dt"] = plan.engine.dt;
  j["t_run_max"] = plan.cessation.t_max;
  j["steps"] = steps;
  j["n"] = plan.n;
  j["dim"] = plan.dim;
  j["lx"] = plan.lx;
  if (plan.dim == 3) j["ly"] = plan.ly;
  j["seed"] = plan.seed;
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--";
  const long s = std::lround(seconds);
  return s >= 3600 ? fmt::format("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60)
                   : fmt::format("{}:{:02}", s / 60, s % 60);
}

namespace {

std::string profiles_csv(const Profiles& p) {
  std::string out = "z,phi,vx_grain,vx_fluid,ax_over_theta_g\n";
  for (std::size_t k = 0; k < p.z.size(); ++k)
    out += fmt::format("{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}\n", p.z[k], p.phi[k], p.vx_grain[k], p.vx_fluid[k],
                       p.ax_over_theta_g[k]);
  return out;
}

template <int D>
RunOutcome run_dim(const RunPlan& plan, const RunOptions& opt, std::ostream& log) {
  namespace fs = std::filesystem;
  const fs::path dir = opt.out_dir;
  fs::create_directories(dir);
  write_file_atomic(dir / "config.toml", resolved_toml(plan, false));

  Engine<D> engine = build_engine<D>(plan, opt.threads);
  StreamingFile ts(dir / "timeseries.csv");
  ts.stream() << "t,q_star,mobile,kinetic_energy,a_max,v_max,z_top,z_max_mobile\n";

  CessationHooks hooks;
  hooks.interrupt = opt.interrupt;
  hooks.on_sample = [&](const Sample& s) {
    ts.stream() << fmt::format("{:.10g},{:.10g},{},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}\n", s.t, s.q_star, s.mobile,
                               s.kinetic_energy, s.a_max, s.v_max, s.z_top, s.z_max_mobile);
  };
  if (opt.progress) {
    double last_print = -1.0;
    hooks.on_check = [&, last_print](const Sample& s, double wall) mutable {
      if (last_print >= 0.0 && wall - last_print < 0.5) return;  // at most two lines a second
      last_print = wall;
      const double frac = s.t / plan.cessation.t_max;
      const double eta = frac > 0 ? wall * (1.0 - frac) / frac : NAN;
      log << fmt::format("\r  t = {:.1f}/{:.0f} ({:3.0f}%)  q* = {:.4g}  mobile = {}/{}  ETA {}   ", s.t,
                         plan.cessation.t_max, 100.0 * frac, s.q_star, s.mobile, plan.n, format_duration(eta))
          << std::flush;
    };
  }

  CessationResult r = run_cessation(engine, plan.cessation, hooks);
  if (opt.progress) log << "\n";
  ts.commit();
  write_file_atomic(dir / "profiles.csv", profiles_csv(r.profiles));
  write_file_atomic(dir / "final.xyz", xyz_frame(engine));

  const auto& c = plan.coeffs;
  nlohmann::ordered_json j;
  j["status"] = to_string(r.status);
  j["stopped"] = r.status == RunStatus::kStopped;
  j["t_stop"] = r.t_stop >= 0 ? nlohmann::ordered_json(r.t_stop) : nlohmann::ordered_json(nullptr);
  j["t_end"] = r.t_end;
  j["q_star"] = r.q_star;
  j["mobile"] = r.mobile;
  j["z_max"] = r.z_max;
  j["phi_bulk"] = r.bed.phi_bulk;
  // Hops in the final window (protocol/hops.hpp); the means are null without hops.
  auto finite = [](double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); };
  j["hops"] = r.hops.hops;
  j["hop_rate"] = r.hops.rate;
  j["hop_duration"] = finite(r.hops.mean_duration);
  j["hop_length"] = finite(r.hops.mean_length);
  j["hop_height"] = finite(r.hops.mean_height);
  j["bed_surface"] = r.bed.surface;
  j["theta"] = plan.fluid_inputs.theta;
  add_run_fields(j, plan, r.steps);
  for (const NamedValue& nv : named_values(c)) j[nv.name] = nv.value;
  j["neighbor_builds"] = engine.lists().builds();
  j["message"] = r.message;
  j["state_hash"] = hex64(state_hash(engine.grains()));  // core/state_hash.hpp
  j["wall_seconds"] = r.wall_seconds;
  j["particle_steps_per_second"] =
      r.wall_seconds > 0 ? static_cast<double>(plan.n) * static_cast<double>(r.steps) / r.wall_seconds : 0.0;
  write_file_atomic(dir / "summary.json", j.dump(2) + "\n");

  RunOutcome out{std::move(r), std::nullopt, 0};
  if (out.result.status == RunStatus::kFailed) out.exit_code = 3;
  if (out.result.status == RunStatus::kInterrupted) out.exit_code = 130;
  return out;
}

}  // namespace

RunOutcome execute_run(const RunPlan& plan, const RunOptions& opt, std::ostream& log) {
  if (plan.protocol == Protocol::kOnset) return execute_onset(plan, opt, log);
  return plan.dim == 2 ? run_dim<2>(plan, opt, log) : run_dim<3>(plan, opt, log);
}

template std::string xyz_frame<2>(const Engine<2>&);
template std::string xyz_frame<3>(const Engine<3>&);

}  // namespace sedonset
