#include "run/resume.hpp"

#include <stdexcept>

#include "io/checkpoint.hpp"

namespace sedonset {

bool resume_from(const RunOptions& opt, const std::filesystem::path& file, const CheckpointHead& expected,
                 std::ostream& log, const std::function<void(StateReader&, const CheckpointHead&)>& load) {
  using Resume = RunOptions::Resume;
  if (opt.resume == Resume::kNever || !std::filesystem::exists(file)) return false;
  try {
    StateReader r = read_checkpoint(file);
    CheckpointHead saved;
    saved.transfer(r);
    if (saved.kind != expected.kind) r.invalid("a checkpoint of a " + saved.kind + " run, this is a " + expected.kind);
    if (saved.config != expected.config)
      r.invalid("written for another configuration than this run's (config.toml differs)");
    load(r, saved);
    r.finish();
    return true;
  } catch (const std::exception& e) {
    if (opt.resume == Resume::kRequired)
      throw std::runtime_error(std::string(e.what()) + "; remove it or run without --resume to start afresh");
    log << "sedonset: " << e.what() << "; starting afresh\n";
    return false;
  }
}

std::optional<StreamingFile> continue_file(const std::filesystem::path& path, std::uint64_t offset) {
  namespace fs = std::filesystem;
  const fs::path part = path.string() + ".part";
  if (!fs::exists(part) && fs::exists(path)) fs::rename(path, part);
  return std::optional<StreamingFile>(std::in_place, path, offset);
}

void remove_checkpoint(const std::filesystem::path& file) {
  std::error_code ec;
  std::filesystem::remove(file, ec);
}

}  // namespace sedonset
