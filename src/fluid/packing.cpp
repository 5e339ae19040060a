#include "fluid/packing.hpp"

#include <algorithm>
#include <cmath>

#include "fluid/geometry.hpp"

namespace sedonset {

template <int D>
void local_packing(Grains<D>& g, const NeighborLists<D>& nl, double d_large, bool lift, LiftScratch& scratch) {
  using geometry::below_plane;
  using geometry::overlap;
  constexpr int Z = kZ<D>;
  const std::size_t n = g.size();
  // Covered measure of each probe, normalised at the end.
  std::vector<double>& lo = scratch.below;
  std::vector<double>& hi = scratch.above;
  if (lift) {
    lo.resize(n);
    hi.resize(n);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double r = 0.5 * g.diameter[i];
    const double p = r + d_large;
    g.phi[i] = g.volume[i] + below_plane<D>(p, g.x[i][Z]);
    if (lift) {
      lo[i] = below_plane<D>(p, g.x[i][Z] - r);
      hi[i] = below_plane<D>(p, g.x[i][Z] + r);
    }
  }
  const PairList& list = nl.probe();
  for (std::size_t i = 0; i < n; ++i) {
    const double ri = 0.5 * g.diameter[i];
    const double pi = ri + d_large;
    for (std::uint32_t q = list.start[i]; q < list.start[i + 1]; ++q) {
      const std::uint32_t j = list.j[q];
      const double rj = 0.5 * g.diameter[j];
      const double pj = rj + d_large;
      const Vec<D> d = g.x[i] - (g.x[j] + nl.shift(list.image[q]));
      const double d2 = norm2(d);
      // The list reaches 2 D_l + skin; most pairs in the skin shell touch neither probe.
      const double reach = d_large + ri + rj + (lift ? std::max(ri, rj) : 0.0);
      if (d2 >= reach * reach) continue;
      const double dist = std::sqrt(d2);
      // A self-image pair (j == i) adds both images ±shift: same volume twice.
      if constexpr (D == 3) {
        const double inv12d = 1.0 / (12.0 * dist);
        g.phi[i] += geometry::ball_overlap_inv(pi, rj, dist, inv12d);
        g.phi[j] += geometry::ball_overlap_inv(pj, ri, dist, inv12d);
      } else {
        g.phi[i] += overlap<D>(pi, rj, dist);
        g.phi[j] += overlap<D>(pj, ri, dist);
      }
      if (lift) {
        Vec<D> dlo = d, dhi = d;  // probe centre minus the other grain's centre
        dlo[Z] -= ri;
        dhi[Z] += ri;
        lo[i] += overlap<D>(pi, rj, norm(dlo));
        hi[i] += overlap<D>(pi, rj, norm(dhi));
        Vec<D> elo = d, ehi = d;  // j's probes at x_j ∓ R_j ẑ, seen from x_i: −(d ± R_j ẑ)
        elo[Z] += rj;
        ehi[Z] -= rj;
        lo[j] += overlap<D>(pj, ri, norm(elo));
        hi[j] += overlap<D>(pj, ri, norm(ehi));
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double inv = 1.0 / geometry::measure<D>(0.5 * g.diameter[i] + d_large);
    g.phi[i] = std::min(1.0, g.phi[i] * inv);
    if (lift) {
      const double dphi = std::min(1.0, lo[i] * inv) - std::min(1.0, hi[i] * inv);
      g.lift[i] = dphi / 0.3;
    } else {
      g.lift[i] = 0.0;
    }
  }
}

template <int D>
void layer_profile(const Grains<D>& g, const Box<D>& box, double dz, std::vector<double>& profile) {
  constexpr int Z = kZ<D>;
  double top = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) top = std::max(top, g.x[i][Z] + 0.5 * g.diameter[i]);
  profile.assign(static_cast<std::size_t>(std::ceil(top / dz)) + 1, 0.0);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double r = 0.5 * g.diameter[i];
    const double zc = g.x[i][Z];
    const auto k0 = static_cast<std::size_t>(std::max(0.0, std::floor((zc - r) / dz)));
    const auto k1 = std::min(profile.size() - 1, static_cast<std::size_t>(std::max(0.0, std::floor((zc + r) / dz))));
    for (std::size_t k = k0; k <= k1; ++k)
      profile[k] += geometry::in_slab<D>(r, zc, static_cast<double>(k) * dz, static_cast<double>(k + 1) * dz);
  }
  const double inv = 1.0 / (box.area() * dz);
  for (double& v : profile) v = std::min(1.0, v * inv);
}

double interpolate_profile(const std::vector<double>& profile, double dz, double z) {
  if (profile.empty()) return 0.0;
  const double u = z / dz - 0.5;
  if (u <= 0.0) return profile.front();
  const auto k = static_cast<std::size_t>(u);
  const double w = u - static_cast<double>(k);
  if (k + 1 < profile.size()) return (1.0 - w) * profile[k] + w * profile[k + 1];
  // Above the last centre φ falls linearly to zero over one bin (nothing lies above).
  return k + 1 == profile.size() ? profile.back() * (1.0 - w) : 0.0;
}

template <int D>
void layer_packing(Grains<D>& g, const Box<D>& box, double dz, bool lift, std::vector<double>& scratch) {
  layer_profile(g, box, dz, scratch);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double z = g.x[i][kZ<D>];
    g.phi[i] = interpolate_profile(scratch, dz, z);
    if (lift) {
      const double r = 0.5 * g.diameter[i];
      g.lift[i] = (interpolate_profile(scratch, dz, z - r) - interpolate_profile(scratch, dz, z + r)) / 0.3;
    } else {
      g.lift[i] = 0.0;
    }
  }
}

template void local_packing<2>(Grains<2>&, const NeighborLists<2>&, double, bool, LiftScratch&);
template void local_packing<3>(Grains<3>&, const NeighborLists<3>&, double, bool, LiftScratch&);
template void layer_profile<2>(const Grains<2>&, const Box<2>&, double, std::vector<double>&);
template void layer_profile<3>(const Grains<3>&, const Box<3>&, double, std::vector<double>&);
template void layer_packing<2>(Grains<2>&, const Box<2>&, double, bool, std::vector<double>&);
template void layer_packing<3>(Grains<3>&, const Box<3>&, double, bool, std::vector<double>&);

}  // namespace sedonset
