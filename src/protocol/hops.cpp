#include "protocol/hops.hpp"

#include <algorithm>
#include <cmath>

namespace sedonset {

template <int D>
void HopTracker<D>::update(const Engine<D>& e) {
  constexpr int Z = kZ<D>;
  const Grains<D>& g = e.grains();
  const std::size_t n = g.size();
  if (flight_.empty()) flight_.resize(n);
  touch_.assign(n, 0);
  const PairList& list = e.lists().contact();
  for (std::size_t i = 0; i < n; ++i) {
    if (e.on_floor(i)) touch_[i] = 1;
    for (std::uint32_t q = list.start[i]; q < list.start[i + 1]; ++q) {
      const std::uint32_t j = list.j[q];
      const Vec<D> d = g.x[i] - (g.x[j] + e.lists().shift(list.image[q]));
      const double dij = 0.5 * (g.diameter[i] + g.diameter[j]);
      if (norm2(d) < dij * dij) touch_[i] = touch_[j] = 1;
    }
  }
  const double t = e.time();
  for (std::size_t i = 0; i < n; ++i) {
    Flight& f = flight_[g.id[i]];
    const double x = g.x[i][0] + g.image[i][0] * e.box().length[0];  // unwrapped
    const double z = g.x[i][Z];
    if (!touch_[i]) {
      if (!f.airborne) f = {true, t, x, z, z};
      f.z_top = std::max(f.z_top, z);
      continue;
    }
    if (f.airborne && t - f.t0 >= min_duration_) hops_.push_back({t, t - f.t0, x - f.x0, f.z_top - f.z0});
    f.airborne = false;
  }
}

template <int D>
HopStats HopTracker<D>::stats(double t_from, double window, std::size_t n) const {
  HopStats s;
  double dur = 0, len = 0, hgt = 0;
  for (const Hop& h : hops_) {
    if (h.t_land < t_from) continue;
    ++s.hops;
    dur += h.duration, len += h.length, hgt += h.height;
  }
  const double inv = s.hops ? 1.0 / static_cast<double>(s.hops) : NAN;
  s.mean_duration = dur * inv;
  s.mean_length = len * inv;
  s.mean_height = hgt * inv;
  s.rate = window > 0 && n > 0 ? static_cast<double>(s.hops) / (window * static_cast<double>(n)) : 0.0;
  return s;
}

template class HopTracker<2>;
template class HopTracker<3>;

}  // namespace sedonset
