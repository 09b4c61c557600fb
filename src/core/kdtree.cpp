#include "core/kdtree.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace grasp {

KdTree3::KdTree3(std::vector<Eigen::Vector3f> points) : points_(std::move(points)) {
  std::vector<uint32_t> order(points_.size());
  std::iota(order.begin(), order.end(), 0u);
  nodes_.reserve(points_.size());
  root_ = build(order.data(), order.data() + order.size(), 0);
}

int32_t KdTree3::build(uint32_t* begin, uint32_t* end, int depth) {
  if (begin == end) return -1;
  // Split on the axis of largest spread for balanced cells whatever the point layout.
  Eigen::Vector3f lo = points_[*begin], hi = lo;
  for (uint32_t* it = begin; it != end; ++it) {
    lo = lo.cwiseMin(points_[*it]);
    hi = hi.cwiseMax(points_[*it]);
  }
  Eigen::Index axis;
  (hi - lo).maxCoeff(&axis);
  uint32_t* mid = begin + (end - begin) / 2;
  std::nth_element(begin, mid, end, [&](uint32_t a, uint32_t b) {
    const float pa = points_[a][axis], pb = points_[b][axis];
    return pa < pb || (pa == pb && a < b);
  });
  const int32_t id = int32_t(nodes_.size());
  nodes_.push_back(Node{*mid, -1, -1, uint8_t(axis)});
  const int32_t l = build(begin, mid, depth + 1);
  const int32_t r = build(mid + 1, end, depth + 1);
  nodes_[size_t(id)].left = l;
  nodes_[size_t(id)].right = r;
  return id;
}

void KdTree3::search(int32_t node, const Eigen::Vector3f& q, int64_t* best, float* best_d2) const {
  if (node < 0) return;
  const Node& n = nodes_[size_t(node)];
  const Eigen::Vector3f& p = points_[n.index];
  const float d2 = (p - q).squaredNorm();
  // The first point visited is the best so far even when its distance overflows to infinity
  // (points ~1e20 m apart): a non-empty tree always answers.
  if (*best < 0 || d2 < *best_d2 || (d2 == *best_d2 && int64_t(n.index) < *best)) {
    *best_d2 = d2;
    *best = n.index;
  }
  const float delta = q[n.axis] - p[n.axis];
  search(delta < 0 ? n.left : n.right, q, best, best_d2);  // the side holding q first
  if (delta * delta <= *best_d2) search(delta < 0 ? n.right : n.left, q, best, best_d2);
}

int64_t KdTree3::nearest(const Eigen::Vector3f& q, float* dist2) const {
  int64_t best = -1;
  float best_d2 = INFINITY;
  search(root_, q, &best, &best_d2);
  if (dist2) *dist2 = best_d2;
  return best;
}

// The k best as a sorted array (k is small: insertion keeps it ordered nearest first).
struct KdTree3::Heap {
  uint32_t* index;
  float* dist2;
  size_t k, n = 0;
  float worst() const { return n < k ? INFINITY : dist2[n - 1]; }
  void offer(uint32_t i, float d2) {
    const auto before = [&](size_t j) { return d2 < dist2[j] || (d2 == dist2[j] && i < index[j]); };
    if (n == k && !before(n - 1)) return;
    size_t j = n < k ? n++ : n - 1;
    for (; j > 0 && before(j - 1); --j) {
      index[j] = index[j - 1];
      dist2[j] = dist2[j - 1];
    }
    index[j] = i;
    dist2[j] = d2;
  }
};

void KdTree3::search_k(int32_t node, const Eigen::Vector3f& q, Heap& heap) const {
  if (node < 0) return;
  const Node& n = nodes_[size_t(node)];
  const Eigen::Vector3f& p = points_[n.index];
  heap.offer(n.index, (p - q).squaredNorm());
  const float delta = q[n.axis] - p[n.axis];
  search_k(delta < 0 ? n.left : n.right, q, heap);
  if (delta * delta <= heap.worst()) search_k(delta < 0 ? n.right : n.left, q, heap);
}

size_t KdTree3::nearest_k(const Eigen::Vector3f& q, size_t k, uint32_t* index, float* dist2) const {
  if (k == 0) return 0;
  Heap heap{index, dist2, k};
  search_k(root_, q, heap);
  return heap.n;
}

}  // namespace grasp
