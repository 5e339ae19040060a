// Files that are never half-written: content goes to NAME.part and is renamed to NAME
// when complete, so a reader (or a resumed study) sees a whole file or none.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace sedonset {

/// Writes `content` to path atomically (temporary file in the same folder, then rename).
/// Throws std::runtime_error naming the path on failure.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);

/// A file written in pieces (e.g. a time series during a run) under NAME.part and renamed
/// by commit(). If never committed, NAME.part is left for inspection and NAME untouched.
class StreamingFile {
 public:
  explicit StreamingFile(std::filesystem::path path);
  /// Continues the NAME.part of an interrupted run from byte `offset` (what its checkpoint
  /// recorded), dropping what was written after it. Throws std::runtime_error naming the
  /// file when NAME.part is missing or shorter than `offset`.
  StreamingFile(std::filesystem::path path, std::uintmax_t offset);
  std::ofstream& stream() { return out_; }
  /// Bytes written so far, flushed to the file first: what a checkpoint records.
  /// Throws std::runtime_error when the stream has failed (a full disk).
  std::uintmax_t offset();
  void commit();

 private:
  std::filesystem::path path_, part_;
  std::ofstream out_;
  bool committed_ = false;
};

std::string read_file(const std::filesystem::path& path);

/// An exclusive lock on a folder: flock(2) on FOLDER/.lock, held while the object lives
/// and released by the kernel when the process ends, however it ends. ok() is false when
/// another process (or another FolderLock) holds it, or the lock file cannot be made;
/// error() then says which.
class FolderLock {
 public:
  explicit FolderLock(const std::filesystem::path& dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  bool ok() const { return fd_ >= 0; }
  const std::string& error() const { return error_; }

 private:
  int fd_ = -1;
  std::string error_;
};

/// A CSV file with a header row (sedonset's own: no quoting, no commas in fields), as
/// rows of column name → text. Throws std::runtime_error naming the file and the line
/// when a row has the wrong number of fields.
std::vector<std::map<std::string, std::string>> read_csv_table(const std::filesystem::path& path);

}  // namespace sedonset
