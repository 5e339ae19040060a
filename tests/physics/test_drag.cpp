// A single grain in the model fluid against the exact solutions of its equation of
// motion m dV/dt = B1 w + B2 |w| w, w = u − V (MODEL.md §4).
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.hpp"

using namespace sedonset;

namespace {

template <int D>
EngineParams fluid_params(double B1, double B2, double v0, double gravity) {
  EngineParams p = testkit::bare_params(0.9);
  p.gravity = gravity;
  p.fluid.enabled = true;
  p.fluid.B1 = B1;
  p.fluid.B2 = B2;
  p.fluid.v0 = v0;
  p.fluid.profile = {D == 2 ? 0.5 : 0.42, 0.70, 5.0};
  return p;
}

template <int D>
void relaxes_in_uniform_flow(double B2) {
  const double B1 = 0.5;
  Grains<D> g;
  Vec<D> x{};
  x[kZ<D>] = 50.0;  // isolated: φ is constant, so the fluid velocity u is uniform
  g.add(x, 1.0, Species::kSmall);
  Engine<D> e(std::move(g), testkit::cube<D>(10.0), fluid_params<D>(B1, B2, 1.0, 0.0));
  const double u = e.grains().u_fluid[0];
  ASSERT_GT(u, 0.0);
  // Separating variables: w(t) = B1 w0 e^(−B1 t/m) / (B1 + B2 w0 (1 − e^(−B1 t/m))), w0 = u.
  double worst = 0.0;
  const double tau_nu = 1.0 / B1;
  while (e.time() < 10.0 * tau_nu) {
    e.step();
    const double t = e.time();
    if (t < 0.1 * tau_nu) continue;
    const double ex = std::exp(-B1 * t);
    const double V = u - B1 * u * ex / (B1 + B2 * u * (1.0 - ex));
    worst = std::max(worst, std::abs(e.grains().v[0][0] - V) / V);
  }
  EXPECT_LT(worst, 1e-4);  // relative error below 1e-4 (velocity Verlet: O(dt²) ≈ 1e-7 here)
}

template <int D>
void settles_at_terminal_velocity(double B1, double B2) {
  Grains<D> g;
  Vec<D> x{};
  x[kZ<D>] = 1000.0;
  g.add(x, 1.0, Species::kSmall);
  Engine<D> e(std::move(g), testkit::cube<D>(10.0), fluid_params<D>(B1, B2, 0.0, 1.0));
  while (e.time() < 40.0) e.step();
  // m g' = B1 v + B2 v², positive root.
  const double vt = B2 > 0 ? (-B1 + std::sqrt(B1 * B1 + 4 * B2)) / (2 * B2) : 1.0 / B1;
  // After 40 t0 ≫ the relaxation time (≤ 2 t0 here) only round-off remains.
  EXPECT_NEAR(-e.grains().v[0][kZ<D>] / vt, 1.0, 1e-9);
  EXPECT_EQ(e.grains().v[0][0], 0.0);
}

}  // namespace

TEST(Drag, RelaxationInUniformFlow3D) { relaxes_in_uniform_flow<3>(0.1); }
TEST(Drag, RelaxationInUniformFlow2D) { relaxes_in_uniform_flow<2>(0.1); }
// Linear drag (B2 = 0) takes its own branch in add_fluid_force: w = u e^(−B1 t/m).
TEST(Drag, LinearRelaxationInUniformFlow3D) { relaxes_in_uniform_flow<3>(0.0); }
TEST(Drag, LinearRelaxationInUniformFlow2D) { relaxes_in_uniform_flow<2>(0.0); }
TEST(Drag, StillFluidBrakesAGrainExactly) {
  // fluid.flow = "still": u = 0, so a grain launched at V0 obeys dV/dt = −(B1 V + B2 V²),
  // V(t) = B1 V0 e^(−B1 t) / (B1 + B2 V0 (1 − e^(−B1 t))); φ is never computed.
  const double B1 = 0.5, B2 = 0.1, V0 = 2.0;
  EngineParams p = fluid_params<3>(B1, B2, 1.0, 0.0);
  p.fluid.still = true;
  Grains<3> g;
  g.add({1.0, 1.0, 50.0}, 1.0, Species::kSmall);
  g.v[0][0] = V0;
  Engine<3> e(std::move(g), testkit::cube<3>(10.0), p);
  double worst = 0.0;
  while (e.time() < 10.0) {
    e.step();
    const double ex = std::exp(-B1 * e.time());
    const double V = B1 * V0 * ex / (B1 + B2 * V0 * (1.0 - ex));
    worst = std::max(worst, std::abs(e.grains().v[0][0] - V) / V);
  }
  EXPECT_LT(worst, 1e-4);
  EXPECT_EQ(e.grains().phi[0], 0.0);
  EXPECT_EQ(e.lists().probe().pairs(), 0u);
}

TEST(Drag, TerminalVelocityQuadratic) {
  settles_at_terminal_velocity<3>(0.5, 0.1);
  settles_at_terminal_velocity<2>(0.5, 0.1);
}
TEST(Drag, TerminalVelocityLinear) { settles_at_terminal_velocity<3>(0.8, 0.0); }

TEST(Lift, ForceIsLambdaTimesTheDragScaleTimesL) {
  // F_lift = λ (B1_i v0 + B2_i v0²) l_i ẑ (MODEL.md §4): two engines that differ only in λ
  // differ in f_z by exactly that, grain by grain.
  Grains<3> g;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) g.add({i + 0.5, j + 0.5, 0.5 + k}, 1.0, Species::kSmall);
  g.add({2.0, 2.0, 3.4}, 1.2, Species::kLarge);  // a larger grain resting on top
  auto params = [](double lambda) {
    EngineParams p = testkit::bare_params(0.5);
    p.floor = true;
    p.gravity = 1.0;
    p.d_large = 1.2;
    p.fluid.enabled = true;
    p.fluid.B1 = 0.4;
    p.fluid.B2 = 0.1;
    p.fluid.v0 = 0.7;
    p.fluid.lambda = lambda;
    p.fluid.profile = {0.42, 0.70, 5.0};
    return p;
  };
  const Engine<3> with(g, testkit::cube<3>(4.0), params(2.0));
  const Engine<3> without(g, testkit::cube<3>(4.0), params(1e-300));  // λ ≠ 0: the same lift probes
  const Grains<3>& a = with.grains();
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double d = a.diameter[i];
    const double scale = 0.4 * d * 0.7 + 0.1 * d * d * 0.49;
    EXPECT_NEAR(a.f[i][2] - without.grains().f[i][2], 2.0 * scale * a.lift[i], 1e-12) << i;
  }
  EXPECT_GT(a.lift.back(), 0.5);  // the top grain is lifted
}

TEST(LayerPhi, GrainsSeeTheHorizontallyAveragedProbe) {
  // A simple cubic lattice of unit spheres, 4 planes touching the floor and each other:
  // the slab profile is φ(z) = π(1/4 − t²) per unit area, t the distance to the nearest
  // plane centre. A grain's φ is that profile, binned, convolved with its probe's
  // cross-section π(P² − (z − z_i)²), P = R + D_l = 1.5, plus the probe's cap below the
  // floor, over |P| — here by a midpoint rule of 20 000 points, not by slab formulas.
  Grains<3> g;
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) g.add({i + 0.5, j + 0.5, 0.5 + k}, 1.0, Species::kSmall);
  EngineParams p = testkit::bare_params(0.5);
  p.fluid.enabled = true;
  p.fluid.v0 = 1.0;
  p.fluid.B1 = 1.0;
  p.fluid.phi_mode = PhiMode::kLayer;
  p.fluid.layer_dz = 0.25;
  p.fluid.profile = {0.42, 0.70, 5.0};
  const Engine<3> e(g, testkit::cube<3>(4.0), p);
  const double dz = 0.25, P = 1.5;
  auto binned = [&](double z) {  // the slab average of φ over z's bin
    if (z < 0 || z >= 4.0) return 0.0;
    const double z0 = std::floor(z / dz) * dz;
    double s = 0;
    for (int q = 0; q < 1000; ++q) {
      const double t = std::fmod(z0 + (q + 0.5) * dz / 1000, 1.0) - 0.5;
      s += M_PI * (0.25 - t * t);
    }
    return s / 1000;
  };
  for (std::size_t i = 0; i < e.grains().size(); i += 5) {
    const double zc = e.grains().x[i][2];
    const double h = P - zc;
    double cov = zc < P ? M_PI * h * h * (3 * P - h) / 3 : 0.0;  // cap below the floor
    const int n = 20000;
    for (int q = 0; q < n; ++q) {
      const double t = -P + (q + 0.5) * 2 * P / n;
      cov += binned(zc + t) * M_PI * (P * P - t * t) * 2 * P / n;
    }
    const double phi = std::min(1.0, cov / (4.0 / 3.0 * M_PI * P * P * P));
    EXPECT_NEAR(e.grains().phi[i], phi, 2e-4) << i;  // midpoint rule across bin edges
    EXPECT_NEAR(e.grains().u_fluid[i], p.fluid.profile.f3(e.grains().phi[i]), 1e-12);
  }
  // The top plane sees a half-empty probe, the bottom one a probe partly under the floor.
  EXPECT_LT(e.grains().phi.back(), e.grains().phi.front());
}

TEST(Drag, NewCoefficientsActFromTheNextStep) {
  // The onset ramp changes Θ (so B1, B2, v0) mid-run: afterwards the grain must relax
  // towards the new fluid velocity with the new coefficients, exactly as a grain that had
  // them from the start, once the one step of lag (the kept force) has decayed.
  auto grain = [] {
    Grains<3> g;
    g.add({1.0, 1.0, 50.0}, 1.0, Species::kSmall);
    return g;
  };
  Engine<3> changed(grain(), testkit::cube<3>(10.0), fluid_params<3>(0.5, 0.1, 1.0, 0.0));
  changed.set_fluid_coefficients(0.8, 0.05, 2.0);
  Engine<3> fresh(grain(), testkit::cube<3>(10.0), fluid_params<3>(0.8, 0.05, 2.0, 0.0));
  EXPECT_DOUBLE_EQ(changed.grains().u_fluid[0], fresh.grains().u_fluid[0]);  // u = v0 f(φ) at once
  EXPECT_NEAR(changed.grains().u_fluid[0], 2.0 * fresh.params().fluid.profile.f3(fresh.grains().phi[0]), 1e-15);
  while (fresh.time() < 20.0) changed.step(), fresh.step();  // 16 viscous times m/B1
  // The first half-kick used the old force (a velocity error ≈ F_old dt/2 ≈ 5e-4),
  // which decays as e^(−B_eff t/m) to ≪ 1e-9 after 16 τ_ν.
  EXPECT_NEAR(changed.grains().v[0][0], fresh.grains().v[0][0], 1e-9);
  // Terminal, V = u: the slip left is below u e^(−B1 t/m) = 17.4 e^(−16) = 2e-6.
  EXPECT_NEAR(fresh.grains().v[0][0], fresh.grains().u_fluid[0], 2e-6);
}
