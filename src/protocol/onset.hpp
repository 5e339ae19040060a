// The onset (static → mobile) protocol of MODEL.md §6: a static bed (prepared by a cessation
// run at Θ_prep) is loaded by Θ raised in steps ΔΘ = step·Θ (step ≤ 0.05), dwelling
// `dwell` at each level. When motion is detected (a_max > a_thresh or v_max > v_thresh)
// Θ is held until the bed is static again (then the ramp resumes) or until the motion
// has lasted `hold_max` (sustained motion: the bed failed at this Θ, Θ_f). Reduced units.
//
// The ramp logic is written against a Bed (a template parameter, no virtual calls):
//   void set_theta(double θ)     fluid forces for Θ (Re* held fixed)
//   OnsetCheck advance(double t) run for t0 t and report the state at the end
//   double time() const
// so the same code drives the engine (EngineBed in io/onset_output.cpp) and the scripted
// fake beds of the tests.
#pragma once

#include <atomic>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "core/state_io.hpp"

namespace sedonset {

struct OnsetSettings {
  double theta_prep = 0.033;    ///< Θ of the cessation run that prepares the bed
  double theta_start = 0.0;     ///< first ramp level (0: Θ_prep)
  double theta_max = 1.0;       ///< the ramp ends here; a bed still static is censored
  double step = 0.05;           ///< ΔΘ/Θ, in (0, 0.05]
  double dwell = 20.0;          ///< t0 at each level
  double hold_max = 100.0;      ///< t0: motion lasting this long is sustained
  double check_interval = 1.0;  ///< t0 between motion checks
  double a_thresh = 0.1;        ///< g'
  double v_thresh = 1e-3;       ///< units of v0 at the current Θ
  double t_m_fraction = 0.9;    ///< t_m: q first reaches this fraction of its later mean
  int prep_attempts = 5;        ///< cessation runs (new seeds) tried to get a static bed
};

/// The state a Bed reports after advance(): the observables the ramp needs.
struct OnsetCheck {
  double t = 0.0;
  double q_star = 0.0;
  double a_max = 0.0;
  double v_max = 0.0;     ///< sqrt(g'D)
  double v_thresh = 0.0;  ///< absolute, at the current Θ (10^-3 v0(Θ) by default)
  long mobile = 0;
  bool ok = true;  ///< false: numerical blow-up (message says why)
  std::string message;
};

inline bool is_static(const OnsetCheck& c, double a_thresh) { return c.a_max < a_thresh && c.v_max < c.v_thresh; }

enum class OnsetStatus {
  kMobilised,  ///< sustained motion at Θ_f
  kStatic,     ///< reached theta_max without failing (censored at theta_max)
  kFailed,     ///< numerical blow-up
  kInterrupted,
};
std::string to_string(OnsetStatus s);

/// One row of the ramp history: a motion check.
struct RampRow {
  double t = 0.0;
  double theta = 0.0;
  int level = 0;
  bool hold = false;  ///< during a hold (motion detected at this level)
  double q_star = 0.0, a_max = 0.0, v_max = 0.0;
  long mobile = 0;
};

/// One Θ level of the ramp.
struct RampLevel {
  double theta = 0.0;
  double t_start = 0.0, t_end = 0.0;
  bool moved = false;   ///< motion detected during the dwell
  double hold = 0.0;    ///< t0 held (0 if no motion)
  bool failed = false;  ///< the hold reached hold_max
};

struct OnsetResult {
  OnsetStatus status = OnsetStatus::kStatic;
  double theta_f = NAN;       ///< failure level (NaN unless mobilised)
  double t_m = NAN;           ///< mobilisation time of the failure hold, t0 (NaN if q never rose)
  double q_steady = NAN;      ///< mean q* over the second half of the failure hold
  double t_hold_start = NAN;  ///< time motion was detected at Θ_f
  double t_end = 0.0;
  std::vector<RampLevel> levels;
  std::vector<RampRow> history;
  std::string message;
};

/// t_m of MODEL.md §6 from a flux history (t, q): the steady mean is the mean q over
/// t ≥ steady_from; t_m = (first t ≥ t_hold with q ≥ fraction·mean) − t_hold. NaN if the
/// mean is not positive or no sample is in the window.
double mobilisation_time(const std::vector<double>& t, const std::vector<double>& q, double t_hold, double steady_from,
                         double fraction, double* steady_mean = nullptr);

/// The ramp levels: Θ_k = Θ_start (1 + step)^k up to theta_max (inclusive).
std::vector<double> ramp_levels(const OnsetSettings& s);

/// Where a ramp is between two checks: enough to continue it from a checkpoint exactly
/// (the result so far, the level, the dwell or the hold under way).
struct RampState {
  OnsetResult r;
  int level = -1;      ///< index of the level under way (−1: not started)
  bool hold = false;   ///< holding Θ on motion at that level
  double dwelt = 0.0;  ///< t0 of dwell done at that level
  double t_hold = 0.0;
  std::vector<double> ht, hq;  ///< the hold's flux history (for t_m)

  template <class A>
  void transfer(A& a) {
    a.field("ramp.levels", r.levels);
    a.field("ramp.history", r.history);
    a.field("ramp.level", level);
    a.field("ramp.hold", hold);
    a.field("ramp.dwelt", dwelt);
    a.field("ramp.t_hold", t_hold);
    a.field("ramp.ht", ht);
    a.field("ramp.hq", hq);
    if constexpr (A::kLoading) {
      if (level < 0 || static_cast<std::size_t>(level) + 1 != r.levels.size() || ht.size() != hq.size())
        a.invalid("a ramp state out of range");
      for (const RampLevel& l : r.levels)
        if (!is_flag(l.moved) || !is_flag(l.failed)) a.invalid("ramp.levels: a flag is neither 0 nor 1");
      for (const RampRow& h : r.history)
        if (!is_flag(h.hold)) a.invalid("ramp.history: a flag is neither 0 nor 1");
    }
  }
};

/// Checkpoints and splitting of a ramp (run/onset_run.cpp): on_checkpoint(state) is
/// called after a check when due() says so, and at an interruption before the ramp
/// stops; the ramp also stops as interrupted at the first check at or after stop_at.
struct RampHooks {
  const std::atomic<bool>* interrupt = nullptr;
  std::function<bool()> due;
  std::function<void(const RampState&)> on_checkpoint;
  double stop_at = HUGE_VAL;
};

/// The ramp, from its start or (resume != nullptr) from a saved state, on a bed whose own
/// state was restored with it. A bed may offer restore_theta(θ): what set_theta(θ) sets
/// outside the engine (its thresholds), without touching the engine (a resumed ramp).
template <class Bed>
OnsetResult run_ramp(Bed& bed, const OnsetSettings& s, const RampHooks& hooks, RampState* resume = nullptr) {
  RampState fresh;
  RampState& st = resume ? *resume : fresh;
  OnsetResult& r = st.r;
  const std::vector<double> thetas = ramp_levels(s);
  auto record = [&](const OnsetCheck& c, bool hold) {
    r.history.push_back(
        {c.t, thetas[static_cast<std::size_t>(st.level)], st.level, hold, c.q_star, c.a_max, c.v_max, c.mobile});
  };
  auto stop = [&](OnsetStatus status, std::string msg) {
    r.status = status;
    r.message = std::move(msg);
    r.t_end = bed.time();
    if (!r.levels.empty()) r.levels.back().t_end = r.t_end;
    return r;
  };
  // The next level; false when the ramp has climbed them all.
  auto next_level = [&] {
    if (st.level >= 0) r.levels.back().t_end = bed.time();
    if (static_cast<std::size_t>(++st.level) == thetas.size()) return false;
    const double theta = thetas[static_cast<std::size_t>(st.level)];
    bed.set_theta(theta);
    r.levels.push_back({theta, bed.time(), bed.time(), false, 0.0, false});
    st.hold = false;
    st.dwelt = 0.0;
    return true;
  };
  auto interrupted = [&] {
    const bool now = (hooks.interrupt && hooks.interrupt->load()) || bed.time() >= hooks.stop_at;
    if (now && hooks.on_checkpoint) hooks.on_checkpoint(st);
    return now;
  };
  auto checkpoint_if_due = [&] {
    if (hooks.on_checkpoint && hooks.due && hooks.due()) hooks.on_checkpoint(st);
  };
  const double eps = 1e-9 * s.check_interval;
  if (!resume) {
    if (!next_level()) return stop(OnsetStatus::kStatic, "");
  } else if constexpr (requires { bed.restore_theta(0.0); }) {
    bed.restore_theta(thetas[static_cast<std::size_t>(st.level)]);
  }
  for (;;) {
    RampLevel& lv = r.levels.back();
    if (!st.hold) {
      if (st.dwelt >= s.dwell - eps) {  // the dwell is over, static: the next level
        if (!next_level()) return stop(OnsetStatus::kStatic, "");
        continue;
      }
      const double step = std::min(s.check_interval, s.dwell - st.dwelt);
      const OnsetCheck c = bed.advance(step);
      st.dwelt += step;
      if (!c.ok) return stop(OnsetStatus::kFailed, c.message);
      record(c, false);
      // Each check updates the state first, so that a checkpoint taken after it (an
      // interruption, or one that is due) continues exactly.
      if (!is_static(c, s.a_thresh)) {
        // Motion: hold Θ until the bed is static again or the motion is sustained.
        lv.moved = true;
        st.hold = true;
        st.t_hold = c.t;
        st.ht = {c.t};
        st.hq = {c.q_star};
      }
    } else {
      const OnsetCheck h = bed.advance(s.check_interval);
      if (!h.ok) return stop(OnsetStatus::kFailed, h.message);
      record(h, true);
      st.ht.push_back(h.t);
      st.hq.push_back(h.q_star);
      lv.hold = h.t - st.t_hold;
      if (is_static(h, s.a_thresh)) {  // static again: the ramp goes on at the next level
        if (!next_level()) return stop(OnsetStatus::kStatic, "");
      } else if (lv.hold >= s.hold_max - eps) {
        lv.failed = true;
        r.theta_f = lv.theta;
        r.t_hold_start = st.t_hold;
        r.t_m = mobilisation_time(st.ht, st.hq, st.t_hold, st.t_hold + 0.5 * s.hold_max, s.t_m_fraction, &r.q_steady);
        return stop(OnsetStatus::kMobilised, "");
      }
    }
    if (interrupted()) return stop(OnsetStatus::kInterrupted, "interrupted");
    checkpoint_if_due();
  }
}

/// A ramp from its start, interrupted by `interrupt` (the tests' scripted beds).
template <class Bed>
OnsetResult run_ramp(Bed& bed, const OnsetSettings& s, const std::atomic<bool>* interrupt = nullptr) {
  RampHooks hooks;
  hooks.interrupt = interrupt;
  return run_ramp(bed, s, hooks);
}

}  // namespace sedonset
