// The arm_dh driver's JSON configuration (documented in README.md, "arm_dh"):
//
//   {"preset": "wam7" | "panda" | "ur5",          optional; the keys below override it
//    "convention": "standard" | "modified",
//    "joints": [{"a": m, "alpha": rad, "d": m, "theta": rad, "type": "revolute"|"prismatic",
//                "lower": rad|m, "upper": rad|m}, ...],
//    "flange": {"a", "alpha", "d", "theta"},       optional fixed last row
//    "base": pose, "tool": pose,                   pose: 16 numbers (4x4 row-major) or
//                                                  {"xyz": [x,y,z], "rpy": [roll,pitch,yaw]}
//                                                  (R = Rz(yaw)·Ry(pitch)·Rx(roll), as URDF)
//    "initial_joints": [dof numbers within the limits],
//    "joint_names": [dof names],                   the presets': their makers' URDF names (UR's
//                                                  shoulder_pan_joint ...); else "joint_1" ..
//    "ik": {"max_iterations", "max_starts", "extra_starts", "position_tolerance",
//           "orientation_tolerance"}}
//
// Unknown keys are refused (a typo must not silently fall back to a default).
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "dh_chain.h"
#include "kinematics/dls_ik.h"

namespace grasp::arm_dh {

struct ArmConfig {
  DhChain chain;
  kinematics::JointVector initial_joints;
  kinematics::DlsOptions ik;
  std::vector<std::string> joint_names;  // dof of them
};

// Throws std::invalid_argument with a one-line message naming the offending key.
ArmConfig parse_config(const std::string& json_text);

// The pieces every serial-arm driver's configuration shares (arm_dh's and arm_urdf's; the
// JSON itself and its keys: common/driver_config.h), each throwing std::invalid_argument with a
// message naming the key:
//   parse_pose            16 numbers (4x4 row-major, rigid) or {"xyz", "rpy"} (URDF's rpy)
//   parse_initial_joints  config's "initial_joints" (n values within [lower, upper]); absent:
//                         0 clamped into each joint's limits
//   parse_ik              config's "ik" object over kinematics::DlsOptions' defaults
//   check_joint_names     refuses names breaking plugin.h's joint_name rules (empty, too
//                         long, a character outside 0x21..0x7e, a repeat), naming `where`
//   parse_joint_names     config's "joint_names" (n strings, checked); absent: joint_1..joint_n
Eigen::Matrix4d parse_pose(const nlohmann::json& j, const std::string& where);
kinematics::JointVector parse_initial_joints(const nlohmann::json& config, const double* lower, const double* upper,
                                             int n);
kinematics::DlsOptions parse_ik(const nlohmann::json& config, uint32_t revolute_mask);
void check_joint_names(const std::vector<std::string>& names, const std::string& where);
std::vector<std::string> parse_joint_names(const nlohmann::json& config, int n);

}  // namespace grasp::arm_dh
