#include "core/approach.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace grasp {

ApproachTable::ApproachTable(std::vector<ApproachRecord> records, uint32_t classes, double tol)
    : records_(std::move(records)), class_groups_(classes) {
  for (uint32_t i = 0; i < records_.size(); ++i) {
    const ApproachRecord& r = records_[i];
    require(r.class_id < classes, "demonstration class out of range");
    long found = -1;
    for (uint32_t g : class_groups_[r.class_id])
      if (std::abs(wrap_angle_pi(groups_[g].alpha - r.alpha)) < tol) found = long(g);
    if (found < 0) {
      found = long(groups_.size());
      groups_.push_back(Group{r.class_id, r.alpha, {}, {}});
      class_groups_[r.class_id].push_back(uint32_t(found));
    }
    groups_[size_t(found)].records.push_back(i);
  }
  for (Group& g : groups_) {
    std::vector<Eigen::Vector3f> pts;
    pts.reserve(g.records.size());
    for (uint32_t r : g.records) pts.push_back(records_[r].relative_position.cast<float>());
    g.tree = KdTree3(std::move(pts));
  }
}

bool ApproachTable::has_class(uint32_t class_id) const {
  return class_id < class_groups_.size() && !class_groups_[class_id].empty();
}

const ApproachTable::Group& ApproachTable::view_group(const ApproachQuery& q, double* alpha_t) const {
  if (!has_class(q.class_id))
    fail(Status::kNotTrained, "class " + std::to_string(q.class_id) + " has no demonstrations");
  // α_t: the smallest rotation onto a demonstrated view.
  const Group* best = nullptr;
  *alpha_t = 0;
  for (uint32_t g : class_groups_[q.class_id]) {
    const double t = wrap_angle_pi(groups_[g].alpha - q.alpha_g);
    if (!best || std::abs(t) < std::abs(*alpha_t) - 1e-12) {
      best = &groups_[g];
      *alpha_t = t;
    }
  }
  return *best;
}

void ApproachTable::nearest(const ApproachQuery& q, size_t k, NearestDemonstrations& out) const {
  double alpha_t = 0;
  const Group& g = view_group(q, &alpha_t);
  out.view_alpha = g.alpha;
  out.alpha_t = alpha_t;
  const Eigen::Vector3d rel = rotation_z(alpha_t) * (q.grasp_point - q.object_mean);
  out.projected_point = rel + q.object_mean;
  const Eigen::Matrix3d back = rotation_z(-alpha_t);
  uint32_t index[NearestDemonstrations::kMax];
  float dist2[NearestDemonstrations::kMax];
  k = std::clamp<size_t>(k, 1, NearestDemonstrations::kMax);
  // The one nearest by the tree's own search when one is asked for (the paper's lookup).
  if (k == 1) {
    index[0] = uint32_t(g.tree.nearest(rel.cast<float>(), &dist2[0]));
    out.count = 1;
  } else {
    out.count = g.tree.nearest_k(rel.cast<float>(), k, index, dist2);  // >= 1: the group is not empty
  }
  for (size_t i = 0; i < out.count; ++i) {
    const ApproachRecord& r = records_[g.records[index[i]]];
    DemonstratedGrasp& d = out.grasp[i];
    d.demonstration = r.demonstration;
    d.distance = std::sqrt(double(dist2[i]));
    d.rotation = back * r.rotation;
    d.position = q.object_mean + back * r.relative_position;
  }
}

ApproachResult ApproachTable::lookup(const ApproachQuery& query) const {
  NearestDemonstrations nearest;
  this->nearest(query, 1, nearest);
  return approach_result(nearest, 0);
}

ApproachResult approach_result(const NearestDemonstrations& nearest, size_t i) {
  ApproachResult out;
  out.view_alpha = nearest.view_alpha;
  out.alpha_t = nearest.alpha_t;
  out.projected_point = nearest.projected_point;
  const DemonstratedGrasp& g = nearest.grasp[i];
  out.demonstration = g.demonstration;
  out.distance = g.distance;
  out.rotation = g.rotation;
  out.demonstrated_position = g.position;
  out.hand_position = g.position;
  return out;
}

}  // namespace grasp
