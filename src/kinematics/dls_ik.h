// Inverse kinematics by damped least squares (Levenberg–Marquardt) with restarts.
//
// One solver for every serial arm: the plugin host runs it over a driver's forward kinematics
// with a finite-difference Jacobian (drivers that provide FK only), and the arm_dh driver runs
// it over its analytic DH Jacobian. Header-only and Eigen-only, so a driver can compile it in
// without linking libgrasp.
//
// Algorithm. The pose error e = [p* − p; log(R* Rᵀ)] (metres; radians, base frame) is driven
// to zero by steps Δq = Jᵀ (J Jᵀ + λ I)⁻¹ e, each step clamped to ±max_step per joint and the
// result projected onto the joint limits; a joint resting on a limit that the step would push
// further out is frozen for that step (its Jacobian column removed) and the step re-solved.
// λ adapts as in Levenberg–Marquardt: ×0.3 after a step that lowers |e|, ×10 after one that
// does not (the step is then retried). A start ends when
// |e_p| ≤ position_tolerance and |e_r| ≤ orientation_tolerance (converged), after
// max_iterations steps, or when λ exceeds max_damping (stuck at a limit or a singularity).
// Starts: the seed, then the middle of the limits, then uniformly random in-limit vectors
// (a fixed-seed generator, so results are reproducible). After the first solution a few more
// starts are tried (extra_starts) unless the solution came from the seed itself, and the
// solution nearest the seed wins; a revolute joint whose range exceeds 2π is moved by ±2π
// towards the seed when that stays within its limits.
//
// Defaults were chosen by measurement (README.md, "IK accuracy and cost"): over 5000 random
// reachable poses per preset (WAM, Panda, UR5) 80 steps x 100 starts found every pose, where
// 150 x 48 without freezing limit-bound joints missed 2 in 1000 WAM poses.
//
// Allocation-free: every matrix is fixed-size or bounded by kMaxJoints.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace grasp::kinematics {

inline constexpr int kMaxJoints = 16;

using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJoints, 1>;
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxJoints>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

struct DlsOptions {
  int max_iterations = 80;                // steps per start
  int max_starts = 100;                   // seed + middle + random starts
  int extra_starts = 4;                   // starts tried after the first solution
  double position_tolerance = 1e-9;       // metres
  double orientation_tolerance = 1e-9;    // radians
  double initial_damping = 1e-3;          // λ at the start of each run
  double max_damping = 1e8;               // give up a start beyond this λ
  double max_step = 0.4;                  // radians (metres) per joint per step
  uint64_t random_seed = 0x9e3779b97f4a7c15ull;
  uint32_t revolute_mask = 0xffffffffu;   // bit i set: joint i is revolute (2π wrapping)
};

struct DlsResult {
  bool converged = false;
  int iterations = 0;           // steps over all starts
  int starts = 0;               // starts run
  double position_error = 0;    // metres, of the returned q
  double orientation_error = 0; // radians, of the returned q
};

// [p* − p; log(R* Rᵀ)] for target pose `target` and current pose `pose` (4x4, base frame).
inline Vector6 pose_error(const Eigen::Matrix4d& target, const Eigen::Matrix4d& pose) {
  Vector6 e;
  e.head<3>() = target.block<3, 1>(0, 3) - pose.block<3, 1>(0, 3);
  const Eigen::Matrix3d r = target.topLeftCorner<3, 3>() * pose.topLeftCorner<3, 3>().transpose();
  const Eigen::AngleAxisd aa(r);
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

// For the chains the drivers build (arm_dh's DH chain, arm_urdf's URDF chain), whose joints
// have .lower and .upper (radians; metres for prismatic joints) and .prismatic:
//   joint_limits     their limits into lower[0..n), upper[0..n), as solve_ik takes them;
//   revolute_mask    DlsOptions::revolute_mask (bit i: joint i is revolute);
//   jacobian_column  column c of the geometric Jacobian (rows: linear velocity of tool_point,
//                    angular velocity; base frame) of a joint turning about, or sliding along,
//                    the unit `axis` through `origin`.
template <class Joints>
void joint_limits(const Joints& joints, double* lower, double* upper) {
  for (size_t i = 0; i < joints.size(); ++i) {
    lower[i] = joints[i].lower;
    upper[i] = joints[i].upper;
  }
}

template <class Joints>
uint32_t revolute_mask(const Joints& joints) {
  uint32_t mask = 0;
  for (size_t i = 0; i < joints.size(); ++i)
    if (!joints[i].prismatic) mask |= 1u << i;
  return mask;
}

inline void jacobian_column(Jacobian& out, Eigen::Index c, const Eigen::Vector3d& axis, const Eigen::Vector3d& origin,
                            const Eigen::Vector3d& tool_point, bool prismatic) {
  if (prismatic) {
    out.block<3, 1>(0, c) = axis;
    out.block<3, 1>(3, c).setZero();
  } else {
    out.block<3, 1>(0, c) = axis.cross(tool_point - origin);
    out.block<3, 1>(3, c) = axis;
  }
}

namespace detail {

// splitmix64: small, fast, good enough for restart seeds.
inline uint64_t next_random(uint64_t& state) {
  uint64_t z = (state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

inline double uniform(uint64_t& state) { return double(next_random(state) >> 11) * 0x1.0p-53; }

inline void clamp_to_limits(JointVector& q, const double* lower, const double* upper) {
  for (Eigen::Index i = 0; i < q.size(); ++i) q[i] = std::min(std::max(q[i], lower[i]), upper[i]);
}

constexpr double kTwoPi = 6.283185307179586476925286766559;

// Moves revolute joints by multiples of 2π towards the seed while staying within limits.
inline void wrap_towards(JointVector& q, const JointVector& seed, const double* lower,
                         const double* upper, uint32_t revolute_mask) {
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    if (!((revolute_mask >> i) & 1u)) continue;
    const double k = std::round((seed[i] - q[i]) / kTwoPi);
    for (double shift : {k * kTwoPi, (k - 1) * kTwoPi, (k + 1) * kTwoPi}) {
      const double c = q[i] + shift;
      if (c >= lower[i] && c <= upper[i] && std::abs(c - seed[i]) < std::abs(q[i] - seed[i])) q[i] = c;
    }
  }
}

}  // namespace detail

// Solves for q (model.dof() values) with model.pose(q, T) == target.
//
// Model: int dof() const;
//        void pose(const JointVector& q, Eigen::Matrix4d& T) const;           // forward kinematics
//        void jacobian(const JointVector& q, const Eigen::Matrix4d& T, Jacobian& J) const;
//          // geometric Jacobian (rows: linear velocity of the tool point, angular velocity),
//          // base frame, at q whose pose is T
// Model calls may throw; the exception propagates. `seed` and `q_out` hold dof values;
// q_out is written only when the result converged.
template <class Model>
DlsResult solve_ik(const Model& model, const Eigen::Matrix4d& target, const double* lower,
                   const double* upper, const double* seed, double* q_out,
                   const DlsOptions& options = DlsOptions()) {
  const int n = model.dof();
  DlsResult result;
  JointVector seed_q(n), q(n), q_try(n), best(n), dq(n);
  for (int i = 0; i < n; ++i) seed_q[i] = seed[i];
  Eigen::Matrix4d pose, pose_try;
  Jacobian jac(6, n), active(6, n);
  uint64_t rng = options.random_seed;
  bool have_best = false;
  bool best_from_seed = false;
  double best_distance = 0;
  int starts_after_solution = 0;

  for (int start = 0; start < options.max_starts; ++start) {
    if (have_best && (best_from_seed || starts_after_solution >= options.extra_starts)) break;
    if (have_best) ++starts_after_solution;
    if (start == 0) {
      q = seed_q;
    } else if (start == 1) {
      for (int i = 0; i < n; ++i) q[i] = 0.5 * (lower[i] + upper[i]);
    } else {
      for (int i = 0; i < n; ++i) q[i] = lower[i] + detail::uniform(rng) * (upper[i] - lower[i]);
    }
    detail::clamp_to_limits(q, lower, upper);
    ++result.starts;

    model.pose(q, pose);
    Vector6 e = pose_error(target, pose);
    double err = e.squaredNorm();
    double lambda = options.initial_damping;
    bool converged = false;
    bool need_jacobian = true;
    for (int it = 0; it < options.max_iterations; ++it) {
      if (e.head<3>().norm() <= options.position_tolerance &&
          e.tail<3>().norm() <= options.orientation_tolerance) {
        converged = true;
        break;
      }
      if (lambda > options.max_damping) break;
      ++result.iterations;
      if (need_jacobian) model.jacobian(q, pose, jac);
      // Joints resting on a limit and pushed outwards are frozen (their column removed) and
      // the step re-solved, so the others compensate instead of the clamp eating the step.
      active = jac;
      for (int pass = 0; pass < 3; ++pass) {
        Eigen::Matrix<double, 6, 6> a = active * active.transpose();
        a.diagonal().array() += lambda;
        const Vector6 y = a.ldlt().solve(e);
        dq.noalias() = active.transpose() * y;
        bool froze = false;
        for (int i = 0; i < n; ++i) {
          const bool at_lower = q[i] <= lower[i] && dq[i] < 0, at_upper = q[i] >= upper[i] && dq[i] > 0;
          if ((at_lower || at_upper) && !active.col(i).isZero(0)) {
            active.col(i).setZero();
            froze = true;
          }
        }
        if (!froze) break;
      }
      for (int i = 0; i < n; ++i)
        if (active.col(i).isZero(0)) dq[i] = 0;
      const double largest = dq.cwiseAbs().maxCoeff();
      if (largest > options.max_step) dq *= options.max_step / largest;
      q_try = q + dq;
      detail::clamp_to_limits(q_try, lower, upper);
      model.pose(q_try, pose_try);
      const Vector6 e_try = pose_error(target, pose_try);
      const double err_try = e_try.squaredNorm();
      if (err_try < err) {
        q = q_try;
        pose = pose_try;
        e = e_try;
        err = err_try;
        lambda = std::max(lambda * 0.3, 1e-12);
        need_jacobian = true;
      } else {
        lambda *= 10;
        need_jacobian = false;
      }
    }
    if (!converged &&
        !(e.head<3>().norm() <= options.position_tolerance &&
          e.tail<3>().norm() <= options.orientation_tolerance))
      continue;

    detail::wrap_towards(q, seed_q, lower, upper, options.revolute_mask);
    const double distance = (q - seed_q).squaredNorm();
    if (!have_best || distance < best_distance) {
      best = q;
      best_distance = distance;
      best_from_seed = (start == 0);
      result.position_error = e.head<3>().norm();
      result.orientation_error = e.tail<3>().norm();
    }
    have_best = true;
  }
  result.converged = have_best;
  if (have_best)
    for (int i = 0; i < n; ++i) q_out[i] = best[i];
  return result;
}

}  // namespace grasp::kinematics
