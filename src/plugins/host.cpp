#include "plugins/host.h"

#include "core/error.h"

namespace grasp::plugins {

PluginArm& plugin_arm(grasp_arm* arm) {
  require(arm != nullptr && arm->impl != nullptr, "arm is NULL");
  return *arm->impl;
}

Arm& arm_impl(grasp_arm* arm) { return plugin_arm(arm); }

const Arm& arm_impl(const grasp_arm* arm) {
  require(arm != nullptr && arm->impl != nullptr, "arm is NULL");
  return *arm->impl;
}

PluginCamera& plugin_camera(grasp_camera* camera) {
  require(camera != nullptr && camera->impl != nullptr, "camera is NULL");
  return *camera->impl;
}

}  // namespace grasp::plugins
