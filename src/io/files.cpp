#include "io/files.hpp"

#include <sstream>
#include <stdexcept>

namespace sedonset {

namespace {
std::filesystem::path part_of(const std::filesystem::path& p) { return p.string() + ".part"; }
}  // namespace

void write_file_atomic(const std::filesystem::path& path, const std::string& content) {
  const auto part = part_of(path);
  {
    std::ofstream out(part, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + part.string());
    out << content;
    out.flush();
    if (!out) throw std::runtime_error("write failed: " + part.string());
  }
  std::filesystem::rename(part, path);
}

StreamingFile::StreamingFile(std::filesystem::path path) : path_(std::move(path)), part_(part_of(path_)) {
  out_.open(part_, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot write " + part_.string());
}

void StreamingFile::commit() {
  if (committed_) return;
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok) throw std::runtime_error("write failed: " + part_.string());
  std::filesystem::rename(part_, path_);
  committed_ = true;
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace sedonset
