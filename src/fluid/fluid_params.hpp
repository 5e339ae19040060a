// From the run's dimensionless inputs (Θ, Re*, drag law, s, λ) to the coefficients of
// the model fluid (MODEL.md §4), the profile f(φ), and the physical-units input form.
// Reduced units: the mean grain has m = D = g' = 1.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace sedonset {

enum class Drag { kLinear, kQuadratic };
enum class ReStarConvention { kStudy, kStokes };
/// The packing fraction a grain sees (MODEL.md §4): its probe's covered fraction (local,
/// the default); the same with the grain itself left out of its probe (others); whole
/// grains counted whose centres lie in the probe (centres); or the horizontal average of
/// the probe's covered fraction at the grain's height (layer).
enum class PhiMode { kLocal, kOthers, kCentres, kLayer };

struct FluidInputs {
  double theta = 0.1;    ///< Shields number Θ
  double re_star = 1.0;  ///< shear Reynolds number Re*, in `convention`
  Drag drag = Drag::kQuadratic;
  double density_ratio = 3.0;  ///< s = ρ_g/ρ_f
  double lift = 0.0;           ///< λ = F_l/F_d
  ReStarConvention convention = ReStarConvention::kStudy;
};

struct FluidCoefficients {
  double B1;              ///< linear drag coefficient of the mean grain, m/t0
  double B2;              ///< quadratic drag coefficient of the mean grain, m/D
  double v0;              ///< fluid velocity scale, sqrt(g'D)
  double re_p0;           ///< particle Reynolds number v0 D/ν = 60 B2 v0 / B1
  double tau_nu;          ///< viscous time m/B1, t0
  double tau_theta;       ///< sqrt(D/(Θ g')), t0
  double re_star_study;   ///< √3 τ_ν/τ_Θ
  double re_star_stokes;  ///< (18/√s) τ_ν/τ_Θ = u* D/ν for the grain's own Stokes drag
};

/// Θ = (2/3)(B1 v0 + B2 v0²)/(m g'); B1 from Re* in the chosen convention;
/// B2 = (π/20) ρ_f D² = 0.3 m/(s D) for quadratic drag.
FluidCoefficients derive_coefficients(const FluidInputs& in);

/// v0 from the force balance Θ = (2/3)(B1 v0 + B2 v0²)/(m g'), the positive root, in the
/// form derive_coefficients uses (the same bits).
double v0_from_balance(double theta, double B1, double B2);

/// A named derived quantity, for every place that lists them (params, config.toml,
/// summary.json), so the names and descriptions are written once.
struct NamedValue {
  const char* name;
  double value;
  const char* meaning;
};
std::vector<NamedValue> named_values(const FluidCoefficients& c);

/// The inverse map, for checks: Θ and Re* (in `convention`) that give B1, B2, v0.
struct ThetaReStar {
  double theta;
  double re_star;
};
ThetaReStar recover_inputs(double B1, double B2, double v0, double density_ratio, ReStarConvention convention);

/// Physical input form (SI units): Θ = u*² ρ_f/((ρ_g − ρ_f) g D), Re* = u* D/ν, s = ρ_g/ρ_f.
struct PhysicalInputs {
  double diameter;       ///< m
  double grain_density;  ///< kg/m³
  double fluid_density;  ///< kg/m³
  double viscosity;      ///< kinematic, m²/s
  double u_star;         ///< shear velocity, m/s
  double g = 9.81;       ///< m/s²
};
struct FromPhysical {
  double theta, re_star, density_ratio;
};
FromPhysical from_physical(const PhysicalInputs& p);

/// The profile f(φ) of MODEL.md §4 (u = v0 f(φ) x̂).
struct FluidProfile {
  double phi_t;
  double phi_m;  ///< 3D only
  double b;
  /// Cap on f (fluid.f_max; ∞: none). f(0) is 12.2 in 2D and 10.6 in 3D at the
  /// defaults, so a cap of a few limits the clear-fluid speed above the bed.
  double f_max = std::numeric_limits<double>::infinity();

  /// f with its constant exponentials (3D: e^(−bφ_m), e^(−bφ_t)) taken once: one
  /// exponential per φ in a loop over grains, the same operations as f, so the same bits.
  template <int D>
  struct Curve {
    double b, phi_t, em, den, f_max;
    double operator()(double phi) const {
      if constexpr (D == 2) {
        return std::min(std::exp(-b * (phi - phi_t)), f_max);
      } else {
        const double v = (std::exp(-b * phi) - em) / den;
        return std::min(v > 0.0 ? v : 0.0, f_max);
      }
    }
  };
  template <int D>
  Curve<D> curve() const {
    const double em = D == 3 ? std::exp(-b * phi_m) : 0.0;
    return {b, phi_t, em, D == 3 ? std::exp(-b * phi_t) - em : 1.0, f_max};
  }

  /// 2D: exp(−b(φ − φ_t)).
  double f2(double phi) const { return std::exp(-b * (phi - phi_t)); }
  /// 3D: max(0, (e^(−bφ) − e^(−bφ_m)) / (e^(−bφ_t) − e^(−bφ_m))).
  double f3(double phi) const {
    const double em = std::exp(-b * phi_m);
    const double v = (std::exp(-b * phi) - em) / (std::exp(-b * phi_t) - em);
    return v > 0.0 ? v : 0.0;
  }
  /// f of MODEL.md §4 with its cap: f2 or f3, then min(·, f_max).
  template <int D>
  double f(double phi) const {
    return curve<D>()(phi);
  }
};

std::string to_string(Drag d);
std::string to_string(ReStarConvention c);
std::string to_string(PhiMode m);

}  // namespace sedonset
