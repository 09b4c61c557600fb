// A serial arm as the pipeline sees it: enough to turn the chosen tool pose into joint angles.
// The plugin host implements it over a driver's function table (and its numeric IK fallback);
// tests may implement it directly.
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace grasp {

// Largest number of joints an arm may have.
inline constexpr uint32_t kMaxDof = 16;

class Arm {
 public:
  virtual ~Arm() = default;

  // Number of joints, 1..kMaxDof.
  virtual uint32_t dof() const = 0;

  // Joint vector q[0..dof) (radians for revolute joints, metres for prismatic ones) within the
  // joint limits whose forward kinematics is `tool_pose` (tool frame of ARCHITECTURE §2 in the
  // base frame), preferring the solution nearest `seed` (dof values, or nullptr: the arm's
  // current joints). Writes q and returns on success. Throws Error(kUnreachable) when no
  // in-limit solution reaches the pose, Error(kPlugin) when the driver fails.
  // Thread safety: implementations must allow concurrent calls (the host serialises calls
  // into a driver that is not thread-safe). Must not allocate after the first call (orienting
  // is allocation-free in steady state).
  virtual void inverse_kinematics(const Eigen::Matrix4d& tool_pose, const double* seed,
                                  double* q) const = 0;
};

}  // namespace grasp
