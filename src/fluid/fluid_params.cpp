#include "fluid/fluid_params.hpp"

namespace sedonset {

namespace {
// B1 per unit sqrt(Θ)/Re*: √3 m sqrt(g'/D) (study), 18 m sqrt(g'/D)/√s (Stokes drag
// B1 = 3π ρ_f ν D with Re* = u* D/ν, u* = sqrt(Θ g' D s)).
double b1_prefactor(ReStarConvention c, double s) {
  return c == ReStarConvention::kStudy ? std::sqrt(3.0) : 18.0 / std::sqrt(s);
}
}  // namespace

FluidCoefficients derive_coefficients(const FluidInputs& in) {
  FluidCoefficients c{};
  const double sq_theta = std::sqrt(in.theta);
  c.B1 = b1_prefactor(in.convention, in.density_ratio) * sq_theta / in.re_star;
  c.B2 = in.drag == Drag::kQuadratic ? 0.3 / in.density_ratio : 0.0;
  // Positive root of B2 v0² + B1 v0 − 1.5 Θ = 0 in the cancellation-free form
  // v0 = 3Θ / (B1 + sqrt(B1² + 6 B2 Θ)); reduces to 1.5 Θ/B1 for B2 = 0.
  c.v0 = v0_from_balance(in.theta, c.B1, c.B2);
  c.re_p0 = 60.0 * c.B2 * c.v0 / c.B1;
  c.tau_nu = 1.0 / c.B1;
  c.tau_theta = 1.0 / sq_theta;
  c.re_star_study = std::sqrt(3.0) * c.tau_nu / c.tau_theta;
  c.re_star_stokes = 18.0 / std::sqrt(in.density_ratio) * c.tau_nu / c.tau_theta;
  return c;
}

double v0_from_balance(double theta, double B1, double B2) {
  return 3.0 * theta / (B1 + std::sqrt(B1 * B1 + 6.0 * B2 * theta));
}

std::vector<NamedValue> named_values(const FluidCoefficients& c) {
  return {{"B1", c.B1, "linear drag coefficient of the mean grain, m/t0"},
          {"B2", c.B2, "quadratic drag coefficient of the mean grain, m/D"},
          {"v0", c.v0, "fluid velocity scale, sqrt(g'D)"},
          {"re_p0", c.re_p0, "particle Reynolds number v0 D/ν = 60 B2 v0/B1"},
          {"tau_nu", c.tau_nu, "viscous time m/B1, t0"},
          {"tau_theta", c.tau_theta, "sqrt(D/(Θ g')), t0"},
          {"re_star_study", c.re_star_study, "√3 τ_ν/τ_Θ"},
          {"re_star_stokes", c.re_star_stokes, "(18/√s) τ_ν/τ_Θ = u*D/ν for the grain's Stokes drag"}};
}

ThetaReStar recover_inputs(double B1, double B2, double v0, double density_ratio, ReStarConvention convention) {
  const double theta = (2.0 / 3.0) * (B1 * v0 + B2 * v0 * v0);
  return {theta, b1_prefactor(convention, density_ratio) * std::sqrt(theta) / B1};
}

FromPhysical from_physical(const PhysicalInputs& p) {
  const double theta = p.u_star * p.u_star * p.fluid_density / ((p.grain_density - p.fluid_density) * p.g * p.diameter);
  return {theta, p.u_star * p.diameter / p.viscosity, p.grain_density / p.fluid_density};
}

std::string to_string(Drag d) { return d == Drag::kLinear ? "linear" : "quadratic"; }
std::string to_string(ReStarConvention c) { return c == ReStarConvention::kStudy ? "study" : "stokes"; }
std::string to_string(PhiMode m) {
  switch (m) {
    case PhiMode::kOthers:
      return "others";
    case PhiMode::kCentres:
      return "centres";
    case PhiMode::kLayer:
      return "layer";
    case PhiMode::kLocal:
      break;
  }
  return "local";
}

}  // namespace sedonset
