#include "sim/camera.h"

#include <cmath>

#include "core/error.h"

namespace grasp::sim {

void Camera::validate() const {
  require(width >= 1 && width <= 8192 && height >= 1 && height <= 8192,
          "camera size " + std::to_string(width) + "x" + std::to_string(height) + " is outside 1..8192");
  require(std::isfinite(fx) && std::isfinite(fy) && fx > 0 && fy > 0, "camera focal lengths must be positive");
  require(std::isfinite(cx) && std::isfinite(cy), "camera principal point is not finite");
  require(std::isfinite(baseline) && baseline > 0, "camera baseline must be positive");
  require(std::isfinite(min_depth) && std::isfinite(max_depth) && min_depth > 0 && max_depth > min_depth,
          "camera depth range must satisfy 0 < min_depth < max_depth");
  require(pose.matrix().allFinite(), "camera pose is not finite");
  const Eigen::Matrix3d r = pose.linear();
  require((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6 && r.determinant() > 0,
          "camera pose rotation is not a rotation");
}

Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  Eigen::Vector3d z = target - eye;
  require(z.norm() > 1e-9, "look_at: eye and target coincide");
  z.normalize();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());  // image right
  require(x.norm() > 1e-9, "look_at: the view direction is vertical (image up undefined)");
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);  // image down
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = x;
  pose.linear().col(1) = y;
  pose.linear().col(2) = z;
  pose.translation() = eye;
  return pose;
}

Camera camera_preset(const std::string& name) {
  Camera c;
  // 45° pitch, written out so that the C header's GRASP_SIM_CAMERA_INIT holds the same numbers.
  const double s = 0.70710678118654752440;
  Eigen::Matrix4d m;
  m << 0, -s, s, 0.0,  //
      -1, 0, 0, 0.0,   //
      0, -s, -s, 0.70,  //
      0, 0, 0, 1;
  c.pose.matrix() = m;
  if (name == "bumblebee2_head") return c;
  if (name == "bumblebee2_wide_head") {
    c.fx = c.fy = 513.5;
    return c;
  }
  if (name == "realsense_d435") {
    c.fx = c.fy = 615.0;
    c.baseline = 0.050;
    c.min_depth = 0.17;
    c.max_depth = 3.0;
    c.pose = look_at(Eigen::Vector3d(0.14, 0.0, 0.30), Eigen::Vector3d(0.60, 0.0, 0.05));
    return c;
  }
  fail(Status::kInvalidArgument, "no camera preset named \"" + name +
                                     "\" (there are: bumblebee2_head, bumblebee2_wide_head, realsense_d435)");
}

Camera camera_like(const CameraGeometry& geometry, const Eigen::Vector2d& position, double table_height,
                   const Camera& base) {
  require(geometry.source != CameraSource::kNone, "camera geometry is unknown (source NONE)");
  validate_recorded(geometry);
  require(position.allFinite() && std::isfinite(table_height), "camera_like: position or table height is not finite");
  Camera c = base;
  c.width = geometry.width;
  c.height = geometry.height;
  c.fx = geometry.fx;
  c.fy = geometry.fy;
  c.cx = geometry.cx;
  c.cy = geometry.cy;
  Eigen::Isometry3d object_frame = Eigen::Isometry3d::Identity();
  object_frame.translation() = Eigen::Vector3d(position.x(), position.y(), table_height);
  c.pose = object_frame * geometry.camera_in_object;
  if (geometry.source == CameraSource::kGiven) {
    c.min_depth = geometry.min_depth;
    c.max_depth = geometry.max_depth;
  } else {
    c.min_depth = std::max(0.01, 0.5 * geometry.min_depth);
    c.max_depth = std::max(c.min_depth * 2, 2 * geometry.max_depth);
  }
  c.validate();
  return c;
}

CameraGeometry geometry_of(const Camera& camera, const Eigen::Vector3d& object_mean, double table_height) {
  camera.validate();
  CameraGeometry g;
  g.source = CameraSource::kGiven;
  g.width = camera.width;
  g.height = camera.height;
  g.fx = camera.fx;
  g.fy = camera.fy;
  g.cx = camera.cx;
  g.cy = camera.cy;
  g.camera_pose = camera.pose;
  g.min_depth = camera.min_depth;
  g.max_depth = camera.max_depth;
  place_camera(g, Eigen::Vector4d(0, 0, 1, -table_height), object_mean);
  return g;
}

}  // namespace grasp::sim
