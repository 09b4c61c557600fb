#include "presets.h"

#include <cstring>

namespace grasp::arm_dh {
namespace {

struct Preset {
  const char* name;
  const char* config;
};

// π/2 = 1.5707963267948966, π = 3.141592653589793, 2π = 6.283185307179586.
constexpr Preset kPresets[] = {
    {"wam7", R"({
  "convention": "standard",
  "joints": [
    {"a": 0,      "alpha": -1.5707963267948966, "d": 0,      "lower": -2.6,   "upper": 2.6},
    {"a": 0,      "alpha":  1.5707963267948966, "d": 0,      "lower": -1.985, "upper": 1.985},
    {"a": 0.045,  "alpha": -1.5707963267948966, "d": 0.55,   "lower": -2.8,   "upper": 2.8},
    {"a": -0.045, "alpha":  1.5707963267948966, "d": 0,      "lower": -0.9,   "upper": 3.141592653589793},
    {"a": 0,      "alpha": -1.5707963267948966, "d": 0.30,   "lower": -4.55,  "upper": 1.25},
    {"a": 0,      "alpha":  1.5707963267948966, "d": 0,      "lower": -1.5707, "upper": 1.5707},
    {"a": 0,      "alpha": 0,                   "d": 0.0609, "lower": -3.0,   "upper": 3.0}
  ],
  "initial_joints": [0, 0, 0, 0, 0, 0, 0],
  "joint_names": ["wam/base_yaw_joint", "wam/shoulder_pitch_joint", "wam/shoulder_yaw_joint", "wam/elbow_pitch_joint",
                  "wam/wrist_yaw_joint", "wam/wrist_pitch_joint", "wam/palm_yaw_joint"]
})"},
    {"panda", R"({
  "convention": "modified",
  "joints": [
    {"a": 0,       "alpha": 0,                   "d": 0.333, "lower": -2.8973, "upper": 2.8973},
    {"a": 0,       "alpha": -1.5707963267948966, "d": 0,     "lower": -1.7628, "upper": 1.7628},
    {"a": 0,       "alpha":  1.5707963267948966, "d": 0.316, "lower": -2.8973, "upper": 2.8973},
    {"a": 0.0825,  "alpha":  1.5707963267948966, "d": 0,     "lower": -3.0718, "upper": -0.0698},
    {"a": -0.0825, "alpha": -1.5707963267948966, "d": 0.384, "lower": -2.8973, "upper": 2.8973},
    {"a": 0,       "alpha":  1.5707963267948966, "d": 0,     "lower": -0.0175, "upper": 3.7525},
    {"a": 0.088,   "alpha":  1.5707963267948966, "d": 0,     "lower": -2.8973, "upper": 2.8973}
  ],
  "flange": {"a": 0, "alpha": 0, "d": 0.107},
  "initial_joints": [0, -0.7853981633974483, 0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483],
  "joint_names": ["panda_joint1", "panda_joint2", "panda_joint3", "panda_joint4", "panda_joint5", "panda_joint6",
                  "panda_joint7"]
})"},
    {"ur5", R"({
  "convention": "standard",
  "joints": [
    {"a": 0,        "alpha": 1.5707963267948966,  "d": 0.089159, "lower": -6.283185307179586, "upper": 6.283185307179586},
    {"a": -0.42500, "alpha": 0,                   "d": 0,        "lower": -6.283185307179586, "upper": 6.283185307179586},
    {"a": -0.39225, "alpha": 0,                   "d": 0,        "lower": -3.141592653589793, "upper": 3.141592653589793},
    {"a": 0,        "alpha": 1.5707963267948966,  "d": 0.10915,  "lower": -6.283185307179586, "upper": 6.283185307179586},
    {"a": 0,        "alpha": -1.5707963267948966, "d": 0.09465,  "lower": -6.283185307179586, "upper": 6.283185307179586},
    {"a": 0,        "alpha": 0,                   "d": 0.0823,   "lower": -6.283185307179586, "upper": 6.283185307179586}
  ],
  "initial_joints": [0, -1.5707963267948966, 1.5707963267948966, -1.5707963267948966, -1.5707963267948966, 0],
  "joint_names": ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint",
                  "wrist_3_joint"]
})"},
};

}  // namespace

const char* preset_config(const std::string& name) {
  for (const Preset& p : kPresets)
    if (name == p.name) return p.config;
  return nullptr;
}

std::vector<std::string> preset_names() {
  std::vector<std::string> names;
  for (const Preset& p : kPresets) names.emplace_back(p.name);
  return names;
}

}  // namespace grasp::arm_dh
