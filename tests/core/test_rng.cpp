#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.hpp"

using sedonset::Rng;

TEST(Rng, SameSeedSameStreamDifferentSeedDifferent) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next();
    EXPECT_EQ(x, b.next());
    EXPECT_NE(x, c.next());
  }
}

TEST(Rng, MomentsOfUniformAndNormal) {
  Rng r(7);
  const int n = 200000;
  double su = 0, sn = 0, sn2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    const double z = r.normal();
    sn += z;
    sn2 += z * z;
  }
  // 5σ bounds: σ(mean of uniform) = sqrt(1/12/n), σ(mean of normal) = 1/sqrt(n),
  // σ(variance estimate) ≈ sqrt(2/n).
  EXPECT_NEAR(su / n, 0.5, 5 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(sn / n, 0.0, 5 / std::sqrt(n));
  EXPECT_NEAR(sn2 / n, 1.0, 5 * std::sqrt(2.0 / n));
}

TEST(Rng, BelowIsInRangeAndCoversIt) {
  Rng r(3);
  int seen[7] = {};
  for (int i = 0; i < 7000; ++i) {
    const auto k = r.below(7);
    ASSERT_LT(k, 7u);
    ++seen[k];
  }
  for (int k = 0; k < 7; ++k) EXPECT_GT(seen[k], 800);  // expected 1000, σ ≈ 29
}

TEST(Rng, DerivedSeedsAreDistinct) {
  EXPECT_NE(Rng::derive(1, 0), Rng::derive(1, 1));
  EXPECT_NE(Rng::derive(1, 0), Rng::derive(2, 0));
  EXPECT_EQ(Rng::derive(5, 3), Rng::derive(5, 3));
}
