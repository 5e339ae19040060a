// The cell/Verlet lists against the O(N²) reference, across periodic boundaries,
// in boxes narrower than the cut-off, and after rebuilds.
#include <gtest/gtest.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "core/neighbor_list.hpp"
#include "core/rng.hpp"
#include "helpers.hpp"

using namespace sedonset;

namespace {

template <int D>
Grains<D> random_grains(std::size_t n, const Box<D>& box, double height, std::uint64_t seed) {
  Rng rng(seed);
  Grains<D> g;
  for (std::size_t i = 0; i < n; ++i) {
    Vec<D> x{};
    for (int k = 0; k < D - 1; ++k) x[k] = rng.uniform() * box.length[k];
    x[kZ<D>] = rng.uniform() * height;
    g.add(x, i % 2 ? 1.1 : 0.9, i % 2 ? Species::kLarge : Species::kSmall);
  }
  return g;
}

template <int D>
void expect_lists_match(double L, std::size_t n, std::uint64_t seed, double contact = 1.1, double probe = 2.2) {
  const Box<D> box = testkit::cube<D>(L);
  Grains<D> g = random_grains<D>(n, box, 6.0, seed);
  const double skin = 0.3;
  NeighborLists<D> nl(contact, probe, skin);
  nl.build(g, box);
  EXPECT_EQ(nl.keys(nl.contact()), (NeighborLists<D>::brute_force(g, box, contact + skin)));
  EXPECT_EQ(nl.keys(nl.probe()), (NeighborLists<D>::brute_force(g, box, probe + skin)));

  // Move every grain by less than skin/2 (many across the periodic edge): no rebuild is
  // due, and every pair now within the true cut-off must already be listed.
  Rng rng(seed + 1);
  for (auto& x : g.x)
    for (int k = 0; k < D; ++k) x[k] += (rng.uniform() - 0.5) * skin / std::sqrt(static_cast<double>(D)) * 0.99;
  EXPECT_FALSE(nl.needs_rebuild(g));
  // Positions are unwrapped between builds; the reference needs them wrapped.
  Grains<D> wrapped = g;
  for (auto& x : wrapped.x) box.wrap(x);
  const auto listed = nl.keys(nl.contact());
  for (const PairKey& k : NeighborLists<D>::brute_force(wrapped, box, contact)) {
    // The same pair may carry a different image once a grain crossed the edge: compare
    // by distance instead of by key.
    bool found = false;
    for (const PairKey& l : listed) {
      if (l.i != k.i || l.j != k.j) continue;
      Vec<D> s{};
      s[0] = l.kx * box.length[0];
      if constexpr (D == 3) s[1] = l.ky * box.length[1];
      if (norm(g.x[l.i] - (g.x[l.j] + s)) < contact) found = true;
    }
    EXPECT_TRUE(found) << "pair " << k.i << "-" << k.j << " missing before rebuild";
  }

  // A larger move forces a rebuild, after which the lists match the reference again.
  for (auto& x : g.x) x[0] += 0.7 * skin;
  EXPECT_TRUE(nl.needs_rebuild(g));
  nl.build(g, box);
  EXPECT_EQ(nl.keys(nl.contact()), (NeighborLists<D>::brute_force(g, box, contact + skin)));
  EXPECT_EQ(nl.keys(nl.probe()), (NeighborLists<D>::brute_force(g, box, probe + skin)));
  for (const auto& x : g.x)
    for (int k = 0; k < D - 1; ++k) {
      EXPECT_GE(x[k], 0.0);
      EXPECT_LT(x[k], box.length[k]);
    }
}

/// Both lists come from one pass over the candidates, each row in candidate order: the
/// shorter list's row is the longer one's pairs within its cut-off, in the same order
/// (whichever list is the shorter, and so whichever way the build fills them).
template <int D>
void expect_rows_nested(const Grains<D>& g, const NeighborLists<D>& nl, const PairList& inner, double cut,
                        const PairList& outer) {
  std::size_t kept = 0, dropped = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    std::vector<std::pair<std::uint32_t, std::uint8_t>> want, got;
    for (std::uint32_t q = outer.start[i]; q < outer.start[i + 1]; ++q) {
      const bool within = norm2((g.x[i] - nl.shift(outer.image[q])) - g.x[outer.j[q]]) < cut * cut;
      if (within) want.emplace_back(outer.j[q], outer.image[q]);
      kept += within, dropped += !within;
    }
    for (std::uint32_t q = inner.start[i]; q < inner.start[i + 1]; ++q) got.emplace_back(inner.j[q], inner.image[q]);
    ASSERT_EQ(got, want) << "row " << i;
  }
  EXPECT_GT(kept, g.size());     // rows with pairs,
  EXPECT_GT(dropped, g.size());  // and pairs of the longer list only
}

}  // namespace

TEST(NeighborLists, ContactCutWiderThanTheProbe) {
  // Asperity clusters can reach further than the probe list does.
  expect_lists_match<3>(8.0, 400, 5, 2.2, 1.1);
  expect_lists_match<2>(20.0, 120, 6, 2.2, 1.1);
}

TEST(NeighborLists, EachRowOfTheShorterListIsTheLongerRowFiltered) {
  const Box<3> box = testkit::cube<3>(6.0);
  for (const bool contact_shorter : {true, false}) {
    Grains<3> g = random_grains<3>(300, box, 6.0, 9);
    const double a = 1.1, b = 2.2, skin = 0.3;
    NeighborLists<3> nl(contact_shorter ? a : b, contact_shorter ? b : a, skin);
    nl.build(g, box);
    if (contact_shorter)
      expect_rows_nested(g, nl, nl.contact(), a + skin, nl.probe());
    else
      expect_rows_nested(g, nl, nl.probe(), a + skin, nl.contact());
  }
}

/// Without a probe list (probe cut-off 0: no fluid, a still one, or layer φ) the
/// candidates go to the contact list alone: it is still complete, and the probe list empty.
template <int D>
void expect_contact_list_alone(double L, std::size_t n, std::uint64_t seed) {
  const Box<D> box = testkit::cube<D>(L);
  Grains<D> g = random_grains<D>(n, box, 6.0, seed);
  NeighborLists<D> nl(1.1, 0.0, 0.3);
  nl.build(g, box);
  const auto want = NeighborLists<D>::brute_force(g, box, 1.4);
  EXPECT_GT(want.size(), n);  // a real test: most grains have partners
  EXPECT_EQ(nl.keys(nl.contact()), want);
  EXPECT_EQ(nl.probe().pairs(), 0u);
  EXPECT_EQ(nl.probe().start.back(), 0u);
}

TEST(NeighborLists, ContactListAloneWithoutAProbeList) {
  expect_contact_list_alone<3>(8.0, 400, 7);
  expect_contact_list_alone<2>(20.0, 120, 8);
  expect_contact_list_alone<3>(2.3, 30, 9);  // a box narrower than the cut-off: images
}

TEST(NeighborLists, Match2D) { expect_lists_match<2>(20.0, 120, 1); }
TEST(NeighborLists, Match3D) { expect_lists_match<3>(8.0, 400, 2); }
// Boxes narrower than the probe cut-off + skin (2.5): grains see several images of each
// other and of themselves.
TEST(NeighborLists, NarrowBox2D) { expect_lists_match<2>(2.2, 12, 3); }
TEST(NeighborLists, NarrowBox3D) { expect_lists_match<3>(2.3, 30, 4); }

TEST(NeighborLists, SelfImageOfALoneGrainInATinyBox) {
  // One grain in a 2D box of length 1.5: within cut 2.5 it meets its images at ±1.5
  // (stored once, positive shift) and not ±3.0.
  Box<2> box = testkit::cube<2>(1.5);
  Grains<2> g;
  g.add({0.7, 3.0}, 1.0, Species::kSmall);
  NeighborLists<2> nl(1.0, 2.2, 0.3);
  nl.build(g, box);
  const auto keys = nl.keys(nl.probe());
  ASSERT_EQ(keys.size(), 1u);
  EXPECT_EQ(keys[0].kx, 1);
}

TEST(NeighborLists, ImageFlagsCountCrossings) {
  Box<2> box = testkit::cube<2>(10.0);
  Grains<2> g;
  g.add({9.9, 1.0}, 1.0, Species::kSmall);
  NeighborLists<2> nl(1.0, 0.0, 0.3);
  nl.build(g, box);
  g.x[0][0] += 0.3;  // crosses x = L
  nl.build(g, box);
  EXPECT_NEAR(g.x[0][0], 0.2, 1e-12);
  EXPECT_EQ(g.image[0][0], 1);
}
