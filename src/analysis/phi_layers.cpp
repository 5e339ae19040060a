#include "analysis/phi_layers.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/neighbor_list.hpp"
#include "core/packing.hpp"

namespace sedonset {

template <int D>
std::vector<PhiLayerRow> phi_layers(Grains<D> g, const Box<D>& box, double d_large, double layer_dz, double dz) {
  constexpr int Z = kZ<D>;
  const std::size_t n = g.size();
  NeighborLists<D> nl(d_large, probe_reach(d_large, false), 0.0);
  nl.build(g, box);
  PackingScratch scratch;
  local_packing(g, nl, d_large, false, scratch, 1, PhiMode::kLocal);
  const std::vector<double> local = g.phi;
  local_packing(g, nl, d_large, false, scratch, 1, PhiMode::kOthers);
  const std::vector<double> others = g.phi;
  std::vector<double> slab_fine;
  layer_packing(g, box, layer_dz, d_large, false, slab_fine);  // the layer φ as a run sees it
  const std::vector<double> layer = g.phi;

  double top = 0.0;
  for (std::size_t i = 0; i < n; ++i) top = std::max(top, g.x[i][Z]);
  std::vector<double> slab;
  layer_profile(g, box, dz, slab);
  const auto bins = static_cast<std::size_t>(std::floor(top / dz)) + 1;
  std::vector<PhiLayerRow> rows(bins);
  for (std::size_t k = 0; k < bins; ++k) {
    rows[k].z = (static_cast<double>(k) + 0.5) * dz;
    rows[k].slab = k < slab.size() ? slab[k] : 0.0;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = std::min(bins - 1, static_cast<std::size_t>(std::max(0.0, g.x[i][Z]) / dz));
    PhiLayerRow& r = rows[k];
    ++r.grains;
    r.local += local[i];
    r.others += others[i];
    r.layer += layer[i];
  }
  for (PhiLayerRow& r : rows) {
    const double inv = r.grains ? 1.0 / r.grains : NAN;
    r.local *= inv;
    r.others *= inv;
    r.layer *= inv;
  }
  return rows;
}

std::string phi_layers_csv(const std::vector<PhiLayerRow>& rows) {
  std::string csv = "z,grains,phi_slab,phi_local,phi_others,phi_layer\n";
  auto num = [](double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : std::string(); };
  for (const PhiLayerRow& r : rows)
    csv +=
        fmt::format("{:.10g},{},{},{},{},{}\n", r.z, r.grains, num(r.slab), num(r.local), num(r.others), num(r.layer));
  return csv;
}

template std::vector<PhiLayerRow> phi_layers<2>(Grains<2>, const Box<2>&, double, double, double);
template std::vector<PhiLayerRow> phi_layers<3>(Grains<3>, const Box<3>&, double, double, double);

}  // namespace sedonset
