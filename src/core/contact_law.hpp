// The normal contact law of MODEL.md §3 and the calibration of its damping from the
// restitution coefficient, with the inverse maps that the tests use.
//
// Head-on collision of two mean grains (m_ij = m/2, overlap δ = D − r):
//   m_ij δ'' = −K δ/D − γ m_ij δ'  ⇒  δ'' + γ δ' + ω0² δ = 0,  ω0² = 2K/(m D).
// Under-damped solution δ = A e^(−γt/2) sin(ω t), ω = sqrt(ω0² − γ²/4): the contact ends
// at τ_c = π/ω, and the velocity ratio is e_n = exp(−γ τ_c / 2). With L = −ln e_n this
// gives γ = 2 L ω0 / sqrt(π² + L²). The force is not clipped at zero, so this closed
// form is exact for the law as implemented.
#pragma once

#include <cmath>

#include "core/contact_kernels.hpp"
#include "core/vec.hpp"
#include "fluid/geometry.hpp"  // kPi

namespace sedonset {

struct NormalLaw {
  double stiffness;  ///< K, in m g'
  double gamma;      ///< γ, in 1/t0 (multiplies the reduced mass)

  /// ω0 = sqrt(2K/(m D)) for two mean grains (m = D = 1).
  static double omega0(double stiffness) { return std::sqrt(2.0 * stiffness); }

  /// γ from e_n (MODEL.md §3).
  static double gamma_from_restitution(double stiffness, double e_n) {
    const double L = -std::log(e_n);
    return 2.0 * L * omega0(stiffness) / std::sqrt(kPi * kPi + L * L);
  }
  /// Inverse of gamma_from_restitution: e_n = exp(−γ τ_c / 2).
  static double restitution_from_gamma(double stiffness, double gamma) {
    return std::exp(-0.5 * gamma * collision_time(stiffness, gamma));
  }
  /// τ_c = π / sqrt(ω0² − γ²/4).
  static double collision_time(double stiffness, double gamma) {
    const double w0 = omega0(stiffness);
    return kPi / std::sqrt(w0 * w0 - 0.25 * gamma * gamma);
  }

  static NormalLaw from_restitution(double stiffness, double e_n) {
    return {stiffness, gamma_from_restitution(stiffness, e_n)};
  }
  double collision_time() const { return collision_time(stiffness, gamma); }

  /// Magnitude along n (positive = repulsive) for overlap fraction ξ = 1 − r/D_ij,
  /// reduced mass m_ij and normal relative velocity v_n = (v_i − v_j)·n:
  /// F = K ξ − γ m_ij v_n  (MODEL.md §3, F^r + F^d; kernel::normal_force).
  double force(double xi, double m_ij, double v_n) const {
    return kernel::normal_force(stiffness, xi, gamma * m_ij, v_n);
  }

  /// Largest overlap fraction of a head-on impact at normal speed v of two grains of
  /// reduced mass m_ij whose contact has diameter d_c (D_ij for round grains, the asperity
  /// diameter for clusters): the exact maximum of the damped spring
  /// m_ij δ'' = −K δ/d_c − γ m_ij δ', δ(0) = 0, δ'(0) = v, i.e. δ'' + γ δ' + ω0² δ = 0 with
  /// ω0² = K/(m_ij d_c). Underdamped (γ/2 < ω0): δ = (v/ω_d) e^{−γt/2} sin(ω_d t), largest
  /// at ω_d t* = atan2(ω_d, γ/2), where δ = (v/ω0) e^{−γ t*/2}; overdamped: the two real
  /// roots r1 > r2, largest at t* = ln(r2/r1)/(r1 − r2).
  double head_on_max_overlap(double v, double m_ij, double d_c) const {
    const double w0 = std::sqrt(stiffness / (m_ij * d_c));
    const double h = 0.5 * gamma;
    double delta;
    if (h < w0) {
      const double wd = std::sqrt(w0 * w0 - h * h);
      delta = v / w0 * std::exp(-h * std::atan2(wd, h) / wd);
    } else if (h == w0) {
      delta = v / (std::exp(1.0) * w0);
    } else {
      const double s = std::sqrt(h * h - w0 * w0), r1 = -h + s, r2 = -h - s;
      const double t = std::log(r2 / r1) / (r1 - r2);
      delta = v * (std::exp(r1 * t) - std::exp(r2 * t)) / (r1 - r2);
    }
    return delta / d_c;
  }

  /// The stiffness K at which a law of restitution e_n (γ from e_n, so γ ∝ √K) gives a
  /// head-on impact at speed v a largest overlap fraction xi: the damping ratio of every
  /// pair is then independent of K and ξ_max ∝ K^(−1/2), so K = (ξ_max at K = 1 / xi)².
  static double stiffness_for_overlap(double e_n, double xi, double v, double m_ij, double d_c) {
    const double xi1 = from_restitution(1.0, e_n).head_on_max_overlap(v, m_ij, d_c);
    return (xi1 / xi) * (xi1 / xi);
  }

  /// Elastic energy stored in a contact of overlap fraction ξ and diameter D_ij:
  /// U = ∫ K (1 − r/D_ij) dr = K D_ij ξ² / 2.
  double energy(double xi, double d_ij) const { return 0.5 * stiffness * d_ij * xi * xi; }
};

/// contact.restitution_model = "stokes" (MODEL.md §3): a contact's restitution depends on
/// the Stokes number of its impact, e = e_dry exp(−β/St) (Legendre et al. 2006), and no
/// rebound (critical damping) below St_c (Joseph et al. 2001), with
/// St = (ρ_g + ρ_f/2) v d/(9 μ) = (s + ½) v d/(9 ν), v the normal approach speed at first
/// contact. γ is fixed at that first contact and kept for the contact's life.
struct WetRestitution {
  bool on = false;
  double e_dry = 0.9;         ///< contact.restitution
  double beta = 35.0;         ///< β of the fit
  double st_critical = 10.0;  ///< St_c: below it, no rebound
  double st_per_speed = 0.0;  ///< St/(v d) = (s + ½)/(9 ν), in 1/(sqrt(g'D) D)

  double stokes(double v, double d) const { return st_per_speed * v * d; }
  /// e_dry exp(−β/St), or 0 below St_c.
  double restitution(double st) const { return st < st_critical ? 0.0 : e_dry * std::exp(-beta / st); }
  /// γ that gives a contact of reduced mass m_c and law diameter d_c (D_ij for a pair, R_i
  /// with the floor's mirror image) the restitution of an impact at speed v: with
  /// ω0² = K/(m_c d_c) and L = −ln e, γ = 2 L ω0/sqrt(π² + L²) (MODEL.md §3's closed form,
  /// for this contact's own ω0), and 2 ω0 (critical damping) for e = 0. d_st: the
  /// diameter of the Stokes number (D_ij, or D_i with the floor).
  double gamma(double stiffness, double v, double d_st, double m_c, double d_c) const {
    const double w0 = std::sqrt(stiffness / (m_c * d_c));
    const double e = restitution(stokes(v, d_st));
    if (e <= 0.0) return 2.0 * w0;
    const double L = -std::log(e);
    return 2.0 * L * w0 / std::sqrt(kPi * kPi + L * L);
  }
};

}  // namespace sedonset

namespace sedonset {

/// Tangential model: none, Cundall–Strack springs, or asperity clusters (2D: each grain
/// is n frictionless disks on a ring, and shape supplies the tangential forces).
enum class Friction { kNone, kCundallStrack, kAsperity };

/// Asperity clusters (MODEL.md §3) in units of the grain's effective diameter D_i: n
/// asperities of diameter d D_i on a ring of radius a D_i (core/asperity.hpp computes d
/// and a from n and a/d, and the moment of inertia per mass).
struct AsperityModel {
  int n = 0;
  double d = 1.0;  ///< asperity diameter / D_i
  double a = 0.0;  ///< ring radius / D_i
};

/// Cundall–Strack friction (MODEL.md §3): a tangential spring k_t = K/(3 D_ij) on the
/// accumulated tangential displacement u_t of the contact point, F^t = −k_t u_t, capped
/// by Coulomb, |F^t| ≤ μ |F^r| with F^r = K ξ the elastic normal force. Past the cap,
/// u_t is rescaled to length μ|F^r|/k_t (sliding).
struct TangentialLaw {
  double mu = 0.5;  ///< Coulomb friction coefficient μ

  /// k_t = K/(3 D_ij).
  static double stiffness(double normal_stiffness, double inv_dij) {
    return kernel::tangential_stiffness(normal_stiffness, inv_dij, 3.0);
  }

  /// One step of the spring (kernel::tangential_spring): u_t turned into the current
  /// tangent plane, advanced by the tangential velocity of the contact point, v_t dt, and
  /// capped. Returns F^t on grain i; updates u_t. `n` is the unit normal from j to i,
  /// `f_elastic` = K ξ ≥ 0.
  template <int D>
  Vec<D> update(Vec<D>& u_t, const Vec<D>& n, const Vec<D>& v_t, double dt, double k_t, double f_elastic) const {
    Vec<D> ft;
    kernel::tangential_spring<D>(u_t.c, n.c, v_t.c, k_t, f_elastic, kernel::scalar_params(0.0, 0.0, mu, dt), ft.c);
    return ft;
  }
};

}  // namespace sedonset
