#include "serial_chain.h"

#include <Eigen/Geometry>

namespace grasp::arm_urdf {
namespace {

Eigen::Matrix4d motion(const ChainJoint& j, double q) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  if (j.prismatic) m.block<3, 1>(0, 3) = q * j.axis;
  else m.topLeftCorner<3, 3>() = Eigen::AngleAxisd(q, j.axis).toRotationMatrix();
  return m;
}

}  // namespace

void SerialChain::pose(const kinematics::JointVector& q, Eigen::Matrix4d& out) const {
  Eigen::Matrix4d t = base;
  for (size_t i = 0; i < joints.size(); ++i) t = t * joints[i].origin * motion(joints[i], q[Eigen::Index(i)]);
  out = t * tip * tool;
}

void SerialChain::jacobian(const kinematics::JointVector& q, const Eigen::Matrix4d& tool_pose,
                           kinematics::Jacobian& out) const {
  const Eigen::Vector3d end = tool_pose.block<3, 1>(0, 3);
  Eigen::Matrix4d t = base;
  for (size_t i = 0; i < joints.size(); ++i) {
    const ChainJoint& j = joints[i];
    t = t * j.origin;  // the joint frame: the axis turns (or slides) here
    const Eigen::Vector3d axis = t.topLeftCorner<3, 3>() * j.axis;
    const Eigen::Vector3d o = t.block<3, 1>(0, 3);
    kinematics::jacobian_column(out, Eigen::Index(i), axis, o, end, j.prismatic);
    t = t * motion(j, q[Eigen::Index(i)]);
  }
}

}  // namespace grasp::arm_urdf
