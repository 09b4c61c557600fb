// The teacher: demonstrations like the paper's operator, who moved the arm in gravity
// compensation to many valid grasps around the object at each demonstrated view.
//
// It samples the object's grasp hints (object.h), each hint getting its weight's share of the
// demonstrations: side grasps at various heights and azimuths, top grasps on caps, lids and
// handles, with human-like jitter in tilt and roll; moves the open hand in along the approach
// until its palm is a few millimetres from touching the object anywhere on its face;
// centres it on the object between the fingers (as a compliant hand closing would); and keeps
// only poses that pass the grasp check with a margin: both contact normals within cone_share
// of the friction cone, as a demonstrator shows firm grasps rather than ones at the edge of
// slipping (a pose the check accepts with a normal 25° off the closing axis, μ = 0.5 allowing
// 26.6°, fails when the object is met 5 mm aside), and that still hold with the object turned
// a few degrees (yaw_margin), as a demonstrator shows grasps that do not depend on meeting the
// object exactly as shown. Approaches whose horizontal heading is more than
// max_heading away from the direction from the arm's base to the object are not demonstrated
// (the operator stands by the robot and guides its arm).
#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <vector>

#include "sim/grasp_check.h"

namespace grasp::sim {

// TeacherOptions::certain_load's default (grasp/sim.h gives its measurement).
constexpr double kCertainLoad = GRASP_SIM_DEMO_FILTER_CERTAIN_LOAD;

// Calls of TeacherOptions::keep per demonstration wanted, at most, when keep_calls is 0.
constexpr uint32_t kKeepCallsPerDemo = 3;

struct TeacherOptions {
  uint32_t count = 0;         // demonstrations wanted; 0: the object's demos_per_view
  uint64_t seed = 1;
  uint32_t max_attempts = 0;  // candidates tried at most; 0: 60 × count
  double max_heading = 100.0 * M_PI / 180.0;
  // Kept poses have both contact normals within cone_share · atan(hand.friction) of the
  // closing axis; 1: every pose the grasp check accepts. Default 0.7, by measurement
  // (`grasp demo`, grasp success trained / similar novel / completely novel):
  //   cone_share 1     built-in objects 98.3 / 88.3 / 90.0 %   YCB scans 85.0 / 73.3 / 50.0 %
  //   cone_share 0.7   built-in objects  100 / 91.7 /  100 %   YCB scans 91.7 / 80.0 / 50.0 %
  //   cone_share 0.5   built-in objects 96.7 / 91.7 /  100 %   YCB scans 93.3 / 80.0 / 45.0 %
  // (the YCB mug went 5 → 8 of 10 and the drill 6 → 8: the generic hints aim at the bounding
  // box's centre, beside the mug's axis, and many accepted poses were at the cone's edge).
  double cone_share = 0.7;
  // Kept poses (other than rim grasps, which are placed, not approached) also pass the grasp
  // check, with the full friction cone, with the object turned ±yaw_margin radians about its
  // vertical axis: the pose turned the other way about that axis and re-approached until
  // contact (kExecuteStandoff), as an arm executing it would. Layer 2 estimates the rotation
  // to a few degrees, and a demonstration at the edge of holding — a plate on the YCB mug's
  // handle, met 2° off, touches the handle's side 40–75° off the closing axis — fails when
  // the object is met that far off. 0: not checked; at most π/4. Default 5°, chosen on seed 1
  // (`grasp demo --grasp-trials 30`, grasp success trained / similar novel / completely novel):
  //   yaw_margin 0    built-in 93.9 / 90.0 / 96.7 %   YCB scans 90.0 / 86.7 / 90.0 %
  //   yaw_margin 3°                                   YCB scans 96.1 / 86.7 / 90.0 %
  //   yaw_margin 5°   built-in 94.4 / 90.6 / 96.7 %   YCB scans 95.6 / 87.8 / 90.0 %
  //   yaw_margin 8°                                   YCB scans 96.7 / 86.7 / 88.3 %
  // (the YCB mug 20 → 29 of 30, the drill 23 → 28); on the seeds nothing was tuned on, the
  // README's table.
  double yaw_margin = 5.0 * M_PI / 180.0;
  Hand hand;
  // Optional: a last judge of a pose that passed every check above — e.g. the MuJoCo trial of
  // libgrasp_physics (grasp_physics_filter_keep), so that only demonstrations that hold in
  // physics are kept; false drops the pose. Called from the thread calling teach() — training
  // sets teach on several threads at once, so it must be thread-safe. An exception it throws
  // ends teach().
  std::function<bool(const Scene&, const Eigen::Isometry3d&)> keep;
  // Cheap checks first: with `keep`, a pose the grasp check's weight rule (rule 7) finds
  // carrying its load with room to spare — load share at most certain_load, weighed with the
  // hand's grip facts (GRASP_SIM_GRIP_FORCE when hand.grip_force is 0: the physics judge's
  // grip) — is kept without asking `keep`. 0: every pose is judged by `keep`.
  double certain_load = kCertainLoad;
  // Calls of `keep` per teach() at most; 0: kKeepCallsPerDemo × count. Once they are spent, a
  // pose certain_load does not decide is dropped, and teaching stops when as many more have
  // been dropped so: an object whose grasps `keep` must judge gets fewer demonstrations
  // rather than an unbounded number of trials.
  uint32_t keep_calls = 0;
};

// Throws kInvalidArgument unless `load` is a valid TeacherOptions::certain_load, [0, 1).
void require_certain_load(double load);

// Tool poses in the base frame, each passing check_grasp(scene, options.hand, pose). Fewer
// than wanted when the attempts run out. Deterministic for a seed. Throws kInvalidArgument for
// a scene without object or invalid options.
std::vector<Eigen::Isometry3d> teach(const Scene& scene, const TeacherOptions& options);

}  // namespace grasp::sim
