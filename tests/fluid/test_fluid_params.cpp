// The (Θ, Re*) → coefficient mapping of MODEL.md §4 against values worked by hand, its
// round trip, the physical-units form and the profile f(φ).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "fluid/fluid_params.hpp"

using namespace sedonset;

TEST(FluidParams, LinearByHand) {
  FluidInputs in;
  in.theta = 0.1;
  in.re_star = 1.0;
  in.drag = Drag::kLinear;
  const auto c = derive_coefficients(in);
  // B1 = √3 sqrt(0.1)/1 = 0.5477226; v0 = 1.5 Θ/B1 = 0.2738613.
  EXPECT_NEAR(c.B1, 0.5477226, 1e-7);
  EXPECT_EQ(c.B2, 0.0);
  EXPECT_NEAR(c.v0, 0.2738613, 1e-7);
  EXPECT_EQ(c.re_p0, 0.0);
  EXPECT_NEAR(c.tau_nu, 1.0 / 0.5477226, 1e-6);
  EXPECT_NEAR(c.tau_theta, 3.1622777, 1e-7);
}

TEST(FluidParams, QuadraticByHand) {
  FluidInputs in;
  in.theta = 0.1;
  in.re_star = 1.0;
  in.drag = Drag::kQuadratic;
  in.density_ratio = 3.0;
  const auto c = derive_coefficients(in);
  // B2 = 0.3/s = 0.1; B1² = 0.3, 6 B2 Θ = 0.06 → v0 = 3Θ/(B1 + 0.6) = 0.2613872;
  // Re_p0 = 60 B2 v0/B1 = 2.863353.
  EXPECT_DOUBLE_EQ(c.B2, 0.1);
  EXPECT_NEAR(c.v0, 0.2613872, 1e-7);
  EXPECT_NEAR(c.re_p0, 2.863353, 1e-6);
}

TEST(FluidParams, StokesConventionAndBothReStarsReported) {
  FluidInputs in;
  in.theta = 0.2;
  in.re_star = 5.0;
  in.density_ratio = 3.0;
  in.convention = ReStarConvention::kStokes;
  const auto c = derive_coefficients(in);
  EXPECT_NEAR(c.B1, 18.0 * std::sqrt(0.2) / (std::sqrt(3.0) * 5.0), 1e-14);
  EXPECT_NEAR(c.re_star_stokes, 5.0, 1e-12);
  // For s = 3 the two conventions differ by 18/(√3 √3) = 6.
  EXPECT_NEAR(c.re_star_stokes / c.re_star_study, 6.0, 1e-12);
  // They agree for s = 108.
  in.density_ratio = 108.0;
  const auto d = derive_coefficients(in);
  EXPECT_NEAR(d.re_star_study, d.re_star_stokes, 1e-12);
}

TEST(FluidParams, RoundTrip) {
  for (Drag drag : {Drag::kLinear, Drag::kQuadratic})
    for (auto conv : {ReStarConvention::kStudy, ReStarConvention::kStokes})
      for (double theta : {0.01, 0.1, 1.7})
        for (double re : {0.03, 1.0, 2000.0}) {
          FluidInputs in;
          in.theta = theta;
          in.re_star = re;
          in.drag = drag;
          in.convention = conv;
          const auto c = derive_coefficients(in);
          const auto back = recover_inputs(c.B1, c.B2, c.v0, in.density_ratio, conv);
          EXPECT_NEAR(back.theta / theta, 1.0, 1e-12);
          EXPECT_NEAR(back.re_star / re, 1.0, 1e-12);
        }
}

TEST(FluidParams, PhysicalUnits) {
  // 1 mm quartz sand in water at u* = 2 cm/s: Θ = 4e-4·1000/(1650·9.81·1e-3) = 0.0247120,
  // Re* = 0.02·1e-3/1e-6 = 20, s = 2.65.
  const auto p = from_physical({1e-3, 2650.0, 1000.0, 1e-6, 0.02, 9.81});
  EXPECT_NEAR(p.theta, 0.0247120, 1e-7);
  EXPECT_NEAR(p.re_star, 20.0, 1e-12);
  EXPECT_NEAR(p.density_ratio, 2.65, 1e-15);
}

TEST(FluidProfile, ValuesAtTheMarks) {
  const FluidProfile p{0.42, 0.70, 5.0};
  EXPECT_DOUBLE_EQ(p.f3(0.42), 1.0);
  EXPECT_NEAR(p.f3(0.70), 0.0, 1e-15);
  EXPECT_EQ(p.f3(0.8), 0.0);  // clipped at zero inside dense beds
  // f(0) = (1 − e^(−3.5))/(e^(−2.1) − e^(−3.5)) = 10.6185 (by hand).
  EXPECT_NEAR(p.f3(0.0), (1 - std::exp(-3.5)) / (std::exp(-2.1) - std::exp(-3.5)), 1e-14);
  const FluidProfile q{0.5, 1.0, 5.0};
  EXPECT_DOUBLE_EQ(q.f2(0.5), 1.0);
  EXPECT_NEAR(q.f2(0.0), std::exp(2.5), 1e-12);
  EXPECT_NEAR(q.f2(0.82), std::exp(-1.6), 1e-15);
}

TEST(FluidProfile, CapLimitsOnlyTheClearFluid) {
  // fluid.f_max: f = min(f(φ), f_max); below the cap the profile is untouched.
  FluidProfile p{0.42, 0.70, 5.0};
  p.f_max = 4.0;
  EXPECT_EQ(p.f<3>(0.0), 4.0);          // f(0) = 10.6 is capped
  EXPECT_DOUBLE_EQ(p.f<3>(0.42), 1.0);  // f(φ_t) = 1 < 4
  EXPECT_EQ(p.f<3>(0.3), std::min(4.0, p.f3(0.3)));
  EXPECT_GT(p.f3(0.3), 1.0);
  FluidProfile q{0.5, 1.0, 5.0};
  q.f_max = 2.0;
  EXPECT_EQ(q.f<2>(0.0), 2.0);
  EXPECT_NEAR(q.f<2>(0.82), std::exp(-1.6), 1e-15);
  // No cap by default.
  const FluidProfile r{0.5, 1.0, 5.0};
  EXPECT_NEAR(r.f<2>(0.0), std::exp(2.5), 1e-12);
}

TEST(FluidProfile, CurveGivesTheFormulasBits) {
  // FluidProfile::curve takes 3D's constant exponentials once; every value must be the
  // formula's to the bit (f3 and f2 compute all of it per call), capped or not.
  for (const double cap : {std::numeric_limits<double>::infinity(), 4.0}) {
    FluidProfile p{0.42, 0.70, 5.0};
    p.f_max = cap;
    const auto c3 = p.curve<3>();
    const auto c2 = p.curve<2>();
    int capped = 0, clipped = 0;
    for (int k = 0; k <= 1000; ++k) {
      const double phi = 0.9 * k / 1000.0 + 1e-7 * (k % 7);
      EXPECT_EQ(c3(phi), std::min(p.f3(phi), cap)) << phi;
      EXPECT_EQ(c2(phi), std::min(p.f2(phi), cap)) << phi;
      EXPECT_EQ(p.f<3>(phi), c3(phi));
      capped += c3(phi) == cap;
      clipped += c3(phi) == 0.0;
    }
    EXPECT_GT(clipped, 100);  // φ > φ_m: f3 clipped at 0
    if (cap < 10.0) {
      EXPECT_GT(capped, 10);
    }
  }
}
