// Reading a bed back: an onset ramp can start from a bed prepared earlier (onset.bed,
// `sedonset onset --bed`), either from the bed state an onset run writes (bed.ckpt: the
// engine's whole state, contact springs included, so the ramp is the one the prepared bed
// would have had) or from extended XYZ (bed.xyz, final.xyz: positions and velocities;
// Cundall–Strack springs start unloaded).
#pragma once

#include <filesystem>
#include <string>

#include "core/engine.hpp"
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

/// Whether the file is a bed state (a checkpoint file, by its first bytes) rather than
/// extended XYZ; false for a file that cannot be read.
bool is_bed_state(const std::filesystem::path& file);

/// Writes the engine's whole state as a bed state (a checkpoint of kind "bed"), atomically.
template <int D>
void write_bed_state(const std::filesystem::path& file, const Engine<D>& e);

/// Loads a bed state into an engine built from the ramp's own plan. Throws
/// std::runtime_error ("onset.bed = FILE: …") when the file is damaged, of another format
/// version, not a bed, or of another bed (grains, box, contact law, asperities).
template <int D>
void read_bed_state(const std::filesystem::path& file, Engine<D>& e);

}  // namespace sedonset
