#include "sim/teacher.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "sim/rng.h"

namespace grasp::sim {
namespace {

using Eigen::Vector3d;

double angle_diff(double a, double b) { return std::remainder(a - b, 2 * M_PI); }

// One candidate: the approach direction, the closing axis and the aimed-at point (base frame).
struct Candidate {
  Vector3d approach, closing, target;
};

bool sample_candidate(const Scene& scene, const GraspHint& h, double bearing, double max_heading, Rng& rng,
                      Candidate* out) {
  const double theta = scene.object_theta();
  const Eigen::Isometry3d& obj = scene.object_pose();
  const double z = rng.uniform(h.z_min, h.z_max);
  double closing_yaw = rng.uniform(0, 2 * M_PI);  // base frame
  const bool aligned = !h.closing_yaws.empty();
  if (aligned)
    closing_yaw = theta + h.closing_yaws[rng.below(uint32_t(h.closing_yaws.size()))] +
                  rng.uniform(-h.yaw_jitter, h.yaw_jitter);
  if (h.kind == GraspHint::Kind::kSide) {
    // Heading of the approach: perpendicular to the closing axis when aligned, else anywhere
    // the operator would guide the arm.
    double heading = bearing + rng.uniform(-max_heading, max_heading);
    if (aligned) {
      heading = closing_yaw + M_PI / 2 + (rng.uniform() < 0.5 ? M_PI : 0.0);
      if (std::abs(angle_diff(heading, bearing)) > max_heading) return false;
    }
    const double tilt = rng.uniform(0, h.tilt_max);
    out->approach = Vector3d(std::cos(heading) * std::cos(tilt), std::sin(heading) * std::cos(tilt), -std::sin(tilt));
    const Vector3d horizontal(-std::sin(heading), std::cos(heading), 0);
    const double roll = rng.uniform(-5, 5) * M_PI / 180;
    out->closing = Eigen::AngleAxisd(roll, out->approach) * horizontal;
    out->target = obj * Vector3d(h.axis.x(), h.axis.y(), z);
  } else if (h.kind == GraspHint::Kind::kRim) {
    // Down along the outer wall on the arm's side of the rim, heading inwards: the approach
    // tilted from the vertical by the wall's angle, the closing axis across the wall.
    const double limit = std::min(max_heading, 60 * M_PI / 180);
    const double heading = bearing + rng.uniform(-limit, limit);
    const double w = std::clamp(h.wall_angle + rng.uniform(-h.tilt_max, h.tilt_max), 0.0, 75 * M_PI / 180);
    const Vector3d inward(std::cos(heading), std::sin(heading), 0);
    out->approach = std::sin(w) * inward - std::cos(w) * Vector3d::UnitZ();
    const double roll = rng.uniform(-5, 5) * M_PI / 180;
    out->closing = Eigen::AngleAxisd(roll, out->approach) * (std::cos(w) * inward + std::sin(w) * Vector3d::UnitZ());
    // The pinched point: on the outer wall z below the rim's top.
    const Vector3d outward_local = obj.linear().transpose() * -inward;
    const double r = h.rim_radius - (h.rim_top - z) * std::tan(h.wall_angle);
    out->target = obj * Vector3d(h.axis.x() + r * outward_local.x(), h.axis.y() + r * outward_local.y(), z);
  } else {
    const double tilt = rng.uniform(0, h.tilt_max), dir = rng.uniform(0, 2 * M_PI);
    out->approach = Vector3d(std::sin(tilt) * std::cos(dir), std::sin(tilt) * std::sin(dir), -std::cos(tilt));
    Vector3d y0(std::cos(closing_yaw), std::sin(closing_yaw), 0);
    // A parallel jaw is symmetric: of the two closing directions take the one pointing left of
    // the arm's bearing, as a wrist that does not twist over would (consistent rotations).
    if (y0.dot(Vector3d(-std::sin(bearing), std::cos(bearing), 0)) < 0) y0 = -y0;
    y0 -= y0.dot(out->approach) * out->approach;
    out->closing = y0.normalized();
    const double r = rng.uniform(0, 0.005), phi = rng.uniform(0, 2 * M_PI);
    out->target = obj * Vector3d(h.axis.x() + r * std::cos(phi), h.axis.y() + r * std::sin(phi), z);
  }
  return true;
}

Eigen::Isometry3d pose_from(const Vector3d& approach, const Vector3d& closing, const Vector3d& origin) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Vector3d z = approach.normalized();
  const Vector3d y = (closing - closing.dot(z) * z).normalized();
  T.linear().col(0) = y.cross(z);
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = origin;
  return T;
}

}  // namespace

void require_certain_load(double load) {
  require(std::isfinite(load) && load >= 0 && load < 1, "teacher certain_load must be in [0, 1)");
}

std::vector<Eigen::Isometry3d> teach(const Scene& scene, const TeacherOptions& options) {
  const ObjectModel& object = scene.object();
  options.hand.validate();
  require(std::isfinite(options.max_heading) && options.max_heading > 0, "teacher max_heading must be > 0");
  require(std::isfinite(options.cone_share) && options.cone_share > 0 && options.cone_share <= 1,
          "teacher cone_share must be in (0, 1]");
  require(std::isfinite(options.yaw_margin) && options.yaw_margin >= 0 && options.yaw_margin <= M_PI / 4,
          "teacher yaw_margin must be in [0, pi/4] radians");
  require_certain_load(options.certain_load);
  const double max_normal_angle = options.cone_share * std::atan(options.hand.friction);
  const uint32_t wanted = options.count ? options.count : object.demos_per_view;
  const uint64_t attempts = options.max_attempts ? options.max_attempts : uint64_t(60) * wanted;
  const std::vector<GraspHint> all_hints = object.hints.empty() ? generic_hints(object.mesh) : object.hints;
  // Rim grasps are the fallback of an object no other hint demonstrates (a bowl too wide and
  // too shallow for the hand), not mixed in where side and top grasps work: mixed in (every
  // rim hint one more hint of its object), `grasp demo --seed 1 --grasp-trials 30 --mesh-dir
  // data/meshes/ycb` gave the same figures but one trial more of 180 kept by the check
  // (trained 96.67 → 97.22 %; physics closed and held unchanged), so they do not earn a share
  // of the mug's and the cup's demonstrations.
  std::vector<GraspHint> hints, fallback;
  for (const auto& h : all_hints) (h.kind == GraspHint::Kind::kRim ? fallback : hints).push_back(h);
  double total_weight = 0;
  for (const auto& h : hints) total_weight += h.weight;
  for (const auto& h : fallback) total_weight += h.weight;
  require(total_weight > 0, "object \"" + object.name + "\" has no usable grasp hints");

  const Vector3d arm = scene.arm.base_pose.translation();
  const double bearing = std::atan2(scene.object_y() - arm.y(), scene.object_x() - arm.x());
  Rng rng(options.seed);
  std::vector<Eigen::Isometry3d> poses;
  poses.reserve(wanted);

  // A kept pose must also hold with the object turned ±yaw_margin about its vertical axis:
  // the pose turned the other way about that axis, re-approached until contact as an arm
  // executing it would, passes the grasp check (the full friction cone).
  const Vector3d axis_point(scene.object_x(), scene.object_y(), 0);
  auto holds_turned = [&](const Eigen::Isometry3d& pose) {
    if (!(options.yaw_margin > 0)) return true;
    for (const double sign : {-1.0, 1.0}) {
      const Eigen::Isometry3d turned = Eigen::Translation3d(axis_point) *
                                       Eigen::AngleAxisd(sign * options.yaw_margin, Vector3d::UnitZ()) *
                                       Eigen::Translation3d(-axis_point) * pose;
      const std::optional<Eigen::Isometry3d> placed = approach_until_contact(scene, options.hand, turned, kExecuteStandoff);
      if (!placed || !check_grasp(scene, options.hand, *placed).ok()) return false;
    }
    return true;
  };

  // The keep judge's calls so far and their cap, and poses left undecided once the calls ran
  // out; `call_limit` is the cap for the hint being demonstrated (each hint's quota gets its
  // weight's share of the calls, so the first hint does not spend them all).
  uint64_t judged = 0, undecided = 0;
  const uint64_t judge_cap = options.keep_calls ? options.keep_calls : uint64_t(kKeepCallsPerDemo) * wanted;
  uint64_t call_limit = judge_cap;
  // The hand the weight rule weighs with, to decide a pose without `keep`.
  Hand weighing = options.hand;
  if (!(weighing.grip_force > 0)) weighing.grip_force = GRASP_SIM_GRIP_FORCE;
  auto certain = [&](const Eigen::Isometry3d& pose) {
    if (!(options.certain_load > 0)) return false;
    const GraspCheckResult w = check_grasp(scene, weighing, pose);
    return w.ok() && w.load_share <= options.certain_load;
  };

  // One candidate from hint h: aim, move in until the palm nearly touches (a rim grasp: until
  // the finger tips are just past the pinched point, the palm clear above the rim), centre,
  // check.
  auto attempt = [&](const GraspHint& h) {
    Candidate c;
    if (!sample_candidate(scene, h, bearing, options.max_heading, rng, &c)) return false;
    const double standoff = rng.uniform(0.003, 0.015);
    Eigen::Isometry3d pose = pose_from(c.approach, c.closing, c.target);
    if (h.kind == GraspHint::Kind::kRim) {
      pose.translation() -= (options.hand.finger_length - standoff) * c.approach.normalized();
      if (palm_clearance(scene, options.hand, pose) < 0.002) return false;  // the palm would touch
    } else {
      const std::optional<Eigen::Isometry3d> placed = approach_until_contact(scene, options.hand, pose, standoff);
      if (!placed) return false;
      pose = *placed;
    }
    const ClosingProfile p = closing_profile(scene, options.hand, pose);
    if (!p.hit) return false;
    pose.translation() += pose.linear().col(1) * ((p.y_min + p.y_max) / 2);
    const GraspCheckResult g = check_grasp(scene, options.hand, pose);
    if (!g.ok() || std::max(g.angle[0], g.angle[1]) > max_normal_angle) return false;
    // (A rim grasp is placed, not approached until contact: it is not turned.)
    if (h.kind != GraspHint::Kind::kRim && !holds_turned(pose)) return false;
    if (options.keep && !certain(pose)) {
      if (judged >= call_limit) {
        ++undecided;
        return false;
      }
      ++judged;
      if (!options.keep(scene, pose)) return false;
    }
    poses.push_back(pose);
    return true;
  };

  // Each hint gets its share of the demonstrations (by weight), so the mix of side and top
  // grasps does not depend on which family succeeds more often; a share a hint cannot fill
  // within its attempts goes to the others afterwards.
  uint64_t used = 0;
  const uint64_t per_demo = std::max<uint64_t>(1, attempts / wanted);
  // `family` until `budget` attempts in all; none found after `give_up` of them: stop.
  auto demonstrate = [&](const std::vector<GraspHint>& family, uint64_t budget, uint64_t give_up) {
    double weight = 0;
    for (const auto& h : family) weight += h.weight;
    if (family.empty() || !(weight > 0)) return;
    auto hopeless = [&] { return (poses.empty() && used >= give_up) || (options.keep && undecided >= judge_cap); };
    for (const auto& h : family) {
      const uint32_t quota = uint32_t(std::round(wanted * h.weight / weight));
      const uint64_t share = std::max<uint64_t>(1, uint64_t(std::round(double(judge_cap) * h.weight / weight)));
      call_limit = std::min(judge_cap, judged + share);
      const uint64_t undecided_before = undecided;
      uint32_t got = 0;
      for (uint64_t k = 0; k < per_demo * quota && got < quota && poses.size() < wanted && used < budget; ++k, ++used) {
        if (hopeless()) return;
        if (options.keep && undecided - undecided_before >= share) break;
        got += attempt(h);
      }
    }
    call_limit = judge_cap;
    for (; used < budget && poses.size() < wanted && !hopeless(); ++used) {
      double pick = rng.uniform(0, weight);
      size_t hi = 0;
      while (hi + 1 < family.size() && pick >= family[hi].weight) pick -= family[hi++].weight;
      attempt(family[hi]);
    }
  };
  // Side and top grasps first; when a third of the attempts found none of them and there is
  // a fallback, the fallback with a budget of its own.
  demonstrate(hints, attempts, fallback.empty() ? attempts : attempts / 3);
  if (poses.empty() && !fallback.empty()) demonstrate(fallback, used + attempts, used + attempts);
  return poses;
}

}  // namespace grasp::sim
