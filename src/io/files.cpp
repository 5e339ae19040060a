#include "io/files.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace sedonset {

namespace {
std::filesystem::path part_of(const std::filesystem::path& p) { return p.string() + ".part"; }
}  // namespace

namespace {
// Why the last write failed, for the message: "No space left on device", "File too large".
std::string os_reason() { return errno != 0 ? std::string(": ") + std::strerror(errno) : std::string(); }
}  // namespace

void write_file_atomic(const std::filesystem::path& path, const std::string& content) {
  const auto part = part_of(path);
  errno = 0;
  {
    std::ofstream out(part, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + part.string() + os_reason());
    out << content;
    out.flush();
    if (!out) {
      const std::string why = os_reason();
      out.close();
      std::error_code ec;
      std::filesystem::remove(part, ec);  // no half-written file is left; NAME is untouched
      throw std::runtime_error("cannot write " + path.string() + why);
    }
  }
  std::filesystem::rename(part, path);
}

StreamingFile::StreamingFile(std::filesystem::path path) : path_(std::move(path)), part_(part_of(path_)) {
  out_.open(part_, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot write " + part_.string() + os_reason());
}

StreamingFile::StreamingFile(std::filesystem::path path, std::uintmax_t offset)
    : path_(std::move(path)), part_(part_of(path_)) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(part_, ec);
  if (ec) throw std::runtime_error("cannot resume " + part_.string() + ": " + ec.message());
  if (size < offset)
    throw std::runtime_error(fmt::format("cannot resume {}: it holds {} bytes, the checkpoint expects at least {}",
                                         part_.string(), size, offset));
  std::filesystem::resize_file(part_, offset, ec);
  if (ec) throw std::runtime_error("cannot resume " + part_.string() + ": " + ec.message());
  // in | out: opened without truncation, so tellp() counts from the file's start.
  out_.open(part_, std::ios::binary | std::ios::in | std::ios::out);
  out_.seekp(0, std::ios::end);
  if (!out_) throw std::runtime_error("cannot write " + part_.string() + os_reason());
}

std::uintmax_t StreamingFile::offset() {
  errno = 0;
  out_.flush();
  if (!out_) {
    const std::string why = os_reason();
    throw std::runtime_error("cannot write " + part_.string() +
                             (why.empty() ? ": the stream failed (disk full, or a file size limit?)" : why));
  }
  return static_cast<std::uintmax_t>(out_.tellp());
}

void StreamingFile::commit() {
  if (committed_) return;
  errno = 0;
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  const std::string why = os_reason();
  out_.close();
  // A stream that failed earlier (a full disk mid-run) says no more than that it failed.
  if (!ok)
    throw std::runtime_error("cannot write " + part_.string() +
                             (why.empty() ? ": the stream failed (disk full, or a file size limit?)" : why));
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

std::vector<std::map<std::string, std::string>> read_csv_table(const std::filesystem::path& path) {
  std::istringstream in(read_file(path));
  auto split = [](const std::string& line) {
    std::vector<std::string> f;
    std::size_t at = 0;
    for (;;) {
      const std::size_t comma = line.find(',', at);
      f.push_back(line.substr(at, comma == std::string::npos ? std::string::npos : comma - at));
      if (comma == std::string::npos) break;
      at = comma + 1;
    }
    return f;
  };
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> names = split(line);
  std::vector<std::map<std::string, std::string>> rows;
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    if (line.empty()) continue;
    const std::vector<std::string> f = split(line);
    if (f.size() != names.size())
      throw std::runtime_error(
          fmt::format("{}:{}: {} fields, the header has {}", path.string(), line_no, f.size(), names.size()));
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < f.size(); ++k) row[names[k]] = f[k];
    rows.push_back(std::move(row));
  }
  return rows;
}

FolderLock::FolderLock(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const std::string file = (dir / ".lock").string();
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    error_ = fmt::format("cannot create the lock file {}: {}", file, std::strerror(errno));
    return;
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    error_ = e == EWOULDBLOCK ? fmt::format(
                                    "another study is running in {} (it holds {}); wait for it to end, or "
                                    "choose another --out",
                                    dir.string(), file)
                              : fmt::format("cannot lock {}: {}", file, std::strerror(e));
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the flock
}

}  // namespace sedonset
