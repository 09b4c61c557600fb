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
//
// The fit check (core/hand_fit.h, not in the paper) chooses among the nearest demonstrations
// the one the hand fits around; its fields of the result are here.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/angles.h"
#include "core/kdtree.h"

namespace grasp {

struct ApproachRecord {
  uint32_t class_id = 0;
  double alpha = 0;                     // view α, radians in [0, 2π)
  Eigen::Vector3d relative_position = Eigen::Vector3d::Zero();  // tool position − object mean
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();         // R_E
  uint32_t demonstration = 0;           // index in the training dataset
};

// A query of layer 3 (working frame): the class, its estimated rotation α_g (radians), the
// grasp point p_g and the object cloud's mean p_m (metres).
struct ApproachQuery {
  uint32_t class_id = 0;
  double alpha_g = 0;
  Eigen::Vector3d grasp_point = Eigen::Vector3d::Zero();
  Eigen::Vector3d object_mean = Eigen::Vector3d::Zero();
};

// One demonstration brought back to the query: R_z(−α_t) R_E and p_m + R_z(−α_t)(p_d − p_m,d).
struct DemonstratedGrasp {
  uint32_t demonstration = 0;  // dataset index
  double distance = 0;         // |its relative position − (p_p − p_m)|, metres
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

// The demonstrations of the chosen view nearest p_p, nearest first.
struct NearestDemonstrations {
  static constexpr size_t kMax = 64;  // the most asked for (HandFit::kMaxFitCandidates)
  double view_alpha = 0;  // α_d of the chosen demonstrated view
  double alpha_t = 0;     // radians, (−π, π]
  Eigen::Vector3d projected_point = Eigen::Vector3d::Zero();  // p_p
  size_t count = 0;
  DemonstratedGrasp grasp[kMax];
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
  // The fit check (HandFit): candidates examined (0 when off), whether the returned one fits,
  // and the observed width between its plates (metres; 0 when off or nothing is between them).
  uint32_t fit_tried = 0;
  bool fits = false;
  double fit_width = 0;
  // How far beyond where the palm meets them the observed points over the palm face reach
  // along the approach (metres; 0 when off): what is seen of the object's depth in the hand.
  double fit_depth = 0;
  // Where the hand goes: demonstrated_position moved fit_shift metres along the closing axis
  // (R_g's y; 0 unless the check fitted the hand by shifting it, see above).
  double fit_shift = 0;
  // Radians about the vertical through the object's mean by which the returned
  // demonstration was turned (rotation and demonstrated_position include it); 0 unless the
  // check found a fit only for a turned one.
  double fit_yaw = 0;
  Eigen::Vector3d hand_position = Eigen::Vector3d::Zero();
};

class ApproachTable {
 public:
  ApproachTable() = default;
  // Groups the records; views whose α differ by less than `alpha_tolerance` are one view.
  ApproachTable(std::vector<ApproachRecord> records, uint32_t classes, double alpha_tolerance = 1e-6);

  // The `k` demonstrations (1..NearestDemonstrations::kMax) of the view nearest the query's
  // rotation nearest p_p (Eq. 8), brought back (Eq. 9), nearest first; fewer when the view
  // has fewer. Throws Error(kNotTrained) when class_id has no demonstrations. Allocation-free.
  void nearest(const ApproachQuery& query, size_t k, NearestDemonstrations& out) const;

  // The paper's layer 3: the nearest demonstration (the fit check's fields zero).
  ApproachResult lookup(const ApproachQuery& query) const;

  bool has_class(uint32_t class_id) const;
  const std::vector<ApproachRecord>& records() const { return records_; }

 private:
  struct Group {
    uint32_t class_id;
    double alpha;
    std::vector<uint32_t> records;  // into records_, in kd-tree point order
    KdTree3 tree;
  };
  const Group& view_group(const ApproachQuery& query, double* alpha_t) const;
  std::vector<ApproachRecord> records_;
  std::vector<Group> groups_;
  std::vector<std::vector<uint32_t>> class_groups_;  // group indices per class
};

// The result for one of `nearest`'s demonstrations (the fit check's fields zero).
ApproachResult approach_result(const NearestDemonstrations& nearest, size_t i);

}  // namespace grasp
