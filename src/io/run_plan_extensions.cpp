// The plan's keys beyond the study (MODEL.md §3 and §12), each off by default: the law of
// the wall and Wiberg & Smith's lift, restitution by Stokes number, turbulence.
#include <fmt/format.h>

#include "fluid/wall_law.hpp"
#include "io/run_plan.hpp"

namespace sedonset {

void plan_extensions(const Config& cfg, RunPlan& p, std::vector<std::string>& err) {
  const FluidInputs& fi = p.fluid_inputs;
  FluidModel& fm = p.engine.fluid;
  // Beyond the study (MODEL.md §12): the wall law and Wiberg & Smith's lift.
  fm.wall = cfg.text("fluid.profile") == "wall";
  fm.wiberg_smith = cfg.text("fluid.lift_model") == "wiberg-smith";
  fm.lift_coefficient = cfg.real("fluid.lift_coefficient");
  fm.density_ratio = fi.density_ratio;
  fm.u_star = shear_velocity(fi.theta, fi.density_ratio);
  fm.wall_law.kappa = cfg.real("fluid.kappa");
  fm.wall_law.C = cfg.real("fluid.reichardt_c");
  fm.wall_law.ks = cfg.real("fluid.roughness");
  fm.wall_law.smooth_below = cfg.real("fluid.smooth_below");
  fm.wall_law.rough_above = cfg.real("fluid.rough_above");
  fm.wall_law.re_star = p.coeffs.re_star_stokes;
  if (fm.wall && fi.convention != ReStarConvention::kStokes)
    err.push_back(
        "fluid.profile = \"wall\": the law of the wall needs the textbook Re* = u*D/ν of the grain's own drag; set "
        "fluid.re_star_convention = \"stokes\"");
  if (fm.wall && fm.still)
    err.push_back(
        "fluid.profile = \"wall\": fluid.flow = \"still\" has no flow to profile (use fluid.flow = \"model\")");
  if (fm.wall_law.smooth_below > fm.wall_law.rough_above)
    err.push_back(fmt::format("fluid.smooth_below = {}: must not exceed fluid.rough_above = {}",
                              format_value(Value{fm.wall_law.smooth_below}),
                              format_value(Value{fm.wall_law.rough_above})));
  // contact.restitution_model = "stokes": St = (s + ½) v d/(9 ν), with the fluid's ν from
  // the textbook Re* = u* D/ν whatever the drag's convention (SPEC §12).
  WetRestitution& wet = p.engine.wet;
  wet.on = cfg.text("contact.restitution_model") == "stokes";
  wet.e_dry = cfg.real("contact.restitution");
  wet.beta = cfg.real("contact.stokes_beta");
  wet.st_critical = cfg.real("contact.stokes_critical");
  if (wet.on) {
    if (p.engine.friction == Friction::kAsperity)
      err.push_back(
          "contact.restitution_model = \"stokes\": needs round grains (contact.friction = \"none\" or "
          "\"cundall-strack\"), not \"asperity\"");
    if (!fm.enabled || fi.theta <= 0.0 || p.coeffs.re_star_stokes <= 0.0)
      err.push_back(
          "contact.restitution_model = \"stokes\": needs the fluid (fluid.enabled = true, fluid.theta > 0) for "
          "its viscosity");
    else
      wet.st_per_speed = (fi.density_ratio + 0.5) * p.coeffs.re_star_stokes / (9.0 * fm.u_star);
  }
  TurbulenceParams& tp = fm.turbulence;
  const std::string turbulence = cfg.text("fluid.turbulence");
  tp.kind = turbulence == "stress"  ? Turbulence::kStress
            : turbulence == "field" ? Turbulence::kField
                                    : Turbulence::kNone;
  tp.intensity = cfg.real("fluid.turbulence_intensity");
  tp.time = cfg.real("fluid.turbulence_time");
  tp.length = cfg.real("fluid.turbulence_length");
  tp.sigma_u = cfg.real("fluid.turbulence_sigma_u");
  tp.sigma_w = cfg.real("fluid.turbulence_sigma_w");
  tp.reynolds_stress = cfg.real("fluid.turbulence_reynolds_stress");
  tp.modes = static_cast<int>(cfg.integer("fluid.turbulence_modes"));
  if (tp.kind == Turbulence::kField && tp.reynolds_stress > tp.sigma_u * tp.sigma_w)
    err.push_back(fmt::format(
        "fluid.turbulence_reynolds_stress = {}: must not exceed fluid.turbulence_sigma_u × fluid.turbulence_sigma_w "
        "= {} (a correlation of u′_x and u′_z beyond ±1)",
        format_value(Value{tp.reynolds_stress}), format_value(Value{tp.sigma_u * tp.sigma_w})));
  if (tp.kind != Turbulence::kNone && (fm.still || !fm.enabled))
    err.push_back(fmt::format("fluid.turbulence = \"{}\": needs a flowing fluid (fluid.flow = \"model\")", turbulence));
  if (fm.wiberg_smith && fm.lambda != 0.0)
    err.push_back(
        fmt::format("fluid.lift = {}: fluid.lift_model = \"wiberg-smith\" replaces the study's lift (set "
                    "fluid.lift = 0)",
                    format_value(Value{fm.lambda})));
}

}  // namespace sedonset
