// Grain data as a struct of arrays. Hot per-step data (x, v, f) are separate arrays the
// kernels stream over; per-grain constants (diameter, mass, drag coefficients) are
// computed once. All quantities in reduced units (MODEL.md §1): lengths in D, masses in
// m, time in sqrt(D/g').
//
// Record size per grain, 3D: x, v, vp, f, x_build 5×24 B + 8 scalars 64 B + id 4 B ≈ 190 B.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/vec.hpp"
#include "fluid/geometry.hpp"  // kPi

namespace sedonset {

/// a[k] = a[order[k]] for every k (a permutation: order holds each index once); empty
/// arrays (features that are off) stay empty.
template <class T>
void permute(std::vector<T>& a, const std::vector<std::uint32_t>& order) {
  if (a.empty()) return;
  const std::vector<T> copy = a;
  for (std::size_t k = 0; k < order.size(); ++k) a[k] = copy[order[k]];
}

enum class Species : std::uint8_t { kSmall = 0, kLarge = 1 };

template <int D>
struct Grains {
  // Hot, per step.
  std::vector<Vec<D>> x;   ///< position; unwrapped in x (and y) between list rebuilds
  std::vector<Vec<D>> v;   ///< velocity
  std::vector<Vec<D>> vp;  ///< predicted velocity v + a dt, seen by velocity-dependent forces
  std::vector<Vec<D>> f;   ///< total force of the last evaluation (gravity included)
  // Rotation. Unused by frictionless normal contacts; kept so that tangential models
  // (Cundall-Strack, asperity clusters with orientation) add torques without a new layout.
  std::vector<Spin<D>> omega;
  std::vector<Spin<D>> torque;
  std::vector<double> orientation;  ///< 2D only: angle of the grain body (asperity clusters)

  // Per-grain constants.
  std::vector<double> diameter;  ///< D_i
  std::vector<double> mass;      ///< m_i = (D_i/D)^d
  std::vector<double> inv_mass;
  std::vector<double> inertia;  ///< m D_i²/8 (disk), m D_i²/10 (sphere)
  std::vector<double> volume;   ///< grain area (2D) or volume (3D)
  std::vector<Species> species;
  std::vector<std::uint32_t> id;  ///< stable identity: survives re-sorting; keys contact history
  /// Times each grain was wrapped across the periodic x (and y) edges, LAMMPS-style image
  /// flags: x + image·L is the continuous position, and a pair's image shift corrected by
  /// the flags of its two grains names the same physical contact across rebuilds.
  std::vector<std::array<std::int32_t, 2>> image;

  // Fluid state, refreshed on the φ schedule.
  std::vector<double> phi;      ///< local packing fraction φ_i
  std::vector<double> u_fluid;  ///< stream-wise fluid velocity at the grain, v0 f(φ_i)
  std::vector<double> lift;     ///< l_i = Δφ_i / 0.3

  std::size_t size() const { return x.size(); }

  /// Calls visit(array) on every array above, in declaration order: the one list of them
  /// that every permutation (reorder, the engine's re-sort) goes through. Grains holds
  /// nothing else, and tests/core/test_grains.cpp fails when a member is added to the
  /// struct but not here (its size must be kArrays vectors).
  template <class Visit>
  void for_each_array(Visit&& visit) {
    visit(x), visit(v), visit(vp), visit(f), visit(omega), visit(torque), visit(orientation);
    visit(diameter), visit(mass), visit(inv_mass), visit(inertia), visit(volume), visit(species), visit(id);
    visit(image), visit(phi), visit(u_fluid), visit(lift);
  }
  static constexpr std::size_t kArrays = 18;

  /// Puts grain order[k] at position k, in every array (spatial sorting, tests of
  /// order independence). Grain identity travels in `id`.
  void reorder(const std::vector<std::uint32_t>& order) {
    for_each_array([&](auto& a) { permute(a, order); });
  }

  /// Appends a grain at rest; diameter in units of the mean diameter.
  void add(const Vec<D>& pos, double d, Species s) {
    x.push_back(pos);
    v.push_back({});
    vp.push_back({});
    f.push_back({});
    omega.push_back({});
    torque.push_back({});
    orientation.push_back(0.0);
    diameter.push_back(d);
    const double m = D == 2 ? d * d : d * d * d;
    mass.push_back(m);
    inv_mass.push_back(1.0 / m);
    inertia.push_back(m * d * d / (D == 2 ? 8.0 : 10.0));
    volume.push_back(D == 2 ? kPi * d * d / 4.0 : kPi * d * d * d / 6.0);
    species.push_back(s);
    id.push_back(static_cast<std::uint32_t>(id.size()));
    image.push_back({0, 0});
    phi.push_back(0.0);
    u_fluid.push_back(0.0);
    lift.push_back(0.0);
  }
};

/// Bidisperse diameters of MODEL.md §2: number-mean 1, ratio r = D_l/D_s.
struct Bidisperse {
  double small;
  double large;
  static Bidisperse from_ratio(double r) { return {2.0 / (1.0 + r), 2.0 * r / (1.0 + r)}; }
};

}  // namespace sedonset
