#include "io/checkpoint.hpp"

#include <cstring>
#include <string_view>

#include "core/state_hash.hpp"
#include "io/files.hpp"

namespace sedonset {

namespace {
constexpr std::string_view kMagic = "SEDONSET CHECKPOINT\n";
constexpr std::uint32_t kByteOrder = 0x01020304;
constexpr std::size_t kHeader = kMagic.size() + 4 + 4 + 8 + 8;

template <class T>
void put(std::string& s, const T& v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
T get(const std::string& s, std::size_t at) {
  T v;
  std::memcpy(&v, s.data() + at, sizeof v);
  return v;
}
}  // namespace

void write_checkpoint(const std::filesystem::path& file, const StateWriter& w) {
  const std::string& payload = w.bytes();
  std::string out;
  out.reserve(kHeader + payload.size());
  out.append(kMagic);
  put(out, kCheckpointVersion);
  put(out, kByteOrder);
  put(out, static_cast<std::uint64_t>(payload.size()));
  put(out, fnv1a(payload));
  out.append(payload);
  write_file_atomic(file, out);
}

StateReader parse_checkpoint(const std::string& bytes, const std::string& name) {
  if (bytes.size() < kMagic.size() || std::string_view(bytes).substr(0, kMagic.size()) != kMagic)
    throw StateError(name + ": not a sedonset checkpoint");
  if (bytes.size() < kHeader) throw StateError(name + ": truncated (the header is incomplete)");
  std::size_t at = kMagic.size();
  const auto version = get<std::uint32_t>(bytes, at);
  const auto order = get<std::uint32_t>(bytes, at + 4);
  const auto size = get<std::uint64_t>(bytes, at + 8);
  const auto sum = get<std::uint64_t>(bytes, at + 16);
  if (order != kByteOrder) throw StateError(name + ": written on a machine of another byte order");
  if (version != kCheckpointVersion)
    throw StateError(name + ": checkpoint format version " + std::to_string(version) +
                     ", this sedonset reads version " + std::to_string(kCheckpointVersion) +
                     "; rerun without --resume");
  const std::size_t have = bytes.size() - kHeader;
  if (size != have)
    throw StateError(name + ": " + (size > have ? "truncated" : "has extra bytes") + " (the header announces " +
                     std::to_string(size) + " bytes of state, the file holds " + std::to_string(have) + ")");
  std::string payload = bytes.substr(kHeader);
  if (fnv1a(payload) != sum) throw StateError(name + ": damaged (its checksum does not match its content)");
  return StateReader(std::move(payload), name);
}

StateReader read_checkpoint(const std::filesystem::path& file) {
  std::string bytes;
  try {
    bytes = read_file(file);
  } catch (const std::exception& e) {
    throw StateError(e.what());
  }
  return parse_checkpoint(bytes, file.string());
}

}  // namespace sedonset
