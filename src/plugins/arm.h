// An arm driven by a plugin: grasp::Arm over a driver's function table (plugin.h).
//
// Every call into the driver is serialised by one mutex per arm (drivers need no locking of
// their own) and every value the driver returns is checked; failures become grasp::Error with
// the driver's own message. Arms without a driver IK get the library's numeric solver
// (kinematics/dls_ik.h over the driver's FK with a central-difference Jacobian).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/arm.h"
#include "core/error.h"
#include "grasp/plugin.h"
#include "plugins/library.h"

namespace grasp::plugins {

class PluginArm final : public Arm {
 public:
  // Opens an arm with the driver's open(config_json) and reads its description.
  // Throws Error (the driver's status mapped, or kPlugin for an invalid description).
  PluginArm(std::shared_ptr<Library> library, const std::string& config_json);
  ~PluginArm() override;
  PluginArm(const PluginArm&) = delete;
  PluginArm& operator=(const PluginArm&) = delete;

  uint32_t dof() const override { return info_.dof; }
  // See grasp::Arm. Uses the driver's ik when it has one (its answer is checked against fk to
  // kDriverIkPositionTolerance / kDriverIkOrientationTolerance), else the numeric solver.
  void inverse_kinematics(const Eigen::Matrix4d& tool_pose, const double* seed,
                          double* q) const override;

  // Tool pose in the base frame for joints q (dof values).
  Eigen::Matrix4d forward_kinematics(const double* q) const;
  void read_joints(double* q) const;
  // q must be within the limits (kInvalidArgument otherwise).
  void move_to(const double* q);
  void set_teach(bool on);
  void teach_set_joints(const double* q);
  // Closes the driver's handle now (the destructor does it otherwise); a second close is a
  // no-op, and every other call then throws kInvalidArgument "the arm is closed".
  void close();

  const grasp_plugin_arm_info& info() const { return info_; }
  bool driver_ik() const { return has_ik_; }
  bool can_set_teach_joints() const { return has_teach_set_joints_; }
  // dof names: the driver's (joint_name, checked at open), else "joint_1" .. "joint_<dof>".
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  const Library& library() const { return *library_; }

  // How far the driver's IK answer may be from the target, checked by forward kinematics.
  static constexpr double kDriverIkPositionTolerance = 1e-4;    // metres
  static constexpr double kDriverIkOrientationTolerance = 1e-3; // radians

  // Called with mutex_ held: checked driver FK (throws kPlugin for NaN or non-rigid poses).
  void fk_locked(const double* q, Eigen::Matrix4d& pose) const;

 private:
  // Throws the driver's failure (status mapped, message from last_error) unless rc is OK;
  // kInvalidArgument "the arm is closed" after close().
  void check(int rc, const char* entry) const;
  // Called with mutex_ held before each driver call.
  void require_open() const;
  void check_in_limits(const double* q, const char* what) const;
  void read_joints_locked(double* q) const;

  std::shared_ptr<Library> library_;
  const grasp_arm_plugin_api* api_ = nullptr;
  void* handle_ = nullptr;
  grasp_plugin_arm_info info_{};
  bool has_ik_ = false;
  bool has_teach_set_joints_ = false;
  std::vector<std::string> joint_names_;
  mutable std::mutex mutex_;
};

}  // namespace grasp::plugins
