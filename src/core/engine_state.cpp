// Engine::save and Engine::load: the engine's whole dynamic state as named fields of a
// checkpoint (core/state_io.hpp, io/checkpoint.hpp), written and read by one template.
#include <cmath>
#include <string>
#include <vector>

#include "core/engine.hpp"

namespace sedonset {

template <int D>
template <class A>
void Engine<D>::transfer(A& a) {
  const std::size_t n = g_.size();
  int dim = D;
  std::uint64_t grains = n;
  a.field("engine.dim", dim);
  a.field("engine.grains", grains);
  if constexpr (A::kLoading)
    if (dim != D || grains != n)
      a.invalid("the state is of " + std::to_string(grains) + " grains in " + std::to_string(dim) + "D, this run has " +
                std::to_string(n) + " in " + std::to_string(D) + "D");
  // The box and the contact law: a state is only read into an engine of the same bed.
  Vec<D> box = box_.length;
  auto friction = static_cast<int>(p_.friction);
  int asperities = p_.friction == Friction::kAsperity ? p_.asperity.n : 0;
  a.field("engine.box", box);
  a.field("engine.friction", friction);
  a.field("engine.asperities", asperities);
  if constexpr (A::kLoading) {
    for (int c = 0; c < Box<D>::kPeriodic; ++c)
      if (box[c] != box_.length[c]) a.invalid("the state is of a box of another size than this run's");
    if (friction != static_cast<int>(p_.friction))
      a.invalid("the state is of another contact law (contact.friction) than this run's");
    if (asperities != (p_.friction == Friction::kAsperity ? p_.asperity.n : 0))
      a.invalid("the state is of clusters of another number of asperities than this run's");
  }
  int k = 0;
  g_.for_each_array([&](auto& v) {
    a.field("grains." + std::to_string(k++), v);
    if constexpr (A::kLoading)
      if (v.size() != n)
        a.invalid("grain array " + std::to_string(k - 1) + " is not for " + std::to_string(n) + " grains");
  });
  k = 0;
  const Turbulence turbulence = p_.fluid.turbulence.kind;
  carried_.for_each_array([&](auto& v) {
    // u′ only where it is used, so the states of every other run keep their bytes.
    if (static_cast<const void*>(&v) == &carried_.u_turb && turbulence != Turbulence::kField) return;
    if (static_cast<const void*>(&v) == &carried_.floor_gamma && !p_.wet.on) return;
    a.field("carried." + std::to_string(k++), v);
    if constexpr (A::kLoading)
      if (!v.empty() && v.size() != n)
        a.invalid("carried array " + std::to_string(k - 1) + " is not for " + std::to_string(n) + " grains");
  });
  lists_.transfer(a, n);
  a.field("engine.springs", history_.values());
  if (p_.wet.on) a.field("engine.pair_damping", damping_.values());
  a.field("engine.asperity_offsets", asp_off_);
  a.field("engine.gear_started", gear_started_);
  a.field("engine.time", time_);
  a.field("engine.steps", steps_);
  a.field("engine.sorts", sorts_);
  a.field("engine.max_overlap", max_overlap_);
  // fluid.phi_skip_scope = "grain": the kept pair terms are state (the next partial
  // refresh adds to them); empty otherwise, where they are rewritten before each read.
  PackingScratch& ps = packing_scratch_;
  const bool terms = phi_per_grain() && phi_terms_valid_;
  std::vector<double> none;
  a.field("engine.phi_terms_valid", phi_terms_valid_);
  for (auto [name, v] : {std::pair{"engine.phi_slots", &ps.phi},
                         {"engine.phi_slots_below", &ps.below},
                         {"engine.phi_slots_above", &ps.above},
                         {"engine.phi_own_pairs", &ps.own_pair},
                         {"engine.phi_own_pairs_below", &ps.own_pair_below},
                         {"engine.phi_own_pairs_above", &ps.own_pair_above}})
    a.field(name, terms || A::kLoading ? *v : none);
  a.field("engine.B1", p_.fluid.B1);
  a.field("engine.B2", p_.fluid.B2);
  a.field("engine.v0", p_.fluid.v0);
  // The shear velocity, which an onset ramp changes with Θ, where it is used.
  if (p_.fluid.wall || turbulence != Turbulence::kNone) a.field("engine.u_star", p_.fluid.u_star);
  if (turbulence == Turbulence::kStress) a.field("engine.turbulence_y", turb_y_);
  if (turbulence == Turbulence::kField) {
    a.field("engine.field_clock", field_clock_);
    if constexpr (A::kLoading)
      if (!(field_clock_.rate > 0.0) || !std::isfinite(field_clock_.s)) a.invalid("a field clock that does not run");
  }
  if constexpr (A::kLoading) {
    set_flow_scale();
    if (turbulence == Turbulence::kField && p_.fluid.u_star > 0.0)
      turb_interval_ = field_update_interval(p_.fluid.turbulence.time / p_.fluid.u_star, p_.dt);
    if (turbulence == Turbulence::kField && carried_.u_turb.size() != n) a.invalid("turbulent fluctuations missing");
    if (p_.wet.on && (damping_.values().size() != lists_.contact().pairs() || carried_.floor_gamma.size() != n))
      a.invalid("the wet contacts' damping is not that of the contact list");
    if (p_.friction != Friction::kNone && history_.values().size() != lists_.contact().pairs())
      a.invalid("the springs are not those of the contact list");
    const std::size_t asp = p_.friction == Friction::kAsperity ? n * static_cast<std::size_t>(p_.asperity.n) : 0;
    if (asp_off_.size() != asp) a.invalid("the asperity offsets are not for this bed's clusters");
    std::vector<char> seen(n, 0);
    for (std::uint32_t id : g_.id) {
      if (id >= n || seen[id]) a.invalid("grain ids are not a permutation");
      seen[id] = 1;
    }
    // Every carried array a step reads must be there for every grain.
    for (const auto* v : {&carried_.b1, &carried_.b2, &carried_.lift_force})
      if (v->size() != n) a.invalid("fluid constants missing");
    if (p_.integrator == Integrator::kGear6 && gear_started_) {
      for (const auto& r : carried_.gear)
        if (r.size() != n) a.invalid("Gear-6 derivatives missing");
      if (carried_.angle.size() != n) a.invalid("Gear-6 angles missing");
      if (p_.friction != Friction::kNone)
        for (const auto& r : carried_.gear_spin)
          if (r.size() != n) a.invalid("Gear-6 spin derivatives missing");
    }
    if (p_.friction != Friction::kNone && carried_.wp.size() != n) a.invalid("predicted spins missing");
    if (phi_terms_valid_ && !phi_per_grain()) {
      // A state of a grain-scope run read by a run of another φ scope (a prepared bed, a
      // test's exact twin): the terms are not used here, and are dropped.
      phi_terms_valid_ = false;
      for (auto* v : {&ps.phi, &ps.below, &ps.above, &ps.own_pair, &ps.own_pair_below, &ps.own_pair_above}) v->clear();
    }
    if (phi_terms_valid_) {
      const std::size_t pairs = lists_.probe().pairs(), want_lift = p_.fluid.lift_probes() ? pairs : 0;
      if (ps.phi.size() != pairs || ps.own_pair.size() != pairs || ps.below.size() != want_lift ||
          ps.above.size() != want_lift || ps.own_pair_below.size() != want_lift ||
          ps.own_pair_above.size() != want_lift)
        a.invalid("the kept φ pair terms are not those of the probe list");
      if (carried_.x_phi.size() != n) a.invalid("φ reference positions missing");
      ps.own_above.resize(want_lift == 0 ? 0 : n);
    }
    if (p_.friction == Friction::kAsperity && carried_.floor_touch.size() != n) a.invalid("floor contacts missing");
    set_pair_constants();
  }
}

template <int D>
void Engine<D>::save(StateWriter& w) const {
  const_cast<Engine*>(this)->transfer(w);  // the writer only reads what it is given
}

template <int D>
void Engine<D>::load(StateReader& r) {
  transfer(r);
}

template void Engine<2>::save(StateWriter&) const;
template void Engine<3>::save(StateWriter&) const;
template void Engine<2>::load(StateReader&);
template void Engine<3>::load(StateReader&);

}  // namespace sedonset
