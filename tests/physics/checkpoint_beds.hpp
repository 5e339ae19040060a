// The short beds of the restart tests (test_checkpoint.cpp, test_run_resume.cpp).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "io/run_plan.hpp"

namespace sedonset::testkit {

struct Bed {
  std::string name, toml;
};

// Beds whose first 2 × 600 steps pass through list rebuilds and re-sorts (checked below),
// with the fluid on: every carried array and the springs are exercised.
inline const std::vector<Bed>& beds() {
  static const std::vector<Bed> all = {
      {"3d-frictionless-lift",
       "[system]\nn = 40\nfill_height = 3.0\n[fluid]\ntheta = 0.5\nre_star = 10.0\nlift = 0.5\n"},
      {"3d-cundall-strack",
       "[system]\nn = 40\nfill_height = 3.0\n[contact]\nfriction = \"cundall-strack\"\nmu = 0.5\n"
       "restitution = 0.5\n[fluid]\ntheta = 0.3\nre_star = 100.0\n"},
      {"2d-asperity",
       "[system]\ndim = 2\nn = 24\nfill_height = 3.0\n[contact]\nrestitution = 0.5\nfriction = \"asperity\"\n"
       "[grain]\nasperities = 3\na_over_d = 0.4\n[fluid]\ntheta = 0.3\nre_star = 10.0\ndrag = \"linear\"\n"},
      {"2d-gear6-cundall-strack",
       "[system]\ndim = 2\nn = 24\nfill_height = 3.0\n[contact]\nrestitution = 0.5\nfriction = \"cundall-strack\"\n"
       "mu = 0.5\n[fluid]\ntheta = 0.3\nre_star = 10.0\ndrag = \"linear\"\n[run]\nintegrator = \"gear6\"\n"},
      {"3d-phi-skip",  // the φ-skip reference positions travel in the checkpoint too
       "[system]\nn = 40\nfill_height = 3.0\n[fluid]\ntheta = 0.05\nre_star = 10.0\nphi_skip = 0.01\n"},
      {"3d-phi-skip-grain-lift",  // and the kept pair terms of the grain scope, lift included
       "[system]\nn = 40\nfill_height = 3.0\n[fluid]\ntheta = 0.3\nre_star = 10.0\nlift = 0.5\nphi_skip = 0.01\n"
       "phi_skip_scope = \"grain\"\n"},
      {"3d-wall-wiberg-smith",  // the wall law's flow and lift (MODEL.md §12)
       "[system]\nn = 40\nfill_height = 3.0\n[fluid]\ntheta = 0.5\nre_star = 10.0\nre_star_convention = \"stokes\"\n"
       "profile = \"wall\"\nlift_model = \"wiberg-smith\"\n"},
      {"3d-study-wiberg-smith-grain-scope",  // Wiberg & Smith's lift on the study's profile
       "[system]\nn = 40\nfill_height = 3.0\n[fluid]\ntheta = 0.3\nre_star = 10.0\nlift_model = \"wiberg-smith\"\n"
       "phi_skip = 0.01\nphi_skip_scope = \"grain\"\n"},
      {"3d-turbulence-stress",  // ln X(t) and u* (MODEL.md §12)
       "[system]\nn = 40\nfill_height = 3.0\n[fluid]\ntheta = 0.5\nre_star = 10.0\nturbulence = \"stress\"\n"},
      {"3d-turbulence-field",  // u′ at the grains, re-sorted with them
       "[system]\nn = 40\nfill_height = 3.0\n[fluid]\ntheta = 0.5\nre_star = 10.0\nturbulence = \"field\"\n"
       "turbulence_modes = 8\n"},
      {"3d-wet-restitution",  // each contact's γ from its impact's St, and the floor's
       "[system]\nn = 40\nfill_height = 3.0\n[contact]\nrestitution_model = \"stokes\"\n[fluid]\ntheta = 0.5\n"
       "re_star = 10.0\n"},
      {"3d-wet-cundall-strack",
       "[system]\nn = 40\nfill_height = 3.0\n[contact]\nfriction = \"cundall-strack\"\nmu = 0.5\n"
       "restitution_model = \"stokes\"\n[fluid]\ntheta = 0.3\nre_star = 100.0\n"},
      {"3d-gear6-frictionless",
       "[system]\nn = 40\nfill_height = 3.0\n[fluid]\ntheta = 0.5\nre_star = 10.0\n[run]\nintegrator = \"gear6\"\n"},
  };
  return all;
}

inline RunPlan plan_of(const Bed& b) {
  PlanResult p = plan_from_text(b.toml, b.name, {});
  if (!p.plan) throw std::runtime_error(b.name + ": " + (p.errors.empty() ? "no plan" : p.errors.front()));
  return *p.plan;
}

}  // namespace sedonset::testkit
