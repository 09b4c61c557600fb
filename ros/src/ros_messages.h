// ROS 1 message glue shared by the grasp_ros node and the camera_rosbag driver (header-only):
// a PointCloud2 as cloud.h's layout, and a geometry_msgs transform as a 4x4 matrix.
#pragma once

#include <geometry_msgs/Transform.h>
#include <sensor_msgs/PointCloud2.h>

#include <Eigen/Geometry>

#include "cloud.h"

namespace grasp_orienter {

// The cloud's layout; its bytes are borrowed (valid while `c` lives).
inline CloudView cloud_view(const sensor_msgs::PointCloud2& c) {
  CloudView v;
  v.width = c.width;
  v.height = c.height;
  for (const auto& f : c.fields) v.fields.push_back({f.name, f.offset, f.datatype, f.count});
  v.is_bigendian = c.is_bigendian;
  v.point_step = c.point_step;
  v.row_step = c.row_step;
  v.data = c.data.data();
  v.size = c.data.size();
  return v;
}

// The transform (child pose in parent) as a 4x4 matrix; the quaternion is normalized first.
inline Eigen::Matrix4d matrix(const geometry_msgs::Transform& t) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() =
      Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z).normalized().toRotationMatrix();
  m(0, 3) = t.translation.x;
  m(1, 3) = t.translation.y;
  m(2, 3) = t.translation.z;
  return m;
}

}  // namespace grasp_orienter
