// The kd-tree of layer 3 (core/kdtree.h) against brute force.
#include "core/kdtree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/random.h"

using namespace grasp;

TEST(KdTree, MatchesBruteForce) {
  Rng rng(4);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 2000; ++i) pts.emplace_back(float(rng.uniform()), float(rng.uniform()), float(rng.uniform() * 0.1));
  const KdTree3 tree(pts);
  for (int q = 0; q < 300; ++q) {
    const Eigen::Vector3f p(float(rng.uniform() * 1.2 - 0.1), float(rng.uniform()), float(rng.uniform()));
    int64_t best = -1;
    float bd = INFINITY;
    for (size_t i = 0; i < pts.size(); ++i)
      if ((pts[i] - p).squaredNorm() < bd) bd = (pts[i] - p).squaredNorm(), best = int64_t(i);
    float d2;
    EXPECT_EQ(tree.nearest(p, &d2), best);
    EXPECT_FLOAT_EQ(d2, bd);
  }
  EXPECT_EQ(KdTree3().nearest(Eigen::Vector3f::Zero()), -1);
}

TEST(KdTree, PointsWhoseDistancesOverflowStillHaveANearest) {
  // 1e20 m away every squared distance is +inf in float: the tree still answers with an index
  // (the lowest of the ties), never -1.
  const KdTree3 t({Eigen::Vector3f(1e20f, 0, 0), Eigen::Vector3f(-1e20f, 0, 0), Eigen::Vector3f(0, 1e20f, 0)});
  float d2 = 0;
  EXPECT_EQ(t.nearest(Eigen::Vector3f::Zero(), &d2), 0);
  EXPECT_TRUE(std::isinf(d2));
  uint32_t index[3];
  float dist2[3];
  EXPECT_EQ(t.nearest_k(Eigen::Vector3f::Zero(), 3, index, dist2), 3u);
  EXPECT_EQ(KdTree3().nearest(Eigen::Vector3f::Zero()), -1);
}

TEST(KdTree, KNearestMatchesASortOfAllDistances) {
  Rng rng(9);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 500; ++i) pts.emplace_back(float(rng.uniform()), float(rng.uniform()), float(rng.uniform()));
  pts.push_back(pts[17]);  // a tie: the lower index comes first
  const KdTree3 tree(pts);
  uint32_t index[64];
  float d2[64];
  for (int q = 0; q < 100; ++q) {
    const Eigen::Vector3f p = q == 0 ? pts[17] : Eigen::Vector3f(float(rng.uniform()), float(rng.uniform()), float(rng.uniform()));
    std::vector<std::pair<float, uint32_t>> all;
    for (uint32_t i = 0; i < pts.size(); ++i) all.push_back({(pts[i] - p).squaredNorm(), i});
    std::sort(all.begin(), all.end());
    for (size_t k : {size_t(1), size_t(7), size_t(64)}) {
      ASSERT_EQ(tree.nearest_k(p, k, index, d2), k);
      for (size_t j = 0; j < k; ++j) {
        EXPECT_EQ(index[j], all[j].second) << "query " << q << " k " << k << " rank " << j;
        EXPECT_FLOAT_EQ(d2[j], all[j].first);
      }
    }
  }
  EXPECT_EQ(tree.nearest_k(pts[17], 64, index, d2), 64u);
  EXPECT_EQ(index[0], 17u);
  EXPECT_EQ(index[1], 500u);
  EXPECT_EQ(tree.nearest_k(pts[0], 0, index, d2), 0u);
  EXPECT_EQ(KdTree3().nearest_k(Eigen::Vector3f::Zero(), 5, index, d2), 0u);
  const KdTree3 three({Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(3, 0, 0)});
  ASSERT_EQ(three.nearest_k(Eigen::Vector3f(2.9f, 0, 0), 10, index, d2), 3u);  // fewer than k
  EXPECT_EQ(index[0], 2u);
  EXPECT_EQ(index[1], 1u);
  EXPECT_EQ(index[2], 0u);
}

// The surface of an axis-aligned box (sx × sy × sz, on z = 0, centred on x = y = 0) seen from
// +x: its front face and top, as one view would measure them, every 5 mm.
