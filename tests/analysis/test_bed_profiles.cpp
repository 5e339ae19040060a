// Mobile-layer statistics and profile averaging on hand-built profiles.
#include <gtest/gtest.h>

#include "analysis/bed_profiles.hpp"

using namespace sedonset;

namespace {
/// Bins at z = 0.125, 0.375, …: a bed (φ = 0.6, at rest) below z = 2, a mobile layer of
/// two bins (φ = 0.3 and 0.1, v_x = 1 and 2, fluid 4 and 5, a_x = 0.2 and 0.6), clear above.
ProfileTable hand_built() {
  ProfileTable p;
  for (int b = 0; b < 12; ++b) {
    const double z = 0.25 * b + 0.125;
    p.z.push_back(z);
    const bool layer1 = b == 8, layer2 = b == 9;
    p.phi.push_back(b < 8 ? 0.6 : layer1 ? 0.3 : layer2 ? 0.1 : 0.0);
    p.vx_grain.push_back(layer1 ? 1.0 : layer2 ? 2.0 : b == 7 ? 0.15 : 0.0);  // 0.15 < 10 % of 2: not in
    p.vx_fluid.push_back(b < 8 ? 0.5 : layer1 ? 4.0 : 5.0);
    p.ax_over_theta_g.push_back(layer1 ? 0.2 : layer2 ? 0.6 : 0.0);
  }
  return p;
}
}  // namespace

TEST(BedProfiles, MobileLayerOfAHandBuiltProfile) {
  const MobileLayer l = mobile_layer(hand_built());
  ASSERT_TRUE(l.ok);
  EXPECT_DOUBLE_EQ(l.lo, 2.125);
  EXPECT_DOUBLE_EQ(l.hi, 2.375);
  // (0.3·1 + 0.1·2) / (0.3·4 + 0.1·5) = 0.5/1.7; (0.3·0.2 + 0.1·0.6)/0.4 = 0.3.
  EXPECT_NEAR(l.velocity_ratio, 0.5 / 1.7, 1e-15);
  EXPECT_NEAR(l.ax_mean, 0.3, 1e-15);
  // A lower cut takes in the slow bin at z = 1.875 as well.
  const MobileLayer wide = mobile_layer(hand_built(), 0.05);
  EXPECT_DOUBLE_EQ(wide.lo, 1.875);
  EXPECT_NEAR(wide.velocity_ratio, (0.6 * 0.15 + 0.5) / (0.6 * 0.5 + 1.7), 1e-15);
}

TEST(BedProfiles, AStaticBedHasNoMobileLayer) {
  ProfileTable p = hand_built();
  for (double& v : p.vx_grain) v = 0.0;
  EXPECT_FALSE(mobile_layer(p).ok);
}

TEST(BedProfiles, MeanOfMembersIsBinwise) {
  ProfileTable a = hand_built(), b = hand_built();
  for (double& v : b.vx_grain) v *= 3.0;
  const ProfileTable m = mean_profiles({a, b});
  EXPECT_DOUBLE_EQ(m.vx_grain[9], 4.0);  // (2 + 6)/2
  EXPECT_DOUBLE_EQ(m.phi[0], 0.6);
  b.z.pop_back();
  EXPECT_THROW(mean_profiles({a, b}), std::invalid_argument);
}
