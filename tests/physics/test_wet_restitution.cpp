// contact.restitution_model = "stokes" (MODEL.md §3): head-on collisions of two mean grains
// and floor bounces at several impact speeds against e_dry exp(−β/St), no rebound below
// St_c, the damping fixed at first touch and cleared at separation, and the plan's St
// from the fluid's ν. Resume from checkpoints: checkpoint_beds.hpp's wet beds.
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.hpp"
#include "high_grain.hpp"

using namespace sedonset;

namespace {

// St = st_per_speed · v D. dt = τ_c/300 of the dry law, so that the integration's own
// error stays below 1 % for the strongly damped contacts of small St; at the runs'
// τ_c/30 it is up to 2.2 % (e/law = 0.999, 1.022, 1.006 at St = 15, 30, 100; MODEL.md §3).
EngineParams wet_params(double st_per_speed, double e_dry = 0.9, int steps_per_collision = 300) {
  EngineParams p = testkit::bare_params(e_dry, 5000.0, steps_per_collision);
  p.wet.on = true;
  p.wet.e_dry = e_dry;
  p.wet.st_per_speed = st_per_speed;
  return p;
}

// Two mean grains meet head-on at relative speed v; returns the speed ratio after
// separation (0 if they have not separated after 40 dry collision times), and the pair's
// γ during contact.
template <int D>
std::pair<double, double> head_on(const EngineParams& p, double v) {
  Grains<D> g;
  Vec<D> a{}, b{};
  a[0] = 4.45, b[0] = 5.55;
  a[kZ<D>] = b[kZ<D>] = 5.0;
  g.add(a, 1.0, Species::kSmall);
  g.add(b, 1.0, Species::kSmall);
  g.v[0][0] = 0.5 * v, g.v[1][0] = -0.5 * v;
  Engine<D> e(std::move(g), testkit::cube<D>(20.0), p);
  const auto gap = [&] { return norm(e.grains().x[1] - e.grains().x[0]) - 1.0; };
  bool touched = false;
  double gamma = 0.0;
  const long steps = static_cast<long>(40.0 * p.normal.collision_time() / p.dt) + static_cast<long>(0.2 / v / p.dt);
  for (long k = 0; k < steps; ++k) {
    e.step();
    if (gap() < 0.0) {
      touched = true;
      for (double gp : e.pair_damping()) gamma = std::max(gamma, gp);
    } else if (touched) {
      for (double gp : e.pair_damping()) EXPECT_EQ(gp, 0.0);  // cleared at separation
      return {(e.grains().v[1][0] - e.grains().v[0][0]) / v, gamma};
    }
  }
  return {0.0, gamma};
}

}  // namespace

TEST(WetRestitution, HeadOnCollisionsFollowTheStokesLaw) {
  // Measured within 2 % of e_dry exp(−35/St), from St = 15 to 1000.
  for (const double st : {15.0, 30.0, 100.0, 1000.0}) {
    const double v = 1.0, per = st / v;  // St = per · v · D
    const EngineParams p = wet_params(per);
    const double want = 0.9 * std::exp(-35.0 / st);
    const auto [e2, g2] = head_on<2>(p, v);
    const auto [e3, g3] = head_on<3>(p, v);
    EXPECT_NEAR(e2 / want, 1.0, 0.02) << "St = " << st;
    EXPECT_NEAR(e3 / want, 1.0, 0.02) << "St = " << st;
    EXPECT_GT(g3, 0.0);
  }
  // The same St at another speed: e depends on St alone.
  const auto [a, ga] = head_on<3>(wet_params(100.0), 0.3);
  const auto [b, gb] = head_on<3>(wet_params(30.0), 1.0);
  EXPECT_NEAR(a / b, 1.0, 0.02);
}

TEST(WetRestitution, ASlowImpactDoesNotRebound) {
  // St = 7.5 < St_c = 10: critical damping, γ = 2 ω0 with ω0² = K/(m_ij D_ij) = 2K; the
  // grains come to rest against each other instead of flying apart.
  const EngineParams p = wet_params(50.0);
  const auto [e, gamma] = head_on<3>(p, 0.15);
  EXPECT_EQ(e, 0.0);
  EXPECT_NEAR(gamma, 2.0 * std::sqrt(2.0 * p.normal.stiffness), 1e-9 * gamma);
}

TEST(WetRestitution, FloorBouncesFollowTheStokesLaw) {
  // The floor's mirror image: St from the grain's own diameter, ω0² = K/(m_i R_i).
  for (const double st : {20.0, 200.0}) {
    EngineParams p = wet_params(st);
    p.floor = true;
    Grains<3> g;
    Vec<3> x{2.0, 2.0, 0.6};
    g.add(x, 1.0, Species::kSmall);
    g.v[0][2] = -1.0;
    Engine<3> e(std::move(g), testkit::cube<3>(10.0), p);
    bool touched = false;
    double out = 0.0;
    for (int k = 0; k < 200000; ++k) {
      e.step();
      if (e.grains().x[0][2] < 0.5) {
        touched = true;
        EXPECT_GT(e.floor_damping()[0], 0.0);
      } else if (touched) {
        out = e.grains().v[0][2];
        EXPECT_EQ(e.floor_damping()[0], 0.0);
        break;
      }
    }
    EXPECT_NEAR(out / (0.9 * std::exp(-35.0 / st)), 1.0, 0.02) << "St = " << st;
  }
}

TEST(WetRestitution, ThePlanTakesStFromTheFluidsViscosity) {
  // St/(v D) = (s + ½)/(9 ν), ν = u*/Re* (textbook Re*, whatever the drag's convention).
  const std::string bed = "[system]\nn = 200\nfill_height = 3.0\n[fluid]\ntheta = 0.1\nre_star = 10.0\n";
  const RunPlan p = testkit::plan_with(bed, {"contact.restitution_model=\"stokes\""});
  ASSERT_TRUE(p.engine.wet.on);
  const double nu = std::sqrt(3.0 * 0.1) / p.coeffs.re_star_stokes;
  EXPECT_NEAR(p.engine.wet.st_per_speed, 3.5 / (9.0 * nu), 1e-12);
  EXPECT_EQ(p.engine.wet.e_dry, 0.9);
  EXPECT_NE(testkit::plan_errors(bed + "[contact]\nrestitution_model = \"stokes\"\nstokes_beta = -1\n")
                .find("contact.stokes_beta"),
            std::string::npos);
  EXPECT_NE(testkit::plan_errors("[system]\ndim = 2\nn = 24\nfill_height = 3.0\n[contact]\nfriction = \"asperity\"\n"
                                 "restitution_model = \"stokes\"\n[grain]\nasperities = 3\na_over_d = "
                                 "0.4\n[fluid]\ntheta = 0.15\nre_star = 10.0\n")
                .find("needs round grains"),
            std::string::npos);
  const std::string plain = resolved_toml(testkit::plan_with(bed));
  EXPECT_EQ(plain.find("restitution_model"), std::string::npos);
  EXPECT_EQ(plain.find("stokes_beta"), std::string::npos);
}
