// The force evaluation of Engine<D>: contacts (normal law, Cundall–Strack friction,
// relative damping), asperity clusters, the floor, gravity and the model fluid
// (MODEL.md §3–4), in the pair-slot scheme of core/neighbor_list.hpp that keeps every
// sum in one order whatever the number of threads.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <type_traits>

#include "core/contact_simd.hpp"
#include "core/engine.hpp"
#include "core/one_grain_forces.hpp"
#include "core/parallel.hpp"

namespace sedonset {

namespace {

/// Velocity Verlet's second half kick of grain i, v += F/m · h (ω += τ/I · h with spin),
/// and the floor's hold of a grain that touches it.
template <int D>
SEDONSET_INLINE inline void half_kick(Grains<D>& g, std::size_t i, const Vec<D>& f, const Spin<D>& t, double h,
                                      bool spin, bool floored) {
  g.v[i] += f * (h * g.inv_mass[i]);
  if (spin) g.omega[i] += t * (h / g.inertia[i]);
  if (floored) hold_on_floor(g.v[i], g.omega[i]);
}

}  // namespace

template <int D>
void Engine<D>::compute_forces(double kick_h) {
  if (p_.friction == Friction::kAsperity)
    compute_forces_asperity(kick_h);
  else if (p_.friction == Friction::kCundallStrack)
    compute_forces_with<true>(kick_h);
  else if (p_.relative_damping)
    compute_forces_with<false, true>(kick_h);
  else
    compute_forces_with<false>(kick_h);
}

template <int D>
template <bool kFriction, bool kRelativeDamping>
void Engine<D>::compute_forces_with(double kick_h) {
  constexpr int Z = kZ<D>;
  const std::size_t n = g_.size();
  const double K = p_.normal.stiffness;
  const double gamma = p_.normal.gamma;
  const PairList& full = lists_.contact();
  std::vector<Vec<D>>& springs = history_.values();
  // The pass goes over the near rows (core/near_list.hpp), with their own slots and
  // per-pair constants. A Cundall–Strack spring stays with its list pair, and the spring
  // of a pair the rows leave out is zeroed at the take, as a pass over it would (apart).
  const bool near = p_.near_skin > 0.0;
  if (near) {
    // max_i |x_i − x_at_i|²: from step_verlet's pass when it took it, else a pass here
    // (needed only while the rows are not the whole list, and at a take).
    double moved2 = near_moved2_;
    near_moved2_ = -1.0;
    const auto measure = [&] { return parallel_max(team_, n, [&](std::size_t i) { return near_.moved2(g_, i); }); };
    if (moved2 < 0.0 && !near_.whole()) moved2 = measure();
    if (!near_.valid(full, n, moved2))
      near_.take(full, lists_, g_, pair_inv_dij_, pair_mass_, p_.near_skin, p_.skin, steps_,
                 moved2 < 0.0 ? measure() : moved2, team_, [&]([[maybe_unused]] std::uint32_t q) {
                   if constexpr (kFriction) springs[q] = Vec<D>{};
                 });
  }
  const bool thin = near && !near_.whole();
  const PairList& list = thin ? near_.list() : full;
  // On one thread the pass adds −F straight onto the partner's sum, in pair order; on
  // several it writes −F to the partner's slot and pass 2 adds the slots in slot order,
  // the same order (PartnerSums). The partner sums are zero here: pass 2 zeroes them.
  const bool scatter = team_ == 1 && p_.partner_sums == PartnerSums::kAuto;
  if (scatter) {
    if constexpr (kFriction) {
      if (partner_ft_.size() != n) partner_ft_.assign(n, FrictionSlot{});
    } else {
      if (partner_force_.size() != n) partner_force_.assign(n, Vec<D>{});
    }
  } else if constexpr (kFriction) {
    pair_ft_.resize(list.slots());
  } else {
    pair_force_.resize(list.slots());
  }

  // Normal contacts, F = [K ξ − γ m_ij (v_i − v_j)·n] n  (MODEL.md §3). Pass 1 over the
  // pairs of each grain i sums F on i, and −F on j (its partner sum, or its slot).
  own_force_.resize(n);
  if constexpr (kFriction) own_torque_.resize(n);
  // Locals, not members: the pass's stores of doubles may alias any double of the engine,
  // so members read in the loop would be re-read after every store.
  const NormalLaw law = p_.normal;
  const double* const inv_dij = thin ? near_.inv_dij().data() : pair_inv_dij_.data();
  const double* const pair_mass = thin ? near_.mass().data() : pair_mass_.data();
  const std::uint32_t* const spring_q = thin ? near_.q().data() : nullptr;
  const auto spring_of = [spring_q](std::uint32_t q) { return spring_q ? spring_q[q] : q; };
  // The partner sums through local pointers: through the members, the one-thread
  // scalar pass ran 3–5 % slower than with slots in beds of 400–1000 grains (measured
  // with `sedonset bench --ab sums --scalar-contacts`), 3 % faster this way.
  Vec<D>* const partner_f = partner_force_.data();
  FrictionSlot* const partner_t = partner_ft_.data();
  const auto scalar_pass = [&](auto scatter_form) {
    constexpr bool kScatter = decltype(scatter_form)::value;
    return [&](std::size_t i) {
      const Vec<D> xi_pos = g_.x[i];
      const double ri = 0.5 * g_.diameter[i];
      double max_xi = 0.0;
      Vec<D> fi{};
      Spin<D> ti{};
      for (std::uint32_t q = list.start[i]; q < list.start[i + 1]; ++q) {
        const std::uint32_t j = list.j[q];
        const Vec<D> d = xi_pos - (g_.x[j] + lists_.shift(list.image[q]));
        const double rj = 0.5 * g_.diameter[j];
        const double dij = ri + rj;
        const double r2 = norm2(d);
        if (r2 >= dij * dij) {
          if constexpr (kFriction) {
            springs[spring_of(q)] = Vec<D>{};  // the history lives as long as the contact
            if constexpr (!kScatter) pair_ft_[list.mirror[q]] = FrictionSlot{};
          } else {
            if constexpr (!kScatter) pair_force_[list.mirror[q]] = Vec<D>{};
          }
          continue;
        }
        const double r = std::sqrt(r2);
        const Vec<D> nrm = d * (1.0 / r);
        const double xi = 1.0 - r * inv_dij[q];
        max_xi = std::max(max_xi, xi);
        const Vec<D> dv = g_.vp[i] - g_.vp[j];
        const double vn = dot(dv, nrm);
        Vec<D> F = nrm * law.force(xi, pair_mass[q], vn);
        // The whole-velocity reading of the study's −γ m_ij (v_i − v_j)·r̂_ij: its
        // tangential part damps sliding too, −γ m_ij (Δv − v_n n).
        if constexpr (kRelativeDamping) F -= (dv - nrm * vn) * (gamma * pair_mass[q]);
        if constexpr (kFriction) {
          // Contact point at arms a_i = R_i (1 − ξ), a_j = R_j (1 − ξ) from the centres
          // (the study's R_i to first order in ξ; a_i + a_j = r exactly, so the pair's torques
          // conserve angular momentum to round-off). Its relative velocity is
          // v_c = v_i − v_j − (a_i ω_i + a_j ω_j) × n, and v_t its tangential part.
          const double ai = ri * (1.0 - xi), aj = rj * (1.0 - xi);
          const Vec<D> vc = dv - spin_cross(carried_.wp[i] * ai + carried_.wp[j] * aj, nrm);
          const Vec<D> vt = vc - nrm * dot(vc, nrm);
          const double k_t = TangentialLaw::stiffness(K, inv_dij[q]);
          const Vec<D> Ft = p_.tangential.update(springs[spring_of(q)], nrm, vt, p_.dt, k_t, K * std::max(xi, 0.0));
          F += Ft;
          // Torques (−a_i n) × F^t on i and (a_j n) × (−F^t) = −a_j n × F^t on j.
          const Spin<D> nxf = cross(nrm, Ft);
          ti += nxf * (-ai);
          if constexpr (kScatter) {
            partner_t[j].f -= F;
            partner_t[j].t += nxf * (-aj);
          } else {
            pair_ft_[list.mirror[q]] = FrictionSlot{-F, nxf * (-aj)};
          }
        } else {
          if constexpr (kScatter)
            partner_f[j] -= F;
          else
            pair_force_[list.mirror[q]] = -F;
        }
        fi += F;
      }
      own_force_[i] = fi;
      if constexpr (kFriction) own_torque_[i] = ti;
      return max_xi;
    };
  };
  // Which pass runs (the same bits either way). With kAuto, the faster of two as timed on
  // this bed: for the frictionless law, the scalar loop (0) or the vector pass (1); for
  // Cundall–Strack, the vector pass with its touching test as a branch (0) or without (1).
  // The branch-free form keeps, per listed pair, whether it touched at its last
  // evaluation, and writes an apart pair's zeros only when it has just come apart: it wins
  // in large beds, where the branch mispredicts, and loses a few per cent in small
  // settled ones, where the predictor learns it (docs/PERFORMANCE.md).
  // On thin near rows the frictionless vector pass goes over the pairs flat (FrictionRows::
  // row_of), and it was faster than the scalar loop in every bed measured, the small
  // settled ones where the scalar loop's branches are learnt included (docs/PERFORMANCE.md):
  // there kAuto takes it without trials, which cost most in large beds.
  const bool choose = p_.contact_kernel == ContactKernel::kAuto && (kFriction || !thin);
  const bool timed = choose && contact_choice_.timing();
  const int picked = choose ? contact_choice_.pick() : (p_.contact_kernel == ContactKernel::kScalar ? 0 : 1);
  const bool vector_pass = kFriction ? p_.contact_kernel != ContactKernel::kScalar : picked == 1;
  const auto t_start = timed ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
  double max_pair = 0.0;
  // The flags are valid for the list they were taken on, and only while no other pass
  // has written the slots since.
  std::uint8_t* touched = nullptr;
  if constexpr (kFriction) {
    // After partner sums the slots of pairs that came apart meanwhile hold old forces.
    if (!scatter && scattered_) touched_stamp_ = 0;
    scattered_ = scatter;
    if (vector_pass && picked == 1) {
      if (touched_stamp_ != list.stamp || touched_.size() != list.pairs()) {
        touched_.assign(list.pairs(), 1);  // unknown: as if every pair had touched
        touched_stamp_ = list.stamp;
      }
      touched = touched_.data();
    } else {
      touched_stamp_ = 0;  // another pass wrote the slots
    }
  }
  if (vector_pass) {  // the same bits, in vector code
    // Vec<D> and Spin<D> arrays as flat doubles (a Vec is its array c; empty arrays give
    // null, which the kernel then never reads).
    const auto flat = [](auto& a) { return reinterpret_cast<double*>(a.data()); };
    const FrictionRows rows{flat(g_.x),
                            flat(g_.vp),
                            flat(carried_.wp),
                            g_.diameter.data(),
                            list.start.data(),
                            list.j.data(),
                            list.mirror.data(),
                            list.image.data(),
                            lists_.shift(0).c,
                            inv_dij,
                            pair_mass,
                            K,
                            gamma,
                            p_.tangential.mu,
                            p_.dt,
                            flat(springs),
                            spring_q,
                            flat(own_force_),
                            flat(own_torque_),
                            kFriction ? reinterpret_cast<double*>(pair_ft_.data()) : flat(pair_force_),
                            kFriction ? reinterpret_cast<double*>(pair_ft_.data()) + D : nullptr,
                            kRelativeDamping,
                            touched,
                            !scatter    ? nullptr
                            : kFriction ? reinterpret_cast<double*>(partner_ft_.data())
                                        : flat(partner_force_),
                            thin ? near_.row_of().data() : nullptr};
    // The frictionless pass writes the slots of touching pairs only, except on thin rows,
    // where its flat form writes every slot (an apart pair's −0 changes no slot sum).
    if constexpr (!kFriction)
      if (!scatter && !thin) std::fill(pair_force_.begin(), pair_force_.end(), Vec<D>{});
    // One call per thread on its block of grains, the blocks of parallel_for.
    const int T = team_;
    max_pair = parallel_max(T, static_cast<std::size_t>(T), [&](std::size_t t) {
      const std::size_t b = block_begin(n, static_cast<int>(t), T), e = block_begin(n, static_cast<int>(t) + 1, T);
      if constexpr (kFriction) return D == 2 ? friction_rows_2d(rows, b, e) : friction_rows_3d(rows, b, e);
      return D == 2 ? normal_rows_2d(rows, b, e) : normal_rows_3d(rows, b, e);
    });
  } else {
    max_pair = scatter ? parallel_max(team_, n, scalar_pass(std::true_type{}))
                       : parallel_max(team_, n, scalar_pass(std::false_type{}));
  }
  if (choose)
    contact_choice_.record(timed ? std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count()
                                 : 0.0);

  // Pass 2 and the one-grain forces: gravity, the fluid (MODEL.md §4),
  // F_f = B1_i w + B2_i |w| w + λ (B1_i v0 + B2_i v0²) l_i ẑ, w = u_i x̂ − v_i, and the
  // floor as a mirror image, F = K (1 − 2z/D_i) − γ m_i v_z with reduced mass m_i
  // (MODEL.md §2); the horizontal force on a touching grain is taken up by the floor's
  // infinite friction.
  const bool fluid = p_.fluid.enabled;
  const bool kick = kick_h > 0.0;
  // One loop per form of the partner sums (a constant in each), so neither carries the
  // other's branch.
  const auto pass2 = [&](auto scatter_form) {
    constexpr bool kScatter = decltype(scatter_form)::value;
    return parallel_max(team_, n, [&](std::size_t i) SEDONSET_INLINE {
      double max_xi = 0.0;
      Vec<D> f = own_force_[i];
      f[Z] -= g_.mass[i] * p_.gravity;
      if (!carried_.external.empty()) f += carried_.external[i];
      Spin<D> t{};
      // The partner sums, from +0 in slot order (two in their own registers with friction),
      // added once.
      if constexpr (kFriction) {
        FrictionSlot s{};
        if constexpr (kScatter) {
          s = partner_ft_[i], partner_ft_[i] = FrictionSlot{};
        } else {
          for (std::uint32_t k = list.row[i]; k < list.row[i + 1]; ++k) s.f += pair_ft_[k].f, s.t += pair_ft_[k].t;
        }
        f += s.f;
        t = own_torque_[i] + s.t;
        g_.torque[i] = t;
      } else {
        Vec<D> s{};
        if constexpr (kScatter) {
          s = partner_force_[i], partner_force_[i] = Vec<D>{};
        } else {
          for (std::uint32_t k = list.row[i]; k < list.row[i + 1]; ++k) s += pair_force_[k];
        }
        f += s;
      }
      if (fluid)
        add_fluid_force(f, g_.vp[i], g_.u_fluid[i], carried_.b1[i], carried_.b2[i], carried_.lift_force[i], g_.lift[i]);
      bool floored = false;
      if (p_.floor) {
        const double z = g_.x[i][Z];
        const double ri = 0.5 * g_.diameter[i];
        if (z < ri) {
          const double xi = floor_overlap(z, ri);
          max_xi = std::max(max_xi, xi);
          f[Z] += floor_normal_force(xi, g_.vp[i][Z], K, gamma, g_.mass[i]);
          hold_force_on_floor(f);
          floored = true;
        }
      }
      g_.f[i] = f;
      if (kick) half_kick(g_, i, f, t, kick_h, kFriction, floored);
      return max_xi;
    });
  };
  const double max_floor = scatter ? pass2(std::true_type{}) : pass2(std::false_type{});
  max_overlap_ = std::max(max_pair, max_floor);
}

template <int D>
void Engine<D>::compute_forces_asperity([[maybe_unused]] double kick_h) {
  // Asperity clusters (MODEL.md §3): every asperity pair of two grains interacts by the
  // normal law with the asperity diameter, d_ij = (d_i + d_j)/2, and the grains' reduced
  // mass; the force acts at the asperities, so grain i gets the torque off_ik × F. The
  // floor pushes each asperity below z = d_i/2 (mirror image). Forces are central on the
  // asperity pair, so linear and angular momentum are conserved to round-off.
  if constexpr (D == 2) {
    constexpr int Z = kZ<D>;
    const std::size_t n = g_.size();
    const int na = p_.asperity.n;
    const double K = p_.normal.stiffness, gamma = p_.normal.gamma;
    const PairList& list = lists_.contact();
    pair_ft_.resize(list.slots());
    own_force_.resize(n);
    own_torque_.resize(n);
    asp_off_.resize(n * static_cast<std::size_t>(na));
    if (asp_unit_.size() != static_cast<std::size_t>(na)) {
      asp_unit_.resize(static_cast<std::size_t>(na));
      for (int k = 0; k < na; ++k) {
        const double t = 2.0 * kPi * k / na;
        asp_unit_[k] = Vec<D>{{std::cos(t), std::sin(t)}};
      }
    }
    // The ring turned by the grain's orientation θ, by angle addition: one cos and one
    // sin per grain instead of one pair per asperity (within a few ulp of cos(θ + 2πk/n),
    // tested in AsperityDynamics.OffsetsAreTheRingTurnedByTheOrientation).
    parallel_for(team_, n, [&](std::size_t i) {
      const double a = p_.asperity.a * g_.diameter[i];
      const double c = a * std::cos(g_.orientation[i]), s = a * std::sin(g_.orientation[i]);
      for (int k = 0; k < na; ++k) {
        const Vec<D>& u = asp_unit_[k];
        asp_off_[i * na + k] = Vec<D>{{c * u[0] - s * u[1], s * u[0] + c * u[1]}};
      }
    });
    const double max_pair = parallel_max(team_, n, [&](std::size_t i) {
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
    const bool fluid = p_.fluid.enabled;
    const bool kick = kick_h > 0.0;
    const double max_floor = parallel_max(team_, n, [&](std::size_t i) {
      double max_xi = 0.0;
      Vec<D> f = own_force_[i];
      Spin<D> t = own_torque_[i];
      f[Z] -= g_.mass[i] * p_.gravity;
      if (!carried_.external.empty()) f += carried_.external[i];
      for (std::uint32_t k = list.row[i]; k < list.row[i + 1]; ++k) f += pair_ft_[k].f, t += pair_ft_[k].t;
      if (fluid)  // drag and lift on the effective disk (MODEL.md §3)
        add_fluid_force(f, g_.vp[i], g_.u_fluid[i], carried_.b1[i], carried_.b2[i], carried_.lift_force[i], g_.lift[i]);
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
        // The floor's infinite friction, as for round grains: no sliding, no spin.
        if (carried_.floor_touch[i]) hold_force_on_floor(f), t = Spin<D>{};
      }
      g_.f[i] = f;
      g_.torque[i] = t;
      if (kick) half_kick(g_, i, f, t, kick_h, true, on_floor(i));
      return max_xi;
    });
    max_overlap_ = std::max(max_pair, max_floor);
  }
}

// engine.hpp's `extern template class` stops implicit instantiation here: every member
// defined in this file is instantiated explicitly.
template void Engine<2>::compute_forces(double);
template void Engine<3>::compute_forces(double);
template void Engine<2>::compute_forces_asperity(double);
template void Engine<3>::compute_forces_asperity(double);

}  // namespace sedonset
