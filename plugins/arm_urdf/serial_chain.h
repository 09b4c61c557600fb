// A serial chain as URDF describes one: each moving joint is a fixed origin (parent link frame
// to joint frame at q = 0) followed by a motion along its unit axis (a rotation for revolute
// and continuous joints, a translation for prismatic ones); fixed joints are folded into the
// next origin, or into `tip` after the last moving joint.
//
//   tool pose = base · Π_i (origin_i · motion_i(q_i)) · tip · tool
//
// base places the chain's base link in the driver's base frame and tool maps the tip link to
// the tool frame of ARCHITECTURE §2 (z approach, y finger closing), both from the driver's
// configuration. Evaluations do not allocate; a chain is immutable once built and may be shared
// by threads.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "kinematics/dls_ik.h"

namespace grasp::arm_urdf {

struct ChainJoint {
  std::string name;
  Eigen::Matrix4d origin = Eigen::Matrix4d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit, in the joint frame
  bool prismatic = false;
  double lower = 0, upper = 0;  // radians or metres
};

struct SerialChain {
  std::vector<ChainJoint> joints;
  Eigen::Matrix4d tip = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d base = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d tool = Eigen::Matrix4d::Identity();

  int dof() const { return int(joints.size()); }
  // Tool pose in the base frame.
  void pose(const kinematics::JointVector& q, Eigen::Matrix4d& out) const;
  // Geometric Jacobian (linear velocity of the tool point; angular velocity), base frame, at q
  // whose tool pose is `tool_pose`.
  void jacobian(const kinematics::JointVector& q, const Eigen::Matrix4d& tool_pose, kinematics::Jacobian& out) const;
};

}  // namespace grasp::arm_urdf
