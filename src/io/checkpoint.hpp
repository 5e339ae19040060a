// Checkpoint files: the state of a run at one step (core/state_io.hpp's fields), so that
// an interrupted run continues exactly where it stopped (docs/USAGE.md "Checkpoints").
//
//   "SEDONSET CHECKPOINT\n"  20 bytes of magic
//   u32 format version       kCheckpointVersion; another version is refused, not guessed
//   u32 byte-order mark      0x01020304 as the writer's host stored it
//   u64 payload size
//   u64 FNV-1a of the payload (core/state_hash.hpp): a flipped bit anywhere is found
//   payload                  the fields, in the order the writer wrote them
//
// Files are written atomically (NAME.part, then rename), so a kill during the write
// leaves the previous checkpoint intact.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "core/state_io.hpp"

namespace sedonset {

// 2: hops kept per look, in the window only; 3: the kept probe-pair terms of
// fluid.phi_skip_scope = "grain"
inline constexpr std::uint32_t kCheckpointVersion = 3;

/// Writes the writer's fields as a checkpoint file, atomically. Throws std::runtime_error
/// naming the file when it cannot be written.
void write_checkpoint(const std::filesystem::path& file, const StateWriter& w);

/// Reads a checkpoint file and checks its header and checksum; the reader then yields the
/// fields. Throws StateError naming the file and what is wrong: not a checkpoint, another
/// format version or byte order, truncated, or damaged (checksum).
StateReader read_checkpoint(const std::filesystem::path& file);
/// The same from the file's bytes; `name` names it in messages.
StateReader parse_checkpoint(const std::string& bytes, const std::string& name);

}  // namespace sedonset
