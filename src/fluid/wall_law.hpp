// The near-bed mean flow that varies with Re* (MODEL.md §12, `fluid.profile = "wall"`):
// the law of the wall in wall units, u = u* u⁺(z⁺), z⁺ = z u*/ν, z measured from the
// bed's zero plane, and Wiberg & Smith's lift from it. Pure math of the fluid layer; the
// engine evaluates it per grain at each φ refresh.
//
// In the model's units (D = g' = m = 1; MODEL.md §1), with the textbook Re* = u*D/ν of
// the grain's own Stokes drag (`fluid.re_star_convention = "stokes"`):
//   Θ = ρ_f u*² / ((ρ_g − ρ_f) g D) = u*² / (s g' D)  ⇒  u* = sqrt(s Θ),
//   ν = u* D / Re*,   z⁺ = z u*/ν = Re* z,   k_s⁺ = Re* k_s.
#pragma once

#include <cstddef>
#include <vector>

namespace sedonset {

struct WallLaw {
  // Reichardt (1951), smooth bed: u⁺ = (1/κ) ln(1 + κ z⁺) + C [1 − e^(−z⁺/11) − (z⁺/11) e^(−z⁺/3)].
  double kappa = 0.41;  ///< von Kármán's constant κ
  double C = 7.8;       ///< Reichardt's constant
  /// Rough bed (Nikuradse): u⁺ = (1/κ) ln(30 z/k_s), zero below z = k_s/30.
  double ks = 1.0;  ///< equivalent roughness k_s, D
  /// The blend from the smooth to the rough law by k_s⁺ = k_s u*/ν: smooth up to
  /// smooth_below, rough from rough_above, between them a smoothstep in ln k_s⁺
  /// (Nikuradse's transitional range 5–70; equal values give Wiberg & Smith's switch).
  double smooth_below = 5.0;
  double rough_above = 70.0;
  double re_star = 1.0;  ///< textbook Re* = u* D/ν

  /// Reichardt's u⁺ at z⁺ ≥ 0.
  double smooth(double z_plus) const;
  /// The rough law's u⁺ at height z (D) above the zero plane, ≥ 0.
  double rough(double z) const;
  /// The rough law's weight w(k_s⁺) in [0, 1].
  double rough_weight() const;
  /// u⁺ at height z (D) above the zero plane: (1 − w) smooth(Re* z) + w rough(z); 0 for z ≤ 0.
  double u_plus(double z) const;
  /// ⟨u⁺⟩ over the projected area of a grain of radius r whose centre is z_c above the zero
  /// plane (0 below it): the chord-weighted mean, weight sqrt(r² − (z − z_c)²), of a sphere
  /// (dim 3), the plain mean over the height of a disk (dim 2), by Gauss–Legendre
  /// quadrature over the part above the plane.
  double mean_over_grain(double z_c, double r, int dim) const;
};

/// The bed's zero plane, the height z = 0 of the wall law, from the horizontally averaged
/// slab profile φ(z) in bins of dz from the floor up (core's layer_profile): the profile
/// is averaged over a window of 1 D (so a lattice's layering averages out), φ_ref is the
/// window average's largest value (the bulk), and the zero plane is where the window
/// average, scanned from the top down, first reaches φ_ref/2 (linear between bin
/// centres). 0 for an empty profile.
double zero_plane_height(const std::vector<double>& slab_phi, double dz);

/// The wall law's two per-grain quantities, tabulated once per grain size for a run's Re*
/// (u⁺ depends on Re* and z only, not on Θ): ⟨u⁺⟩ over the grain (mean_over_grain) and
/// u⁺(h + r)² − u⁺(h − r)², its top and bottom (Wiberg & Smith's lift), against the
/// height h of its centre above the zero plane, on a grid of step `dh` from h = −r to
/// h_max; linear between grid points, computed directly above h_max.
class WallTable {
 public:
  WallTable() = default;
  WallTable(const WallLaw& law, double r, int dim, double h_max, double dh = 1e-3);
  double mean_u_plus(double h) const {
    return lookup(mean_, h, [&] { return law_.mean_over_grain(h, r_, dim_); });
  }
  double lift_term(double h) const {
    return lookup(lift_, h, [&] {
      const double t = law_.u_plus(h + r_), b = law_.u_plus(h - r_);
      return t * t - b * b;
    });
  }
  double radius() const { return r_; }  ///< 0 for a table not built

 private:
  template <class Direct>
  double lookup(const std::vector<double>& table, double h, Direct&& direct) const {
    const double s = (h + r_) / dh_;
    if (s <= 0.0) return table.empty() ? 0.0 : table.front();
    const auto k = static_cast<std::size_t>(s);
    if (k + 1 >= table.size()) return direct();
    const double f = s - static_cast<double>(k);
    return table[k] + f * (table[k + 1] - table[k]);
  }
  WallLaw law_;
  double r_ = 0.0, dh_ = 1e-3;
  int dim_ = 3;
  std::vector<double> mean_, lift_;
};

/// Wiberg & Smith's lift, F_l = C_l ½ ρ_f (u_t² − u_b²) A, on a grain of diameter d with
/// the fluid speeds u_t and u_b (sqrt(g'D)) at its top and bottom: A = π d²/4 (3D) or d
/// (2D, per unit depth), ρ_f = ρ_g/s with ρ_g = 6/π (3D) or 4/π (2D) so that the mean
/// grain has unit mass. In m g'.
double wiberg_smith_lift(double lift_coefficient, double u_top, double u_bottom, double d, double density_ratio,
                         int dim);

/// u* = sqrt(s Θ) in sqrt(g'D).
double shear_velocity(double theta, double density_ratio);

}  // namespace sedonset
