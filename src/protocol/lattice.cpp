#include "protocol/lattice.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "fluid/geometry.hpp"

namespace sedonset {

template <int D>
Box<D> box_for_bed(std::size_t n, Bidisperse sizes, double fill_height, double phi_bed, double lx, double ly) {
  const double mean_measure = 0.5 * (geometry::measure<D>(0.5 * sizes.small) + geometry::measure<D>(0.5 * sizes.large));
  const double area = static_cast<double>(n) * mean_measure / (phi_bed * fill_height);
  Box<D> box;
  if constexpr (D == 2) {
    box.length[0] = lx > 0.0 ? lx : area;
  } else {
    if (lx > 0.0 && ly > 0.0) {
      box.length[0] = lx;
      box.length[1] = ly;
    } else if (lx > 0.0) {
      box.length[0] = lx;
      box.length[1] = area / lx;
    } else if (ly > 0.0) {
      box.length[1] = ly;
      box.length[0] = area / ly;
    } else {
      box.length[0] = box.length[1] = std::sqrt(area);
    }
  }
  return box;
}

template <int D>
Grains<D> lattice_start(std::size_t n, Bidisperse sizes, const Box<D>& box, Rng& rng, double v_init,
                        double spacing_diameter, double spacing_factor, double z0) {
  constexpr int P = Box<D>::kPeriodic;
  int per_axis[2] = {1, 1};
  double spacing[2] = {0.0, 0.0};
  const double reach = std::max(sizes.large, spacing_diameter) * spacing_factor;
  double az = reach;
  for (int k = 0; k < P; ++k) {
    per_axis[k] = std::max(1, static_cast<int>(std::floor(box.length[k] / reach)));
    spacing[k] = box.length[k] / per_axis[k];
    az = std::max(az, spacing[k]);  // square lattice: vertical spacing = the widest horizontal one
  }
  const std::size_t per_layer = static_cast<std::size_t>(per_axis[0]) * static_cast<std::size_t>(per_axis[1]);

  std::vector<Species> order(n, Species::kSmall);
  for (std::size_t i = n / 2; i < n; ++i) order[i] = Species::kLarge;
  for (std::size_t i = n; i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);  // Fisher–Yates

  Grains<D> g;
  for (std::size_t s = 0; s < n; ++s) {
    const std::size_t layer = s / per_layer;
    const std::size_t in_layer = s % per_layer;
    Vec<D> x{};
    x[0] = (static_cast<double>(in_layer % static_cast<std::size_t>(per_axis[0])) + 0.5) * spacing[0];
    if constexpr (D == 3)
      x[1] = (static_cast<double>(in_layer / static_cast<std::size_t>(per_axis[0])) + 0.5) * spacing[1];
    x[kZ<D>] = z0 + (static_cast<double>(layer) + 0.5) * az;
    g.add(x, order[s] == Species::kSmall ? sizes.small : sizes.large, order[s]);
  }
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < D; ++k) g.v[i][k] = v_init * rng.normal();
  return g;
}

template Box<2> box_for_bed<2>(std::size_t, Bidisperse, double, double, double, double);
template Box<3> box_for_bed<3>(std::size_t, Bidisperse, double, double, double, double);
template Grains<2> lattice_start<2>(std::size_t, Bidisperse, const Box<2>&, Rng&, double, double, double, double);
template Grains<3> lattice_start<3>(std::size_t, Bidisperse, const Box<3>&, Rng&, double, double, double, double);

}  // namespace sedonset
