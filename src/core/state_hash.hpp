// A fingerprint of a bed's dynamic state: FNV-1a (64 bit) over the bytes of each grain's
// position, periodic image, velocity, spin and orientation, grain by grain in id order
// (so it does not depend on the memory order that re-sorting leaves). Two runs end in
// bit-identical states exactly when their hashes agree, up to a 2^-64 collision chance.
// summary.json carries it as "state_hash"; tests/physics/test_reference.cpp stores it.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/grains.hpp"

namespace sedonset {

/// FNV-1a, 64 bit (Fowler–Noll–Vo): continues `h` over `n` bytes.
inline std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h = 0xcbf29ce484222325ULL) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t k = 0; k < n; ++k) {
    h ^= p[k];
    h *= 0x100000001b3ULL;
  }
  return h;
}

inline std::uint64_t fnv1a(std::string_view s, std::uint64_t h = 0xcbf29ce484222325ULL) {
  return fnv1a(s.data(), s.size(), h);
}

template <int D>
std::uint64_t state_hash(const Grains<D>& g) {
  std::vector<std::size_t> slot(g.size());
  for (std::size_t k = 0; k < g.size(); ++k) slot[g.id[k]] = k;
  const int dim = D;
  std::uint64_t h = fnv1a(&dim, sizeof dim);
  for (std::size_t k : slot) {
    h = fnv1a(&g.x[k], sizeof g.x[k], h);
    h = fnv1a(&g.image[k], sizeof g.image[k], h);
    h = fnv1a(&g.v[k], sizeof g.v[k], h);
    h = fnv1a(&g.omega[k], sizeof g.omega[k], h);
    h = fnv1a(&g.orientation[k], sizeof g.orientation[k], h);
  }
  return h;
}

/// 16 lower-case hex digits.
inline std::string hex64(std::uint64_t h) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s(16, '0');
  for (int k = 15; k >= 0; --k, h >>= 4) s[static_cast<std::size_t>(k)] = kDigits[h & 0xf];
  return s;
}

}  // namespace sedonset
