// The contact list's near rows (core/near_list.hpp): exactly the listed pairs within
// D_ij + margin, in row order, with slots of their own; valid until a grain has moved
// half the margin; a margin that follows the bed's speed.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/near_list.hpp"
#include "core/rng.hpp"
#include "helpers.hpp"

using namespace sedonset;

namespace {

/// A random bed of two sizes, dense enough that most grains have near and far partners.
Grains<3> near_rows_bed(const Box<3>& box, std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  Grains<3> g;
  for (std::size_t i = 0; i < n; ++i) {
    Vec<3> x{{rng.uniform() * box.length[0], rng.uniform() * box.length[1], rng.uniform() * 4.0}};
    g.add(x, i % 2 ? 1.2 : 0.9, i % 2 ? Species::kLarge : Species::kSmall);
  }
  return g;
}

struct NearRowsFixture {
  Box<3> box = testkit::cube<3>(6.0);
  Grains<3> g = near_rows_bed(box, 300, 5);
  NeighborLists<3> lists{1.2, 0.0, 0.3};
  std::vector<double> inv_dij, mass;
  NearRowsFixture() {
    lists.build(g, box);
    const PairList& l = lists.contact();
    for (std::size_t i = 0; i < g.size(); ++i)
      for (std::uint32_t q = l.start[i]; q < l.start[i + 1]; ++q) inv_dij.push_back(1.0 + q), mass.push_back(-1.0 - q);
  }
  double distance(std::size_t i, std::uint32_t j, std::uint8_t image) const {
    return norm(g.x[i] - (g.x[j] + lists.shift(image)));
  }
};

TEST(NearRows, AreTheListedPairsWithinTheMarginInRowOrder) {
  NearRowsFixture f;
  NearRows<3> near;
  const double margin = 0.05;
  std::vector<int> left_out(f.lists.contact().pairs(), 0);
  near.take(f.lists.contact(), f.lists, f.g, f.inv_dij, f.mass, margin, 0.3, 0, 0.0, 1,
            [&](std::uint32_t q) { ++left_out[q]; });
  ASSERT_FALSE(near.whole());
  EXPECT_DOUBLE_EQ(near.margin(), margin);  // the first take: the floor
  const PairList& l = f.lists.contact();
  const PairList& r = near.list();
  std::size_t kept = 0;
  for (std::size_t i = 0; i < f.g.size(); ++i) {
    std::uint32_t p = r.start[i];
    for (std::uint32_t q = l.start[i]; q < l.start[i + 1]; ++q) {
      const double dij = 0.5 * (f.g.diameter[i] + f.g.diameter[l.j[q]]);
      if (f.distance(i, l.j[q], l.image[q]) >= dij + margin) {
        EXPECT_EQ(left_out[q], 1) << "a pair left out is reported once";
        continue;
      }
      EXPECT_EQ(left_out[q], 0);
      // The next near pair of the row is this one, with this pair's constants.
      ASSERT_LT(p, r.start[i + 1]);
      EXPECT_EQ(r.j[p], l.j[q]);
      EXPECT_EQ(r.image[p], l.image[q]);
      EXPECT_EQ(near.q()[p], q);
      EXPECT_EQ(near.inv_dij()[p], f.inv_dij[q]);
      EXPECT_EQ(near.mass()[p], f.mass[q]);
      ++p, ++kept;
    }
    EXPECT_EQ(p, r.start[i + 1]) << "grain " << i << " has a near pair too many";
  }
  // Not vacuous: the rows leave out a good share of the list and keep the rest.
  EXPECT_GT(kept, 100u);
  EXPECT_LT(kept, l.pairs() * 3 / 4);
  // Their own slots: every near pair's mirror slot lies among its partner's.
  for (std::size_t i = 0; i < f.g.size(); ++i)
    for (std::uint32_t p = r.start[i]; p < r.start[i + 1]; ++p) {
      EXPECT_GE(r.mirror[p], r.row[r.j[p]]);
      EXPECT_LT(r.mirror[p], r.row[r.j[p] + 1]);
    }
  EXPECT_NE(r.stamp, l.stamp);
}

TEST(NearRows, HoldUntilAGrainHasMovedHalfTheMargin) {
  NearRowsFixture f;
  NearRows<3> near;
  const double margin = 0.04;
  const PairList& l = f.lists.contact();
  near.take(l, f.lists, f.g, f.inv_dij, f.mass, margin, 0.3, 0, 0.0, 1, [](std::uint32_t) {});
  auto moved2 = [&] {
    double m = 0.0;
    for (std::size_t i = 0; i < f.g.size(); ++i) m = std::max(m, near.moved2(f.g, i));
    return m;
  };
  EXPECT_TRUE(near.valid(l, f.g.size(), moved2()));
  f.g.x[7][0] += 0.499 * margin;
  EXPECT_NEAR(std::sqrt(moved2()), 0.499 * margin, 1e-12);
  EXPECT_TRUE(near.valid(l, f.g.size(), moved2()));
  f.g.x[7][0] += 0.002 * margin;
  EXPECT_FALSE(near.valid(l, f.g.size(), moved2()));
  // A rebuilt list (a new stamp) needs new rows, however little anything moved.
  f.g.x[7][0] -= 0.501 * margin;
  f.lists.build(f.g, f.box);
  EXPECT_FALSE(near.valid(f.lists.contact(), f.g.size(), 0.0));
}

TEST(NearRows, MarginFollowsTheFastestGrainsSpeed) {
  NearRowsFixture f;
  NearRows<3> near;
  const PairList& l = f.lists.contact();
  const double floor = 0.02, ceiling = 0.3;
  auto take = [&](long step, double moved) {
    near.take(l, f.lists, f.g, f.inv_dij, f.mass, floor, ceiling, step, moved * moved, 1, [](std::uint32_t) {});
  };
  take(0, 0.0);
  EXPECT_DOUBLE_EQ(near.margin(), floor);
  // The fastest grain moved 0.01 D in 100 steps: a margin that lasts 50 steps at that
  // speed, 2 · 10^-4 · 50 = 0.01, is below the floor.
  take(100, 0.01);
  EXPECT_DOUBLE_EQ(near.margin(), floor);
  // 0.05 D in 50 steps: 2 · 10^-3 · 50 = 0.1 D.
  take(150, 0.05);
  EXPECT_NEAR(near.margin(), 0.1, 1e-12);
  EXPECT_FALSE(near.whole());
  // 0.05 D in 5 steps would need 1 D: the ceiling, so the whole list, no rows copied.
  take(155, 0.05);
  EXPECT_DOUBLE_EQ(near.margin(), ceiling);
  EXPECT_TRUE(near.whole());
  EXPECT_TRUE(near.valid(l, f.g.size(), 1e9));  // whole rows hold for as long as the list
  EXPECT_EQ(near.takes(), 4);
  // A floor of 0: always the whole list.
  NearRows<3> all;
  all.take(l, f.lists, f.g, f.inv_dij, f.mass, 0.0, ceiling, 0, 0.0, 1, [](std::uint32_t) {});
  EXPECT_TRUE(all.whole());
}

TEST(NearRows, BoundTheMotionSinceTheListsBuild) {
  // The rebuild test's pass over x_build is skipped only when no grain can have moved
  // skin/2 since the build: the bound is |x − x_at| + max |x_at − x_build|.
  NearRowsFixture f;
  NearRows<3> near;
  const PairList& l = f.lists.contact();
  const double reach = 0.15, margin = 0.04;  // skin/2, and the rows' floor
  auto moved2 = [&] {
    double m = 0.0;
    for (std::size_t i = 0; i < f.g.size(); ++i) m = std::max(m, near.moved2(f.g, i));
    return m;
  };
  auto since_build = [&] {
    double m = 0.0;
    for (std::size_t i = 0; i < f.g.size(); ++i) m = std::max(m, norm(f.g.x[i] - f.lists.x_build()[i]));
    return m;
  };
  // Grain 3 drifts 0.1 before the take, so the take's offset is 0.1; no other grain moves.
  f.g.x[3][1] += 0.1;
  near.take(l, f.lists, f.g, f.inv_dij, f.mass, margin, 0.3, 0, 0.0, 1, [](std::uint32_t) {});
  ASSERT_FALSE(near.whole());
  EXPECT_TRUE(near.within_since_build(l, f.g.size(), moved2(), reach));
  // Grain 9 moves 0.049 after the take: 0.1 + 0.049 < 0.15 bounds everything.
  f.g.x[9][0] += 0.049;
  EXPECT_TRUE(near.within_since_build(l, f.g.size(), moved2(), reach));
  EXPECT_LT(since_build(), reach);
  // Grain 3 moves on by 0.049: |x − x_build| = 0.149, within; the bound says so too.
  f.g.x[3][1] += 0.049;
  EXPECT_TRUE(near.within_since_build(l, f.g.size(), moved2(), reach));
  // And by 0.002 more: 0.151 > skin/2, so the bound must not settle it (the exact pass
  // then finds the rebuild).
  f.g.x[3][1] += 0.002;
  EXPECT_GT(since_build(), reach);
  EXPECT_FALSE(near.within_since_build(l, f.g.size(), moved2(), reach));
  // The bound is not tight: grain 9 alone at 0.051 from its take (0.051 since the build)
  // fails it, as 0.1 + 0.051 > 0.15, and the exact pass decides.
  f.g.x[3][1] -= 0.051;
  f.g.x[9][0] += 0.002;
  EXPECT_LT(since_build(), reach);
  EXPECT_FALSE(near.within_since_build(l, f.g.size(), moved2(), reach));
  // Rows of another list filling, other grains, or the whole list never settle it.
  EXPECT_FALSE(near.within_since_build(l, f.g.size() + 1, 0.0, reach));
  f.lists.build(f.g, f.box);
  EXPECT_FALSE(near.within_since_build(f.lists.contact(), f.g.size(), 0.0, reach));
  NearRows<3> all;
  all.take(f.lists.contact(), f.lists, f.g, f.inv_dij, f.mass, 0.0, 0.3, 0, 0.0, 1, [](std::uint32_t) {});
  EXPECT_FALSE(all.within_since_build(f.lists.contact(), f.g.size(), 0.0, reach));
}

}  // namespace
