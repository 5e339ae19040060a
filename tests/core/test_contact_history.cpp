// Contact history follows the physical contact across list rebuilds, periodic wraps and
// grain re-ordering (the groundwork Cundall–Strack friction needs).
#include <gtest/gtest.h>

#include <numeric>

#include "core/contact_history.hpp"
#include "core/rng.hpp"
#include "helpers.hpp"

using namespace sedonset;

namespace {

/// Continuous separation X_lo − X_hi of a listed pair, oriented from the lower id.
template <int D>
Vec<D> separation(const NeighborLists<D>& nl, const Grains<D>& g, std::uint32_t i, std::uint32_t j, std::uint8_t code) {
  Vec<D> r = g.x[i] - (g.x[j] + nl.shift(code));
  return g.id[i] < g.id[j] ? r : -r;
}

template <int D>
void carried_across(double L, std::size_t n) {
  const Box<D> box = testkit::cube<D>(L);
  Rng rng(17);
  Grains<D> g;
  for (std::size_t k = 0; k < n; ++k) {
    Vec<D> x{};
    for (int a = 0; a < D - 1; ++a) x[a] = rng.uniform() * L;
    x[kZ<D>] = 1.0 + rng.uniform() * 3.0;
    g.add(x, 1.0, Species::kSmall);
  }
  NeighborLists<D> nl(1.0, 0.0, 0.4);
  nl.build(g, box);
  ContactHistory<D, Vec<D>> h;
  h.reset(nl);
  // Give every pair its own separation as "history": after the rebuild a correctly
  // carried value still equals the pair's separation up to how far the grains moved.
  const PairList& l0 = nl.contact();
  for (std::size_t i = 0; i < g.size(); ++i)
    for (std::uint32_t q = l0.start[i]; q < l0.start[i + 1]; ++q)
      h.values()[q] = separation(nl, g, static_cast<std::uint32_t>(i), l0.j[q], l0.image[q]);
  const std::size_t before = l0.pairs();

  // Move everything by up to 0.1 (many across the periodic edge), re-order the grains,
  // and rebuild.
  for (auto& x : g.x)
    for (int a = 0; a < D; ++a) x[a] += 0.1 * (2 * rng.uniform() - 1) + (a == 0 ? 0.35 : 0.0);
  h.capture(nl, g);
  std::vector<std::uint32_t> order(g.size());
  std::iota(order.begin(), order.end(), 0u);
  for (std::size_t k = order.size(); k > 1; --k) std::swap(order[k - 1], order[rng.below(k)]);
  g.reorder(order);
  nl.build(g, box);
  h.restore(nl, g);

  const PairList& l1 = nl.contact();
  std::size_t carried = 0;
  for (std::size_t i = 0; i < g.size(); ++i)
    for (std::uint32_t q = l1.start[i]; q < l1.start[i + 1]; ++q) {
      const Vec<D> now = separation(nl, g, static_cast<std::uint32_t>(i), l1.j[q], l1.image[q]);
      const Vec<D>& old = h.values()[q];
      if (norm(old) == 0.0) continue;  // a new pair
      ++carried;
      // Each grain moved ≤ 0.1·√D relative to the common drift: the separation ≤ 0.35.
      EXPECT_LT(norm(now - old), 0.35) << "history landed on another pair or image";
    }
  EXPECT_GT(carried, before / 2);  // most contacts survive a small move
}

}  // namespace

TEST(ContactHistory, CarriedAcrossRebuildWrapAndReorder3D) { carried_across<3>(5.0, 120); }
TEST(ContactHistory, CarriedAcrossRebuildWrapAndReorder2D) { carried_across<2>(9.0, 40); }
// In a box narrower than the cut-off a grain meets several images of another one: the
// history must stay with the right image.
TEST(ContactHistory, KeepsImagesApartInANarrowBox) { carried_across<2>(1.8, 6); }
