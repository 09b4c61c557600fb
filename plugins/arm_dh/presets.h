// Built-in arms of the arm_dh driver, compiled in (no data files at run time). The numbers are
// those of data/arms/README.md, each checked there against an independent URDF:
//
//   wam7   Barrett WAM 7-DOF (the paper's arm): libbarrett wam7w.conf, standard DH, tool plate
//          d7 = 0.0609 m (libbarrett; the URDF's hand mount is 0.06 m — we follow libbarrett).
//          Base: the DH frame 0 at the shoulder (J1/J2 intersection); the URDF base_link lies
//          0.346 m below it — put {"base": {"xyz": [0, 0, 0.346]}} to use base_link. Limits from
//          jhu-lcsr/barrett_model. Starts at q = 0 (libbarrett's home (0,-2,0,3.13,0,0,0) is
//          outside the URDF's J2 limit of ±1.985).
//   panda  Franka Emika Panda (FER): Craig (modified) DH from the Franka docs, flange row
//          d = 0.107 m, joint limits from the Franka docs. Tool = flange; for the Franka Hand TCP
//          use {"tool": {"xyz": [0, 0, 0.1034], "rpy": [0, 0, -0.7853981633974483]}}.
//          Starts at the "ready" pose (0, -π/4, 0, -3π/4, 0, π/2, π/4).
//   ur5    Universal Robots UR5 (CB3, series 3): standard DH from the UR manual; limits ±2π,
//          elbow ±π (ROS). Starts at (0, -π/2, π/2, -π/2, -π/2, 0).
//
// With base = tool = identity, forward kinematics equals the "T_dh" poses of
// fk_crosscheck.json (a test checks this to 1e-6 m).
#pragma once

#include <string>
#include <vector>

namespace grasp::arm_dh {

// The JSON configuration of a preset ("wam7", "panda", "ur5"), or nullptr when unknown.
const char* preset_config(const std::string& name);

// Names of all presets.
std::vector<std::string> preset_names();

}  // namespace grasp::arm_dh
