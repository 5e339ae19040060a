// What packing fraction the grains of a bed see, layer by layer: the slab profile φ(z),
// the local probe φ of MODEL.md §4 averaged over the grains centred in each layer, the same
// without each grain's own volume (fluid.phi = "others"), and the horizontal average of
// the probe φ that fluid.phi = "layer" gives them. The local φ of a grain always holds
// the grain itself; a probe at a random horizontal position does not: the layer φ is
// lower where the grains are sparse (at the surface), which is why the two readings of
// "horizontally averaged φ" differ. Reduced units (MODEL.md §1).
#pragma once

#include <string>
#include <vector>

#include "core/box.hpp"
#include "core/grains.hpp"

namespace sedonset {

struct PhiLayerRow {
  double z = 0.0;       ///< bin centre, D
  int grains = 0;       ///< grains whose centre lies in the bin
  double slab = 0.0;    ///< slab φ(z) of the bin
  double local = 0.0;   ///< mean local φ of those grains (NaN if none)
  double others = 0.0;  ///< the same without each grain's own volume
  double layer = 0.0;   ///< mean layer φ (horizontal probe average) at their heights
};

/// Bins of height dz from the floor to the highest grain centre. d_large: the probe
/// radius is R_i + d_large; layer_dz: the slab bins of the layer φ (fluid.layer_dz).
/// `g` is taken by value: its φ fields are overwritten.
template <int D>
std::vector<PhiLayerRow> phi_layers(Grains<D> g, const Box<D>& box, double d_large, double layer_dz, double dz);

std::string phi_layers_csv(const std::vector<PhiLayerRow>& rows);

}  // namespace sedonset
