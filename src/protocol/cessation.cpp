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
CessationResult run_cessation(Engine<D>& e, const CessationSettings& s, const CessationHooks& hooks) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  const double dt = e.params().dt;
  const long sample_every = every(s.output_interval, dt);
  const long check_every = every(s.check_interval, dt);
  const long max_steps = std::lround(s.t_max / dt);
  const long frame_every = s.frame_interval > 0.0 && hooks.on_frame ? every(s.frame_interval, dt) : 0;
  if (frame_every) hooks.on_frame();

  CessationResult r;
  ProfileAccumulator profiles(s.profile_dz, s.profile_height, s.theta);
  const bool track_hops = e.params().friction != Friction::kAsperity;
  const long hop_every = every(s.hop_check, dt);
  HopTracker<D> hops(s.hop_min);
  std::vector<Sample> samples;
  auto take_sample = [&]() {
    const Sample smp = measure(e, s.v_thresh);
    samples.push_back(smp);
    profiles.add(e);
    if (hooks.on_sample) hooks.on_sample(smp);
    return smp;
  };
  take_sample();

  while (e.steps() < max_steps) {
    e.step();
    const long k = e.steps();
    if (e.max_overlap() > s.max_overlap) {
      r.status = RunStatus::kFailed;
      r.message = blowup_message(e, s.max_overlap);
      break;
    }
    if (track_hops && k % hop_every == 0) hops.update(e);
    if (frame_every && k % frame_every == 0) hooks.on_frame();
    const bool sample_now = k % sample_every == 0;
    const bool check_now = k % check_every == 0;
    if (!sample_now && !check_now) continue;
    const Sample smp = sample_now ? take_sample() : measure(e, s.v_thresh);
    if (!std::isfinite(smp.kinetic_energy) || !std::isfinite(smp.a_max)) {
      r.status = RunStatus::kFailed;
      r.message = fmt::format("numerical blow-up at t = {:.6g}: non-finite velocity or force", e.time());
      break;
    }
    if (check_now) {
      if (hooks.on_check) hooks.on_check(smp, std::chrono::duration<double>(clock::now() - start).count());
      if (smp.a_max < s.a_thresh && smp.v_max < s.v_thresh) {
        r.status = RunStatus::kStopped;
        r.t_stop = e.time();
        if (!sample_now) take_sample();
        break;
      }
      if (hooks.interrupt && hooks.interrupt->load()) {
        r.status = RunStatus::kInterrupted;
        r.message = fmt::format("interrupted at t = {:.6g}", e.time());
        if (!sample_now) take_sample();
        break;
      }
    }
  }
  if (r.status == RunStatus::kMoving && samples.back().t < e.time()) take_sample();
  if (frame_every && e.steps() % frame_every != 0) hooks.on_frame();  // the last frame is the final state

  r.t_end = e.time();
  r.steps = e.steps();
  const double t_from = (1.0 - s.average_window) * r.t_end;
  double q_sum = 0.0;
  int q_count = 0;
  for (const Sample& smp : samples) {
    if (smp.t < t_from) continue;
    q_sum += smp.q_star;
    ++q_count;
    r.z_max = std::max(r.z_max, smp.z_max_mobile);
  }
  r.q_star = q_count > 0 ? q_sum / q_count : samples.back().q_star;
  r.mobile = samples.back().mobile;
  r.profiles = profiles.average(t_from);
  double solid = 0.0;
  for (double v : e.grains().volume) solid += v;
  r.bed = bed_shape(r.profiles, solid / e.box().area());
  r.hops = hops.stats(t_from, r.t_end - t_from, e.grains().size());
  r.wall_seconds = std::chrono::duration<double>(clock::now() - start).count();
  return r;
}

template CessationResult run_cessation<2>(Engine<2>&, const CessationSettings&, const CessationHooks&);
template CessationResult run_cessation<3>(Engine<3>&, const CessationSettings&, const CessationHooks&);

}  // namespace sedonset
