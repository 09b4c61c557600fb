// A serial arm described by Denavit–Hartenberg parameters: forward kinematics and the
// analytic geometric Jacobian, in either convention.
//
//   standard (distal):       T_i = Rz(θ_i) · Tz(d_i) · Tx(a_i) · Rx(α_i)
//   modified (Craig):        T_i = Rx(α_i) · Tx(a_i) · Rz(θ_i) · Tz(d_i)
//                            (row i's a, α are those of the link before joint i)
//
// For a revolute joint θ_i = q_i + theta offset, for a prismatic one d_i = q_i + d offset.
// Tool pose = base · T_1 ⋯ T_n · flange · tool, where flange is an optional fixed row in the
// chain's own convention (Panda's d = 0.107 m) and tool maps the flange to the tool frame of
// ARCHITECTURE §2 (z approach, y finger closing, x = y × z).
//
// Evaluations do not allocate; a chain is immutable once built and may be shared by threads.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "kinematics/dls_ik.h"

namespace grasp::arm_dh {

enum class Convention { kStandard, kModified };

struct DhRow {
  double a = 0;      // metres
  double alpha = 0;  // radians
  double d = 0;      // metres (offset for a prismatic joint)
  double theta = 0;  // radians (offset for a revolute joint)
};

struct DhJoint {
  DhRow row;
  bool prismatic = false;
  double lower = 0, upper = 0;  // joint limits, radians or metres
};

struct DhChain {
  Convention convention = Convention::kStandard;
  std::vector<DhJoint> joints;
  bool has_flange = false;
  DhRow flange;
  Eigen::Matrix4d base = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d tool = Eigen::Matrix4d::Identity();

  int dof() const { return int(joints.size()); }

  // The transform of one row for joint variable value `theta` and `d` (already offset).
  Eigen::Matrix4d link(const DhRow& row, double theta, double d) const;

  // Tool pose in the base frame.
  void pose(const kinematics::JointVector& q, Eigen::Matrix4d& out) const;
  // Geometric Jacobian (linear velocity of the tool point; angular velocity), base frame, at
  // q whose tool pose is `tool_pose`.
  void jacobian(const kinematics::JointVector& q, const Eigen::Matrix4d& tool_pose,
                kinematics::Jacobian& out) const;
};

}  // namespace grasp::arm_dh
