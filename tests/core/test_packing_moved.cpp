// local_packing_moved (fluid.phi_skip_scope = "grain"): the probe pass over the pairs of
// moved grains only, every other pair's terms kept, by the scalar and the vector kernel.
// Two exact properties: with every grain flagged it is local_packing bit for bit, and
// when only the flagged grains have moved (the others exactly still) it again gives the
// bits of a full pass of the new positions, refreshing exactly the flagged grains and
// their probe-list partners.
#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "core/packing.hpp"
#include "core/rng.hpp"
#include "helpers.hpp"

using namespace sedonset;

namespace {

using testkit::kDl;

/// A dense polydisperse bed in a small periodic box (grains meet their own images), some
/// grains within a probe radius of the floor.
template <int D>
Grains<D> bed(Rng& rng, int n, double side) {
  Grains<D> g;
  for (int k = 0; k < n; ++k) {
    const double d = rng.uniform() < 0.5 ? 1.0 : 1.2;
    Vec<D> x{};
    for (int a = 0; a < D - 1; ++a) x[a] = side * rng.uniform();
    x[kZ<D>] = 0.3 + 6.0 * rng.uniform();
    g.add(x, d, d > 1.1 ? Species::kLarge : Species::kSmall);
  }
  return g;
}

template <int D>
std::size_t differing(const Grains<D>& a, const Grains<D>& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += (a.phi[i] != b.phi[i]) + (a.lift[i] != b.lift[i]);
  return n;
}

template <int D>
void check_bed() {
  // The vector kernel serves local and others, with and without lift; it must give the bits too.
  for (const PhiKernel kernel : {PhiKernel::kScalar, PhiKernel::kVector})
    for (const bool lift : {false, true})
      for (const PhiMode mode : {PhiMode::kLocal, PhiMode::kOthers, PhiMode::kCentres}) {
        SCOPED_TRACE(testing::Message() << D << "D, lift " << lift << ", mode " << static_cast<int>(mode)
                                        << (kernel == PhiKernel::kVector ? ", vector" : ", scalar"));
        Rng rng(7);
        const double side = D == 3 ? 3.0 : 12.0;
        Grains<D> g = bed<D>(rng, D == 3 ? 60 : 45, side);
        const Box<D> box = testkit::cube<D>(side);
        NeighborLists<D> nl(kDl, probe_reach(kDl, lift), 0.3);
        nl.build(g, box);
        // 1. Every grain flagged: the full pass's bits.
        Grains<D> full = g, moved = g;
        PackingScratch sf, sm;
        local_packing(full, nl, kDl, lift, sf, 1, mode, PhiKernel::kScalar);
        local_packing_moved(moved, nl, kDl, lift, sm, nullptr, 1, mode, kernel);
        EXPECT_EQ(differing(full, moved), 0u);
        // Not vacuous: the bed spans loose and dense probes, and lift is not zero.
        const auto [lo, hi] = std::minmax_element(full.phi.begin(), full.phi.end());
        EXPECT_LT(*lo, 0.9);
        EXPECT_GT(*hi, 0.3);
        // 2. Three grains moved by the same 0.22 D (less than the skin, and not relative to
        // one another: the lists stay valid), the others exactly still: the kept terms are exact, so a partial pass
        // must give a full pass's bits of the new positions.
        std::vector<unsigned char> flag(g.size(), 0);
        for (const std::size_t i : {std::size_t{3}, std::size_t{11}, g.size() - 2}) {
          flag[i] = 1;
          moved.x[i][0] += 0.2;
          moved.x[i][kZ<D>] -= 0.1;
        }
        Grains<D> fresh = moved;
        PackingScratch sr;
        local_packing(fresh, nl, kDl, lift, sr, 1, mode, PhiKernel::kScalar);
        ASSERT_GT(differing(fresh, full), 0u) << "the moves must change some φ";
        local_packing_moved(moved, nl, kDl, lift, sm, flag.data(), 1, mode, kernel);
        EXPECT_EQ(differing(moved, fresh), 0u);
        // Exactly the flagged grains and their probe-list partners were refreshed.
        std::set<std::size_t> want;
        const PairList& list = nl.probe();
        for (std::size_t i = 0; i < g.size(); ++i)
          for (std::uint32_t q = list.start[i]; q < list.start[i + 1]; ++q)
            if (flag[i] || flag[list.j[q]]) want.insert(i), want.insert(list.j[q]);
        std::set<std::size_t> got;
        for (std::size_t i = 0; i < g.size(); ++i)
          if (sm.refreshed[i]) got.insert(i);
        EXPECT_EQ(got, want);
        EXPECT_LT(got.size(), g.size()) << "the test bed must have grains out of the moved grains' reach";
      }
}

}  // namespace

TEST(PackingMoved, EqualsTheFullPassBitForBit3D) { check_bed<3>(); }
TEST(PackingMoved, EqualsTheFullPassBitForBit2D) { check_bed<2>(); }
