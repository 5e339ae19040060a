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
#include <string>
#include <vector>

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

template <class Bed>
OnsetResult run_ramp(Bed& bed, const OnsetSettings& s, const std::atomic<bool>* interrupt = nullptr) {
  OnsetResult r;
  const std::vector<double> thetas = ramp_levels(s);
  auto record = [&](const OnsetCheck& c, double theta, int level, bool hold) {
    r.history.push_back({c.t, theta, level, hold, c.q_star, c.a_max, c.v_max, c.mobile});
  };
  auto stop = [&](OnsetStatus st, std::string msg) {
    r.status = st;
    r.message = std::move(msg);
    r.t_end = bed.time();
    if (!r.levels.empty()) r.levels.back().t_end = r.t_end;
    return r;
  };
  const double eps = 1e-9 * s.check_interval;
  for (std::size_t k = 0; k < thetas.size(); ++k) {
    const double theta = thetas[k];
    const int level = static_cast<int>(k);
    bed.set_theta(theta);
    r.levels.push_back({theta, bed.time(), bed.time(), false, 0.0, false});
    double dwelt = 0.0;
    while (dwelt < s.dwell - eps) {
      const OnsetCheck c = bed.advance(std::min(s.check_interval, s.dwell - dwelt));
      dwelt += std::min(s.check_interval, s.dwell - dwelt);
      if (!c.ok) return stop(OnsetStatus::kFailed, c.message);
      record(c, theta, level, false);
      if (interrupt && interrupt->load()) return stop(OnsetStatus::kInterrupted, "interrupted");
      if (is_static(c, s.a_thresh)) continue;
      // Motion: hold Θ until the bed is static again or the motion is sustained.
      RampLevel& lv = r.levels.back();
      lv.moved = true;
      const double t_hold = c.t;
      std::vector<double> ht{c.t}, hq{c.q_star};
      bool again_static = false;
      while (!again_static) {
        const OnsetCheck h = bed.advance(s.check_interval);
        if (!h.ok) return stop(OnsetStatus::kFailed, h.message);
        record(h, theta, level, true);
        ht.push_back(h.t);
        hq.push_back(h.q_star);
        lv.hold = h.t - t_hold;
        if (interrupt && interrupt->load()) return stop(OnsetStatus::kInterrupted, "interrupted");
        again_static = is_static(h, s.a_thresh);
        if (!again_static && lv.hold >= s.hold_max - eps) {
          lv.failed = true;
          r.theta_f = theta;
          r.t_hold_start = t_hold;
          r.t_m = mobilisation_time(ht, hq, t_hold, t_hold + 0.5 * s.hold_max, s.t_m_fraction, &r.q_steady);
          return stop(OnsetStatus::kMobilised, "");
        }
      }
      break;  // static again: resume the ramp at the next level
    }
    r.levels.back().t_end = bed.time();
  }
  return stop(OnsetStatus::kStatic, "");
}

}  // namespace sedonset
