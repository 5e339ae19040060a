#include "core/engine.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/one_grain_forces.hpp"
#include "core/parallel.hpp"

namespace sedonset {

namespace {
/// Contact reach: the largest D_ij, or for asperity clusters the largest outer diameter
/// (2a + d) D_l.
double contact_cut_for(const EngineParams& p) {
  if (p.friction != Friction::kAsperity) return p.d_large;
  return std::max(p.d_large, p.d_large * (2.0 * p.asperity.a + p.asperity.d));
}

double probe_cut_for(const EngineParams& p) {
  if (!p.fluid.enabled || p.fluid.still || p.fluid.phi_mode == PhiMode::kLayer) return 0.0;
  return probe_reach(p.d_large, p.fluid.lift_probes());
}
}  // namespace

template <int D>
Engine<D>::Engine(Grains<D> grains, const Box<D>& box, const EngineParams& params)
    : g_(std::move(grains)),
      box_(box),
      p_(params),
      lists_(contact_cut_for(params), probe_cut_for(params), params.skin),
      contact_choice_(params.contact_choice) {
  if (params.friction == Friction::kAsperity && (D != 2 || params.asperity.n < 2 || params.asperity.n > 5))
    throw std::invalid_argument("asperity clusters need system.dim = 2 and 2 … 5 asperities");
  const std::size_t n = g_.size();
  lists_.set_threads(p_.threads);
  team_ = team_size(p_.threads, n);
  if (p_.fluid.wall) {
    // One table per species (its one diameter; the clusters' effective one), up to 50 D
    // above the zero plane (higher grains are computed directly).
    wall_tables_.resize(2);
    for (std::size_t i = 0; i < n; ++i) {
      const auto s = static_cast<std::size_t>(g_.species[i]);
      if (wall_tables_[s].radius() != 0.5 * g_.diameter[i])
        wall_tables_[s] = WallTable(p_.fluid.wall_law, 0.5 * g_.diameter[i], D, 50.0);
    }
  }
  set_grain_fluid_constants();
  rebuild_lists();
  history_.reset(lists_);
  if (p_.wet.on) {
    if (p_.friction == Friction::kAsperity)
      throw std::invalid_argument("contact.restitution_model = \"stokes\" needs round grains");
    damping_.reset(lists_);
    carried_.floor_gamma.assign(n, 0.0);
  }
  carried_.wp = g_.omega;
  carried_.floor_touch.assign(n, 0);
  if (p_.floor)
    for (std::size_t i = 0; i < n; ++i)
      if (on_floor(i))
        for (int k = 0; k < kZ<D>; ++k) g_.v[i][k] = 0.0;
  g_.vp = g_.v;
  refresh_fluid();
  start_turbulence();
  compute_forces();
}

template <int D>
void Engine<D>::set_grain_fluid_constants() {
  const std::size_t n = g_.size();
  carried_.b1.resize(n);
  carried_.b2.resize(n);
  carried_.lift_force.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double d = g_.diameter[i];
    carried_.b1[i] = p_.fluid.B1 * d;
    carried_.b2[i] = p_.fluid.B2 * d * d;
    carried_.lift_force[i] =
        p_.fluid.wiberg_smith
            // C_l ½ ρ_f A_i, which the lift term u_t² − u_b² (in g.lift) multiplies.
            ? wiberg_smith_lift(p_.fluid.lift_coefficient, 1.0, 0.0, d, p_.fluid.density_ratio, D)
            : p_.fluid.lambda * (carried_.b1[i] * p_.fluid.v0 + carried_.b2[i] * p_.fluid.v0 * p_.fluid.v0);
  }
}

template <int D>
void Engine<D>::set_fluid_coefficients(double B1, double B2, double v0, double u_star) {
  p_.fluid.B1 = B1;
  p_.fluid.B2 = B2;
  p_.fluid.v0 = v0;
  // The field's time scale follows u* (an onset ramp); an unchanged u* leaves its clock,
  // so a run whose u* never changes has the modes' time t exactly.
  if (u_star > 0.0 && u_star != p_.fluid.u_star && p_.fluid.turbulence.kind == Turbulence::kField && field_u0_ > 0.0)
    retime_field(u_star);
  if (u_star > 0.0) p_.fluid.u_star = u_star;
  set_grain_fluid_constants();
  refresh_fluid();
  set_flow_scale();
}

template <int D>
void Engine<D>::refresh_fluid() {
  if (!p_.fluid.enabled || p_.fluid.still) return;  // still fluid: u_i, l_i stay 0
  const bool lift = p_.fluid.lift_probes();
  keep_lift_phis();
  if (p_.fluid.phi_mode == PhiMode::kLayer) {
    layer_packing(g_, box_, p_.fluid.layer_dz, p_.d_large, lift, layer_scratch_, &packing_scratch_);
  } else if (phi_per_grain()) {
    local_packing_moved(g_, lists_, p_.d_large, lift, packing_scratch_, nullptr, p_.threads, p_.fluid.phi_mode,
                        p_.fluid.phi_kernel);
    phi_terms_valid_ = true;
  } else {
    local_packing(g_, lists_, p_.d_large, lift, packing_scratch_, p_.threads, p_.fluid.phi_mode, p_.fluid.phi_kernel);
  }
  set_fluid_velocities();
  if (p_.fluid.phi_skip > 0.0) {
    carried_.x_phi.resize(g_.size());
    parallel_for(team_, g_.size(), [&](std::size_t i) { carried_.x_phi[i] = continuous_position(i); });
  }
}

template <int D>
void Engine<D>::keep_lift_phis() {
  PackingScratch& s = packing_scratch_;
  s.keep_lift_phis = p_.fluid.wiberg_smith && !p_.fluid.wall;
  if (s.keep_lift_phis) s.lift_phi_below.resize(g_.size()), s.lift_phi_above.resize(g_.size());
}

template <int D>
void Engine<D>::set_fluid_velocities(const unsigned char* only) {
  const FluidModel& fl = p_.fluid;
  const std::size_t n = g_.size();
  if (!fl.wall) {
    const auto f = fl.profile.template curve<D>();
    const double v0 = fl.v0;
    parallel_for(team_, n, [&](std::size_t i) {
      if (only && !only[i]) return;
      g_.u_fluid[i] = v0 * f(g_.phi[i]);
      if (fl.wiberg_smith) {  // u_t² − u_b² from the study's profile at the lift probes
        const double ut = v0 * f(packing_scratch_.lift_phi_above[i]), ub = v0 * f(packing_scratch_.lift_phi_below[i]);
        g_.lift[i] = ut * ut - ub * ub;
      }
    });
    return;
  }
  // The wall law (MODEL.md §12): heights from the zero plane of the horizontally averaged
  // packing, here each grain's volume binned by its centre (the 1 D window of
  // zero_plane_height smooths the profile far more than exact slabs would change it).
  constexpr int Z = kZ<D>;
  const double dz = fl.layer_dz;
  double top = 0.0;
  for (std::size_t i = 0; i < n; ++i) top = std::max(top, g_.x[i][Z]);
  layer_scratch_.assign(static_cast<std::size_t>(std::max(0.0, top) / dz) + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    layer_scratch_[static_cast<std::size_t>(std::max(0.0, g_.x[i][Z]) / dz)] += g_.volume[i];
  const double inv = 1.0 / (box_.area() * dz);
  for (double& v : layer_scratch_) v *= inv;
  zero_plane_ = zero_plane_height(layer_scratch_, dz);
  const double us = fl.u_star;
  parallel_for(team_, n, [&](std::size_t i) {
    const WallTable& t = wall_tables_[static_cast<std::size_t>(g_.species[i])];
    const double h = g_.x[i][kZ<D>] - zero_plane_;
    g_.u_fluid[i] = us * t.mean_u_plus(h);
    g_.lift[i] = fl.wiberg_smith ? us * us * t.lift_term(h) : (fl.lambda != 0.0 ? g_.lift[i] : 0.0);
  });
}

template <int D>
void Engine<D>::refresh_fluid_on_schedule() {
  if (!p_.fluid.enabled || p_.fluid.still) return;
  if (phi_per_grain()) return refresh_moved_grains();
  const double skip = p_.fluid.phi_skip;
  if (skip > 0.0 && carried_.x_phi.size() == g_.size()) {
    // Positions are continuous (x + image L), so a wrap at a list rebuild is no motion.
    const double moved2 = parallel_max(
        team_, g_.size(), [&](std::size_t i) { return norm2(continuous_position(i) - carried_.x_phi[i]); });
    if (moved2 < skip * skip) {
      ++phi_skips_;
      return;
    }
  }
  ++phi_refreshes_;
  phi_grains_refreshed_ += static_cast<long>(g_.size());
  refresh_fluid();
}

template <int D>
void Engine<D>::refresh_moved_grains() {
  // A grain is flagged when it has moved δ/2 since its own last refresh; a pair is
  // recomputed when either grain is flagged, with both at their present positions. So
  // each grain of a kept pair is within δ/2 of its reference and its reference within
  // δ/2 of where the pair was computed: every pair distance is off by < 2δ, the bound of
  // the whole-bed skip (MODEL.md §4).
  const std::size_t n = g_.size();
  if (carried_.x_phi.size() != n) {  // a state loaded from a run without the skip
    ++phi_refreshes_;
    phi_grains_refreshed_ += static_cast<long>(n);
    return refresh_fluid();
  }
  const double half = 0.5 * p_.fluid.phi_skip;
  phi_moved_.resize(n);
  parallel_for(team_, n, [&](std::size_t i) {
    const Vec<D> x = continuous_position(i);
    const bool moved = norm2(x - carried_.x_phi[i]) >= half * half;
    phi_moved_[i] = moved;
    if (moved) carried_.x_phi[i] = x;
  });
  const auto flagged = static_cast<std::size_t>(std::count(phi_moved_.begin(), phi_moved_.end(), 1));
  if (flagged == 0) {
    ++phi_skips_;
    return;
  }
  ++phi_refreshes_;
  // With new lists every pair is recomputed, and so it is when over a third of the grains
  // moved: more than half the pairs would be, and the full pass saves the marking and the
  // per-pair sums. Every reference is then reset, which keeps the
  // bound: each pair is computed at the references of both its grains.
  if (!phi_terms_valid_ || 3 * flagged > n) {
    phi_grains_refreshed_ += static_cast<long>(n);
    return refresh_fluid();
  }
  const bool lift = p_.fluid.lift_probes();
  keep_lift_phis();
  local_packing_moved(g_, lists_, p_.d_large, lift, packing_scratch_, phi_moved_.data(), p_.threads, p_.fluid.phi_mode,
                      p_.fluid.phi_kernel);
  const unsigned char* fresh = packing_scratch_.refreshed.data();
  // The wall law's zero plane is the whole bed's, so every grain's flow follows it.
  set_fluid_velocities(p_.fluid.wall ? nullptr : fresh);
  for (std::size_t i = 0; i < n; ++i) phi_grains_refreshed_ += fresh[i];
}

template <int D>
void Engine<D>::step() {
  if (p_.integrator == Integrator::kGear6)
    step_gear6();
  else
    step_verlet();
}

template <int D>
void Engine<D>::step_gear6() {
  // Gear's 6-value predictor–corrector for x'' = F(x, x')/m (Allen & Tildesley §3.2;
  // Gear 1966). Scaled derivatives r_k = x^(k) dt^k/k!; the predictor is the Taylor step
  // (Pascal's triangle), the force is evaluated once at the predicted state, and the
  // mismatch Δ = a dt²/2 − r2 corrects every r_k by c_k Δ, with the coefficients for
  // velocity-dependent forces, c = (3/16, 251/360, 1, 11/18, 1/6, 1/60).
  constexpr double c0 = 3.0 / 16.0, c1 = 251.0 / 360.0, c3 = 11.0 / 18.0, c4 = 1.0 / 6.0, c5 = 1.0 / 60.0;
  const std::size_t n = g_.size();
  const double dt = p_.dt, inv_dt = 1.0 / dt, half_dt2 = 0.5 * dt * dt;
  const bool spin = p_.friction != Friction::kNone;
  // Plain references, not structured bindings: lambdas below capture them (clang 14
  // cannot capture a structured binding).
  auto& r2 = carried_.gear[0];
  auto& r3 = carried_.gear[1];
  auto& r4 = carried_.gear[2];
  auto& r5 = carried_.gear[3];
  auto& s2 = carried_.gear_spin[0];
  auto& s3 = carried_.gear_spin[1];
  auto& s4 = carried_.gear_spin[2];
  auto& s5 = carried_.gear_spin[3];
  if (!gear_started_) {
    // Start from the forces of the initial state; higher derivatives zero.
    for (auto* a : {&r2, &r3, &r4, &r5}) a->assign(n, Vec<D>{});
    for (auto* a : {&s2, &s3, &s4, &s5}) a->assign(n, Spin<D>{});
    carried_.angle.assign(n, Spin<D>{});
    if constexpr (D == 2)
      for (std::size_t i = 0; i < n; ++i) carried_.angle[i] = g_.orientation[i];
    for (std::size_t i = 0; i < n; ++i) {
      r2[i] = g_.f[i] * (half_dt2 * g_.inv_mass[i]);
      if (spin) s2[i] = g_.torque[i] * (half_dt2 / g_.inertia[i]);
    }
    gear_started_ = true;
  }
  parallel_for(team_, n, [&](std::size_t i) {
    g_.x[i] += g_.v[i] * dt + r2[i] + r3[i] + r4[i] + r5[i];
    g_.v[i] += (r2[i] * 2.0 + r3[i] * 3.0 + r4[i] * 4.0 + r5[i] * 5.0) * inv_dt;
    r2[i] += r3[i] * 3.0 + r4[i] * 6.0 + r5[i] * 10.0;
    r3[i] += r4[i] * 4.0 + r5[i] * 10.0;
    r4[i] += r5[i] * 5.0;
    g_.vp[i] = g_.v[i];
    if (spin) {
      carried_.angle[i] += g_.omega[i] * dt + s2[i] + s3[i] + s4[i] + s5[i];
      g_.omega[i] += (s2[i] * 2.0 + s3[i] * 3.0 + s4[i] * 4.0 + s5[i] * 5.0) * inv_dt;
      s2[i] += s3[i] * 3.0 + s4[i] * 6.0 + s5[i] * 10.0;
      s3[i] += s4[i] * 4.0 + s5[i] * 10.0;
      s4[i] += s5[i] * 5.0;
      carried_.wp[i] = g_.omega[i];
      if constexpr (D == 2) g_.orientation[i] = carried_.angle[i];  // the forces see the predicted shape
    }
  });
  if (lists_.needs_rebuild(g_)) rebuild();
  ++steps_;
  time_ += dt;
  if (steps_ % p_.fluid.phi_interval == 0) refresh_fluid_on_schedule();
  advance_turbulence();
  compute_forces();
  parallel_for(team_, n, [&](std::size_t i) {
    const Vec<D> delta = g_.f[i] * (half_dt2 * g_.inv_mass[i]) - r2[i];
    g_.x[i] += delta * c0;
    g_.v[i] += delta * (c1 * inv_dt);
    r2[i] += delta;
    r3[i] += delta * c3;
    r4[i] += delta * c4;
    r5[i] += delta * c5;
    if (spin) {
      const Spin<D> ds = g_.torque[i] * (half_dt2 / g_.inertia[i]) - s2[i];
      carried_.angle[i] += ds * c0;
      g_.omega[i] += ds * (c1 * inv_dt);
      s2[i] += ds;
      s3[i] += ds * c3;
      s4[i] += ds * c4;
      s5[i] += ds * c5;
      if constexpr (D == 2) g_.orientation[i] = carried_.angle[i];
    }
    if (p_.floor && on_floor(i)) {  // the floor's infinite friction, with the higher derivatives
      hold_on_floor(g_.v[i], g_.omega[i]);
      hold_on_floor(r2[i], s2[i]), hold_on_floor(r3[i], s3[i]), hold_on_floor(r4[i], s4[i]);
      hold_on_floor(r5[i], s5[i]);
    }
  });
}

template <int D>
void Engine<D>::step_verlet() {
  const std::size_t n = g_.size();
  const double dt = p_.dt;
  const double h = 0.5 * dt;
  const bool spin = p_.friction != Friction::kNone;
  // One pass: the half kick and drift, v(t + dt/2) = v + a dt/2, x(t + dt) = x + v(t + dt/2) dt;
  // the predicted velocity v(t) + a(t) dt for the dissipative, frictional and fluid forces
  // (the re-sort of a rebuild carries it with the grains); and how far each grain has
  // moved since the lists were built.
  const std::vector<Vec<D>>& x_build = lists_.x_build();
  const bool built = x_build.size() == n;
  // And how far since the contact pass's near rows were taken (round grains).
  const bool near = p_.near_skin > 0.0 && p_.friction != Friction::kAsperity && !near_.whole();
  const auto verlet = [&](std::size_t i) SEDONSET_INLINE {
    const Vec<D> a = g_.f[i] * (h * g_.inv_mass[i]);
    g_.v[i] += a;
    g_.vp[i] = g_.v[i] + a;
    if (spin) {
      const Spin<D> b = g_.torque[i] * (h / g_.inertia[i]);
      g_.omega[i] += b;
      carried_.wp[i] = g_.omega[i] + b;
    }
    g_.x[i] += g_.v[i] * dt;
    if constexpr (D == 2)
      if (spin) g_.orientation[i] += g_.omega[i] * dt;  // θ(t + dt) = θ + ω(t + dt/2) dt
  };
  const auto moved_since_build = [&](std::size_t i)
                                     SEDONSET_INLINE { return built ? norm2(g_.x[i] - x_build[i]) : 0.0; };
  double moved = 0.0, near_moved2 = -1.0;
  if (near) {
    near_moved2 = parallel_max(team_, n, [&](std::size_t i) SEDONSET_INLINE {
      verlet(i);
      return near_.moved2(g_, i);
    });
    // The rebuild test's own pass over x_build only when the near rows' bound does not
    // settle it (NearRows::within_since_build): the same answer, without the pass in a
    // bed that creeps.
    if (!near_.within_since_build(lists_.contact(), n, near_moved2, 0.5 * lists_.skin()))
      moved = parallel_max(team_, n, moved_since_build);
  } else {
    moved = parallel_max(team_, n, [&](std::size_t i) SEDONSET_INLINE {
      verlet(i);
      return moved_since_build(i);
    });
  }
  near_moved2_ = near_moved2;
  if (lists_.needs_rebuild(moved, n)) rebuild();
  ++steps_;
  time_ += dt;
  if (steps_ % p_.fluid.phi_interval == 0) refresh_fluid_on_schedule();
  advance_turbulence();
  // Second half kick, v(t + dt) = v(t + dt/2) + a(t + dt) dt/2, grain by grain as its force
  // is summed. The floor has infinite friction: a touching grain's horizontal velocity and
  // spin are held at zero (its horizontal force was zeroed with it).
  compute_forces(h);
}

template <int D>
void Engine<D>::rebuild() {
  const bool history = p_.friction != Friction::kNone;
  // u_t is the displacement of the pair's first grain relative to its second, and a new
  // list may name the pair the other way round (after a re-sort): store it oriented
  // from the lower grain id to the higher while the lists change.
  auto orient = [&] {
    const PairList& list = lists_.contact();
    std::vector<Vec<D>>& u = history_.values();
    parallel_for(team_, g_.size(), [&](std::size_t i) {
      for (std::uint32_t q = list.start[i]; q < list.start[i + 1]; ++q)
        if (g_.id[i] > g_.id[list.j[q]]) u[q] = -u[q];
    });
  };
  if (history) {
    orient();
    history_.capture(lists_, g_);  // keyed by grain ids: survives the re-sort
  }
  if (p_.wet.on) damping_.capture(lists_, g_);  // a scalar: no orientation
  if (p_.sort_interval > 0 && (lists_.builds() + 1) % p_.sort_interval == 0) {
    // Grains that are near in space become near in memory, so the pair loops stream
    // through cache lines instead of jumping across them. The previous build's cell order
    // is still a valid permutation (grains moved less than skin/2 since), so one build
    // serves. Identity travels in g_.id; the order is a deterministic function of the
    // state, so a seed still fixes the trajectory.
    const std::vector<std::uint32_t> order = lists_.cell_order();
    g_.reorder(order);
    carried_.for_each_array([&](auto& a) { permute(a, order); });
    ++sorts_;
  }
  rebuild_lists();
  if (history) {
    history_.restore(lists_, g_);
    orient();
  }
  if (p_.wet.on) damping_.restore(lists_, g_);
}

template <int D>
void Engine<D>::rebuild_lists() {
  lists_.build(g_, box_);
  phi_terms_valid_ = false;  // the kept pair terms are those of the old lists
  set_pair_constants();
}

template <int D>
void Engine<D>::set_pair_constants() {
  // Per-pair constants of the contact law, 1/D_ij and m_ij: two divisions per pair and
  // build instead of per pair and step.
  const PairList& list = lists_.contact();
  pair_inv_dij_.resize(list.pairs());
  pair_mass_.resize(list.pairs());
  parallel_for(team_, g_.size(), [&](std::size_t i) {
    for (std::uint32_t q = list.start[i]; q < list.start[i + 1]; ++q) {
      const std::uint32_t j = list.j[q];
      pair_inv_dij_[q] = 2.0 / (g_.diameter[i] + g_.diameter[j]);
      pair_mass_[q] = g_.mass[i] * g_.mass[j] / (g_.mass[i] + g_.mass[j]);
    }
  });
}

template class Engine<2>;
template class Engine<3>;

}  // namespace sedonset
