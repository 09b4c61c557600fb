#include "core/approach.h"

#include <cmath>
#include <string>

#include "core/error.h"

namespace grasp {

double wrap_angle_pi(double a) {
  double w = std::remainder(a, 2.0 * M_PI);  // [−π, π]
  if (w <= -M_PI) w += 2.0 * M_PI;
  return w;
}

Eigen::Matrix3d rotation_z(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Matrix3d r;
  r << c, -s, 0, s, c, 0, 0, 0, 1;
  return r;
}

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

ApproachResult ApproachTable::lookup(uint32_t class_id, double alpha_g,
                                     const Eigen::Vector3d& grasp_point,
                                     const Eigen::Vector3d& object_mean) const {
  if (!has_class(class_id))
    fail(Status::kNotTrained, "class " + std::to_string(class_id) + " has no demonstrations");
  // α_t: the smallest rotation onto a demonstrated view.
  const Group* best = nullptr;
  double alpha_t = 0;
  for (uint32_t g : class_groups_[class_id]) {
    const double t = wrap_angle_pi(groups_[g].alpha - alpha_g);
    if (!best || std::abs(t) < std::abs(alpha_t) - 1e-12) {
      best = &groups_[g];
      alpha_t = t;
    }
  }
  ApproachResult out;
  out.view_alpha = best->alpha;
  out.alpha_t = alpha_t;
  const Eigen::Vector3d rel = rotation_z(alpha_t) * (grasp_point - object_mean);
  out.projected_point = rel + object_mean;
  float d2 = 0;
  const int64_t k = best->tree.nearest(rel.cast<float>(), &d2);
  const ApproachRecord& r = records_[best->records[size_t(k)]];
  out.demonstration = r.demonstration;
  out.distance = std::sqrt(double(d2));
  out.rotation = rotation_z(-alpha_t) * r.rotation;
  out.demonstrated_position = object_mean + rotation_z(-alpha_t) * r.relative_position;
  return out;
}

}  // namespace grasp
