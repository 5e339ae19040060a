// The binary state of a run, field by field, for checkpoints (io/checkpoint.hpp): a
// StateWriter appends named fields to a byte buffer, a StateReader reads them back in
// the same order and checks each one's name, element size and count, so a file from
// another layout, a truncated payload or a count that does not fit is a clear error
// (StateError) instead of a wrong start or a crash.
//
// A field is: u16 name length, the name, u32 element size, u64 element count, the bytes.
// Values are the host's own bytes (io/checkpoint.cpp records the byte order). Classes
// with state write it through one template, `template <class A> void transfer(A&)`,
// that both archives run, so saving and loading cannot drift apart.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace sedonset {

struct StateError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class StateWriter {
 public:
  static constexpr bool kLoading = false;

  template <class T>
  void field(std::string_view name, const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    header(name, sizeof(T), 1);
    append(&value, sizeof(T));
  }
  template <class T>
  void field(std::string_view name, const std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>);
    header(name, sizeof(T), values.size());
    append(values.data(), values.size() * sizeof(T));
  }
  void field(std::string_view name, const std::string& text) {
    header(name, 1, text.size());
    append(text.data(), text.size());
  }

  const std::string& bytes() const { return buf_; }

 private:
  void header(std::string_view name, std::uint32_t size, std::uint64_t count) {
    const auto len = static_cast<std::uint16_t>(name.size());
    append(&len, sizeof len);
    append(name.data(), name.size());
    append(&size, sizeof size);
    append(&count, sizeof count);
  }
  void append(const void* p, std::size_t n) { buf_.append(static_cast<const char*>(p), n); }
  std::string buf_;
};

/// Whether a bool copied from a file as part of a struct holds 0 or 1. Its byte is
/// inspected, not the bool read, since a bool of another byte is undefined behaviour to
/// read. Loaders of arrays of structs with flags call it (StateReader::invalid otherwise).
inline bool is_flag(const bool& b) {
  unsigned char c = 0;
  std::memcpy(&c, &b, 1);
  return c <= 1;
}

class StateReader {
 public:
  static constexpr bool kLoading = true;

  /// `source` names the file in messages.
  StateReader(std::string bytes, std::string source) : buf_(std::move(bytes)), source_(std::move(source)) {}

  template <class T>
  void field(std::string_view name, T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::uint64_t count = header(name, sizeof(T));
    if (count != 1) fail(name, "holds " + std::to_string(count) + " values, expected 1");
    take(&value, sizeof(T), name);
  }
  /// A flag is one byte, 0 or 1 as the writer stores a bool. Any other byte is damage,
  /// refused here: copied into a bool, it would be undefined behaviour.
  void field(std::string_view name, bool& value) {
    std::uint8_t byte = 0;
    field(name, byte);
    if (byte > 1) fail(name, "holds " + std::to_string(byte) + ", not a flag (0 or 1)");
    value = byte == 1;
  }
  template <class T>
  void field(std::string_view name, std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::uint64_t count = header(name, sizeof(T));
    if (count > remaining() / sizeof(T)) fail(name, "is cut short (" + std::to_string(count) + " values announced)");
    values.resize(static_cast<std::size_t>(count));
    take(values.data(), values.size() * sizeof(T), name);
  }
  void field(std::string_view name, std::string& text) {
    const std::uint64_t count = header(name, 1);
    if (count > remaining()) fail(name, "is cut short");
    text.assign(buf_, at_, static_cast<std::size_t>(count));
    at_ += static_cast<std::size_t>(count);
  }

  /// Every byte read: a longer payload is from another layout.
  void finish() const {
    if (at_ != buf_.size())
      throw StateError(source_ + ": " + std::to_string(buf_.size() - at_) + " bytes after the last field");
  }
  /// For the checks of a loader: throws StateError naming the source and `what`.
  [[noreturn]] void invalid(const std::string& what) const { throw StateError(source_ + ": " + what); }

 private:
  std::size_t remaining() const { return buf_.size() - at_; }
  [[noreturn]] void fail(std::string_view name, const std::string& what) const {
    throw StateError(source_ + ": field '" + std::string(name) + "' " + what);
  }
  std::uint64_t header(std::string_view name, std::uint32_t size) {
    std::uint16_t len = 0;
    take(&len, sizeof len, name);
    if (len > remaining()) fail(name, "is missing (the file ends)");
    const std::string_view found(buf_.data() + at_, len);
    if (found != name) fail(name, "expected, found '" + std::string(found) + "' (another layout)");
    at_ += len;
    std::uint32_t s = 0;
    std::uint64_t count = 0;
    take(&s, sizeof s, name);
    take(&count, sizeof count, name);
    if (s != size)
      fail(name, "has " + std::to_string(s) + "-byte values, expected " + std::to_string(size) + " (another layout)");
    return count;
  }
  void take(void* p, std::size_t n, std::string_view name) {
    if (n > remaining()) fail(name, "is cut short (the file ends)");
    if (n > 0) std::memcpy(p, buf_.data() + at_, n);
    at_ += n;
  }

  std::string buf_;
  std::string source_;
  std::size_t at_ = 0;
};

}  // namespace sedonset
