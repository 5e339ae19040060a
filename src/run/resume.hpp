// What cessation and onset runs share to write and resume checkpoints (docs/USAGE.md
// "Checkpoints"): the head every run checkpoint starts with, the policy of RunOptions::
// Resume, and streamed files continued from the length a checkpoint recorded.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <ostream>
#include <string>

#include "core/state_io.hpp"
#include "io/files.hpp"
#include "run/run.hpp"

namespace sedonset {

/// The fields a run checkpoint starts with, before the engine's and the protocol's.
struct CheckpointHead {
  std::string kind;    ///< "cessation" or "onset"
  std::string config;  ///< the run's config.toml: a checkpoint resumes only the very same run
  std::uint64_t timeseries_bytes = 0, trajectory_bytes = 0;
  template <class A>
  void transfer(A& a) {
    a.field("checkpoint.kind", kind);
    a.field("checkpoint.config", config);
    a.field("checkpoint.timeseries_bytes", timeseries_bytes);
    a.field("checkpoint.trajectory_bytes", trajectory_bytes);
  }
};

/// Resumes from `file` when opt.resume allows and the file exists: reads and checks the
/// head against `expected` (kind and config), then calls load(reader, saved head) for the
/// rest, which must consume every field. True when resumed. On any error: kRequired
/// throws std::runtime_error (what is wrong, and how to start afresh); kIfValid writes it
/// to `log` and returns false, and the caller starts afresh.
bool resume_from(const RunOptions& opt, const std::filesystem::path& file, const CheckpointHead& expected,
                 std::ostream& log, const std::function<void(StateReader&, const CheckpointHead&)>& load);

/// StreamingFile(path, offset), also after an interrupted run that committed `path`.
std::optional<StreamingFile> continue_file(const std::filesystem::path& path, std::uint64_t offset);

/// Removes a stale checkpoint (a fresh start, or a finished run: nothing to resume).
void remove_checkpoint(const std::filesystem::path& file);

}  // namespace sedonset
