// RViz markers both nodes draw: the hand at a tool pose (grasp's tool frame, docs/ros.md) and a
// cloud of points. Header-only (ROS message types).
#pragma once

#include <geometry_msgs/Pose.h>
#include <std_msgs/Header.h>
#include <visualization_msgs/Marker.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace grasp_markers {

inline visualization_msgs::Marker marker(const std_msgs::Header& header, const std::string& ns, int id, int type) {
  visualization_msgs::Marker m;
  m.header = header;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1;
  m.color.a = 1;
  return m;
}

// The hand at `pose`: the palm (a bar across the closing axis, 5 cm behind the pose along the
// approach) and two fingers opened to `aperture` (m), as markers ids first_id .. first_id + 2,
// grey.
inline std::vector<visualization_msgs::Marker> hand(const std_msgs::Header& header, const std::string& ns, int first_id,
                                                    const geometry_msgs::Pose& pose, double aperture) {
  const Eigen::Quaterniond q(pose.orientation.w, pose.orientation.x, pose.orientation.y, pose.orientation.z);
  const Eigen::Vector3d p(pose.position.x, pose.position.y, pose.position.z);
  auto at = [&](const Eigen::Vector3d& local) {
    geometry_msgs::Pose moved = pose;
    const Eigen::Vector3d w = p + q * local;
    moved.position.x = w.x();
    moved.position.y = w.y();
    moved.position.z = w.z();
    return moved;
  };
  const double half = aperture / 2, finger = 0.05, thick = 0.01;
  std::vector<visualization_msgs::Marker> out;
  visualization_msgs::Marker palm = marker(header, ns, first_id, visualization_msgs::Marker::CUBE);
  palm.pose = at({0, 0, -finger});
  palm.scale.x = 0.02;
  palm.scale.y = aperture + 2 * thick;
  palm.scale.z = thick;
  palm.color.r = palm.color.g = palm.color.b = 0.6f;
  out.push_back(palm);
  for (int side = 0; side < 2; ++side) {
    visualization_msgs::Marker f = marker(header, ns, first_id + 1 + side, visualization_msgs::Marker::CUBE);
    f.pose = at({0, side ? half + thick / 2 : -half - thick / 2, -finger / 2});
    f.scale.x = 0.02;
    f.scale.y = thick;
    f.scale.z = finger;
    f.color.r = f.color.g = f.color.b = 0.6f;
    out.push_back(f);
  }
  return out;
}

// `points` as one POINTS marker (3 mm squares), green.
inline visualization_msgs::Marker points(const std_msgs::Header& header, const std::string& ns, int id,
                                         const std::vector<Eigen::Vector3f>& points) {
  visualization_msgs::Marker m = marker(header, ns, id, visualization_msgs::Marker::POINTS);
  m.scale.x = m.scale.y = 0.003;
  m.color.g = 1;
  for (const Eigen::Vector3f& v : points) {
    geometry_msgs::Point pt;
    pt.x = v.x(), pt.y = v.y(), pt.z = v.z();
    m.points.push_back(pt);
  }
  return m;
}

// An Eigen rigid transform as a Pose.
inline geometry_msgs::Pose pose_of(const Eigen::Matrix4d& m) {
  const Eigen::Quaterniond q(Eigen::Matrix3d(m.topLeftCorner<3, 3>()));
  geometry_msgs::Pose p;
  p.position.x = m(0, 3), p.position.y = m(1, 3), p.position.z = m(2, 3);
  p.orientation.x = q.x(), p.orientation.y = q.y(), p.orientation.z = q.z(), p.orientation.w = q.w();
  return p;
}

}  // namespace grasp_markers
