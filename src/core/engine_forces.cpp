// The force evaluation of Engine<D> for round grains (MODEL.md §2–4), in the order of its
// stages:
//   contact_rows          the near rows' upkeep: which pairs the contact pass tests
//   prepare_partner_sums  where the pass puts each pair's −F for the partner grain
//   choose_contact_pass   which code runs the pass (every choice gives the same bits)
//   scalar_contact_pass / vector_contact_pass
//                         pass 1: each grain's sums over its own pairs, and −F for j
//   finish_forces         pass 2: partner sums, gravity, fluid, floor, the half kick
// The contact laws are core/contact_kernels.hpp's, the same functions in every pass.
// Every sum is taken in one order whatever the number of threads (core/neighbor_list.hpp).
#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/contact_kernels.hpp"
#include "core/contact_simd.hpp"
#include "core/engine.hpp"
#include "core/one_grain_forces.hpp"
#include "core/parallel.hpp"

namespace sedonset {

namespace {
// A spin's components as an array: one for disks, three for spheres.
inline double* comps(double& s) { return &s; }
inline const double* comps(const double& s) { return &s; }
inline double* comps(Vec<3>& v) { return v.c; }
inline const double* comps(const Vec<3>& v) { return v.c; }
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
  const ContactRows rows = contact_rows<kFriction>();
  const bool scatter = prepare_partner_sums<kFriction>(*rows.list);
  const ContactPass pass = choose_contact_pass(kFriction, rows.thin);
  using Clock = std::chrono::steady_clock;
  const auto t_start = pass.timed ? Clock::now() : Clock::time_point{};
  std::uint8_t* touched = nullptr;
  if constexpr (kFriction) touched = friction_flags(*rows.list, scatter, pass);
  double max_pair = 0.0;
  if (pass.vector)
    max_pair = vector_contact_pass<kFriction, kRelativeDamping>(rows, scatter, touched);
  else if (p_.wet.on)
    max_pair = scatter ? scalar_contact_pass<kFriction, kRelativeDamping, true, true>(rows)
                       : scalar_contact_pass<kFriction, kRelativeDamping, false, true>(rows);
  else if (scatter)
    max_pair = scalar_contact_pass<kFriction, kRelativeDamping, true>(rows);
  else
    max_pair = scalar_contact_pass<kFriction, kRelativeDamping, false>(rows);
  if (pass.choose)
    contact_choice_.record(pass.timed ? std::chrono::duration<double>(Clock::now() - t_start).count() : 0.0);
  // The per-grain extras of MODEL.md §12 and §3 (turbulence, the floor's wet damping) in
  // their own instance of pass 2, so that without them it is the study's code alone.
  const bool extras = p_.fluid.turbulence.kind != Turbulence::kNone || p_.wet.on;
  double max_floor;
  if (extras)
    max_floor = scatter ? finish_forces<kFriction, true, true>(*rows.list, kick_h)
                        : finish_forces<kFriction, false, true>(*rows.list, kick_h);
  else
    max_floor = scatter ? finish_forces<kFriction, true>(*rows.list, kick_h)
                        : finish_forces<kFriction, false>(*rows.list, kick_h);
  max_overlap_ = std::max(max_pair, max_floor);
}

template <int D>
template <bool kFriction>
typename Engine<D>::ContactRows Engine<D>::contact_rows() {
  const PairList& full = lists_.contact();
  const std::size_t n = g_.size();
  if (p_.near_skin > 0.0) {
    // max_i |x_i − x_at_i|²: from step_verlet's pass when it took it, else a pass here
    // (needed only while the rows are not the whole list, and at a take).
    double moved2 = near_moved2_;
    near_moved2_ = -1.0;
    const auto measure = [&] { return parallel_max(team_, n, [&](std::size_t i) { return near_.moved2(g_, i); }); };
    if (moved2 < 0.0 && !near_.whole()) moved2 = measure();
    // A Cundall–Strack spring stays with its list pair; the spring of a pair the rows
    // leave out is zeroed at the take, as a pass over it would zero it (apart).
    // So does a pair's wet damping, which then ends.
    std::vector<Vec<D>>& springs = history_.values();
    std::vector<double>& damping = damping_.values();
    const bool wet = p_.wet.on;
    if (!near_.valid(full, n, moved2))
      near_.take(full, lists_, g_, pair_inv_dij_, pair_mass_, p_.near_skin, p_.skin, steps_,
                 moved2 < 0.0 ? measure() : moved2, team_, [&]([[maybe_unused]] std::uint32_t q) {
                   if constexpr (kFriction) springs[q] = Vec<D>{};
                   if (wet) damping[q] = 0.0;
                 });
    if (!near_.whole())
      return {&near_.list(),    near_.inv_dij().data(), near_.mass().data(),
              near_.q().data(), near_.row_of().data(),  true};
  }
  return {&full, pair_inv_dij_.data(), pair_mass_.data(), nullptr, nullptr, false};
}

template <int D>
template <bool kFriction>
bool Engine<D>::prepare_partner_sums(const PairList& list) {
  // On one thread the pass adds −F straight onto the partner's sum, in pair order; on
  // several it writes −F to the partner's slot and pass 2 adds the slots in slot order,
  // the same order (PartnerSums). The partner sums are zero here: pass 2 zeroes them.
  const std::size_t n = g_.size();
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
  own_force_.resize(n);
  if constexpr (kFriction) own_torque_.resize(n);
  return scatter;
}

template <int D>
typename Engine<D>::ContactPass Engine<D>::choose_contact_pass(bool friction, bool thin) const {
  // With kAuto, the faster of two as timed on this bed (core/kernel_choice.hpp): for the
  // frictionless law the scalar loop (0) or the vector pass (1); for Cundall–Strack the
  // vector pass with its touching test as a branch (0) or without (1). On thin near rows
  // the frictionless vector pass goes over the pairs flat, and kAuto takes it untimed
  // (docs/PERFORMANCE.md gives the measurements behind both rules).
  ContactPass c;
  if (p_.wet.on) return c;  // per-pair damping: the scalar loop only
  c.choose = p_.contact_kernel == ContactKernel::kAuto && (friction || !thin);
  c.timed = c.choose && contact_choice_.timing();
  const int picked = c.choose ? contact_choice_.pick() : (p_.contact_kernel == ContactKernel::kScalar ? 0 : 1);
  c.vector = friction ? p_.contact_kernel != ContactKernel::kScalar : picked == 1;
  c.branch_free = c.vector && picked == 1;
  return c;
}

template <int D>
std::uint8_t* Engine<D>::friction_flags(const PairList& list, bool scatter, const ContactPass& pass) {
  // The flags say which slots hold zeros, valid for the list they were taken on and only
  // while no other pass has written the slots since. After partner sums the slots of
  // pairs that came apart meanwhile hold old forces.
  if (!scatter && scattered_) touched_stamp_ = 0;
  scattered_ = scatter;
  if (!pass.branch_free) {
    touched_stamp_ = 0;  // another pass writes the slots
    return nullptr;
  }
  if (touched_stamp_ != list.stamp || touched_.size() != list.pairs()) {
    touched_.assign(list.pairs(), 1);  // unknown: as if every pair had touched
    touched_stamp_ = list.stamp;
  }
  return touched_.data();
}

template <int D>
template <bool kFriction, bool kRelativeDamping, bool kScatter, bool kWet>
double Engine<D>::scalar_contact_pass(const ContactRows& rows) {
  const PairList& list = *rows.list;
  const double K = p_.normal.stiffness, gamma = p_.normal.gamma, mu = p_.tangential.mu, dt = p_.dt;
  const std::uint32_t* const spring_q = rows.spring_q;
  const auto spring_of = [spring_q](std::uint32_t q) { return spring_q ? spring_q[q] : q; };
  return parallel_max(team_, g_.size(), [&](std::size_t i) SEDONSET_INLINE {
    // Locals per grain, not members or captures, so that the pair loop keeps them in
    // registers (the pass's stores of doubles may alias any double reached through the
    // engine or the closure) and the law's constants are known.
    const kernel::Params<double> law = kernel::scalar_params(K, gamma, mu, dt);
    const double* const inv_dij = rows.inv_dij;
    const double* const pair_mass = rows.mass;
    Vec<D>* const springs = history_.values().data();
    double* const damping = damping_.values().data();
    const WetRestitution wet = p_.wet;
    Vec<D>* const partner_f = partner_force_.data();
    FrictionSlot* const partner_t = partner_ft_.data();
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
      if (r2 >= dij * dij) {  // apart: the history ends, the slot is zero
        if constexpr (kWet) damping[spring_of(q)] = 0.0;
        if constexpr (kFriction) {
          springs[spring_of(q)] = Vec<D>{};
          if constexpr (!kScatter) pair_ft_[list.mirror[q]] = FrictionSlot{};
        } else {
          if constexpr (!kScatter) pair_force_[list.mirror[q]] = Vec<D>{};
        }
        continue;
      }
      const Vec<D> dv = g_.vp[i] - g_.vp[j];
      // contact.restitution_model = "stokes": the pair's γ, set from the normal approach
      // speed at its first touch.
      const kernel::Params<double> pair_law = [&]() SEDONSET_INLINE {
        if constexpr (kWet) {
          double& gp = damping[spring_of(q)];
          if (gp == 0.0) gp = wet.gamma(K, std::max(0.0, -dot(dv, d) / std::sqrt(r2)), dij, pair_mass[q], dij);
          kernel::Params<double> l = law;
          l.gamma = gp;
          return l;
        } else {
          return law;
        }
      }();
      Vec<D> F;
      double xi;
      if constexpr (kFriction) {
        Spin<D> tq{}, tj{};
        kernel::friction_contact<D>(d.c, r2, dv.c, comps(carried_.wp[i]), comps(carried_.wp[j]), ri, rj, inv_dij[q],
                                    pair_mass[q], pair_law, springs[spring_of(q)].c, xi, F.c, comps(tq), comps(tj));
        ti += tq;
        if constexpr (kScatter) {
          partner_t[j].f -= F;
          partner_t[j].t += tj;
        } else {
          pair_ft_[list.mirror[q]] = FrictionSlot{-F, tj};
        }
      } else {
        xi = kernel::normal_contact<D, kRelativeDamping>(d.c, r2, dv.c, inv_dij[q], pair_mass[q], pair_law, F.c);
        if constexpr (kScatter)
          partner_f[j] -= F;
        else
          pair_force_[list.mirror[q]] = -F;
      }
      max_xi = std::max(max_xi, xi);
      fi += F;
    }
    own_force_[i] = fi;
    if constexpr (kFriction) own_torque_[i] = ti;
    return max_xi;
  });
}

template <int D>
template <bool kFriction, bool kRelativeDamping>
double Engine<D>::vector_contact_pass(const ContactRows& rows, bool scatter, std::uint8_t* touched) {
  const PairList& list = *rows.list;
  // Vec<D> and Spin<D> arrays as flat doubles (a Vec is its array c; empty arrays give
  // null, which the kernel then never reads).
  const auto flat = [](auto& a) { return reinterpret_cast<double*>(a.data()); };
  double* const slots = kFriction ? reinterpret_cast<double*>(pair_ft_.data()) : flat(pair_force_);
  double* const partner = kFriction ? reinterpret_cast<double*>(partner_ft_.data()) : flat(partner_force_);
  const FrictionRows r{.x = flat(g_.x),
                       .vp = flat(g_.vp),
                       .wp = flat(carried_.wp),
                       .diameter = g_.diameter.data(),
                       .start = list.start.data(),
                       .j = list.j.data(),
                       .mirror = list.mirror.data(),
                       .image = list.image.data(),
                       .shift = lists_.shift(0).c,
                       .inv_dij = rows.inv_dij,
                       .mass = rows.mass,
                       .stiffness = p_.normal.stiffness,
                       .gamma = p_.normal.gamma,
                       .mu = p_.tangential.mu,
                       .dt = p_.dt,
                       .spring = flat(history_.values()),
                       .spring_q = rows.spring_q,
                       .own_force = flat(own_force_),
                       .own_torque = flat(own_torque_),
                       .slot_force = slots,
                       .slot_torque = kFriction ? slots + D : nullptr,
                       .relative_damping = kRelativeDamping,
                       .touched = touched,
                       .partner = scatter ? partner : nullptr,
                       .row_of = rows.row_of};
  // The frictionless pass writes the slots of touching pairs only, except on thin rows,
  // where its flat form writes every slot (an apart pair's −0 changes no slot sum).
  if constexpr (!kFriction)
    if (!scatter && !rows.thin) std::fill(pair_force_.begin(), pair_force_.end(), Vec<D>{});
  // One call per thread on its block of grains, the blocks of parallel_for.
  const int T = team_;
  const std::size_t n = g_.size();
  return parallel_max(T, static_cast<std::size_t>(T), [&](std::size_t t) {
    const std::size_t b = block_begin(n, static_cast<int>(t), T), e = block_begin(n, static_cast<int>(t) + 1, T);
    if constexpr (kFriction) return D == 2 ? friction_rows_2d(r, b, e) : friction_rows_3d(r, b, e);
    return D == 2 ? normal_rows_2d(r, b, e) : normal_rows_3d(r, b, e);
  });
}

template <int D>
template <bool kFriction, bool kScatter, bool kExtras>
double Engine<D>::finish_forces(const PairList& list, double kick_h) {
  // Per grain: its own sum, gravity, the partner sum (from +0, added once), the fluid
  // (MODEL.md §4), the floor as a mirror image whose infinite friction takes up the
  // horizontal force (§2), and with kick_h > 0 velocity Verlet's second half kick.
  constexpr int Z = kZ<D>;
  const double K = p_.normal.stiffness, gamma = p_.normal.gamma;
  const bool fluid = p_.fluid.enabled;
  const FlowScale scale = flow_scale_;  // 1 and 1 without fluid.turbulence = "stress": the same bits
  const Vec<D>* du = carried_.u_turb.empty() ? nullptr : carried_.u_turb.data();
  double* const floor_gamma = p_.wet.on ? carried_.floor_gamma.data() : nullptr;
  const bool kick = kick_h > 0.0;
  return parallel_max(team_, g_.size(), [&](std::size_t i) SEDONSET_INLINE {
    double max_xi = 0.0;
    Vec<D> f = own_force_[i];
    f[Z] -= g_.mass[i] * p_.gravity;
    if (!carried_.external.empty()) f += carried_.external[i];
    Spin<D> t{};
    if constexpr (kFriction) {
      FrictionSlot s{};  // force and torque in their own registers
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
    if (fluid) [[likely]] {  // the model fluid, or still fluid's drag: off only in verification beds
      if constexpr (kExtras)
        add_fluid_force(f, g_.vp[i], g_.u_fluid[i] * scale.u, carried_.b1[i], carried_.b2[i],
                        carried_.lift_force[i] * scale.lift, g_.lift[i], du ? du + i : nullptr);
      else
        add_fluid_force(f, g_.vp[i], g_.u_fluid[i], carried_.b1[i], carried_.b2[i], carried_.lift_force[i], g_.lift[i]);
    }
    bool floored = false;
    if (p_.floor) {
      const double z = g_.x[i][Z];
      const double ri = 0.5 * g_.diameter[i];
      if (z < ri) {
        const double xi = floor_overlap(z, ri);
        max_xi = std::max(max_xi, xi);
        double gi = gamma;
        if (kExtras && floor_gamma) {  // contact.restitution_model = "stokes"
          double& gf = floor_gamma[i];
          if (gf == 0.0) gf = p_.wet.gamma(K, std::max(0.0, -g_.vp[i][Z]), 2.0 * ri, g_.mass[i], ri);
          gi = gf;
        }
        f[Z] += floor_normal_force(xi, g_.vp[i][Z], K, gi, g_.mass[i]);
        hold_force_on_floor(f);
        floored = true;
      } else if (kExtras && floor_gamma) {
        floor_gamma[i] = 0.0;
      }
    }
    g_.f[i] = f;
    if (kick) half_kick(g_, i, f, t, kick_h, kFriction, floored);
    return max_xi;
  });
}

// engine.hpp's `extern template class` stops implicit instantiation here: every member
// defined in this file is instantiated explicitly.
template void Engine<2>::compute_forces(double);
template void Engine<3>::compute_forces(double);
template Engine<2>::ContactPass Engine<2>::choose_contact_pass(bool, bool) const;
template Engine<3>::ContactPass Engine<3>::choose_contact_pass(bool, bool) const;
template std::uint8_t* Engine<2>::friction_flags(const PairList&, bool, const ContactPass&);
template std::uint8_t* Engine<3>::friction_flags(const PairList&, bool, const ContactPass&);

}  // namespace sedonset
