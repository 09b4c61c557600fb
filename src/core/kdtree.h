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

  // Index of the point nearest q (ties: the lower index), or -1 when empty. Squared distance
  // in *dist2 when non-null.
  int64_t nearest(const Eigen::Vector3f& q, float* dist2 = nullptr) const;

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

  std::vector<Eigen::Vector3f> points_;
  std::vector<Node> nodes_;
  int32_t root_ = -1;
};

}  // namespace grasp
