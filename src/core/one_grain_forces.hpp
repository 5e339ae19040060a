// The forces on one grain that do not come from another grain, each written once and
// called from every pass that needs it (round grains, asperity clusters, both
// integrators). MODEL.md §2 (the floor) and §4 (the fluid); reduced units (MODEL.md §1).
// Each adds to an accumulator in a fixed order, so that every caller gets the same bits.
#pragma once

#include "core/contact_kernels.hpp"
#include "core/grains.hpp"
#include "core/parallel.hpp"
#include "core/vec.hpp"

namespace sedonset {

/// Adds the fluid force F_f = B1_i w + B2_i |w| w + λ (B1_i v0 + B2_i v0²) l_i ẑ to f,
/// w = u_i x̂ − v_i: drag on the grain's velocity v relative to the stream-wise fluid
/// velocity u at the grain, and lift along z. b1 = B1 D_i, b2 = B2 D_i², lift_force =
/// λ (B1_i v0 + B2_i v0²), lift = l_i = Δφ_i / 0.3. du (or null): a fluctuation u′ of the
/// fluid velocity, added to w (fluid.turbulence = "field").
template <int D>
inline void add_fluid_force(Vec<D>& f, const Vec<D>& v, double u, double b1, double b2, double lift_force, double lift,
                            const Vec<D>* du = nullptr) {
  Vec<D> w = -v;
  if (du) w += *du;
  w[0] += u;
  // Linear drag (b2 = 0) skips the root: b1 + 0 · |w| is b1, bit for bit, for any finite w.
  f += w * (b2 != 0.0 ? b1 + b2 * norm(w) : b1);
  f[kZ<D>] += lift_force * lift;
}

/// Overlap ξ = 1 − z/r of a sphere (or asperity) of radius r whose centre is at height z
/// with the floor's mirror image; ≤ 0 when it does not touch.
inline double floor_overlap(double z, double r) { return 1.0 - z / r; }

/// Normal force of the floor on a touching grain (mirror image, MODEL.md §2): K ξ − γ m v_z,
/// with the grain's own mass as the reduced mass of the pair with its image.
inline double floor_normal_force(double xi, double vz, double stiffness, double gamma, double mass) {
  return kernel::normal_force(stiffness, xi, gamma * mass, vz);
}

/// The floor's infinite friction on the force: the horizontal part on a touching grain
/// is taken up by the floor.
template <int D>
inline void hold_force_on_floor(Vec<D>& f) {
  for (int k = 0; k < kZ<D>; ++k) f[k] = 0.0;
}

/// The floor's infinite friction on the motion: a touching grain neither slides nor spins.
template <int D>
inline void hold_on_floor(Vec<D>& v, Spin<D>& omega) {
  for (int k = 0; k < kZ<D>; ++k) v[k] = 0.0;
  omega = Spin<D>{};
}

/// Velocity Verlet's second half kick of grain i, v += F/m · h (ω += τ/I · h with spin),
/// and the floor's hold of a grain that touches it.
template <int D>
SEDONSET_INLINE inline void half_kick(Grains<D>& g, std::size_t i, const Vec<D>& f, const Spin<D>& t, double h,
                                      bool spin, bool floored) {
  g.v[i] += f * (h * g.inv_mass[i]);
  if (spin) g.omega[i] += t * (h / g.inertia[i]);
  if (floored) hold_on_floor(g.v[i], g.omega[i]);
}

}  // namespace sedonset
