// The one-grain forces (core/one_grain_forces.hpp) against hand values.
#include <gtest/gtest.h>

#include "core/one_grain_forces.hpp"

using namespace sedonset;

// w = u x̂ − v = (3, 0, −4), |w| = 5: F = w (b1 + 5 b2) + lift_force · l ẑ, exactly.
TEST(OneGrainForces, FluidForceIsLinearPlusQuadraticDragPlusLift) {
  Vec<3> f{{1.0, 2.0, 3.0}};  // added to, not overwritten
  add_fluid_force<3>(f, Vec<3>{{0.0, 0.0, 4.0}}, 3.0, 0.5, 0.25, 2.0, 0.75);
  const double c = 0.5 + 5.0 * 0.25;
  EXPECT_DOUBLE_EQ(f[0], 1.0 + 3.0 * c);
  EXPECT_DOUBLE_EQ(f[1], 2.0);
  EXPECT_DOUBLE_EQ(f[2], 3.0 - 4.0 * c + 2.0 * 0.75);
}

// A grain moving with the fluid feels no drag, only lift; in 2D z is the second axis.
TEST(OneGrainForces, GrainAtTheFluidVelocityFeelsOnlyLift) {
  Vec<2> f{};
  add_fluid_force<2>(f, Vec<2>{{1.7, 0.0}}, 1.7, 3.0, 5.0, 0.4, 0.5);
  EXPECT_EQ(f[0], 0.0);
  EXPECT_DOUBLE_EQ(f[1], 0.2);
}

// Mirror image: ξ = 1 − z/r; K ξ − γ m v_z; the floor takes the horizontal force and
// stops sliding and spin, and leaves the vertical parts alone.
TEST(OneGrainForces, FloorPushesBackAndHoldsTheGrain) {
  EXPECT_DOUBLE_EQ(floor_overlap(0.45, 0.5), 0.1);
  EXPECT_LE(floor_overlap(0.5, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(floor_normal_force(0.1, -2.0, 5000.0, 3.0, 1.5), 500.0 + 9.0);
  Vec<3> f{{1.0, -2.0, 7.0}};
  hold_force_on_floor(f);
  EXPECT_EQ(f, (Vec<3>{{0.0, 0.0, 7.0}}));
  Vec<2> v{{0.3, -0.1}};
  Spin<2> w = 4.0;
  hold_on_floor(v, w);
  EXPECT_EQ(v[0], 0.0);
  EXPECT_EQ(v[1], -0.1);
  EXPECT_EQ(w, 0.0);
}
