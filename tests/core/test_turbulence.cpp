// The statistics of fluid.turbulence's processes (core/turbulence.hpp) against the values
// they are set to: the stress factor X(t) (unit mean, relative standard deviation I, ln X
// with autocorrelation e^(−t/τ)), and the Fourier-mode field u′ (intensities σ_u and σ_w,
// Reynolds stress −c u*², spatial and temporal correlations with integral scales L and T,
// periodic across the box). Tolerances are four to five standard errors of each estimate.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/rng.hpp"
#include "core/turbulence.hpp"

using namespace sedonset;

TEST(StressProcess, TheLogNormalHasUnitMeanAndTheSetSpread) {
  // Exact: E[X] = e^(μ + σ²/2) = 1 and Var X = e^(σ²) − 1 = I².
  for (const double I : {0.1, 0.4, 1.0}) {
    const StressProcess x{I, 1.0};
    const double s2 = x.sigma() * x.sigma();
    EXPECT_NEAR(std::exp(x.mean() + 0.5 * s2), 1.0, 1e-15) << I;
    EXPECT_NEAR(std::sqrt(std::expm1(s2)), I, 1e-14) << I;
  }
}

TEST(StressProcess, ASeriesHasTheSetMeanSpreadAndCorrelationTime) {
  // dt = τ/10 over 2·10^5 steps: 2·10^4 τ, about 10^4 independent samples. The standard
  // error of the mean of X is I/100 = 0.004; of its spread about 0.006 (log-normal tails);
  // of the autocorrelation of ln X at lag τ about 0.01.
  const double I = 0.4, tau = 2.0, dt = tau / 10.0;
  const StressProcess x{I, tau};
  const long n = 200000;
  std::vector<double> y(static_cast<std::size_t>(n));
  y[0] = x.stationary(StressProcess::normal(7, 0));
  for (long k = 1; k < n; ++k) y[k] = x.step(y[k - 1], dt, StressProcess::normal(7, k));
  double m = 0.0, m2 = 0.0, ym = 0.0;
  for (const double v : y) m += std::exp(v), m2 += std::exp(2.0 * v), ym += v;
  m /= n, m2 /= n, ym /= n;
  EXPECT_NEAR(m, 1.0, 0.02);
  EXPECT_NEAR(std::sqrt(m2 - m * m), I, 0.03);
  double c0 = 0.0, c1 = 0.0;
  const long lag = 10;  // τ
  for (long k = 0; k + lag < n; ++k) c0 += (y[k] - ym) * (y[k] - ym), c1 += (y[k] - ym) * (y[k + lag] - ym);
  EXPECT_NEAR(c1 / c0, std::exp(-1.0), 0.05);
}

TEST(StressProcess, TheDrawsDependOnlyOnSeedAndStep) {
  EXPECT_EQ(StressProcess::normal(3, 17), StressProcess::normal(3, 17));
  EXPECT_NE(StressProcess::normal(3, 17), StressProcess::normal(3, 18));
  EXPECT_NE(StressProcess::normal(3, 17), StressProcess::normal(4, 17));
}

namespace {

TurbulenceParams field_params(int modes) {
  TurbulenceParams p;
  p.kind = Turbulence::kField;
  p.length = 2.0;
  p.modes = modes;
  p.seed = 11;
  return p;  // σ_u = 2.30, σ_w = 1.27, Reynolds stress 1
}

}  // namespace

TEST(FluctuationField, IntensitiesReynoldsStressAndCorrelationsAreTheSetOnes) {
  // 1000 modes in a box 400 L wide (the lattice rounding of k is then 0.2 % of σ_k), read
  // at 10^4 random points. In space the one-point moments are exact in every realization
  // (each mode's cos² averages ½, and ξ1 ξ3 zero), so their error is the points': a
  // relative 1.4 % for the variances, 0.03 u*² for the Reynolds stress. The correlations
  // have 0.01 from the points and 0.016 from the modes' sampling of the spectrum.
  const TurbulenceParams p = field_params(1000);
  const double T = 0.5;
  const FluctuationField<3> f(p, T, Vec<3>{800.0, 800.0, 0.0});
  Rng rng(5);
  const int points = 10000;
  const double L = p.length;
  double uu = 0.0, ww = 0.0, uw = 0.0, rx = 0.0, rz = 0.0, rt = 0.0, r2 = 0.0;
  for (int k = 0; k < points; ++k) {
    const Vec<3> x{800.0 * rng.uniform(), 800.0 * rng.uniform(), 50.0 * rng.uniform()};
    const Vec<3> u = f.velocity(x, 0.0);
    uu += u[0] * u[0], ww += u[2] * u[2], uw += u[0] * u[2];
    // Correlations of the vertical component (σ_w ξ1) at one integral scale apart in x, in
    // z and in time, and at two in x: exp(−π/4) and exp(−π).
    rx += u[2] * f.velocity(Vec<3>{x[0] + L, x[1], x[2]}, 0.0)[2];
    rz += u[2] * f.velocity(Vec<3>{x[0], x[1], x[2] + L}, 0.0)[2];
    rt += u[2] * f.velocity(x, T)[2];
    r2 += u[2] * f.velocity(Vec<3>{x[0] + 2.0 * L, x[1], x[2]}, 0.0)[2];
  }
  uu /= points, ww /= points, uw /= points;
  EXPECT_NEAR(uu, 2.30 * 2.30, 0.06 * 2.30 * 2.30);
  EXPECT_NEAR(ww, 1.27 * 1.27, 0.06 * 1.27 * 1.27);
  EXPECT_NEAR(uw, -1.0, 0.13);
  EXPECT_LT(uw, 0.0);  // ⟨u′_x u′_z⟩ < 0, as in a boundary layer
  const double var = 1.27 * 1.27 * points;
  EXPECT_NEAR(rx / var, std::exp(-kPi / 4.0), 0.08);
  EXPECT_NEAR(rz / var, std::exp(-kPi / 4.0), 0.08);
  EXPECT_NEAR(rt / var, std::exp(-kPi / 4.0), 0.08);
  EXPECT_NEAR(r2 / var, std::exp(-kPi), 0.08);
}

TEST(FluctuationField, TheIntegralLengthIsTheSetOne) {
  // ∫ R(r) dr of the correlation R(r) = (1/M) Σ cos(k_n,x r) of the modes (the field's
  // spatial mean of ξ(x) ξ(x + r x̂)), out to 4 L where the Gaussian's tail is e^(−4π):
  // L, to the modes' sampling error, which for 2·10^4 modes is 1 %.
  const TurbulenceParams p = field_params(20000);
  const FluctuationField<2> f(p, 1.0, Vec<2>{800.0, 0.0});
  double integral = 0.0;
  const double dr = 0.02;
  for (double r = 0.5 * dr; r < 4.0 * p.length; r += dr) {
    double R = 0.0;
    for (std::size_t n = 0; n < f.modes(); ++n) R += std::cos(f.wave_vector(n)[0] * r);
    integral += R / static_cast<double>(f.modes()) * dr;
  }
  EXPECT_NEAR(integral, p.length, 0.05 * p.length);
}

TEST(FluctuationField, IsPeriodicAcrossTheBoxAndZeroAcrossTheStream) {
  // A box of 12 D, close to the integral length: the rounded wave vectors still make the
  // field periodic.
  const FluctuationField<3> f(field_params(64), 0.3, Vec<3>{12.0, 9.0, 0.0});
  for (const Vec<3> x : {Vec<3>{0.3, 1.1, 2.0}, Vec<3>{5.0, 8.5, 0.7}}) {
    const Vec<3> u = f.velocity(x, 0.4);
    const Vec<3> ux = f.velocity(Vec<3>{x[0] + 12.0, x[1], x[2]}, 0.4);
    const Vec<3> uy = f.velocity(Vec<3>{x[0], x[1] + 9.0, x[2]}, 0.4);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(ux[a], u[a], 1e-9);
      EXPECT_NEAR(uy[a], u[a], 1e-9);
    }
    EXPECT_EQ(u[1], 0.0);
    EXPECT_NE(u[0], 0.0);
  }
}
