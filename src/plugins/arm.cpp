#include "plugins/arm.h"

#include <cmath>
#include <cstring>

#include "common/driver_support.h"
#include "core/error.h"
#include "kinematics/dls_ik.h"
#include "plugins/checks.h"
#include "plugins/driver_call.h"

namespace grasp::plugins {

static_assert(kinematics::kMaxJoints >= int(kMaxDof), "the solver must handle every arm");

namespace {

// The driver's FK as a kinematics::solve_ik model, with a central-difference Jacobian
// (step 1e-6: truncation error ~1e-12, rounding ~1e-10 relative).
struct DriverFkModel {
  const PluginArm* arm;
  int joints;
  int dof() const { return joints; }
  void pose(const kinematics::JointVector& q, Eigen::Matrix4d& t) const { arm->fk_locked(q.data(), t); }
  void jacobian(const kinematics::JointVector& q, const Eigen::Matrix4d&, kinematics::Jacobian& j) const {
    constexpr double h = 1e-6;
    kinematics::JointVector qp = q, qm = q;
    Eigen::Matrix4d tp, tm;
    for (int i = 0; i < joints; ++i) {
      qp[i] = q[i] + h;
      qm[i] = q[i] - h;
      arm->fk_locked(qp.data(), tp);
      arm->fk_locked(qm.data(), tm);
      j.block<3, 1>(0, i) = (tp.block<3, 1>(0, 3) - tm.block<3, 1>(0, 3)) / (2 * h);
      j.block<3, 1>(3, i) = kinematics::pose_error(tp, tm).tail<3>() / (2 * h);
      qp[i] = q[i];
      qm[i] = q[i];
    }
  }
};

// The driver's joint names (plugin.h's joint_name rules), or kPlugin naming the joint.
std::vector<std::string> read_joint_names(const grasp_arm_plugin_api& api, void* handle, uint32_t dof,
                                          const std::string& who) {
  std::vector<std::string> names;
  for (uint32_t i = 0; i < dof; ++i) {
    const std::string joint = who + " joint_name(" + std::to_string(i) + ")";
    const char* text = api.joint_name(handle, i);
    if (text == nullptr) fail(Status::kPlugin, joint + " returned NULL");
    const size_t length = ::strnlen(text, GRASP_PLUGIN_MAX_JOINT_NAME);
    const driver::JointNameFault fault = driver::joint_name_fault(text, length);
    if (fault.kind == driver::JointNameFault::kEmpty) fail(Status::kPlugin, joint + " returned an empty name");
    if (fault.kind == driver::JointNameFault::kTooLong)
      fail(Status::kPlugin, joint + " returned a name of " + std::to_string(GRASP_PLUGIN_MAX_JOINT_NAME) +
                                " or more bytes");
    if (fault.kind == driver::JointNameFault::kByte)
      fail(Status::kPlugin, joint + " returned a name with a character other than printable ASCII (byte " +
                                std::to_string(int(fault.byte)) + ")");
    std::string name(text, length);
    for (uint32_t k = 0; k < i; ++k)
      if (names[k] == name)
        fail(Status::kPlugin, joint + " returned '" + name + "', the name of joint " + std::to_string(k) + " too");
    names.push_back(std::move(name));
  }
  return names;
}

}  // namespace

PluginArm::PluginArm(std::shared_ptr<Library> library, const std::string& config_json)
    : library_(std::move(library)), api_(&library_->arm()) {
  const std::string who = library_->describe();
  handle_ = library_->open_handle(config_json);
  try {
    grasp_plugin_arm_info info{};
    info.struct_size = sizeof(info);
    check(api_->describe(handle_, &info), "describe");
    if (info.struct_size != sizeof(info))
      fail(Status::kPlugin, who + " describe changed struct_size to " + std::to_string(info.struct_size));
    if (info.dof < 1 || info.dof > GRASP_PLUGIN_MAX_DOF)
      fail(Status::kPlugin, who + " describe: dof " + std::to_string(info.dof) + " is outside 1.." +
                                std::to_string(GRASP_PLUGIN_MAX_DOF));
    for (uint32_t i = 0; i < info.dof; ++i)
      if (!std::isfinite(info.lower[i]) || !std::isfinite(info.upper[i]) || !(info.lower[i] < info.upper[i]))
        fail(Status::kPlugin, who + " describe: joint " + std::to_string(i) + " has limits [" +
                                  std::to_string(info.lower[i]) + ", " + std::to_string(info.upper[i]) +
                                  "] (need finite lower < upper)");
    if (!is_rigid(info.base)) fail(Status::kPlugin, who + " describe: base is not a rigid transform");
    if (!is_rigid(info.tool)) fail(Status::kPlugin, who + " describe: tool is not a rigid transform");
    info_ = info;
    has_ik_ = library_->has_entry(offsetof(grasp_arm_plugin_api, ik), 1);
    has_teach_set_joints_ = library_->has_entry(offsetof(grasp_arm_plugin_api, teach_set_joints), 1);
    if (library_->has_entry(offsetof(grasp_arm_plugin_api, joint_name), 2)) {
      joint_names_ = read_joint_names(*api_, handle_, info.dof, who);
    } else {
      for (uint32_t i = 0; i < info.dof; ++i) joint_names_.push_back("joint_" + std::to_string(i + 1));
    }
  } catch (...) {
    api_->close(handle_);
    throw;
  }
}

PluginArm::~PluginArm() { close(); }

void PluginArm::close() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (handle_ != nullptr) api_->close(handle_);
  handle_ = nullptr;
}

void PluginArm::require_open() const {
  if (handle_ == nullptr) fail(Status::kInvalidArgument, "the arm is closed");
}

void PluginArm::check(int rc, const char* entry) const {
  check_driver_call(*library_, api_->last_error, handle_, rc, entry);
}

void PluginArm::check_in_limits(const double* q, const char* what) const {
  for (uint32_t i = 0; i < info_.dof; ++i) {
    if (!std::isfinite(q[i])) fail(Status::kInvalidArgument, std::string(what) + "[" + std::to_string(i) + "] is not finite");
    if (q[i] < info_.lower[i] || q[i] > info_.upper[i])
      fail(Status::kInvalidArgument, std::string(what) + "[" + std::to_string(i) + "] = " +
                                         std::to_string(q[i]) + " is outside the joint limits [" +
                                         std::to_string(info_.lower[i]) + ", " +
                                         std::to_string(info_.upper[i]) + "]");
  }
}

void PluginArm::fk_locked(const double* q, Eigen::Matrix4d& pose) const {
  double out[16];
  for (double& v : out) v = std::nan("");
  require_open();
  check(api_->fk(handle_, q, out), "fk");
  if (!is_rigid(out))
    fail(Status::kPlugin, library_->describe() +
                              " fk returned a pose that is not a rigid transform (NaN, a non-orthonormal "
                              "rotation or a last row other than 0 0 0 1)");
  pose = to_matrix(out);
}

Eigen::Matrix4d PluginArm::forward_kinematics(const double* q) const {
  for (uint32_t i = 0; i < info_.dof; ++i)
    if (!std::isfinite(q[i])) fail(Status::kInvalidArgument, "q[" + std::to_string(i) + "] is not finite");
  std::lock_guard<std::mutex> lock(mutex_);
  Eigen::Matrix4d pose;
  fk_locked(q, pose);
  return pose;
}

void PluginArm::read_joints_locked(double* q) const {
  double out[GRASP_PLUGIN_MAX_DOF];
  for (double& v : out) v = std::nan("");
  require_open();
  check(api_->read_joints(handle_, out), "read_joints");
  if (!all_finite(out, info_.dof))
    fail(Status::kPlugin, library_->describe() + " read_joints returned a non-finite joint value");
  std::memcpy(q, out, info_.dof * sizeof(double));
}

void PluginArm::read_joints(double* q) const {
  std::lock_guard<std::mutex> lock(mutex_);
  read_joints_locked(q);
}

void PluginArm::move_to(const double* q) {
  check_in_limits(q, "q");
  std::lock_guard<std::mutex> lock(mutex_);
  require_open();
  check(api_->move_to(handle_, q), "move_to");
}

void PluginArm::set_teach(bool on) {
  std::lock_guard<std::mutex> lock(mutex_);
  require_open();
  check(api_->set_teach(handle_, on ? 1 : 0), "set_teach");
}

void PluginArm::teach_set_joints(const double* q) {
  if (!has_teach_set_joints_)
    fail(Status::kPlugin, library_->describe() + " cannot have its joints set from outside (no teach_set_joints)");
  check_in_limits(q, "q");
  std::lock_guard<std::mutex> lock(mutex_);
  require_open();
  check(api_->teach_set_joints(handle_, q), "teach_set_joints");
}

void PluginArm::inverse_kinematics(const Eigen::Matrix4d& tool_pose, const double* seed, double* q) const {
  double target[16];
  from_matrix(tool_pose, target);
  if (!is_rigid(target)) fail(Status::kInvalidArgument, "pose is not a rigid transform");
  const uint32_t n = info_.dof;
  double start[GRASP_PLUGIN_MAX_DOF];
  std::lock_guard<std::mutex> lock(mutex_);
  if (seed != nullptr) {
    for (uint32_t i = 0; i < n; ++i)
      if (!std::isfinite(seed[i])) fail(Status::kInvalidArgument, "seed[" + std::to_string(i) + "] is not finite");
    std::memcpy(start, seed, n * sizeof(double));
  } else {
    read_joints_locked(start);
  }

  double out[GRASP_PLUGIN_MAX_DOF];
  if (has_ik_) {
    for (double& v : out) v = std::nan("");
    require_open();
    check(api_->ik(handle_, target, start, out), "ik");
    if (!all_finite(out, n)) fail(Status::kPlugin, library_->describe() + " ik returned a non-finite joint value");
    for (uint32_t i = 0; i < n; ++i) {
      const double slack = 1e-9 * (info_.upper[i] - info_.lower[i]);
      if (out[i] < info_.lower[i] - slack || out[i] > info_.upper[i] + slack)
        fail(Status::kPlugin, library_->describe() + " ik returned joint " + std::to_string(i) + " = " +
                                  std::to_string(out[i]) + ", outside its limits");
    }
    Eigen::Matrix4d reached;
    fk_locked(out, reached);
    const kinematics::Vector6 e = kinematics::pose_error(tool_pose, reached);
    if (e.head<3>().norm() > kDriverIkPositionTolerance || e.tail<3>().norm() > kDriverIkOrientationTolerance)
      fail(Status::kPlugin, library_->describe() + " ik returned joints whose fk is " +
                                std::to_string(e.head<3>().norm()) + " m / " + std::to_string(e.tail<3>().norm()) +
                                " rad from the target");
  } else {
    const DriverFkModel model{this, int(n)};
    const kinematics::DlsResult r =
        kinematics::solve_ik(model, tool_pose, info_.lower, info_.upper, start, out);
    if (!r.converged)
      fail(Status::kUnreachable, "no joint vector within the limits of " + library_->describe() +
                                     " reaches the pose (numeric IK, " + std::to_string(r.starts) +
                                     " starts, " + std::to_string(r.iterations) + " iterations)");
  }
  std::memcpy(q, out, n * sizeof(double));
}

}  // namespace grasp::plugins
