// Beds for the tests of the fluid's forces on one grain (test_wall_flow.cpp,
// test_turbulence_run.cpp): plans from text with overrides, their errors, and an engine
// with one more grain far above the bed, so that the fluid and gravity are its only forces.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "fluid/geometry.hpp"
#include "io/run_plan.hpp"
#include "run/run.hpp"

namespace sedonset::testkit {

inline RunPlan plan_with(const std::string& toml, const std::vector<std::string>& sets = {}) {
  PlanResult p = plan_from_text(toml, "fluid-test", sets);
  if (!p.plan) {
    ADD_FAILURE() << (p.errors.empty() ? "no plan" : p.errors.front());
    throw std::runtime_error("no plan");
  }
  return *p.plan;
}

inline std::string plan_errors(const std::string& toml) {
  PlanResult p = plan_from_text(toml, "fluid-test", {});
  std::string all;
  for (const auto& e : p.errors) all += e + "\n";
  return all;
}

/// The engine of a 3D plan with one more grain, of diameter 1, at rest at height z_top
/// above the bed's lattice, far above every other grain; the grain's index is the last.
inline Engine<3> with_high_grain(const RunPlan& p, double z_top) {
  Engine<3> tmp = build_engine<3>(p, 1);
  Grains<3> g = tmp.grains();
  Vec<3> x{};
  x[0] = 0.5 * tmp.box().length[0], x[1] = 0.5 * tmp.box().length[1], x[2] = z_top;
  g.add(x, 1.0, Species::kSmall);
  for (auto& v : g.v) v = Vec<3>{};
  g.diameter.back() = 1.0;
  g.mass.back() = 1.0, g.inv_mass.back() = 1.0, g.inertia.back() = 0.1, g.volume.back() = kPi / 6.0;
  return Engine<3>(std::move(g), tmp.box(), p.engine);
}

}  // namespace sedonset::testkit
