// Initial state of a cessation run (MODEL.md §6): grains in random order on a square
// (simple-cubic) lattice of spacing ≥ D_l filling the box from the floor up, with
// small random velocities. Reduced units.
#pragma once

#include <cstddef>

#include "core/box.hpp"
#include "core/grains.hpp"
#include "core/rng.hpp"

namespace sedonset {

/// Lateral box from N, the fill height H and the nominal bed packing φ_bed (MODEL.md §2):
/// 2D L_x = N Ā/(φ_bed H); 3D L_x L_y = N V̄/(φ_bed H), L_x = L_y unless one is given
/// (lx or ly > 0 means "given").
template <int D>
Box<D> box_for_bed(std::size_t n, Bidisperse sizes, double fill_height, double phi_bed, double lx, double ly);

/// N/2 small and N/2 large grains (the odd one large) in shuffled order on the lattice;
/// each velocity component v_init × a standard normal draw. The lattice spacing is at
/// least max(D_l, spacing_diameter) × spacing_factor (system.lattice_spacing ≥ 1):
/// asperity clusters reach beyond their effective disk. The lowest row's centres sit at
/// z0 + a_z/2 (system.lattice_z0: a gap under the lattice), a_z the vertical spacing.
template <int D>
Grains<D> lattice_start(std::size_t n, Bidisperse sizes, const Box<D>& box, Rng& rng, double v_init,
                        double spacing_diameter = 0.0, double spacing_factor = 1.0, double z0 = 0.0);

}  // namespace sedonset
