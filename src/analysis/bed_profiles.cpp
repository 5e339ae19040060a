#include "analysis/bed_profiles.hpp"

#include <algorithm>
#include <stdexcept>

namespace sedonset {

ProfileTable mean_profiles(const std::vector<ProfileTable>& members) {
  ProfileTable m;
  if (members.empty()) return m;
  m = members.front();
  for (std::size_t k = 1; k < members.size(); ++k) {
    const ProfileTable& p = members[k];
    if (p.z != m.z) throw std::invalid_argument("profiles with different z bins cannot be averaged");
    for (std::size_t b = 0; b < m.z.size(); ++b) {
      m.phi[b] += p.phi[b];
      m.vx_grain[b] += p.vx_grain[b];
      m.vx_fluid[b] += p.vx_fluid[b];
      m.ax_over_theta_g[b] += p.ax_over_theta_g[b];
    }
  }
  const double inv = 1.0 / static_cast<double>(members.size());
  for (std::size_t b = 0; b < m.z.size(); ++b) {
    m.phi[b] *= inv;
    m.vx_grain[b] *= inv;
    m.vx_fluid[b] *= inv;
    m.ax_over_theta_g[b] *= inv;
  }
  return m;
}

MobileLayer mobile_layer(const ProfileTable& p, double fraction) {
  MobileLayer l;
  double vmax = 0.0;
  for (double v : p.vx_grain) vmax = std::max(vmax, v);
  if (!(vmax > 0.0)) return l;
  double sg = 0.0, sf = 0.0, sa = 0.0, sw = 0.0;
  bool first = true;
  for (std::size_t b = 0; b < p.z.size(); ++b) {
    if (!(p.vx_grain[b] > fraction * vmax) || !(p.phi[b] > 0.0)) continue;
    if (first) l.lo = p.z[b], first = false;
    l.hi = p.z[b];
    sg += p.phi[b] * p.vx_grain[b];
    sf += p.phi[b] * p.vx_fluid[b];
    sa += p.phi[b] * p.ax_over_theta_g[b];
    sw += p.phi[b];
  }
  l.ok = sw > 0.0 && sf > 0.0;
  l.velocity_ratio = sf > 0.0 ? sg / sf : 0.0;
  l.ax_mean = sw > 0.0 ? sa / sw : 0.0;
  return l;
}

}  // namespace sedonset
