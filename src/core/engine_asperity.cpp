// The force evaluation of Engine<D> for asperity clusters (MODEL.md §3; 2D only): every
// asperity pair of two grains interacts by the normal law with the asperity diameter,
// d_ij = (d_i + d_j)/2, and the grains' reduced mass; the force acts at the asperities,
// so grain i gets the torque off_ik × F. The floor pushes each asperity below z = d_i/2
// (mirror image). Forces are central on the asperity pair, so linear and angular
// momentum are conserved to round-off. Stages: asperity_offsets, asperity_pairs (pass 1),
// asperity_finish (pass 2).
#include <algorithm>
#include <cmath>

#include "core/engine.hpp"
#include "core/one_grain_forces.hpp"
#include "core/parallel.hpp"

namespace sedonset {

template <int D>
void Engine<D>::compute_forces_asperity([[maybe_unused]] double kick_h) {
  if constexpr (D == 2) {
    const std::size_t n = g_.size();
    pair_ft_.resize(lists_.contact().slots());
    own_force_.resize(n);
    own_torque_.resize(n);
    asperity_offsets();
    const double max_pair = asperity_pairs();
    const double max_floor = asperity_finish(kick_h);
    max_overlap_ = std::max(max_pair, max_floor);
  }
}

template <int D>
void Engine<D>::asperity_offsets() {
  // The ring turned by the grain's orientation θ, by angle addition: one cos and one sin
  // per grain instead of one pair per asperity (within a few ulp of cos(θ + 2πk/n),
  // tested in AsperityDynamics.OffsetsAreTheRingTurnedByTheOrientation).
  if constexpr (D == 2) {
    const std::size_t n = g_.size();
    const int na = p_.asperity.n;
    asp_off_.resize(n * static_cast<std::size_t>(na));
    if (asp_unit_.size() != static_cast<std::size_t>(na)) {
      asp_unit_.resize(static_cast<std::size_t>(na));
      for (int k = 0; k < na; ++k) {
        const double t = 2.0 * kPi * k / na;
        asp_unit_[k] = Vec<D>{{std::cos(t), std::sin(t)}};
      }
    }
    parallel_for(team_, n, [&](std::size_t i) {
      const double a = p_.asperity.a * g_.diameter[i];
      const double c = a * std::cos(g_.orientation[i]), s = a * std::sin(g_.orientation[i]);
      for (int k = 0; k < na; ++k) {
        const Vec<D>& u = asp_unit_[k];
        asp_off_[i * na + k] = Vec<D>{{c * u[0] - s * u[1], s * u[0] + c * u[1]}};
      }
    });
  }
}

template <int D>
double Engine<D>::asperity_pairs() {
  // Each grain's own sums over its listed pairs, and the partner's force and torque in
  // the pair's slot.
  const int na = p_.asperity.n;
  const PairList& list = lists_.contact();
  return parallel_max(team_, g_.size(), [&](std::size_t i) {
    double max_xi = 0.0;
    Vec<D> fi{};
    Spin<D> ti{};
    const double di = p_.asperity.d * g_.diameter[i];
    for (std::uint32_t q = list.start[i]; q < list.start[i + 1]; ++q) {
      const std::uint32_t j = list.j[q];
      const Vec<D> d = g_.x[i] - (g_.x[j] + lists_.shift(list.image[q]));
      const double dij = 0.5 * (di + p_.asperity.d * g_.diameter[j]);
      Vec<D> fj{};
      Spin<D> tj{};
      // No asperity pair can touch when the centres are further apart than both ring
      // radii plus dij: |r| ≥ |d| − a_i − a_j. The margin (10^-9 relative, far above the
      // rounding of r) makes every skipped pair one whose n² tests would all have failed,
      // so the forces are bit for bit those of the full loop (zero slots, nothing added).
      const double reach = p_.asperity.a * (g_.diameter[i] + g_.diameter[j]) + dij;
      if (norm2(d) > reach * reach * (1.0 + 1e-9)) {
        pair_ft_[list.mirror[q]] = {fj, tj};
        continue;
      }
      for (int k = 0; k < na; ++k) {
        const Vec<D>& oi = asp_off_[i * na + k];
        const Vec<D> vi = g_.vp[i] + spin_cross(carried_.wp[i], oi);
        for (int l = 0; l < na; ++l) {
          const Vec<D>& oj = asp_off_[j * na + l];
          const Vec<D> r = d + oi - oj;
          const double r2 = norm2(r);
          if (r2 >= dij * dij) continue;
          const double rr = std::sqrt(r2);
          const Vec<D> nrm = r * (1.0 / rr);
          const double xi = 1.0 - rr / dij;
          max_xi = std::max(max_xi, xi);
          const double vn = dot(vi - g_.vp[j] - spin_cross(carried_.wp[j], oj), nrm);
          const Vec<D> F = nrm * p_.normal.force(xi, pair_mass_[q], vn);
          fi += F;
          ti += cross(oi, F);
          fj -= F;
          tj -= cross(oj, F);
        }
      }
      pair_ft_[list.mirror[q]] = {fj, tj};
    }
    own_force_[i] = fi;
    own_torque_[i] = ti;
    return max_xi;
  });
}

template <int D>
double Engine<D>::asperity_finish(double kick_h) {
  // Per grain: its own sums, gravity, the slot sums, drag and lift on the effective disk
  // (MODEL.md §3), each asperity below the floor pushed as by its mirror image, and the
  // floor's infinite friction as for round grains (no sliding, no spin).
  constexpr int Z = kZ<D>;
  const int na = p_.asperity.n;
  const double K = p_.normal.stiffness, gamma = p_.normal.gamma;
  const PairList& list = lists_.contact();
  const bool fluid = p_.fluid.enabled;
  const FlowScale scale = flow_scale_;  // 1 and 1 without fluid.turbulence = "stress": the same bits
  const Vec<D>* du = carried_.u_turb.empty() ? nullptr : carried_.u_turb.data();
  const bool kick = kick_h > 0.0;
  return parallel_max(team_, g_.size(), [&](std::size_t i) {
    double max_xi = 0.0;
    Vec<D> f = own_force_[i];
    Spin<D> t = own_torque_[i];
    f[Z] -= g_.mass[i] * p_.gravity;
    if (!carried_.external.empty()) f += carried_.external[i];
    for (std::uint32_t k = list.row[i]; k < list.row[i + 1]; ++k) f += pair_ft_[k].f, t += pair_ft_[k].t;
    if (fluid)
      add_fluid_force(f, g_.vp[i], g_.u_fluid[i] * scale.u, carried_.b1[i], carried_.b2[i],
                      carried_.lift_force[i] * scale.lift, g_.lift[i], du ? du + i : nullptr);
    carried_.floor_touch[i] = 0;
    if (p_.floor) {
      const double ri = 0.5 * p_.asperity.d * g_.diameter[i];
      for (int k = 0; k < na; ++k) {
        const Vec<D>& o = asp_off_[i * na + k];
        const double z = g_.x[i][Z] + o[Z];
        if (z >= ri) continue;
        const double xi = floor_overlap(z, ri);
        max_xi = std::max(max_xi, xi);
        const double vz = g_.vp[i][Z] + spin_cross(carried_.wp[i], o)[Z];
        Vec<D> F{};
        F[Z] = floor_normal_force(xi, vz, K, gamma, g_.mass[i]);
        f += F;
        t += cross(o, F);
        carried_.floor_touch[i] = 1;
      }
      if (carried_.floor_touch[i]) hold_force_on_floor(f), t = Spin<D>{};
    }
    g_.f[i] = f;
    g_.torque[i] = t;
    if (kick) half_kick(g_, i, f, t, kick_h, true, on_floor(i));
    return max_xi;
  });
}

// engine.hpp's `extern template class` stops implicit instantiation here: every member
// defined in this file is instantiated explicitly (the stages for disks only).
template void Engine<2>::compute_forces_asperity(double);
template void Engine<3>::compute_forces_asperity(double);
template void Engine<2>::asperity_offsets();
template double Engine<2>::asperity_pairs();
template double Engine<2>::asperity_finish(double);

}  // namespace sedonset
