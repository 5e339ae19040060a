#include "io/run_plan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/asperity.hpp"
#include "core/rng.hpp"
#include "fluid/wall_law.hpp"
#include "protocol/lattice.hpp"

namespace sedonset {

namespace {

FluidInputs fluid_inputs(const Config& cfg, double theta) {
  FluidInputs fi;
  fi.theta = theta;
  fi.re_star = cfg.real("fluid.re_star");
  fi.drag = cfg.text("fluid.drag") == "linear" ? Drag::kLinear : Drag::kQuadratic;
  fi.density_ratio = cfg.real("fluid.density_ratio");
  fi.lift = cfg.real("fluid.lift");
  fi.convention =
      cfg.text("fluid.re_star_convention") == "stokes" ? ReStarConvention::kStokes : ReStarConvention::kStudy;
  return fi;
}

FluidProfile fluid_profile(const Config& cfg, int dim) {
  FluidProfile f{cfg.real("fluid.phi_t"), dim == 3 ? cfg.real("fluid.phi_m") : 1.0, cfg.real("fluid.b")};
  if (cfg.has("fluid.f_max")) f.f_max = cfg.real("fluid.f_max");
  return f;
}

struct AutoStiffness {
  double stiffness = 0.0;
  double impact_speed = 0.0;
  std::string error;
};

// contact.stiffness = "auto": the smallest K ≥ contact.stiffness_floor at which a head-on
// impact of two large grains at the clear-fluid speed f(0) v0 overlaps at most
// contact.auto_overlap of the contact's diameter (an asperity's, for clusters, with no
// turning: the heaviest case). Large grains overlap most at a given speed (ξ ∝ √(m_ij/D_c)).
// An onset ramp picks K for the highest Θ of its ramp; Θ must be known, and so must a
// moving fluid.
AutoStiffness auto_stiffness(const Config& cfg, const RunPlan& p) {
  AutoStiffness a;
  a.stiffness = cfg.real("contact.stiffness_floor");
  const bool onset = cfg.text("run.protocol") == "onset";
  if (!cfg.flag("fluid.enabled") || cfg.text("fluid.flow") == "still") {
    a.error =
        "contact.stiffness = \"auto\": needs a moving model fluid (fluid.enabled = true, fluid.flow = \"model\"), "
        "whose clear-fluid speed f(0) v0 sets the impacts; give a number";
    return a;
  }
  double theta = 0.0;
  if (onset) {
    theta = std::max(cfg.real("onset.theta_max"), cfg.real("onset.theta_prep"));
  } else if (cfg.has("fluid.theta")) {
    theta = cfg.real("fluid.theta");
  } else {
    a.error = "contact.stiffness = \"auto\": needs Θ (fluid.theta, or the [physical] form) to know the impact speed";
    return a;
  }
  const double v0 = derive_coefficients(fluid_inputs(cfg, theta)).v0;
  const FluidProfile f = fluid_profile(cfg, p.dim);
  a.impact_speed = (p.dim == 2 ? f.f<2>(0.0) : f.f<3>(0.0)) * v0;
  const double dl = p.sizes.large;
  const double m_ij = 0.5 * std::pow(dl, p.dim);
  const double d_c = p.engine.friction == Friction::kAsperity ? p.engine.asperity.d * dl : dl;
  const double need = NormalLaw::stiffness_for_overlap(cfg.real("contact.restitution"),
                                                       cfg.real("contact.auto_overlap"), a.impact_speed, m_ij, d_c);
  a.stiffness = std::max(a.stiffness, need);
  if (a.stiffness > 1e9)
    a.error = fmt::format(
        "contact.stiffness = \"auto\": an impact at the clear-fluid speed f(0) v0 = {:.4g} sqrt(g'D) (Θ = {:g}{}) "
        "needs K = {:.3g} for an overlap of {:g}, above the limit 1e9 (raise contact.auto_overlap, up to 0.5, or "
        "lower Θ)",
        a.impact_speed, theta, onset ? ", the ramp's highest" : "", a.stiffness, cfg.real("contact.auto_overlap"));
  return a;
}

}  // namespace

PlanResult make_plan(Config cfg) {
  PlanResult out;
  auto& err = out.errors;
  RunPlan p;
  p.dim = cfg.dim;

  if (cfg.has("physical.diameter")) {
    PhysicalInputs phys{cfg.real("physical.diameter"), cfg.real("physical.grain_density"),
                        cfg.real("physical.fluid_density"), cfg.real("physical.viscosity"),
                        cfg.real("physical.u_star")};
    if (cfg.has("physical.g")) phys.g = cfg.real("physical.g");
    const FromPhysical fp = from_physical(phys);
    cfg.values["fluid.theta"] = fp.theta;
    cfg.values["fluid.re_star"] = fp.re_star;
    cfg.values["fluid.density_ratio"] = fp.density_ratio;
    for (const char* k : {"fluid.theta", "fluid.re_star"}) {
      const KeySpec& spec = *find_key(k);
      const double v = cfg.real(k);
      if (!(v > spec.lo && v <= spec.hi))
        err.push_back(fmt::format("{} = {:g} (from [physical]): must be in ({:g}, {:g}]", k, v, spec.lo, spec.hi));
    }
  }

  p.n = static_cast<std::size_t>(cfg.integer("system.n"));
  p.sizes = Bidisperse::from_ratio(cfg.real("system.size_ratio"));
  const double fill = cfg.real("system.fill_height");
  const double phi_bed = cfg.real("system.phi_bed");
  const double lx_given = cfg.has("system.lx") ? cfg.real("system.lx") : 0.0;
  const double ly_given = cfg.has("system.ly") ? cfg.real("system.ly") : 0.0;
  if (p.dim == 2) {
    p.lx = box_for_bed<2>(p.n, p.sizes, fill, phi_bed, lx_given, 0.0).length[0];
  } else {
    const Box<3> b = box_for_bed<3>(p.n, p.sizes, fill, phi_bed, lx_given, ly_given);
    p.lx = b.length[0];
    p.ly = b.length[1];
    cfg.values["system.ly"] = p.ly;
  }
  cfg.values["system.lx"] = p.lx;
  for (const char* k : {"system.lx", "system.ly"}) {
    if (!cfg.has(k)) continue;
    const double L = cfg.real(k);
    if (L < p.sizes.large)
      err.push_back(
          fmt::format("{} = {:g}: must be at least the large diameter D_l = {:g} (lower system.phi_bed or "
                      "system.fill_height, or raise system.n)",
                      k, L, p.sizes.large));
  }
  if (!cfg.has("output.profile_height")) cfg.values["output.profile_height"] = 2.0 * fill + 2.0;

  // Contacts and time step.
  const std::string& friction = cfg.text("contact.friction");
  p.engine.friction = friction == "cundall-strack" ? Friction::kCundallStrack
                      : friction == "asperity"     ? Friction::kAsperity
                                                   : Friction::kNone;
  if (p.engine.friction == Friction::kAsperity) {
    if (p.dim != 2) {
      err.push_back("contact.friction = \"asperity\": asperity clusters are 2D only (system.dim = 2)");
    } else {
      const int na = static_cast<int>(cfg.integer("grain.asperities"));
      double ad = cfg.real("grain.a_over_d");
      try {
        if (cfg.has("grain.mu_eff")) {
          ad = a_over_d_for_mu_eff(na, cfg.real("grain.mu_eff"));
          cfg.values["grain.a_over_d"] = ad;
        } else if (!(ad < max_a_over_d(na))) {
          err.push_back(fmt::format("grain.a_over_d = {:g}: must be in (0, {:.6g}) for grain.asperities = {}", ad,
                                    max_a_over_d(na), na));
        }
        const ClusterShape c = cluster_shape(na, ad);
        p.engine.asperity = {na, c.d, c.a};
        p.asperity_inertia_per_mass = c.inertia_per_mass;
      } catch (const std::invalid_argument& e) {
        err.push_back(fmt::format("grain.mu_eff = {:g}: {}", cfg.real("grain.mu_eff"), e.what()));
      }
    }
  }
  const double e_n = cfg.real("contact.restitution");
  double K = 0.0;
  if (cfg.is_auto("contact.stiffness")) {
    const AutoStiffness a = auto_stiffness(cfg, p);
    if (!a.error.empty()) err.push_back(a.error);
    K = a.stiffness;
    p.auto_impact_speed = a.impact_speed;
  } else {
    K = cfg.real("contact.stiffness");
  }
  p.engine.normal = NormalLaw::from_restitution(K, e_n);
  p.engine.relative_damping = cfg.text("contact.damping") == "relative";
  if (p.engine.relative_damping && p.engine.friction != Friction::kNone)
    err.push_back(
        fmt::format("contact.damping = \"relative\": needs contact.friction = \"none\" (here \"{}\"); with "
                    "tangential forces the damping of sliding is theirs",
                    friction));
  p.engine.tangential.mu = cfg.real("contact.mu");
  p.engine.integrator = cfg.text("run.integrator") == "gear6" ? Integrator::kGear6 : Integrator::kVerlet;
  p.tau_c = p.engine.normal.collision_time();
  p.engine.dt = p.tau_c / cfg.real("run.steps_per_collision");
  if (p.engine.friction == Friction::kAsperity && p.asperity_inertia_per_mass > 0.0) {
    // An asperity contact is stiffer than a grain contact (K/d over a smaller diameter)
    // and lighter (the grains turn as well as recoil): for two mean clusters
    // ω² = (2K/(m d))(1 + m a²/I). dt resolves that collision with the same number of
    // steps; τ_c itself stays the grains' unit of time.
    const AsperityModel& am = p.engine.asperity;
    const double faster = std::sqrt((1.0 + am.a * am.a / p.asperity_inertia_per_mass) / am.d);
    p.tau_c_asperity = p.tau_c / faster;
    p.engine.dt = p.tau_c_asperity / cfg.real("run.steps_per_collision");
  }
  p.engine.gravity = cfg.real("system.gravity");
  p.engine.floor = cfg.flag("system.floor");
  p.engine.skin = cfg.real("run.skin");
  p.engine.near_skin = cfg.real("run.near_skin");
  p.engine.sort_interval = static_cast<int>(cfg.integer("run.sort_interval"));
  p.engine.d_large = p.sizes.large;

  // Protocol. An onset ramp sets Θ itself: fluid.theta is not used (and left out of the
  // resolved config), the coefficients below are those of Θ_prep.
  p.protocol = cfg.text("run.protocol") == "onset" ? Protocol::kOnset : Protocol::kCessation;
  if (p.protocol == Protocol::kOnset) {
    cfg.values.erase("fluid.theta");
    OnsetSettings& os = p.onset;
    os.theta_prep = cfg.real("onset.theta_prep");
    os.theta_start = cfg.has("onset.theta_start") ? cfg.real("onset.theta_start") : os.theta_prep;
    os.theta_max = cfg.real("onset.theta_max");
    os.step = cfg.real("onset.step");
    os.dwell = cfg.real("onset.dwell");
    os.hold_max = cfg.real("onset.hold_max");
    os.check_interval = cfg.real("run.check_interval");
    os.a_thresh = cfg.real("run.a_thresh");
    os.v_thresh = cfg.real("run.v_thresh");
    os.t_m_fraction = cfg.real("onset.t_m_fraction");
    os.prep_attempts = static_cast<int>(cfg.integer("onset.prep_attempts"));
    if (cfg.has("onset.bed")) p.bed_file = cfg.text("onset.bed");
    if (!(os.theta_start < os.theta_max))
      err.push_back(fmt::format("onset.theta_max = {:g}: must exceed the ramp's first level {:g} ({})", os.theta_max,
                                os.theta_start,
                                cfg.has("onset.theta_start") ? "onset.theta_start" : "onset.theta_prep"));
    if (os.dwell < os.check_interval)
      err.push_back(
          fmt::format("onset.dwell = {:g}: must be at least run.check_interval = {:g}", os.dwell, os.check_interval));
    if (!cfg.flag("fluid.enabled"))
      err.push_back("fluid.enabled = false: an onset ramp raises the fluid's Θ, so it needs the fluid");
  }

  // Fluid.
  FluidInputs& fi = p.fluid_inputs;
  fi = fluid_inputs(cfg, p.protocol == Protocol::kOnset ? p.onset.theta_prep : cfg.real("fluid.theta"));
  p.coeffs = derive_coefficients(fi);
  FluidModel& fm = p.engine.fluid;
  fm.enabled = cfg.flag("fluid.enabled");
  fm.still = cfg.text("fluid.flow") == "still";
  fm.B1 = p.coeffs.B1;
  fm.B2 = p.coeffs.B2;
  fm.v0 = p.coeffs.v0;
  fm.lambda = fi.lift;
  fm.profile = fluid_profile(cfg, p.dim);
  const std::string& phi = cfg.text("fluid.phi");
  fm.phi_mode = phi == "layer"     ? PhiMode::kLayer
                : phi == "others"  ? PhiMode::kOthers
                : phi == "centres" ? PhiMode::kCentres
                                   : PhiMode::kLocal;
  fm.phi_interval = static_cast<int>(cfg.integer("fluid.phi_interval"));
  fm.phi_skip = cfg.real("fluid.phi_skip");
  fm.phi_skip_per_grain = cfg.text("fluid.phi_skip_scope") == "grain";
  if (fm.phi_skip_per_grain && fm.phi_mode == PhiMode::kLayer)
    err.push_back(
        "fluid.phi_skip_scope = \"grain\": needs a probe φ (fluid.phi = \"local\", \"others\" or "
        "\"centres\"), not \"layer\", which is one profile of the whole bed (use \"bed\")");
  fm.layer_dz = cfg.real("fluid.layer_dz");
  // Beyond the study (MODEL.md §3, §12): io/run_plan_extensions.cpp.
  plan_extensions(cfg, p, err);

  // Explicit drag is accurate only if dt resolves the viscous time of the smallest grain,
  // τ_ν,i = m_i/B1_i = D_s^(d−1) τ_ν.
  // τ_ν falls as Θ rises at fixed Re*: an onset ramp is checked at its top level.
  if (fm.enabled) {
    FluidInputs top = fi;
    if (p.protocol == Protocol::kOnset) top.theta = std::max(p.onset.theta_max, p.onset.theta_prep);
    const double tau_nu_small = std::pow(p.sizes.small, p.dim - 1) * derive_coefficients(top).tau_nu;
    if (p.engine.dt > 0.1 * tau_nu_small) {
      const double need = std::ceil(10.0 * p.tau_c / tau_nu_small);
      err.push_back(
          fmt::format("run.steps_per_collision = {:g}: dt = {:.3g} exceeds a tenth of the small grains' viscous "
                      "time τ_ν = {:.3g} at Re* = {:g}, Θ = {:g} (raise run.steps_per_collision to at least {:g})",
                      cfg.real("run.steps_per_collision"), p.engine.dt, tau_nu_small, fi.re_star, top.theta, need) +
          (p.protocol == Protocol::kOnset ? " or lower onset.theta_max" : ""));
    }
  }

  CessationSettings& cs = p.cessation;
  // The run's length: run.t_max, raised to run.t_max_advective D/v0 where the fluid is
  // slow. At low Re* the grains move at about v0 ≪ sqrt(g'D), so a fixed number of t0 is
  // only a few D/v0 there: beds are still compacting when the run ends and count as
  // moving (MODEL.md §6). The floor makes every Re* of a map equally long in the grains' own
  // time. Without the fluid (or a still fluid) there is no v0 and the floor is off.
  cs.t_max = cfg.real("run.t_max");
  const double adv = cfg.real("run.t_max_advective");
  if (adv > 0.0 && fm.enabled && !fm.still && p.coeffs.v0 > 0.0) cs.t_max = std::max(cs.t_max, adv / p.coeffs.v0);
  cs.t_max = std::max(cs.t_max, cfg.real("run.t_max_collisions") * p.tau_c);
  cs.check_interval = cfg.real("run.check_interval");
  cs.output_interval = cfg.real("output.interval");
  cs.frame_interval = cfg.real("output.trajectory_interval");
  cs.average_window = cfg.real("output.average_window");
  p.checkpoint_interval = cfg.real("output.checkpoint_interval");
  p.checkpoint_wall = cfg.real("output.checkpoint_wall");
  cs.a_thresh = cfg.real("run.a_thresh");
  cs.v_thresh = cfg.real("run.v_thresh") * (fm.enabled ? p.coeffs.v0 : 1.0);
  cs.verdict = cfg.text("run.stop_verdict") == "window-mean" ? StopVerdict::kWindowMean : StopVerdict::kInstantaneous;
  const bool advective = fm.enabled && !fm.still && p.coeffs.v0 > 0.0;
  cs.stop_window = cfg.real("run.stop_window") / (advective ? p.coeffs.v0 : 1.0);
  if (cs.stop_window > 0.0 && cs.verdict != StopVerdict::kWindowMean)
    err.push_back(fmt::format("run.stop_window = {:g}: only with run.stop_verdict = \"window-mean\" (it is \"{}\")",
                              cfg.real("run.stop_window"), cfg.text("run.stop_verdict")));
  cs.theta = fi.theta;
  cs.profile_dz = cfg.real("output.profile_dz");
  cs.profile_height = cfg.real("output.profile_height");
  if (cs.frame_interval > 0.0 && cs.frame_interval < p.engine.dt)
    err.push_back(
        fmt::format("output.trajectory_interval = {:g}: must be 0 (off) or at least one time step dt = {:.3g}",
                    cs.frame_interval, p.engine.dt));
  for (const char* k : {"run.check_interval", "output.interval"})
    if (cfg.real(k) < p.engine.dt)
      err.push_back(fmt::format("{} = {:g}: must be at least one time step dt = {:.3g}", k, cfg.real(k), p.engine.dt));
  p.v_init = cfg.real("run.v_init");
  p.lattice_spacing = cfg.real("system.lattice_spacing");
  p.lattice_z0 = cfg.real("system.lattice_z0");
  p.seed = static_cast<std::uint64_t>(cfg.integer("run.seed"));
  // The turbulence's own stream, apart from the bed's (which the seed also draws).
  p.engine.fluid.turbulence.seed = Rng::derive(p.seed, 0x5475726275ull);

  p.config = std::move(cfg);
  if (err.empty()) out.plan = std::move(p);
  return out;
}

PlanResult plan_from_text(std::string_view toml_text, std::string_view source,
                          const std::vector<std::string>& overrides) {
  ConfigResult c = load_config(toml_text, source, overrides);
  if (!c.config) return {std::nullopt, std::move(c.errors)};
  return make_plan(std::move(*c.config));
}

std::string resolved_toml(const RunPlan& p, bool with_study) {
  std::string out = fmt::format(
      "# Resolved configuration of a sedonset run: every key, defaults and derived values\n"
      "# included. `sedonset run` on this file reproduces the run.\n");
  std::string section;
  for (const KeySpec& k : schema()) {
    auto it = p.config.values.find(k.key);
    if (it == p.config.values.end()) continue;
    if (k.extension && format_value(it->second) == format_value(p.dim == 2 ? *k.default_2d : *k.default_3d)) continue;
    const auto dot = k.key.find('.');
    const std::string sec = k.key.substr(0, dot);
    if (!with_study && sec == "study") continue;
    if (sec != section) {
      out += "\n[" + sec + "]\n";
      section = sec;
    }
    out += fmt::format("{} = {}{}\n", k.key.substr(dot + 1), format_value(it->second),
                       k.unit.empty() ? "" : "  # " + k.unit);
  }
  const auto& c = p.coeffs;
  out += "\n# Computed from the keys above; ignored when this file is read back.\n[derived]\n";
  auto row = [&](const char* name, double v, const char* what) {
    out += fmt::format("{} = {}  # {}\n", name, format_value(Value{v}), what);
  };
  row("d_small", p.sizes.small, "D_s, D");
  row("d_large", p.sizes.large, "D_l, D");
  row("gamma", p.engine.normal.gamma, "normal damping γ, 1/t0");
  row("stiffness", p.engine.normal.stiffness,
      p.config.is_auto("contact.stiffness") ? "K chosen by contact.stiffness = \"auto\", m g'" : "K, m g'");
  if (p.auto_impact_speed > 0.0)
    row("auto_impact_speed", p.auto_impact_speed, "the impact speed f(0) v0 that K was chosen for, sqrt(g'D)");
  row("tau_c", p.tau_c, "collision time, t0");
  if (p.tau_c_asperity > 0.0) row("tau_c_asperity", p.tau_c_asperity, "collision time of two asperities, t0 (sets dt)");
  row("dt", p.engine.dt, "time step, t0");
  for (const NamedValue& nv : named_values(c)) row(nv.name, nv.value, nv.meaning);
  if (p.engine.fluid.wall) {
    const WallLaw& w = p.engine.fluid.wall_law;
    row("u_star", p.engine.fluid.u_star, "shear velocity sqrt(s Θ), sqrt(g'D)");
    row("ks_plus", w.re_star * w.ks, "roughness Reynolds number k_s u*/ν of the wall law");
    row("wall_rough_weight", w.rough_weight(), "weight of the rough law in the wall law's blend");
  }
  if (p.engine.wet.on)
    row("stokes_per_speed", p.engine.wet.st_per_speed,
        "Stokes number of an impact per unit speed and diameter, (s + ½)/(9 ν), 1/(sqrt(g'D) D)");
  if (const TurbulenceParams& tp = p.engine.fluid.turbulence; tp.kind != Turbulence::kNone) {
    if (!p.engine.fluid.wall) row("u_star", p.engine.fluid.u_star, "shear velocity sqrt(s Θ), sqrt(g'D)");
    row("turbulence_time_t0", tp.time / p.engine.fluid.u_star, "correlation time of the fluctuations, t0");
  }
  row("v_thresh_abs", p.cessation.v_thresh, "stop threshold on |v|, sqrt(g'D)");
  if (p.cessation.verdict == StopVerdict::kWindowMean)
    row("stop_window_t0", p.cessation.stop_window > 0.0 ? p.cessation.stop_window : p.cessation.check_interval,
        "window of the window-mean stop verdict, t0");
  row("t_run_max", p.cessation.t_max,
      "longest run time max(run.t_max, run.t_max_advective D/v0, run.t_max_collisions τ_c), t0");
  return out;
}

template <int D>
Engine<D> build_engine(const RunPlan& plan, int threads) {
  Box<D> box;
  box.length[0] = plan.lx;
  if constexpr (D == 3) box.length[1] = plan.ly;
  Rng rng(plan.seed);
  const AsperityModel& am = plan.engine.asperity;
  const bool clusters = plan.engine.friction == Friction::kAsperity;
  Grains<D> g = lattice_start<D>(plan.n, plan.sizes, box, rng, plan.v_init,
                                 clusters ? plan.sizes.large * (2.0 * am.a + am.d) * 1.01 : 0.0, plan.lattice_spacing,
                                 plan.lattice_z0);
  if (clusters)
    for (std::size_t i = 0; i < g.size(); ++i) {
      g.inertia[i] = g.mass[i] * plan.asperity_inertia_per_mass * g.diameter[i] * g.diameter[i];
      g.orientation[i] = 2.0 * kPi * rng.uniform();  // drawn after the velocities
    }
  EngineParams params = plan.engine;
  params.threads = threads;
  return Engine<D>(std::move(g), box, params);
}

template Engine<2> build_engine<2>(const RunPlan&, int);
template Engine<3> build_engine<3>(const RunPlan&, int);

}  // namespace sedonset
