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
#include "core/state_io.hpp"

namespace sedonset {

/// The hops that landed at one look (landings are seen only at looks, so grouping them
/// by look loses nothing): their number and the sums of their durations, lengths and
/// heights.
struct HopLandings {
  double t_land = 0.0;    ///< t0
  long count = 0;         ///< hops
  double duration = 0.0;  ///< Σ t0
  double length = 0.0;    ///< Σ D, stream-wise, signed
  double height = 0.0;    ///< Σ D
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
  /// `window`: the final fraction of the run that stats() will be asked about (the
  /// averaging window; 1 = the whole run). Landings before (1 − window)·t cannot lie in
  /// it once the run ends at t_end ≥ t and are dropped, so the memory a run keeps is one
  /// record per look in the window, whatever the number of grains and hops.
  explicit HopTracker(double min_duration = 0.5, double window = 1.0) : min_duration_(min_duration), window_(window) {}

  /// Looks at the engine's state now: who touches what. Call at a fixed interval (the
  /// interval is the resolution of take-off and landing times).
  void update(const Engine<D>& e);

  /// The hops that landed at t ≥ t_from (t_from ≥ (1 − window)·t_end), over a window of
  /// `span` t0 and n grains.
  HopStats stats(double t_from, double span, std::size_t n) const;

  /// The looks with landings that are kept, in time order.
  std::vector<HopLandings> landings() const {
    return {landings_.begin() + static_cast<std::ptrdiff_t>(head_), landings_.end()};
  }

  /// Flights under way and hops so far, for checkpoints (core/state_io.hpp).
  template <class A>
  void transfer(A& a, std::size_t n) {
    a.field("hops.flights", flight_);
    if constexpr (!A::kLoading) compact();
    a.field("hops.landings", landings_);
    if constexpr (A::kLoading) head_ = 0;
    if constexpr (A::kLoading) {
      if (!flight_.empty() && flight_.size() != n) a.invalid("hop flights are not for this bed's grains");
      for (const Flight& f : flight_)
        if (!is_flag(f.airborne)) a.invalid("hops.flights: a flag is neither 0 nor 1");
    }
  }

 private:
  struct Flight {
    bool airborne = false;
    double t0 = 0.0, x0 = 0.0, z0 = 0.0, z_top = 0.0;
  };
  /// Drops the records before head_ (amortised: only once they are half the vector).
  void compact(bool always = true);

  double min_duration_, window_;
  std::vector<Flight> flight_;       ///< by grain id
  std::vector<std::uint8_t> touch_;  ///< scratch, by current index
  std::vector<HopLandings> landings_;
  std::size_t head_ = 0;  ///< records before it lie before every possible window
};

}  // namespace sedonset
