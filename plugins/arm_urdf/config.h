// The arm_urdf driver's JSON configuration (documented in README.md, "arm_urdf"):
//
//   {"urdf": "PATH.urdf"  |  "urdf_xml": "<robot ...>...</robot>",   exactly one of the two
//    "base_link": name,     the chain's first link; default: the URDF's root link
//    "tip_link": name,      its last link; default: the end of the tree when it does not branch
//    "base": pose, "tool": pose,       as arm_dh (16 numbers, or {"xyz", "rpy"}): the base link
//                                      in the base frame; the tool frame on the tip link
//    "initial_joints": [dof numbers within the limits],
//    "ik": {...}}                      as arm_dh
//
// The chain is the path of joints from base_link down to tip_link. Revolute and prismatic
// joints take their limits from the URDF's <limit lower upper>; continuous joints get
// [-2π, 2π] (the range the IK's wrap-around uses, as UR arms' ±2π); fixed joints fold into the
// next moving one. Floating and planar joints, and mimic joints, are refused: this driver is for
// serial arms whose every moving joint is an independent actuator. The joints are named as in
// the URDF (a name plugin.h's joint_name cannot carry, e.g. with a space, is refused). Unknown
// keys are refused.
#pragma once

#include <string>
#include <vector>

#include "kinematics/dls_ik.h"
#include "serial_chain.h"

namespace grasp::arm_urdf {

struct ArmConfig {
  SerialChain chain;
  kinematics::JointVector initial_joints;
  kinematics::DlsOptions ik;
  std::vector<std::string> joint_names;  // the URDF's names of the chain's moving joints
};

// The chain from base_link to tip_link of a URDF document (its text). Throws
// std::invalid_argument naming the problem (urdfdom's own message when the XML or URDF is bad).
SerialChain chain_from_urdf(const std::string& urdf_xml, const std::string& base_link, const std::string& tip_link);

// Throws std::invalid_argument with a one-line message naming the offending key.
ArmConfig parse_config(const std::string& json_text);

}  // namespace grasp::arm_urdf
