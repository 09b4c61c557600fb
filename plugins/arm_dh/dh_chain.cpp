#include "dh_chain.h"

#include <cmath>

namespace grasp::arm_dh {

Eigen::Matrix4d DhChain::link(const DhRow& row, double theta, double d) const {
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(row.alpha), sa = std::sin(row.alpha);
  Eigen::Matrix4d t;
  if (convention == Convention::kStandard) {
    t << ct, -st * ca, st * sa, row.a * ct,
         st, ct * ca, -ct * sa, row.a * st,
         0, sa, ca, d,
         0, 0, 0, 1;
  } else {
    t << ct, -st, 0, row.a,
         st * ca, ct * ca, -sa, -d * sa,
         st * sa, ct * sa, ca, d * ca,
         0, 0, 0, 1;
  }
  return t;
}

namespace {
inline double joint_theta(const DhJoint& j, double q) { return j.prismatic ? j.row.theta : j.row.theta + q; }
inline double joint_d(const DhJoint& j, double q) { return j.prismatic ? j.row.d + q : j.row.d; }
}  // namespace

void DhChain::pose(const kinematics::JointVector& q, Eigen::Matrix4d& out) const {
  Eigen::Matrix4d t = base;
  for (size_t i = 0; i < joints.size(); ++i) {
    const DhJoint& j = joints[i];
    t = t * link(j.row, joint_theta(j, q[Eigen::Index(i)]), joint_d(j, q[Eigen::Index(i)]));
  }
  if (has_flange) t = t * link(flange, flange.theta, flange.d);
  out = t * tool;
}

void DhChain::jacobian(const kinematics::JointVector& q, const Eigen::Matrix4d& tool_pose,
                       kinematics::Jacobian& out) const {
  const Eigen::Vector3d tip = tool_pose.block<3, 1>(0, 3);
  Eigen::Matrix4d t = base;
  for (size_t i = 0; i < joints.size(); ++i) {
    const DhJoint& j = joints[i];
    const Eigen::Matrix4d next = t * link(j.row, joint_theta(j, q[Eigen::Index(i)]), joint_d(j, q[Eigen::Index(i)]));
    // Standard DH: joint i moves about z of the frame before its row; modified: of the frame after.
    const Eigen::Matrix4d& axis_frame = convention == Convention::kStandard ? t : next;
    const Eigen::Vector3d z = axis_frame.block<3, 1>(0, 2);
    const Eigen::Vector3d o = axis_frame.block<3, 1>(0, 3);
    kinematics::jacobian_column(out, Eigen::Index(i), z, o, tip, j.prismatic);
    t = next;
  }
}

}  // namespace grasp::arm_dh
