// Reading a bed back from the extended XYZ that runs write (bed.xyz, final.xyz): an
// onset ramp can start from a bed prepared earlier (onset.bed, `sedonset onset --bed`).
#pragma once

#include <filesystem>
#include <string>

#include "core/grains.hpp"
#include "io/run_plan.hpp"

namespace sedonset {

/// The grains of the file, in id order, with the plan's per-grain constants (mass,
/// inertia; asperity clusters' orientation from the file). Velocities are taken from the
/// file. Throws std::runtime_error naming the file and what does not match the plan
/// (dimension, number of grains, box, diameters, asperity shape).
template <int D>
Grains<D> read_bed_xyz(const std::filesystem::path& file, const RunPlan& plan);
/// The same from the file's text; `name` is the file's name in messages.
template <int D>
Grains<D> parse_bed_xyz(const std::string& text, const std::string& name, const RunPlan& plan);

}  // namespace sedonset
