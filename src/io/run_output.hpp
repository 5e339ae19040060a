// The formats of a run's files that more than one protocol writes (docs/OUTPUTS.md):
// the extended XYZ frame, the shared summary fields, profiles.csv. The runs
// themselves are driven in run/run.hpp.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "io/run_plan.hpp"
#include "protocol/cessation.hpp"

namespace sedonset {

/// The fields every summary.json shares: Re* and its convention, τ_c, dt, steps, n, dim,
/// lx, ly (3D), seed.
void add_run_fields(nlohmann::ordered_json& j, const RunPlan& plan, long steps);

/// profiles.csv: z, φ, grain and fluid v_x, a_x/(Θ g') per bin.
std::string profiles_csv(const Profiles& p);

/// "0:12", "1:02:03" (m:ss or h:mm:ss); "--:--" when unknown. For progress lines.
std::string format_duration(double seconds);

/// Extended XYZ frame (OVITO/ASE): species H (small) / He (large) since ASE insists on
/// chemical symbols, plus size_class, diameter, radius, velo, id. 2D beds are written in
/// the x–z plane with y = 0.
template <int D>
std::string xyz_frame(const Engine<D>& e);

}  // namespace sedonset
