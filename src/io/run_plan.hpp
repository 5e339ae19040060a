// The build step: a validated Config becomes a RunPlan, the typed description of one
// cessation run (engine parameters, protocol settings, derived coefficients). Cross-field
// rules that need derived quantities (dt against τ_c and τ_ν, box against grain size)
// are checked here and reported like the others.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/engine.hpp"
#include "fluid/fluid_params.hpp"
#include "io/config.hpp"
#include "protocol/cessation.hpp"
#include "protocol/onset.hpp"

namespace sedonset {

enum class Protocol { kCessation, kOnset };

struct RunPlan {
  Config config;  ///< resolved, derived keys (lx, ly, profile_height, [physical] → Θ, Re*, s) filled in
  int dim = 3;
  std::size_t n = 0;
  Bidisperse sizes{1.0, 1.0};
  double lx = 0.0, ly = 0.0;  ///< D; ly unused in 2D
  EngineParams engine;
  Protocol protocol = Protocol::kCessation;
  CessationSettings cessation;  ///< onset: the bed preparation at Θ_prep
  OnsetSettings onset;          ///< onset only
  std::string bed_file;         ///< onset.bed: a prepared bed to start from (empty: prepare one)
  FluidInputs fluid_inputs;
  FluidCoefficients coeffs{};
  double tau_c = 0.0;                      ///< collision time, t0
  double auto_impact_speed = 0.0;          ///< contact.stiffness = "auto": the speed f(0) v0 K is for
  double asperity_inertia_per_mass = 0.0;  ///< D_i² units; asperity clusters only
  double tau_c_asperity = 0.0;             ///< collision time of two mean clusters' asperities, t0
  double v_init = 0.0;                     ///< sqrt(g'D)
  double checkpoint_interval = 0.0;        ///< output.checkpoint_interval, t0 (0: none by simulated time)
  double checkpoint_wall = 600.0;          ///< output.checkpoint_wall, s (0: none by wall time)
  double lattice_spacing = 1.0;            ///< factor on the smallest lattice spacing
  double lattice_z0 = 0.0;                 ///< D, gap under the initial lattice
  std::uint64_t seed = 1;
};

struct PlanResult {
  std::optional<RunPlan> plan;
  std::vector<std::string> errors;
};

PlanResult make_plan(Config cfg);

/// make_plan's part for the keys beyond the study (MODEL.md §3, §12): the engine's wall
/// law, Wiberg & Smith's lift, wet restitution and turbulence, from the plan's fluid
/// inputs and coefficients (set before); errors are appended to err.
void plan_extensions(const Config& cfg, RunPlan& p, std::vector<std::string>& err);

/// The resolved config.toml: every key with its value, then a [derived] table. A run's
/// own folder leaves out the [study] table (`with_study = false`): it does not change the
/// run, so a study member stays reusable when only the study settings change.
std::string resolved_toml(const RunPlan& plan, bool with_study = true);

/// Box, lattice start and engine for the plan's seed, stepping with `threads` OpenMP
/// threads (the trajectory is the same for any number).
template <int D>
Engine<D> build_engine(const RunPlan& plan, int threads = 1);

/// Convenience: load_config + make_plan, errors of both stages together.
PlanResult plan_from_text(std::string_view toml_text, std::string_view source,
                          const std::vector<std::string>& overrides);

}  // namespace sedonset
