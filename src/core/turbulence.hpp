// Turbulent fluctuations of the fluid (MODEL.md §12, `fluid.turbulence`): the processes
// alone; the engine applies them (core/engine_turbulence.cpp).
//  - "stress": the whole bed's driving stress is Θ(t) = Θ X(t), X log-normal with unit
//    mean and relative standard deviation I, ln X an Ornstein–Uhlenbeck process with
//    correlation time τ (StressProcess).
//  - "field": a velocity u′(x, t) added to the flow each grain sees, a sum of random
//    Fourier modes (Kraichnan 1970) with Gaussian spectra in wave vector and frequency,
//    streamwise and vertical intensities σ_u, σ_w and Reynolds stress ⟨u′_x u′_z⟩ = −c u*²
//    (FluctuationField).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/rng.hpp"
#include "core/vec.hpp"

namespace sedonset {

enum class Turbulence { kNone, kStress, kField };

/// The keys of fluid.turbulence, in the units of the schema (u* and D/u*).
struct TurbulenceParams {
  Turbulence kind = Turbulence::kNone;
  double intensity = 0.4;        ///< "stress": I, the relative standard deviation of Θ(t)/Θ
  double time = 0.1353;          ///< correlation time, D/u* (0.33 κ: Maurin et al. 2015 at z = D)
  double length = 2.0;           ///< "field": integral length of the spatial correlation, D
  double sigma_u = 2.30;         ///< "field": σ_u/u* (Nezu & Nakagawa 1993, near the bed)
  double sigma_w = 1.27;         ///< "field": σ_w/u*
  double reynolds_stress = 1.0;  ///< "field": −⟨u′_x u′_z⟩/u*² (Nezu & Nakagawa: 1 near the bed)
  int modes = 32;                ///< "field": Fourier modes per component
  std::uint64_t seed = 0;        ///< from the run's seed (io/run_plan.cpp)
};

/// ln X of the "stress" form. The engine advances it once per step with a standard normal
/// drawn from (seed, step), so the process has no state but y itself.
struct StressProcess {
  double intensity = 0.4;  ///< I, the relative standard deviation of X
  double tau = 1.0;        ///< correlation time of ln X, t0

  /// ln X is normal with variance σ² = ln(1 + I²) and mean −σ²/2, so that E[X] = 1 and
  /// Var X = e^{σ²} − 1 = I².
  double sigma() const { return std::sqrt(std::log1p(intensity * intensity)); }
  double mean() const { return -0.5 * sigma() * sigma(); }
  /// A draw from the stationary law, given a standard normal ξ.
  double stationary(double xi) const { return mean() + sigma() * xi; }
  /// The exact OU update of y = ln X over a time dt, given a standard normal ξ:
  /// y' = μ + (y − μ) e^{−dt/τ} + σ sqrt(1 − e^{−2dt/τ}) ξ (the autocorrelation of y is
  /// e^{−|t|/τ} for any dt).
  double step(double y, double dt, double xi) const {
    const double a = std::exp(-dt / tau);
    const double mu = mean();
    return mu + (y - mu) * a + sigma() * std::sqrt(1.0 - a * a) * xi;
  }
  /// The standard normal of step k of a run with this seed: a fresh generator per step,
  /// so a resumed run draws the same numbers without carrying the generator's state.
  static double normal(std::uint64_t seed, long k) {
    Rng r(Rng::derive(seed, static_cast<std::uint64_t>(k)));
    return r.normal();
  }
};

/// The phases' sines and cosines of a field's modes at one point, cos and sin of
/// θ_n = k_n·x − q_n for n < m, in vector code (core/fluctuation_simd.cpp, Highway's Sin
/// and Cos: at most 3 ULP from std::sin, valid for |θ| < 39 000, which the phases' reduction
/// keeps). k: m wave vectors' components (x, then y in 3D, then z), each array padded to
/// a multiple of 8; cos_out and sin_out get m + padding values.
void fluctuation_phases(const double* const* k, int dim, const double* q, std::size_t m, const double* x,
                        double* cos_out, double* sin_out);

/// u′(x, t) = u* (σ_u (ρ ξ1 + sqrt(1 − ρ²) ξ3), σ_w ξ1) in (x, z), ρ = −c/(σ_u σ_w), where
/// ξ1 = sqrt(2/M) Σ_n cos(k_n·x − ω_n t + ψ_n) and ξ3 the same with the phases a quarter
/// turn on, −sqrt(2/M) Σ_n sin(…): the two share the modes' wave vectors and frequencies
/// and are uncorrelated at a point in every realization, not only on average. Each
/// component of k_n is normal with standard deviation σ_k = sqrt(π/2)/L and ω_n normal
/// with σ_ω = sqrt(π/2)/T, so that the ensemble's correlations are exp(−σ_k² r²/2) in
/// space along any direction and exp(−σ_ω² t²/2) in time, with integral scales L and T.
/// The periodic components of k_n are rounded to the box's lattice 2π m/L_box, so the
/// field is periodic as the box is (the spectrum is then the lattice's sampling of the
/// normal law; close to it when L_box ≫ L). Lengths in D, times in t0, velocities in u*.
/// A time enters through the modes' phases q_n = (ω_n t mod 2π) − ψ_n (phases()), taken
/// once per update for every grain.
/// Steps between updates of a field at the grains: T/20, at least one.
inline int field_update_interval(double T, double dt) { return std::max(1, static_cast<int>(T / (20.0 * dt))); }

template <int D>
class FluctuationField {
 public:
  FluctuationField() = default;
  /// T in t0; box: the periodic lengths (the vertical component is not rounded).
  FluctuationField(const TurbulenceParams& p, double T, const Vec<D>& box) {
    Rng rng(Rng::derive(p.seed, 0x7475726275ull));  // "turbu"
    const double sk = std::sqrt(kPi / 2.0) / p.length, sw = std::sqrt(kPi / 2.0) / T;
    m_ = static_cast<std::size_t>(p.modes);
    const std::size_t padded = (m_ + 7) / 8 * 8;
    for (auto& c : k_) c.assign(padded, 0.0);
    omega_.assign(m_, 0.0), psi_.assign(m_, 0.0);
    for (std::size_t n = 0; n < m_; ++n) {
      for (int a = 0; a < D; ++a) {
        double k = sk * rng.normal();
        if (a != kZ<D>) {
          const double q = 2.0 * kPi / box[a];
          k = q * std::nearbyint(k / q);
        }
        k_[a][n] = k;
      }
      omega_[n] = sw * rng.normal();
      psi_[n] = 2.0 * kPi * rng.uniform();
    }
    norm_ = std::sqrt(2.0 / static_cast<double>(m_));
    const double rho = -p.reynolds_stress / (p.sigma_u * p.sigma_w);
    ax1_ = p.sigma_u * rho;
    ax3_ = p.sigma_u * std::sqrt(1.0 - rho * rho);
    az1_ = p.sigma_w;
  }

  /// q_n = (ω_n t mod 2π) − ψ_n, padded with zeros: the phases of time t, into q (no
  /// allocation once q has the padded length).
  void phases(double t, std::vector<double>& q) const {
    q.assign(k_[0].size(), 0.0);
    for (std::size_t n = 0; n < m_; ++n) q[n] = std::fmod(omega_[n] * t, 2.0 * kPi) - psi_[n];
  }
  std::vector<double> phases(double t) const {
    std::vector<double> q;
    phases(t, q);
    return q;
  }

  /// u′/u* at x for the phases q of a time (phases()): streamwise and vertical
  /// components, zero across the stream. scratch: two arrays of the padded length.
  Vec<D> velocity(const Vec<D>& x, const std::vector<double>& q, double* cos_scratch, double* sin_scratch) const {
    const double* k[D];
    for (int a = 0; a < D; ++a) k[a] = k_[a].data();
    fluctuation_phases(k, D, q.data(), m_, x.c, cos_scratch, sin_scratch);
    double a1 = 0.0, a3 = 0.0;
    for (std::size_t n = 0; n < m_; ++n) a1 += cos_scratch[n], a3 -= sin_scratch[n];  // mode order: any target's bits
    const double xi1 = norm_ * a1, xi3 = norm_ * a3;
    Vec<D> u{};
    u[0] = ax1_ * xi1 + ax3_ * xi3;
    u[kZ<D>] = az1_ * xi1;
    return u;
  }
  /// The same at x and t (for tests and single points).
  Vec<D> velocity(const Vec<D>& x, double t) const {
    std::vector<double> c(padded()), s(padded());
    return velocity(x, phases(t), c.data(), s.data());
  }

  std::size_t modes() const { return m_; }
  std::size_t padded() const { return k_[0].size(); }
  Vec<D> wave_vector(std::size_t n) const {
    Vec<D> k{};
    for (int a = 0; a < D; ++a) k[a] = k_[a][n];
    return k;
  }

 private:
  std::array<std::vector<double>, D> k_;
  std::vector<double> omega_, psi_;
  std::size_t m_ = 0;
  double norm_ = 0.0, ax1_ = 0.0, ax3_ = 0.0, az1_ = 0.0;
};

}  // namespace sedonset
