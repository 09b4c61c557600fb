#include "core/intervals.h"

#include <gtest/gtest.h>

using namespace grasp;

TEST(Intervals, WilsonMatchesItsPublishedValues) {
  // 27 of 30: 0.7438 .. 0.9654 (the score interval at z = 1.96).
  const Interval a = wilson_interval(27, 30);
  EXPECT_NEAR(a.lo, 0.74379, 1e-5);
  EXPECT_NEAR(a.hi, 0.96540, 1e-5);
  // All or none right: not empty, inside [0, 1]. 30 of 30: 0.8865 .. 1.
  const Interval all = wilson_interval(30, 30), none = wilson_interval(0, 30);
  EXPECT_NEAR(all.lo, 0.88649, 1e-5);
  EXPECT_DOUBLE_EQ(all.hi, 1.0);
  EXPECT_DOUBLE_EQ(none.lo, 0.0);
  EXPECT_NEAR(none.hi, 1 - all.lo, 1e-12);  // symmetric
  // More trials, narrower; no trials, no information.
  const Interval many = wilson_interval(270, 300);
  EXPECT_GT(many.lo, a.lo);
  EXPECT_LT(many.hi, a.hi);
  EXPECT_DOUBLE_EQ(wilson_interval(0, 0).lo, 0.0);
  EXPECT_DOUBLE_EQ(wilson_interval(0, 0).hi, 1.0);
}

TEST(Intervals, BootstrapOfAMean) {
  EXPECT_DOUBLE_EQ(bootstrap_mean_interval({2.5}).lo, 2.5);
  const Interval same = bootstrap_mean_interval({3, 3, 3, 3});
  EXPECT_DOUBLE_EQ(same.lo, 3.0);
  EXPECT_DOUBLE_EQ(same.hi, 3.0);
  const Interval b = bootstrap_mean_interval({1, 2, 3, 4, 5});
  EXPECT_LT(b.lo, 3.0);
  EXPECT_GT(b.hi, 3.0);
  EXPECT_GE(b.lo, 1.0);
  EXPECT_LE(b.hi, 5.0);
  // Near the normal approximation 3 ± 1.96 · sqrt(2 / 5) = 1.76 .. 4.24 (means of 5 draws move
  // in steps of 0.2: 1.8 .. 4.2), whatever the seed.
  for (uint64_t seed : {1u, 7u}) {
    const Interval s = bootstrap_mean_interval({1, 2, 3, 4, 5}, 10000, seed);
    EXPECT_NEAR(s.lo, 1.8, 0.2 + 1e-9) << seed;
    EXPECT_NEAR(s.hi, 4.2, 0.2 + 1e-9) << seed;
  }
}
