// A static 3-D kd-tree for nearest-neighbour queries over a few hundred to a few hundred
// thousand points: built once, queried without allocating, safe to query from many threads.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace grasp {

class KdTree3 {
 public:
  KdTree3() = default;
  // Builds over `points`; query results are indices into this array.
  explicit KdTree3(std::vector<Eigen::Vector3f> points);

  // Index of the point nearest q (ties: the lower index), or -1 when empty (never otherwise,
  // even when every squared distance overflows float). Squared distance in *dist2 when
  // non-null.
  int64_t nearest(const Eigen::Vector3f& q, float* dist2 = nullptr) const;

  // The min(k, size()) points nearest q, nearest first (ties: the lower index): their indices
  // in index[0..n), squared distances in dist2[0..n) (both caller-owned, k entries). Returns n.
  // Allocation-free.
  size_t nearest_k(const Eigen::Vector3f& q, size_t k, uint32_t* index, float* dist2) const;

  size_t size() const { return points_.size(); }
  const std::vector<Eigen::Vector3f>& points() const { return points_; }

 private:
  struct Node {
    uint32_t index;  // into points_
    int32_t left = -1, right = -1;
    uint8_t axis = 0;
  };
  int32_t build(uint32_t* begin, uint32_t* end, int depth);
  void search(int32_t node, const Eigen::Vector3f& q, int64_t* best, float* best_d2) const;
  struct Heap;  // the k best so far (nearest_k)
  void search_k(int32_t node, const Eigen::Vector3f& q, Heap& heap) const;

  std::vector<Eigen::Vector3f> points_;
  std::vector<Node> nodes_;
  int32_t root_ = -1;
};

}  // namespace grasp
