// Hops of a cessation run (MODEL.md §7's mobile-layer statistics, VALIDATION.md §f): a hop is
// a contact-free flight of a grain, from the check at which it touches nothing (no grain,
// not the floor) to the check at which it touches again, lasting at least `min_duration`
// (0.5 t0 by default: the time to fall D/8 from rest, longer than the free paths between
// collisions inside a bed). Per hop: its duration, its stream-wise length (unwrapped x at
// landing − at take-off) and its height (highest centre − centre at take-off). Grains
// that roll or creep while touching their neighbours make no hops: at low Re* a mobile
// bed may have none. Round grains only (asperity clusters: contacts are between
// asperities, not the effective disks). Reduced units.
#pragma once

#include <cstdint>
#include <vector>

#include "core/engine.hpp"

namespace sedonset {

struct Hop {
  double t_land = 0.0;    ///< t0
  double duration = 0.0;  ///< t0
  double length = 0.0;    ///< D, stream-wise, signed
  double height = 0.0;    ///< D
};

struct HopStats {
  long hops = 0;               ///< hops that landed in the window
  double rate = 0.0;           ///< hops per grain per t0 in the window
  double mean_duration = 0.0;  ///< t0 (NaN without hops)
  double mean_length = 0.0;    ///< D
  double mean_height = 0.0;    ///< D
};

template <int D>
class HopTracker {
 public:
  explicit HopTracker(double min_duration = 0.5) : min_duration_(min_duration) {}

  /// Looks at the engine's state now: who touches what. Call at a fixed interval (the
  /// interval is the resolution of take-off and landing times).
  void update(const Engine<D>& e);

  /// The hops that landed at t ≥ t_from, over a window of `window` t0 and n grains.
  HopStats stats(double t_from, double window, std::size_t n) const;

  const std::vector<Hop>& hops() const { return hops_; }

  /// Flights under way and hops so far, for checkpoints (core/state_io.hpp).
  template <class A>
  void transfer(A& a, std::size_t n) {
    a.field("hops.flights", flight_);
    a.field("hops.hops", hops_);
    if constexpr (A::kLoading)
      if (!flight_.empty() && flight_.size() != n) a.invalid("hop flights are not for this bed's grains");
  }

 private:
  struct Flight {
    bool airborne = false;
    double t0 = 0.0, x0 = 0.0, z0 = 0.0, z_top = 0.0;
  };
  double min_duration_;
  std::vector<Flight> flight_;       ///< by grain id
  std::vector<std::uint8_t> touch_;  ///< scratch, by current index
  std::vector<Hop> hops_;
};

}  // namespace sedonset
