// The one list of per-grain arrays that every permutation goes through: a
// member added to Grains or to the engine's CarriedArrays but not to its for_each_array
// would be left behind by a re-sort and break the run silently. These tests fail then.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "core/engine.hpp"
#include "core/grains.hpp"

using namespace sedonset;

namespace {

template <class T>
std::size_t visited(T& arrays) {
  std::size_t n = 0;
  arrays.for_each_array([&](auto&) { ++n; });
  return n;
}

/// Each element of every array, as bytes: what a permutation must move.
template <class T>
std::vector<std::vector<std::string>> snapshot(T& arrays) {
  std::vector<std::vector<std::string>> out;
  arrays.for_each_array([&](auto& a) {
    std::vector<std::string> elems;
    for (const auto& e : a) elems.emplace_back(reinterpret_cast<const char*>(&e), sizeof e);
    out.push_back(std::move(elems));
  });
  return out;
}

}  // namespace

// All members are std::vector (all of one size): the struct's size counts them.
TEST(Grains, ForEachArrayVisitsEveryMember) {
  static_assert(sizeof(Grains<2>) == Grains<2>::kArrays * sizeof(std::vector<char>));
  static_assert(sizeof(Grains<3>) == Grains<3>::kArrays * sizeof(std::vector<char>));
  Grains<3> g3;
  Grains<2> g2;
  EXPECT_EQ(visited(g3), Grains<3>::kArrays);
  EXPECT_EQ(visited(g2), Grains<2>::kArrays);
}

TEST(Grains, CarriedArraysOfTheEngineAreAllVisited) {
  static_assert(sizeof(CarriedArrays<2>) == CarriedArrays<2>::kArrays * sizeof(std::vector<char>));
  static_assert(sizeof(CarriedArrays<3>) == CarriedArrays<3>::kArrays * sizeof(std::vector<char>));
  CarriedArrays<3> c3;
  CarriedArrays<2> c2;
  EXPECT_EQ(visited(c3), CarriedArrays<3>::kArrays);
  EXPECT_EQ(visited(c2), CarriedArrays<2>::kArrays);
}

// reorder moves element order[k] of every array to k, whatever the array holds.
TEST(Grains, ReorderPermutesEveryArray) {
  Grains<3> g;
  for (int k = 0; k < 5; ++k)
    g.add({{0.1 * k, 0.2 * k, 0.3 * k}}, 1.0 + 0.01 * k, k % 2 ? Species::kLarge : Species::kSmall);
  // Give every array distinct entries: byte pattern k + 1 in grain k.
  g.for_each_array([&](auto& a) {
    for (std::size_t k = 0; k < a.size(); ++k)
      std::memset(static_cast<void*>(&a[k]), static_cast<int>(k + 1), sizeof a[k]);
  });
  const auto before = snapshot(g);
  const std::vector<std::uint32_t> order = {3, 0, 4, 1, 2};
  g.reorder(order);
  const auto after = snapshot(g);
  ASSERT_EQ(after.size(), Grains<3>::kArrays);
  for (std::size_t a = 0; a < after.size(); ++a)
    for (std::size_t k = 0; k < order.size(); ++k) EXPECT_EQ(after[a][k], before[a][order[k]]) << "array " << a;
}

TEST(Grains, PermuteLeavesAnEmptyArrayEmpty) {
  std::vector<double> empty;
  permute(empty, {1, 0});
  EXPECT_TRUE(empty.empty());
  std::vector<double> a = {10, 20, 30};
  permute(a, {2, 0, 1});
  EXPECT_EQ(a, (std::vector<double>{30, 10, 20}));
}
