#include "io/run_output.hpp"

#include <fmt/format.h>

#include <cmath>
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
  std::string rows;
  // Rows in id order, whatever the current (spatially sorted) memory order.
  std::vector<std::size_t> by_id(g.size());
  for (std::size_t k = 0; k < g.size(); ++k) by_id[g.id[k]] = k;
  for (const std::size_t i : by_id) {
    Vec<D> x = g.x[i];
    box.wrap(x);
    const double y = D == 3 ? x[1] : 0.0;
    const double vy = D == 3 ? g.v[i][1] : 0.0;
    const bool small = g.species[i] == Species::kSmall;
    rows += fmt::format("{} {:.10g} {:.10g} {:.10g} {:.10g} {:.10g} {:.10g} {:.10g} {:.10g} {} {}", small ? "H" : "He",
                        x[0], y, x[kZ<D>], g.v[i][0], vy, g.v[i][kZ<D>], g.diameter[i], 0.5 * g.diameter[i],
                        small ? "small" : "large", g.id[i]);
    if (clusters) rows += fmt::format(" {:.10g}", g.orientation[i]);
    // Spin as a vector in the frame of pos: a disk's spin ω (turning x̂ towards ẑ) is the
    // vector (0, −ω, 0). φ and the fluid speed are those of the last refresh.
    Vec<3> w{};
    if constexpr (D == 3)
      w = g.omega[i];
    else
      w[1] = g.omega[i] == 0.0 ? 0.0 : -g.omega[i];  // no "-0" in the file
    rows += fmt::format(" {:.10g} {:.10g} {:.10g} {:.10g} {:.10g}\n", w[0], w[1], w[2], g.phi[i], g.u_fluid[i]);
  }
  // A checksum of the rows (FNV-1a, core/state_hash.hpp) in the comment line: a reader
  // of the file as a bed (io/bed_file.cpp) finds a flipped bit; viewers ignore the key.
  std::string out = fmt::format(
      "{}\nLattice=\"{:.10g} 0 0 0 {:.10g} 0 0 0 {:.10g}\" "
      "Properties=species:S:1:pos:R:3:velo:R:3:diameter:R:1:radius:R:1:size_class:S:1:id:I:1{}"
      ":omega:R:3:phi:R:1:u_fluid:R:1 pbc=\"T {} F\" Time={:.10g} dim={}{} checksum=fnv1a-{}\n",
      g.size(), box.length[0], ly, top, clusters ? ":orientation:R:1" : "", D == 3 ? "T" : "F", e.time(), D, shape,
      hex64(fnv1a(rows)));
  return out + rows;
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

std::string profiles_csv(const Profiles& p) {
  std::string out = "z,phi,vx_grain,vx_fluid,ax_over_theta_g\n";
  for (std::size_t k = 0; k < p.z.size(); ++k)
    out += fmt::format("{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}\n", p.z[k], p.phi[k], p.vx_grain[k], p.vx_fluid[k],
                       p.ax_over_theta_g[k]);
  return out;
}

template std::string xyz_frame<2>(const Engine<2>&);
template std::string xyz_frame<3>(const Engine<3>&);

}  // namespace sedonset
