#include "protocol/cessation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "protocol/blowup.hpp"

namespace sedonset {

std::string to_string(RunStatus s) {
  switch (s) {
    case RunStatus::kStopped:
      return "stopped";
    case RunStatus::kMoving:
      return "moving";
    case RunStatus::kFailed:
      return "failed";
    case RunStatus::kInterrupted:
      return "interrupted";
  }
  return "?";
}

namespace {
long every(double interval, double dt) { return std::max(1L, std::lround(interval / dt)); }
}  // namespace

template <int D>
CessationRun<D>::CessationRun(Engine<D>& engine, const CessationSettings& s, CessationHooks hooks)
    : e_(engine),
      s_(s),
      hooks_(std::move(hooks)),
      profiles_(s.profile_dz, s.profile_height, s.theta),
      hops_(s.hop_min, s.average_window),
      window_(s.stop_window > 0.0 ? s.stop_window : s.check_interval, s.check_interval) {}

template <int D>
Sample CessationRun<D>::take_sample() {
  const Sample smp = measure(e_, s_.v_thresh);
  samples_.push_back(smp);
  profiles_.add(e_);
  if (hooks_.on_sample) hooks_.on_sample(smp);
  return smp;
}

template <int D>
bool CessationRun<D>::window_stopped() {
  const Grains<D>& g = e_.grains();
  return window_.check(
      e_.time(), g.size(), s_.v_thresh, 0.5 * e_.params().dt, [&](std::size_t i) { return g.id[i]; },
      [&](std::size_t i) { return e_.continuous_position(i); });
}

template <int D>
template <class A>
void CessationRun<D>::transfer(A& a) {
  a.field("cessation.samples", samples_);
  if (s_.verdict == StopVerdict::kWindowMean) window_.transfer(a);  // absent from the study's checkpoints
  profiles_.transfer(a);
  hops_.transfer(a, e_.grains().size());
  a.field("cessation.wall_seconds", wall_before_);
  a.field("cessation.next_checkpoint", next_checkpoint_);
  if constexpr (A::kLoading) {
    if (samples_.empty()) a.invalid("a cessation state without samples");
    resumed_ = true;
  }
}

template <int D>
void CessationRun<D>::save(StateWriter& w) const {
  const_cast<CessationRun*>(this)->transfer(w);  // the writer only reads what it is given
}

template <int D>
void CessationRun<D>::load(StateReader& r) {
  transfer(r);
}

template <int D>
CessationResult CessationRun<D>::run() {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  const double wall_base = wall_before_;  // the sessions before this one (a resumed run)
  auto wall = [&] { return wall_base + std::chrono::duration<double>(clock::now() - start).count(); };
  const double dt = e_.params().dt;
  const long sample_every = every(s_.output_interval, dt);
  const long check_every = every(s_.check_interval, dt);
  const long max_steps = std::lround(s_.t_max / dt);
  const long frame_every = s_.frame_interval > 0.0 && hooks_.on_frame ? every(s_.frame_interval, dt) : 0;
  const bool track_hops = e_.params().friction != Friction::kAsperity;
  const long hop_every = every(s_.hop_check, dt);
  const long checkpoint_every =
      hooks_.on_checkpoint && hooks_.checkpoint_interval > 0.0 ? every(hooks_.checkpoint_interval, dt) : 0;
  const bool checkpoints = static_cast<bool>(hooks_.on_checkpoint);
  double wall_checkpoint = wall();
  auto checkpoint = [&] {
    next_checkpoint_ = checkpoint_every ? e_.steps() + checkpoint_every : 0;
    wall_before_ = wall();  // what the checkpoint records
    hooks_.on_checkpoint();
    wall_checkpoint = wall_before_;
  };
  const bool window_verdict = s_.verdict == StopVerdict::kWindowMean;
  if (!resumed_) {
    if (frame_every) hooks_.on_frame();
    take_sample();
    next_checkpoint_ = checkpoint_every;
    if (window_verdict) window_stopped();  // keeps the start: the first window begins here
  }

  CessationResult r;
  while (e_.steps() < max_steps) {
    e_.step();
    const long k = e_.steps();
    if (e_.max_overlap() > s_.max_overlap) {
      r.status = RunStatus::kFailed;
      r.message = blowup_message(e_, s_.max_overlap);
      break;
    }
    if (track_hops && k % hop_every == 0) hops_.update(e_);
    if (frame_every && k % frame_every == 0) hooks_.on_frame();
    const bool sample_now = k % sample_every == 0;
    const bool check_now = k % check_every == 0;
    if (!sample_now && !check_now) continue;
    const Sample smp = sample_now ? take_sample() : measure(e_, s_.v_thresh);
    if (!std::isfinite(smp.kinetic_energy) || !std::isfinite(smp.a_max)) {
      r.status = RunStatus::kFailed;
      r.message = fmt::format("numerical blow-up at t = {:.6g}: non-finite velocity or force", e_.time());
      break;
    }
    if (check_now) {
      if (hooks_.on_check) hooks_.on_check(smp, wall());
      const bool stopped = window_verdict ? window_stopped() : smp.a_max < s_.a_thresh && smp.v_max < s_.v_thresh;
      if (stopped) {
        r.status = RunStatus::kStopped;
        r.t_stop = e_.time();
        if (!sample_now) take_sample();
        break;
      }
      const bool interrupted = (hooks_.interrupt && hooks_.interrupt->load()) ||
                               (hooks_.cancel && hooks_.cancel->load()) || e_.time() >= hooks_.stop_at - 0.5 * dt;
      if (interrupted) {
        if (checkpoints) checkpoint();
        r.status = RunStatus::kInterrupted;
        r.message = fmt::format("interrupted at t = {:.6g}", e_.time());
        if (!sample_now) take_sample();
        break;
      }
      if (checkpoints && ((checkpoint_every && k >= next_checkpoint_) ||
                          (hooks_.checkpoint_wall > 0.0 && wall() - wall_checkpoint >= hooks_.checkpoint_wall)))
        checkpoint();
    }
  }
  if (r.status == RunStatus::kMoving && samples_.back().t < e_.time()) take_sample();
  if (frame_every && e_.steps() % frame_every != 0) hooks_.on_frame();  // the last frame is the final state
  r.wall_seconds = wall();
  return finish(std::move(r));
}

template <int D>
CessationResult CessationRun<D>::finish(CessationResult r) {
  r.t_end = e_.time();
  r.steps = e_.steps();
  const double t_from = (1.0 - s_.average_window) * r.t_end;
  double q_sum = 0.0;
  int q_count = 0;
  for (const Sample& smp : samples_) {
    if (smp.t < t_from) continue;
    q_sum += smp.q_star;
    ++q_count;
    r.z_max = std::max(r.z_max, smp.z_max_mobile);
  }
  r.q_star = q_count > 0 ? q_sum / q_count : samples_.back().q_star;
  r.mobile = samples_.back().mobile;
  r.profiles = profiles_.average(t_from);
  double solid = 0.0;
  for (double v : e_.grains().volume) solid += v;
  r.bed = bed_shape(r.profiles, solid / e_.box().area());
  r.hops = hops_.stats(t_from, r.t_end - t_from, e_.grains().size());
  return r;
}

template <int D>
CessationResult run_cessation(Engine<D>& e, const CessationSettings& s, const CessationHooks& hooks) {
  return CessationRun<D>(e, s, hooks).run();
}

template class CessationRun<2>;
template class CessationRun<3>;
template CessationResult run_cessation<2>(Engine<2>&, const CessationSettings&, const CessationHooks&);
template CessationResult run_cessation<3>(Engine<3>&, const CessationSettings&, const CessationHooks&);

}  // namespace sedonset
