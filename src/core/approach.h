// Layer 3: the approach, from the nearest human demonstration (paper §III-D, Eq. 8–9).
//
// Demonstrations are grouped by (class, α of the view they were shown on) — the paper shows
// grasps at 12 views, 30° apart. Each keeps its tool position relative to the mean of the
// object cloud it was recorded against, and its rotation R_E. For a query of class M at
// estimated rotation α_g and grasp point p_g on an object with cloud mean p_m:
//   α_t = the smallest signed rotation taking α_g onto a demonstrated view α_d of M (α_d − α_g
//         wrapped into (−π, π]);
//   p_p = R_z(α_t)(p_g − p_m) + p_m            (Eq. 8: the grasp point, seen in that view);
//   the demonstration whose relative position is nearest p_p − p_m (kd-tree per group);
//   R_g = R_z(−α_t) · R_E                      (Eq. 9: its rotation, brought back).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/kdtree.h"

namespace grasp {

struct ApproachRecord {
  uint32_t class_id = 0;
  double alpha = 0;                     // view α, radians in [0, 2π)
  Eigen::Vector3d relative_position = Eigen::Vector3d::Zero();  // tool position − object mean
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();         // R_E
  uint32_t demonstration = 0;           // index in the training dataset
};

struct ApproachResult {
  double view_alpha = 0;   // α_d of the chosen demonstrated view
  double alpha_t = 0;      // radians, (−π, π]
  Eigen::Vector3d projected_point = Eigen::Vector3d::Zero();  // p_p
  uint32_t demonstration = 0;   // dataset index of the chosen demonstration
  double distance = 0;          // |demonstrated relative position − (p_p − p_m)|, metres
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // R_g
  // Where the demonstrated hand was, brought back the same way: p_m + R_z(−α_t)·(p_d − p_m,d).
  Eigen::Vector3d demonstrated_position = Eigen::Vector3d::Zero();
};

// Signed angle a wrapped into (−π, π].
double wrap_angle_pi(double a);

// R_z(θ).
Eigen::Matrix3d rotation_z(double theta);

class ApproachTable {
 public:
  ApproachTable() = default;
  // Groups the records; views whose α differ by less than `alpha_tolerance` are one view.
  ApproachTable(std::vector<ApproachRecord> records, uint32_t classes, double alpha_tolerance = 1e-6);

  // Throws Error(kNotTrained) when class_id has no demonstrations. Allocation-free.
  ApproachResult lookup(uint32_t class_id, double alpha_g, const Eigen::Vector3d& grasp_point,
                        const Eigen::Vector3d& object_mean) const;

  bool has_class(uint32_t class_id) const;
  const std::vector<ApproachRecord>& records() const { return records_; }

 private:
  struct Group {
    uint32_t class_id;
    double alpha;
    std::vector<uint32_t> records;  // into records_, in kd-tree point order
    KdTree3 tree;
  };
  std::vector<ApproachRecord> records_;
  std::vector<Group> groups_;
  std::vector<std::vector<uint32_t>> class_groups_;  // group indices per class
};

}  // namespace grasp
