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
  HopLandings now{t, 0, 0.0, 0.0, 0.0};
  for (std::size_t i = 0; i < n; ++i) {
    Flight& f = flight_[g.id[i]];
    const double x = g.x[i][0] + g.image[i][0] * e.box().length[0];  // unwrapped
    const double z = g.x[i][Z];
    if (!touch_[i]) {
      if (!f.airborne) f = {true, t, x, z, z};
      f.z_top = std::max(f.z_top, z);
      continue;
    }
    if (f.airborne && t - f.t0 >= min_duration_) {
      ++now.count;
      now.duration += t - f.t0;
      now.length += x - f.x0;
      now.height += f.z_top - f.z0;
    }
    f.airborne = false;
  }
  if (now.count > 0) landings_.push_back(now);
  // The same product as the run's t_from = (1 − window)·t_end: rounding is monotone, so a
  // record before this cut is before every later t_from.
  const double cut = (1.0 - window_) * t;
  while (head_ < landings_.size() && landings_[head_].t_land < cut) ++head_;
  compact(false);
}

template <int D>
void HopTracker<D>::compact(bool always) {
  if (head_ == 0 || (!always && 2 * head_ < landings_.size())) return;
  landings_.erase(landings_.begin(), landings_.begin() + static_cast<std::ptrdiff_t>(head_));
  head_ = 0;
}

template <int D>
HopStats HopTracker<D>::stats(double t_from, double span, std::size_t n) const {
  HopStats s;
  double dur = 0, len = 0, hgt = 0;
  for (std::size_t k = head_; k < landings_.size(); ++k) {
    const HopLandings& h = landings_[k];
    if (h.t_land < t_from) continue;
    s.hops += h.count;
    dur += h.duration, len += h.length, hgt += h.height;
  }
  const double inv = s.hops ? 1.0 / static_cast<double>(s.hops) : NAN;
  s.mean_duration = dur * inv;
  s.mean_length = len * inv;
  s.mean_height = hgt * inv;
  s.rate = span > 0 && n > 0 ? static_cast<double>(s.hops) / (span * static_cast<double>(n)) : 0.0;
  return s;
}

template class HopTracker<2>;
template class HopTracker<3>;

}  // namespace sedonset
