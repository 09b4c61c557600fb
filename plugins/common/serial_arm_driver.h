// The body of a simulated serial-arm driver (plugin.h's grasp_arm_plugin_api), shared by the
// drivers that differ only in where their kinematic chain comes from: arm_dh (a DH table) and
// arm_urdf (a URDF file).
//
// The arm is simulated: it keeps a joint state that move_to sets (instantly) and read_joints
// reports; in teach mode move_to is refused and teach_set_joints sets the joints from outside,
// as an operator moving the arm in gravity-compensation mode would. IK is kinematics::solve_ik
// (damped least squares with restarts, nearest solution to the seed) over the chain's FK and
// analytic Jacobian.
//
// A driver instantiates SerialArmDriver<Config, Parse> where
//   Config  has  .chain (dof(), joints[i].lower/.upper/.prismatic, base, tool, pose(), jacobian()),
//                .initial_joints (kinematics::JointVector), .ik (kinematics::DlsOptions) and
//                .joint_names (dof names obeying plugin.h's joint_name rules);
//   Parse   is   Config (*)(const std::string& json) throwing std::invalid_argument,
// and returns SerialArmDriver<...>::table(name, version, with_ik) from its entry symbol.
// Header-only; a driver links no grasp library.
#pragma once

#include <Eigen/Core>
#include <cstring>
#include <memory>
#include <string>

#include "common/driver_support.h"
#include "grasp/plugin.h"
#include "kinematics/dls_ik.h"

namespace grasp::driver {

template <class Config, Config (*Parse)(const std::string&)>
class SerialArmDriver {
 public:
  // The function table; with_ik false leaves ik NULL (the host's numeric fallback solves).
  static grasp_arm_plugin_api table(const char* name, const char* version, bool with_ik) {
    grasp_arm_plugin_api t;
    std::memset(&t, 0, sizeof t);
    t.header = {sizeof(grasp_arm_plugin_api), GRASP_PLUGIN_ABI_VERSION, GRASP_PLUGIN_API_MINOR, 0, name, version};
    t.open = open;
    t.close = close;
    t.last_error = last_error;
    t.describe = describe;
    t.fk = fk;
    t.read_joints = read_joints;
    t.move_to = move_to;
    t.set_teach = set_teach;
    t.ik = with_ik ? ik : nullptr;
    t.teach_set_joints = teach_set_joints;
    t.joint_name = joint_name;
    return t;
  }

 private:
  struct Arm {
    Config config;
    kinematics::JointVector q;
    bool teach = false;
    std::string error;
  };

  // The error of the last open (or of a call on a NULL handle), per thread.
  static std::string& open_error() {
    thread_local std::string text;
    return text;
  }

  static int fail(Arm& arm, int code, const std::string& message) { return record(arm.error, code, message); }

  template <class F>
  static int on_arm(void* handle, F&& body) {
    return guarded_on<Arm>(handle, open_error(), body);
  }

  static int check_joints(Arm& arm, const double* q, const char* what) {
    if (q == nullptr) return fail(arm, GRASP_PLUGIN_E_INVALID_ARGUMENT, std::string(what) + " is NULL");
    const auto& joints = arm.config.chain.joints;
    for (size_t i = 0; i < joints.size(); ++i)
      if (!(q[i] >= joints[i].lower && q[i] <= joints[i].upper))
        return fail(arm, GRASP_PLUGIN_E_INVALID_ARGUMENT,
                    std::string(what) + "[" + std::to_string(i) + "] = " + std::to_string(q[i]) +
                        " is outside the joint limits [" + std::to_string(joints[i].lower) + ", " +
                        std::to_string(joints[i].upper) + "]");
    return GRASP_PLUGIN_OK;
  }

  static void write_pose(const Eigen::Matrix4d& m, double* out) {
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) out[4 * r + c] = m(r, c);
  }

  static int open(const char* config_json, void** out_handle) {
    if (out_handle == nullptr) return record(open_error(), GRASP_PLUGIN_E_INVALID_ARGUMENT, "out_handle is NULL");
    return guarded(open_error(), [&] {
      auto arm = std::make_unique<Arm>();
      arm->config = Parse(config_json ? config_json : "{}");
      arm->q = arm->config.initial_joints;
      *out_handle = arm.release();
      return GRASP_PLUGIN_OK;
    });
  }

  static void close(void* handle) { delete static_cast<Arm*>(handle); }

  static const char* last_error(void* handle) {
    if (handle == nullptr) return open_error().c_str();
    return static_cast<Arm*>(handle)->error.c_str();
  }

  static int describe(void* handle, grasp_plugin_arm_info* info) {
    return on_arm(handle, [&](Arm& arm) {
      if (info == nullptr) return fail(arm, GRASP_PLUGIN_E_INVALID_ARGUMENT, "info is NULL");
      grasp_plugin_arm_info full;
      std::memset(&full, 0, sizeof(full));
      const auto& chain = arm.config.chain;
      full.dof = uint32_t(chain.dof());
      kinematics::joint_limits(chain.joints, full.lower, full.upper);
      write_pose(chain.base, full.base);
      write_pose(chain.tool, full.tool);
      write_within_size(full, info);
      return GRASP_PLUGIN_OK;
    });
  }

  static int fk(void* handle, const double* q, double* out_pose) {
    return on_arm(handle, [&](Arm& arm) {
      if (q == nullptr || out_pose == nullptr) return fail(arm, GRASP_PLUGIN_E_INVALID_ARGUMENT, "q or out_pose is NULL");
      const int n = arm.config.chain.dof();
      kinematics::JointVector v(n);
      for (int i = 0; i < n; ++i) v[i] = q[i];
      Eigen::Matrix4d pose;
      arm.config.chain.pose(v, pose);
      write_pose(pose, out_pose);
      return GRASP_PLUGIN_OK;
    });
  }

  static int read_joints(void* handle, double* out_q) {
    return on_arm(handle, [&](Arm& arm) {
      if (out_q == nullptr) return fail(arm, GRASP_PLUGIN_E_INVALID_ARGUMENT, "out_q is NULL");
      for (Eigen::Index i = 0; i < arm.q.size(); ++i) out_q[i] = arm.q[i];
      return GRASP_PLUGIN_OK;
    });
  }

  static int move_to(void* handle, const double* q) {
    return on_arm(handle, [&](Arm& arm) {
      if (arm.teach)
        return fail(arm, GRASP_PLUGIN_E_STATE, "the arm is in teach mode (an operator moves it); leave teach mode first");
      const int rc = check_joints(arm, q, "q");
      if (rc != GRASP_PLUGIN_OK) return rc;
      for (Eigen::Index i = 0; i < arm.q.size(); ++i) arm.q[i] = q[i];
      return GRASP_PLUGIN_OK;
    });
  }

  static int set_teach(void* handle, int on) {
    return on_arm(handle, [&](Arm& arm) {
      arm.teach = on != 0;
      return GRASP_PLUGIN_OK;
    });
  }

  static const char* joint_name(void* handle, uint32_t index) {
    if (handle == nullptr) return nullptr;
    const auto& names = static_cast<Arm*>(handle)->config.joint_names;
    return index < names.size() ? names[index].c_str() : nullptr;
  }

  static int teach_set_joints(void* handle, const double* q) {
    return on_arm(handle, [&](Arm& arm) {
      if (!arm.teach) return fail(arm, GRASP_PLUGIN_E_STATE, "teach_set_joints needs teach mode (set_teach on)");
      const int rc = check_joints(arm, q, "q");
      if (rc != GRASP_PLUGIN_OK) return rc;
      for (Eigen::Index i = 0; i < arm.q.size(); ++i) arm.q[i] = q[i];
      return GRASP_PLUGIN_OK;
    });
  }

  static int ik(void* handle, const double* pose, const double* seed, double* out_q) {
    return on_arm(handle, [&](Arm& arm) {
      if (pose == nullptr || seed == nullptr || out_q == nullptr)
        return fail(arm, GRASP_PLUGIN_E_INVALID_ARGUMENT, "pose, seed or out_q is NULL");
      Eigen::Matrix4d target;
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) target(r, c) = pose[4 * r + c];
      if (!target.allFinite()) return fail(arm, GRASP_PLUGIN_E_INVALID_ARGUMENT, "pose is not finite");
      const auto& chain = arm.config.chain;
      double lower[kinematics::kMaxJoints], upper[kinematics::kMaxJoints];
      kinematics::joint_limits(chain.joints, lower, upper);
      const kinematics::DlsResult r = kinematics::solve_ik(chain, target, lower, upper, seed, out_q, arm.config.ik);
      if (!r.converged)
        return fail(arm, GRASP_PLUGIN_E_UNREACHABLE,
                    "no joint vector within the limits reaches the pose (" + std::to_string(r.starts) +
                        " starts, " + std::to_string(r.iterations) + " damped-least-squares iterations)");
      return GRASP_PLUGIN_OK;
    });
  }
};

}  // namespace grasp::driver
