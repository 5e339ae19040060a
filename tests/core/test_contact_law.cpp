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

namespace {
// Largest δ of δ'' = −ω0² δ − γ δ', δ(0) = 0, δ'(0) = v, by classical RK4 at 10^5 steps
// per 1/ω0 (error far below 1e-9 of δ), stopped where δ' turns negative.
double integrated_max_overlap(const NormalLaw& law, double v, double m_ij, double d_c) {
  const double w2 = law.stiffness / (m_ij * d_c), g = law.gamma;
  const double h = 1e-5 / std::sqrt(w2);
  double x = 0.0, u = v, best = 0.0;
  auto acc = [&](double xx, double uu) { return -w2 * xx - g * uu; };
  while (u > 0.0) {
    const double k1x = u, k1u = acc(x, u);
    const double k2x = u + 0.5 * h * k1u, k2u = acc(x + 0.5 * h * k1x, u + 0.5 * h * k1u);
    const double k3x = u + 0.5 * h * k2u, k3u = acc(x + 0.5 * h * k2x, u + 0.5 * h * k2u);
    const double k4x = u + h * k3u, k4u = acc(x + h * k3x, u + h * k3u);
    x += h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    u += h / 6.0 * (k1u + 2 * k2u + 2 * k3u + k4u);
    best = std::max(best, x);
  }
  return best / d_c;
}
}  // namespace

TEST(NormalLaw, HeadOnMaxOverlapIsTheDampedSpringsMaximum) {
  // Undamped: δ_max = v/ω0 exactly; two mean grains (m_ij = 1/2, D = 1) at K = 5000 and
  // v = 1: ξ = 1/100.
  EXPECT_NEAR((NormalLaw{5000.0, 0.0}.head_on_max_overlap(1.0, 0.5, 1.0)), 0.01, 1e-15);
  // Under-, critically and over-damped (γ/2 = ω0 = 100 at K = 5000 for mean grains), and
  // a heavy pair (large grains, D_l = 1.4 in 3D) against the integration. The sampled
  // maximum of the integration lies within one step, h v ≈ 1e-7 of ξ, of the true one.
  for (double gamma : {0.0, 20.0, 120.0, 199.0, 200.0, 260.0, 2000.0}) {
    const NormalLaw law{5000.0, gamma};
    for (auto [m_ij, d_c] : {std::pair{0.5, 1.0}, std::pair{0.5 * 1.4 * 1.4 * 1.4, 1.4}, std::pair{0.2, 0.3}}) {
      const double exact = law.head_on_max_overlap(3.0, m_ij, d_c);
      EXPECT_NEAR(exact / integrated_max_overlap(law, 3.0, m_ij, d_c), 1.0, 1e-6)
          << "gamma = " << gamma << ", m_ij = " << m_ij << ", d_c = " << d_c;
    }
  }
}

TEST(NormalLaw, StiffnessForOverlapInvertsTheMaximum) {
  for (double e : {0.1, 0.5, 0.9, 1.0})
    for (double v : {0.5, 30.0, 2000.0}) {
      const double K = NormalLaw::stiffness_for_overlap(e, 0.1, v, 0.5 * 1.4 * 1.4 * 1.4, 1.4);
      EXPECT_NEAR(NormalLaw::from_restitution(K, e).head_on_max_overlap(v, 0.5 * 1.4 * 1.4 * 1.4, 1.4), 0.1, 1e-12)
          << "e_n = " << e << ", v = " << v;
    }
  // Elastic mean grains: ξ = v/sqrt(2K), so K = (v/ξ)²/2; v = 10, ξ = 0.1: K = 5000.
  EXPECT_NEAR(NormalLaw::stiffness_for_overlap(1.0, 0.1, 10.0, 0.5, 1.0), 5000.0, 1e-9);
}
