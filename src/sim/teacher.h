// The teacher: demonstrations like the paper's operator, who moved the arm in gravity
// compensation to many valid grasps around the object at each demonstrated view.
//
// It samples the object's grasp hints (object.h), each hint getting its weight's share of the
// demonstrations: side grasps at various heights and azimuths, top grasps on caps, lids and
// handles, with human-like jitter in tilt and roll; moves the open hand in along the approach
// until its palm is a few millimetres from touching the object anywhere on its face;
// centres it on the object between the fingers (as a compliant hand closing would); and keeps
// only poses that pass the grasp check. Approaches whose horizontal heading is more than
// max_heading away from the direction from the arm's base to the object are not demonstrated
// (the operator stands by the robot and guides its arm).
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "sim/grasp_check.h"

namespace grasp::sim {

struct TeacherOptions {
  uint32_t count = 0;         // demonstrations wanted; 0: the object's demos_per_view
  uint64_t seed = 1;
  uint32_t max_attempts = 0;  // candidates tried at most; 0: 60 × count
  double max_heading = 100.0 * M_PI / 180.0;
  Hand hand;
};

// Tool poses in the base frame, each passing check_grasp(scene, options.hand, pose). Fewer
// than wanted when the attempts run out. Deterministic for a seed. Throws kInvalidArgument for
// a scene without object or invalid options.
std::vector<Eigen::Isometry3d> teach(const Scene& scene, const TeacherOptions& options);

}  // namespace grasp::sim
