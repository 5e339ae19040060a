// Per-contact state (the Cundall–Strack tangential displacement) kept parallel
// to the contact list and carried across list rebuilds and grain re-ordering.
//
// A physical contact is named by its two stable grain ids and its image shift corrected
// by the grains' image flags: with continuous positions X = x + img·L, a list pair
// (i, j, k) has r = X_i − X_j − (k + img_i − img_j) L, so K = k + img_i − img_j (oriented
// from the lower id to the higher) does not change when either grain is wrapped.
#pragma once

#include <algorithm>
#include <cstdint>
#include <tuple>
#include <vector>

#include "core/grains.hpp"
#include "core/neighbor_list.hpp"

namespace sedonset {

template <int D, class T>
class ContactHistory {
 public:
  /// One value per contact-list pair, in list order.
  std::vector<T>& values() { return values_; }
  const std::vector<T>& values() const { return values_; }

  /// Sizes the values for a freshly built list, all default (no contact has history yet).
  void reset(const NeighborLists<D>& nl) { values_.assign(nl.contact().pairs(), T{}); }

  /// Call before NeighborLists::build (and before re-ordering grains): remembers every
  /// pair's value under its physical key.
  void capture(const NeighborLists<D>& nl, const Grains<D>& g) {
    saved_.clear();
    const PairList& list = nl.contact();
    for (std::size_t i = 0; i + 1 < list.start.size(); ++i)
      for (std::uint32_t q = list.start[i]; q < list.start[i + 1]; ++q)
        saved_.push_back({key(g, static_cast<std::uint32_t>(i), list.j[q], list.image[q]), values_[q]});
    std::sort(saved_.begin(), saved_.end(), [](const Saved& a, const Saved& b) { return a.key < b.key; });
  }

  /// Call after the rebuild: pairs that existed before get their value back, new pairs T{}.
  void restore(const NeighborLists<D>& nl, const Grains<D>& g) {
    const PairList& list = nl.contact();
    values_.assign(list.pairs(), T{});
    for (std::size_t i = 0; i + 1 < list.start.size(); ++i)
      for (std::uint32_t q = list.start[i]; q < list.start[i + 1]; ++q) {
        const Key k = key(g, static_cast<std::uint32_t>(i), list.j[q], list.image[q]);
        auto it =
            std::lower_bound(saved_.begin(), saved_.end(), k, [](const Saved& s, const Key& x) { return s.key < x; });
        if (it != saved_.end() && it->key == k) values_[q] = it->value;
      }
  }

 private:
  struct Key {
    std::uint64_t ids;
    std::int32_t kx, ky;
    friend bool operator<(const Key& a, const Key& b) {
      return std::tie(a.ids, a.kx, a.ky) < std::tie(b.ids, b.kx, b.ky);
    }
    friend bool operator==(const Key& a, const Key& b) { return a.ids == b.ids && a.kx == b.kx && a.ky == b.ky; }
  };
  struct Saved {
    Key key;
    T value;
  };

  static Key key(const Grains<D>& g, std::uint32_t i, std::uint32_t j, std::uint8_t code) {
    std::int32_t kx = NeighborLists<D>::image_x(code) + g.image[i][0] - g.image[j][0];
    std::int32_t ky = D == 3 ? NeighborLists<D>::image_y(code) + g.image[i][1] - g.image[j][1] : 0;
    std::uint64_t lo = g.id[i], hi = g.id[j];
    if (lo > hi) {  // orient from the lower id: r_ji = −r_ij
      std::swap(lo, hi);
      kx = -kx;
      ky = -ky;
    } else if (lo == hi && (kx < 0 || (kx == 0 && ky < 0))) {  // a grain and its own image: ±K alike
      kx = -kx;
      ky = -ky;
    }
    return {(lo << 32) | hi, kx, ky};
  }

  std::vector<T> values_;
  std::vector<Saved> saved_;
};

}  // namespace sedonset
