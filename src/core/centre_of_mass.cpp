#include "core/centre_of_mass.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace grasp {

Eigen::Vector3d estimate_centre_of_mass(const Eigen::Vector3f* points, size_t count, const Eigen::Vector3d* viewpoint,
                                        double depth_share) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  if (count == 0) return mean;
  for (size_t i = 0; i < count; ++i) mean += points[i].cast<double>();
  mean /= double(count);
  if (!viewpoint) return mean;
  // The horizontal line of sight to the object, and the horizontal across it.
  Eigen::Vector3d sight = mean - *viewpoint;
  sight.z() = 0;
  if (!(sight.norm() > 1e-9)) return mean;  // looking straight down: no hidden depth to add
  sight.normalize();
  const Eigen::Vector3d across(-sight.y(), sight.x(), 0);
  double near = std::numeric_limits<double>::infinity(), lo = near, hi = -near, bottom = near, top = -near;
  for (size_t i = 0; i < count; ++i) {
    const Eigen::Vector3d p = points[i].cast<double>();
    near = std::min(near, p.dot(sight));
    const double s = p.dot(across);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
    bottom = std::min(bottom, p.z());
    top = std::max(top, p.z());
  }
  const double depth = near + depth_share * (hi - lo) / 2;
  return depth * sight + (lo + hi) / 2 * across + Eigen::Vector3d(0, 0, (bottom + top) / 2);
}

}  // namespace grasp
