#include <gtest/gtest.h>

#include <cmath>

#include "core/contact_law.hpp"

using sedonset::NormalLaw;

TEST(NormalLaw, RestitutionRoundTrips) {
  for (double e : {0.05, 0.1, 0.2, 0.5, 0.8, 0.9, 0.99}) {
    const double g = NormalLaw::gamma_from_restitution(5000.0, e);
    // Pure algebra on doubles: agreement to a few ulps of e.
    EXPECT_NEAR(NormalLaw::restitution_from_gamma(5000.0, g), e, 1e-13) << "e_n = " << e;
  }
}

TEST(NormalLaw, ElasticLimitAndHandValues) {
  // e_n = 1: no damping, τ_c = π/ω0 = π/sqrt(2K) = π/100 for K = 5000.
  EXPECT_EQ(NormalLaw::gamma_from_restitution(5000.0, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(NormalLaw::collision_time(5000.0, 0.0), M_PI / 100.0);
  // e_n = 0.5: L = ln 2, γ = 2 L ω0/sqrt(π² + L²) = 2·0.693147·100/3.217 = 43.09 (by hand).
  const double g = NormalLaw::gamma_from_restitution(5000.0, 0.5);
  EXPECT_NEAR(g, 2.0 * std::log(2.0) * 100.0 / std::sqrt(M_PI * M_PI + std::log(2.0) * std::log(2.0)), 1e-12);
  EXPECT_NEAR(g, 43.09, 0.01);
}

TEST(NormalLaw, ForceAndEnergy) {
  const NormalLaw law{5000.0, 10.0};
  EXPECT_DOUBLE_EQ(law.force(0.01, 0.5, 0.0), 50.0);           // K ξ
  EXPECT_DOUBLE_EQ(law.force(0.0, 0.5, -2.0), 10.0);           // −γ m_ij v_n, approaching
  EXPECT_DOUBLE_EQ(law.energy(0.01, 1.0), 0.5 * 5000 * 1e-4);  // K D ξ²/2
}
