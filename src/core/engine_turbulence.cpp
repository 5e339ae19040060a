// fluid.turbulence (MODEL.md §12): the engine's side of core/turbulence.hpp. "stress"
// scales the flow each grain sees and its lift by what Θ X(t) gives at the run's B1 and
// B2; "field" adds u′ at each grain, updated every T/20.
#include <algorithm>
#include <cmath>

#include "core/engine.hpp"
#include "core/parallel.hpp"

namespace sedonset {

template <int D>
void Engine<D>::start_turbulence() {
  const FluidModel& fl = p_.fluid;
  const TurbulenceParams& tp = fl.turbulence;
  if (tp.kind == Turbulence::kNone || !fl.enabled || fl.still || fl.u_star <= 0.0) return;
  // The correlation time is given in D/u* of the run's Θ, u* = sqrt(s Θ).
  const double T = tp.time / fl.u_star;
  if (tp.kind == Turbulence::kStress) {
    turb_y_ = StressProcess{tp.intensity, T}.stationary(StressProcess::normal(tp.seed, 0));
    set_flow_scale();
    return;
  }
  field_ = FluctuationField<D>(tp, T, box_.length);
  field_u0_ = fl.u_star;
  field_clock_ = FieldClock{};
  turb_interval_ = field_update_interval(T, p_.dt);
  refresh_fluctuations();
}

template <int D>
void Engine<D>::retime_field(double u_star) {
  // The modes keep their draws; their frequencies scale with u* from here on, with the
  // phases continuous: t_f goes on from its value now at the rate u*/u*_0.
  const double now = field_time();
  field_clock_ = FieldClock{time_, now, u_star / field_u0_};
  turb_interval_ = field_update_interval(p_.fluid.turbulence.time / u_star, p_.dt);
}

template <int D>
void Engine<D>::advance_turbulence() {
  const FluidModel& fl = p_.fluid;
  const TurbulenceParams& tp = fl.turbulence;
  if (tp.kind == Turbulence::kNone || !fl.enabled || fl.still || fl.u_star <= 0.0) return;
  if (tp.kind == Turbulence::kStress) {
    const StressProcess x{tp.intensity, tp.time / fl.u_star};
    turb_y_ = x.step(turb_y_, p_.dt, StressProcess::normal(tp.seed, steps_));
    set_flow_scale();
  } else if (steps_ % turb_interval_ == 0) {
    refresh_fluctuations();
  }
}

template <int D>
void Engine<D>::set_flow_scale() {
  const FluidModel& fl = p_.fluid;
  if (fl.turbulence.kind != Turbulence::kStress || fl.v0 <= 0.0) {
    flow_scale_ = FlowScale{};
    return;
  }
  const double X = std::exp(turb_y_);
  // The mean grain's balance 1.5 Θ = B1 v0 + B2 v0² at the run's Θ and at Θ X.
  const double theta = (fl.B1 * fl.v0 + fl.B2 * fl.v0 * fl.v0) / 1.5;
  const double v0 = v0_from_balance(theta * X, fl.B1, fl.B2);
  // The wall law's flow is u* u⁺, u* = sqrt(s Θ X); its shape stays the one of the mean
  // Re* (MODEL.md §12). The study's is v0(Θ X) f(φ).
  flow_scale_.u = fl.wall ? std::sqrt(X) : v0 / fl.v0;
  // Wiberg & Smith's lift goes as u²; the study's λ (B1 v0 + B2 v0²) as the mean
  // grain's drag at v0(Θ X), 1.5 Θ X.
  flow_scale_.lift = fl.wiberg_smith ? flow_scale_.u * flow_scale_.u : X;
}

template <int D>
void Engine<D>::refresh_fluctuations() {
  const FluidModel& fl = p_.fluid;
  const std::size_t n = g_.size();
  carried_.u_turb.resize(n);
  // Inside the bed u′ is damped as the study's mean flow is, by f(φ_i)/f(0).
  const auto f = fl.profile.template curve<D>();
  const double inv_f0 = 1.0 / f(0.0), us = fl.u_star;
  std::vector<double>& q = turb_phases_;
  field_.phases(field_time(), q);
  // One block of grains per thread, each with its own scratch for the modes' terms.
  const std::size_t m = field_.padded();
  turb_scratch_.resize(2 * m * static_cast<std::size_t>(team_));
  parallel_for(team_, static_cast<std::size_t>(team_), [&](std::size_t t) {
    double* c = turb_scratch_.data() + 2 * m * t;
    const std::size_t b = block_begin(n, static_cast<int>(t), team_),
                      e = block_begin(n, static_cast<int>(t) + 1, team_);
    for (std::size_t i = b; i < e; ++i)
      carried_.u_turb[i] = field_.velocity(g_.x[i], q, c, c + m) * (us * f(g_.phi[i]) * inv_f0);
  });
}

// engine.hpp's `extern template class` stops implicit instantiation here: every member
// defined in this file is instantiated explicitly.
template void Engine<2>::start_turbulence();
template void Engine<3>::start_turbulence();
template void Engine<2>::advance_turbulence();
template void Engine<3>::advance_turbulence();
template void Engine<2>::set_flow_scale();
template void Engine<3>::set_flow_scale();
template void Engine<2>::retime_field(double);
template void Engine<3>::retime_field(double);
template void Engine<2>::refresh_fluctuations();
template void Engine<3>::refresh_fluctuations();

}  // namespace sedonset
