// arm_dh: a generic serial arm from a DH table, as a grasp arm driver (plugin.h).
//
// The arm is simulated: it keeps a joint state that move_to sets (instantly) and read_joints
// reports; in teach mode move_to is refused and teach_set_joints sets the joints from outside,
// as an operator moving the arm in gravity-compensation mode would. FK and the analytic
// Jacobian come from dh_chain.h; IK is kinematics::solve_ik (damped least squares with
// restarts, nearest solution to the seed, converged to 1e-9 m / 1e-9 rad, 80 iterations per
// start, 100 starts at most; see README.md for measured figures). Configuration: config.h;
// presets: presets.h.
//
// Built twice: grasp_arm_dh (with ik) and, for the host's numeric fallback tests,
// grasp_arm_dh_fk_only (GRASP_ARM_DH_FK_ONLY: the ik entry is NULL).
#include <algorithm>
#include <cstring>
#include <memory>
#include <string>

#include "common/driver_support.h"
#include "config.h"
#include "grasp/plugin.h"

namespace {

using grasp::arm_dh::ArmConfig;
using grasp::kinematics::JointVector;

struct ArmDh {
  ArmConfig config;
  JointVector q;
  bool teach = false;
  std::string error;
};

thread_local std::string t_open_error;

int fail(ArmDh* arm, int code, const std::string& message) { return grasp::driver::record(arm->error, code, message); }

// Runs an entry's body on the handle, exceptions turned into a status and message.
template <class F>
int guarded(void* handle, F&& body) {
  if (handle == nullptr) return grasp::driver::record(t_open_error, GRASP_PLUGIN_E_INVALID_ARGUMENT, "handle is NULL");
  auto* arm = static_cast<ArmDh*>(handle);
  return grasp::driver::guarded(arm->error, [&] { return body(*arm); });
}

int check_joints(ArmDh& arm, const double* q, const char* what) {
  if (q == nullptr) return fail(&arm, GRASP_PLUGIN_E_INVALID_ARGUMENT, std::string(what) + " is NULL");
  const auto& joints = arm.config.chain.joints;
  for (size_t i = 0; i < joints.size(); ++i)
    if (!(q[i] >= joints[i].lower && q[i] <= joints[i].upper))
      return fail(&arm, GRASP_PLUGIN_E_INVALID_ARGUMENT,
                  std::string(what) + "[" + std::to_string(i) + "] = " + std::to_string(q[i]) +
                      " is outside the joint limits [" + std::to_string(joints[i].lower) + ", " +
                      std::to_string(joints[i].upper) + "]");
  return GRASP_PLUGIN_OK;
}

void write_pose(const Eigen::Matrix4d& m, double* out) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out[4 * r + c] = m(r, c);
}

extern "C" {

int arm_open(const char* config_json, void** out_handle) {
  if (out_handle == nullptr) return grasp::driver::record(t_open_error, GRASP_PLUGIN_E_INVALID_ARGUMENT, "out_handle is NULL");
  return grasp::driver::guarded(t_open_error, [&] {
    auto arm = std::make_unique<ArmDh>();
    arm->config = grasp::arm_dh::parse_config(config_json ? config_json : "{}");
    arm->q = arm->config.initial_joints;
    *out_handle = arm.release();
    return GRASP_PLUGIN_OK;
  });
}

void arm_close(void* handle) { delete static_cast<ArmDh*>(handle); }

const char* arm_last_error(void* handle) {
  if (handle == nullptr) return t_open_error.c_str();
  return static_cast<ArmDh*>(handle)->error.c_str();
}

int arm_describe(void* handle, grasp_plugin_arm_info* info) {
  return guarded(handle, [&](ArmDh& arm) {
    if (info == nullptr) return fail(&arm, GRASP_PLUGIN_E_INVALID_ARGUMENT, "info is NULL");
    grasp_plugin_arm_info full;
    std::memset(&full, 0, sizeof(full));
    const auto& chain = arm.config.chain;
    full.dof = uint32_t(chain.dof());
    for (int i = 0; i < chain.dof(); ++i) {
      full.lower[i] = chain.joints[size_t(i)].lower;
      full.upper[i] = chain.joints[size_t(i)].upper;
    }
    write_pose(chain.base, full.base);
    write_pose(chain.tool, full.tool);
    grasp::driver::write_within_size(full, info);
    return GRASP_PLUGIN_OK;
  });
}

int arm_fk(void* handle, const double* q, double* out_pose) {
  return guarded(handle, [&](ArmDh& arm) {
    if (q == nullptr || out_pose == nullptr) return fail(&arm, GRASP_PLUGIN_E_INVALID_ARGUMENT, "q or out_pose is NULL");
    const int n = arm.config.chain.dof();
    JointVector v(n);
    for (int i = 0; i < n; ++i) v[i] = q[i];
    Eigen::Matrix4d pose;
    arm.config.chain.pose(v, pose);
    write_pose(pose, out_pose);
    return GRASP_PLUGIN_OK;
  });
}

int arm_read_joints(void* handle, double* out_q) {
  return guarded(handle, [&](ArmDh& arm) {
    if (out_q == nullptr) return fail(&arm, GRASP_PLUGIN_E_INVALID_ARGUMENT, "out_q is NULL");
    for (Eigen::Index i = 0; i < arm.q.size(); ++i) out_q[i] = arm.q[i];
    return GRASP_PLUGIN_OK;
  });
}

int arm_move_to(void* handle, const double* q) {
  return guarded(handle, [&](ArmDh& arm) {
    if (arm.teach)
      return fail(&arm, GRASP_PLUGIN_E_STATE, "the arm is in teach mode (an operator moves it); leave teach mode first");
    const int rc = check_joints(arm, q, "q");
    if (rc != GRASP_PLUGIN_OK) return rc;
    for (Eigen::Index i = 0; i < arm.q.size(); ++i) arm.q[i] = q[i];
    return GRASP_PLUGIN_OK;
  });
}

int arm_set_teach(void* handle, int on) {
  return guarded(handle, [&](ArmDh& arm) {
    arm.teach = on != 0;
    return GRASP_PLUGIN_OK;
  });
}

int arm_teach_set_joints(void* handle, const double* q) {
  return guarded(handle, [&](ArmDh& arm) {
    if (!arm.teach) return fail(&arm, GRASP_PLUGIN_E_STATE, "teach_set_joints needs teach mode (set_teach on)");
    const int rc = check_joints(arm, q, "q");
    if (rc != GRASP_PLUGIN_OK) return rc;
    for (Eigen::Index i = 0; i < arm.q.size(); ++i) arm.q[i] = q[i];
    return GRASP_PLUGIN_OK;
  });
}

#ifndef GRASP_ARM_DH_FK_ONLY
int arm_ik(void* handle, const double* pose, const double* seed, double* out_q) {
  return guarded(handle, [&](ArmDh& arm) {
    if (pose == nullptr || seed == nullptr || out_q == nullptr)
      return fail(&arm, GRASP_PLUGIN_E_INVALID_ARGUMENT, "pose, seed or out_q is NULL");
    Eigen::Matrix4d target;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) target(r, c) = pose[4 * r + c];
    if (!target.allFinite()) return fail(&arm, GRASP_PLUGIN_E_INVALID_ARGUMENT, "pose is not finite");
    const auto& chain = arm.config.chain;
    double lower[grasp::kinematics::kMaxJoints], upper[grasp::kinematics::kMaxJoints];
    for (int i = 0; i < chain.dof(); ++i) {
      lower[i] = chain.joints[size_t(i)].lower;
      upper[i] = chain.joints[size_t(i)].upper;
    }
    const grasp::kinematics::DlsResult r =
        grasp::kinematics::solve_ik(chain, target, lower, upper, seed, out_q, arm.config.ik);
    if (!r.converged)
      return fail(&arm, GRASP_PLUGIN_E_UNREACHABLE,
                  "no joint vector within the limits reaches the pose (" + std::to_string(r.starts) +
                      " starts, " + std::to_string(r.iterations) + " damped-least-squares iterations)");
    return GRASP_PLUGIN_OK;
  });
}
#endif

}  // extern "C"

#ifdef GRASP_ARM_DH_FK_ONLY
constexpr const char* kName = "arm_dh_fk_only";
#else
constexpr const char* kName = "arm_dh";
#endif

const grasp_arm_plugin_api kTable = {
    {sizeof(grasp_arm_plugin_api), GRASP_PLUGIN_ABI_VERSION, GRASP_PLUGIN_API_MINOR, 0, kName, "1.0.0"},
    arm_open,
    arm_close,
    arm_last_error,
    arm_describe,
    arm_fk,
    arm_read_joints,
    arm_move_to,
    arm_set_teach,
#ifdef GRASP_ARM_DH_FK_ONLY
    nullptr,
#else
    arm_ik,
#endif
    arm_teach_set_joints,
};

}  // namespace

extern "C" GRASP_PLUGIN_EXPORT const grasp_arm_plugin_api* grasp_arm_plugin_v1(uint32_t host_abi_major,
                                                                              uint32_t /*host_api_minor*/) {
  if (host_abi_major != GRASP_PLUGIN_ABI_VERSION) return nullptr;
  return &kTable;
}
