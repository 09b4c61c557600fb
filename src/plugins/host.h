// The plugin host as the rest of the library sees it: the definitions of the opaque
// grasp_camera and grasp_arm handles of grasp.h, and access to the internal objects behind
// them (grasp_orient takes an opened arm: grasp::plugins::arm_impl(arm) is its grasp::Arm).
#pragma once

#include <memory>
#include <string>

#include "core/arm.h"
#include "grasp/grasp.h"
#include "plugins/arm.h"
#include "plugins/camera.h"

struct grasp_camera {
  std::unique_ptr<grasp::plugins::PluginCamera> impl;
  std::string name, version, path;  // for grasp_camera_info's borrowed strings
};

struct grasp_arm {
  std::unique_ptr<grasp::plugins::PluginArm> impl;
  std::string name, version, path;  // for grasp_arm_info's borrowed strings
};

namespace grasp::plugins {

// The grasp::Arm behind an opened arm handle (thread-safe, allocation-free IK in steady state;
// see core/arm.h). Throws Error(kInvalidArgument) "arm is NULL" for a NULL handle. The
// reference is valid until grasp_arm_close(arm).
Arm& arm_impl(grasp_arm* arm);
const Arm& arm_impl(const grasp_arm* arm);

// The full plugin-backed arm (FK, joints, teach mode) behind a handle; same rules.
PluginArm& plugin_arm(grasp_arm* arm);

// The camera behind an opened camera handle; same rules.
PluginCamera& plugin_camera(grasp_camera* camera);

}  // namespace grasp::plugins
