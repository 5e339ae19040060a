// Bed profiles at the threshold (MODEL.md §7, §8): member profiles averaged bin by bin, and
// the mobile layer's statistics. The mobile layer is the z range of the bins whose
// grain velocity v_x exceeds `fraction` (default 10 %) of the profile's largest; over
// it, weighted by the packing fraction (where the grains are):
//   velocity ratio  Σ φ v_x,grain / Σ φ v_x,fluid
//   acceleration    Σ φ a_x/(Θ g') / Σ φ
#pragma once

#include <vector>

namespace sedonset {

struct ProfileTable {
  std::vector<double> z, phi, vx_grain, vx_fluid, ax_over_theta_g;
};

/// Bin-wise mean of profiles with the same bins (throws std::invalid_argument otherwise).
ProfileTable mean_profiles(const std::vector<ProfileTable>& members);

struct MobileLayer {
  bool ok = false;            ///< false if no grain moves (v_x ≤ 0 everywhere)
  double lo = 0.0, hi = 0.0;  ///< centres of the lowest and highest bin of the layer
  double velocity_ratio = 0.0;
  double ax_mean = 0.0;
};

MobileLayer mobile_layer(const ProfileTable& p, double fraction = 0.1);

}  // namespace sedonset
