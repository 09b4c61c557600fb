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
//    "ik": {"max_iterations", "max_starts", "extra_starts", "position_tolerance",
//           "orientation_tolerance"}}
//
// Unknown keys are refused (a typo must not silently fall back to a default).
#pragma once

#include <stdexcept>
#include <string>

#include "dh_chain.h"
#include "kinematics/dls_ik.h"

namespace grasp::arm_dh {

struct ArmConfig {
  DhChain chain;
  kinematics::JointVector initial_joints;
  kinematics::DlsOptions ik;
};

// Throws std::invalid_argument with a one-line message naming the offending key.
ArmConfig parse_config(const std::string& json_text);

}  // namespace grasp::arm_dh
