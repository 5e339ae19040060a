// Asperity clusters as rigid grains (MODEL.md §3, 2D): elastic collisions conserve energy,
// linear and angular momentum; a cluster resting in another's groove starts to move at
// the load ratio that μ_eff predicts; a bed of clusters settles on the floor with both
// integrators.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/asperity.hpp"
#include "helpers.hpp"

using namespace sedonset;

namespace {

EngineParams cluster_params(int n, double a_over_d, double e_n, Grains<2>& g) {
  const ClusterShape c = cluster_shape(n, a_over_d);
  EngineParams p = testkit::bare_params(e_n);
  p.friction = Friction::kAsperity;
  p.asperity = {n, c.d, c.a};
  p.sort_interval = 0;
  for (std::size_t i = 0; i < g.size(); ++i)
    g.inertia[i] = g.mass[i] * c.inertia_per_mass * g.diameter[i] * g.diameter[i];
  return p;
}

}  // namespace

TEST(AsperityDynamics, ElasticCollisionConservesEnergyAndMomenta) {
  for (int n = 2; n <= 5; ++n) {
    Grains<2> g;
    g.add(Vec<2>{{9.2, 10.0}}, 1.0, Species::kSmall);
    g.add(Vec<2>{{10.8, 10.2}}, 1.0, Species::kSmall);
    g.v[0] = Vec<2>{{0.6, 0.05}}, g.v[1] = Vec<2>{{-0.6, -0.05}};
    g.omega[0] = 0.7, g.omega[1] = -0.4;
    g.orientation[0] = 0.1, g.orientation[1] = 1.3;
    EngineParams p = cluster_params(n, 0.4, 1.0, g);
    p.dt = p.normal.collision_time() / 60.0;
    Engine<2> e(std::move(g), testkit::cube<2>(20.0), p);
    const double k0 = e.kinetic_energy();
    const Vec<2> p0 = e.momentum();
    const double l0 = e.angular_momentum();
    // Round-off scale of L: the orbital terms |x| m |v| it is the difference of.
    double scale = 0.0;
    for (std::size_t i = 0; i < 2; ++i) scale += norm(e.grains().x[i]) * norm(e.grains().v[i]) * e.grains().mass[i];
    bool touched = false;
    for (int k = 0; k < 20000; ++k) {
      e.step();
      if (e.max_overlap() > 0.0) touched = true;
    }
    ASSERT_TRUE(touched) << n;
    EXPECT_EQ(e.max_overlap(), 0.0) << n;  // apart again
    // γ = 0: only the O((ω dt)²) error of each contact remains (as for round grains).
    EXPECT_NEAR(e.kinetic_energy() / k0, 1.0, 1e-3) << n;
    EXPECT_LT(norm(e.momentum() - p0), 1e-13) << n;
    // Every asperity force is central on its pair, so the step conserves L exactly but for
    // round-off, which over 2·10^4 steps stays below 10^-10 of the orbital terms (an
    // O(dt) error in the torques would show as ~10^-4).
    EXPECT_NEAR(e.angular_momentum(), l0, 1e-10 * scale) << n;
    // The collision exchanged spin: shape makes tangential forces.
    EXPECT_GT(std::abs(e.grains().omega[0] - 0.7), 1e-3) << n;
  }
}

TEST(AsperityDynamics, OffsetsAreTheRingTurnedByTheOrientation) {
  // The offsets are computed by angle addition from the ring at orientation 0
  // (engine_forces.cpp): asperity k of grain i lies at a d_i (cos(θ_i + 2πk/n),
  // sin(θ_i + 2πk/n)). Against that formula, to 10^-14 of the ring radius: the
  // addition's rounding is a few ulp, and the reference's own argument θ + 2πk/n carries
  // up to ulp(θ) ≈ 2·10^-15 at |θ| ≈ 10; a wrong sign or a swapped term errs by O(a d).
  for (int n = 2; n <= 5; ++n) {
    const ClusterShape c = cluster_shape(n, 0.4);
    Grains<2> g;
    const std::vector<double> theta = {0.0, 0.3, -1.7, 2.5, 9.9, -7.3};
    for (std::size_t i = 0; i < theta.size(); ++i) {
      g.add(Vec<2>{{3.0 * static_cast<double>(i) + 2.0, 5.0}}, i % 2 ? 1.0 : 1.4, Species::kSmall);
      g.orientation[i] = theta[i];
    }
    EngineParams p = cluster_params(n, 0.4, 0.5, g);
    Engine<2> e(std::move(g), testkit::cube<2>(20.0), p);
    double worst = 0.0;
    for (std::size_t i = 0; i < theta.size(); ++i) {
      const double a = c.a * e.grains().diameter[i];
      for (int k = 0; k < n; ++k) {
        const double t = theta[i] + 2.0 * kPi * k / n;
        const Vec<2> off = e.asperity_offset(i, k);
        worst = std::max(worst, norm(off - Vec<2>{{a * std::cos(t), a * std::sin(t)}}) / a);
      }
    }
    EXPECT_LT(worst, 1e-14) << "n = " << n;
  }
}

TEST(AsperityDynamics, GrooveHoldsUpToTheLoadRatioOfMuEff) {
  // Cluster B (mass 10^9) sits with two asperities either side of +z; cluster A's lowest
  // asperity P rests between them, touching both. A is pressed by F_n = 1 along −z and
  // pushed along +x by F_t = r t, its spin locked so that it can only slide. Both
  // contacts are frictionless, so A holds while the load lies inside the cone of the
  // two contact normals: the left contact opens exactly when F_t/F_n reaches
  // s/sqrt(d² − s²) (s = a sin(π/n)), the tilt of the right contact's normal. At that
  // moment the load is along that normal, and relative to the line from the contact
  // point to B's centre its ratio is μ_eff (core/asperity.hpp).
  for (const auto& [n, ad] : std::vector<std::pair<int, double>>{{2, 0.2}, {3, 0.4}, {4, 0.75}, {5, 0.6}}) {
    const ClusterShape c = cluster_shape(n, ad);
    const double phi = kPi / n, s = c.a * std::sin(phi), h = c.a * std::cos(phi) + std::sqrt(c.d * c.d - s * s);
    const Vec<2> centre_b{{50.0, 50.0}};
    Grains<2> g;
    g.add(centre_b, 1.0, Species::kSmall);
    g.add(centre_b + Vec<2>{{0.0, h + c.a}}, 1.0, Species::kSmall);
    g.orientation[0] = 0.5 * kPi - phi;  // asperities 0 and 1 at π/2 ∓ π/n
    g.orientation[1] = -0.5 * kPi;       // asperity 0 points down: P
    EngineParams p = cluster_params(n, ad, 0.5, g);
    g.mass[0] = 1e9, g.inv_mass[0] = 1e-9, g.inertia[0] = 1e12;  // B stays put
    g.inertia[1] = 1e9;                                          // A slides, does not roll
    Engine<2> e(std::move(g), testkit::cube<2>(100.0), p);
    const double rate = 0.005;
    double ratio_open = -1.0;
    while (e.time() < 2.0 / rate && ratio_open < 0.0) {
      const double ft = rate * (e.time() + p.dt);
      e.set_external_force({Vec<2>{{0.0, 0.0}}, Vec<2>{{ft, -1.0}}});
      e.step();
      const Vec<2> pa = e.grains().x[1] + e.asperity_offset(1, 0);
      const Vec<2> left = e.grains().x[0] + e.asperity_offset(0, 1);
      if (e.time() > 1.0 && norm(pa - left) >= c.d) ratio_open = ft;
    }
    ASSERT_GT(ratio_open, 0.0) << n;
    EXPECT_NEAR(ratio_open / (s / std::sqrt(c.d * c.d - s * s)), 1.0, 0.01) << "n = " << n;
    // The load (F_t, −1) at that moment, against the line from the right contact point to B.
    const Vec<2> b_right{{c.a * std::sin(phi), c.a * std::cos(phi)}}, pp{{0.0, h}};
    const Vec<2> q = (pp + b_right) * 0.5;
    const Vec<2> push{{-ratio_open, 1.0}};  // the contact force that balances the load
    const double mu_sim = std::abs(cross(push, q)) / dot(push, q);
    EXPECT_NEAR(mu_sim / mu_eff(n, ad), 1.0, 0.02) << "n = " << n;
  }
}

TEST(AsperityDynamics, BedOfClustersSettlesWithBothIntegrators) {
  // dt resolves the asperity collision (30 steps of τ_c / sqrt((1 + m a²/I)/d), as
  // make_plan sets it). At the grains' τ_c/30, 20 steps per asperity collision, Gear-6
  // does not settle: max |v| stays at 4·10^-3 after 160 t0 (Verlet: 2·10^-10).
  for (Integrator integ : {Integrator::kVerlet, Integrator::kGear6}) {
    Grains<2> g;
    Rng rng(3);
    for (int row = 0; row < 4; ++row)
      for (int col = 0; col < 8; ++col)
        g.add(Vec<2>{{0.8 + 1.6 * col + 0.1 * rng.uniform(), 0.8 + 1.6 * row}}, row % 2 ? 1.1 : 0.9, Species::kSmall);
    for (std::size_t i = 0; i < g.size(); ++i) g.orientation[i] = 2.0 * kPi * rng.uniform();
    EngineParams p = cluster_params(3, 0.4, 0.5, g);
    const ClusterShape c = cluster_shape(3, 0.4);
    p.dt = p.normal.collision_time() / std::sqrt((1.0 + c.a * c.a / c.inertia_per_mass) / c.d) / 30.0;
    p.gravity = 1.0;
    p.floor = true;
    p.d_large = 1.1;
    p.integrator = integ;
    Box<2> box;
    box.length[0] = 12.8;
    box.length[1] = 100.0;
    Engine<2> e(std::move(g), box, p);
    while (e.time() < 80.0) e.step();
    double vmax = 0.0, zmax = 0.0;
    for (std::size_t i = 0; i < e.grains().size(); ++i)
      vmax = std::max(vmax, norm(e.grains().v[i])), zmax = std::max(zmax, e.grains().x[i][1]);
    EXPECT_LT(vmax, 1e-4) << int(integ);  // at rest, decaying
    EXPECT_LT(e.max_overlap(), 0.01);     // resting contacts: ξ ≈ m g'/K per layer
    EXPECT_LT(zmax, 4.5);                 // 32 grains, 8 per row over 12.8 D: four rows high
  }
}
