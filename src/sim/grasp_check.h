// The grasp check: would the hand, at a given pose, grasp the scene's object?
//
// The success criterion of end-to-end evaluation (ARCHITECTURE §6). For a tool pose in the
// base frame (hand.h), against the object's true mesh and the table, in this order:
//  1. the open hand's swept volume (palm and fingers moved in along +z from
//     approach_distance back) stays above the table top;
//  2. the object's cross-section between the finger plates is at most max_aperture wide and
//     lies between the open fingers (else a finger would land on it);
//  3. the swept palm and fingers do not penetrate the object;
//  4. closing, both plates touch the object (their first contacts, within contact_tolerance);
//  5. the object is wider than min_width there;
//  6. the mean contact normal of each plate lies within the friction cone, atan(μ), of the
//     closing axis (antipodal within friction);
//  7. with hand.grip_force > 0, the grip carries the object's weight: each finger pressing
//     with F = grip_force on pads of μ = pad_friction, the object's weight W = m (g + a)
//     (m: Scene::object_mass, a: lift_accel) has a part W_t across the closing axis, carried
//     by the pads' friction (2μF at most), and a torque τ about the closing axis — the line
//     along tool y through the middle of the two contact patches — from the object's centre
//     of mass (Scene::centre_of_mass), resisted by each patch's torsional friction μ F r, r
//     the mean distance of its contact points from their centre (a uniform pressure over the
//     patch; at least one sampled cell's). Each contact's friction is shared between the two
//     (a soft finger's limit surface, taken as an ellipse): the grip holds when
//     (W_t / 2μF)² + (τ / μF(r₊ + r₋))² <= 1. The same facts as the physics judge's pads
//     (grasp/physics.h: pad_friction × grip_force × the pad's mean lever), computed from the
//     contact the check finds instead of a simulated one.
// The first rule broken is reported, with a message saying why.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "sim/hand.h"
#include "sim/scene.h"

namespace grasp::sim {

enum class GraspFailure : int {
  kNone = 0,
  kTableCollision = 1,
  kObjectCollision = 2,
  kTooWide = 3,
  kNoContact = 4,
  kTooThin = 5,
  kFrictionCone = 6,
  kTooHeavy = 7,  // the pads' friction does not carry the weight across the closing axis
  kTurns = 8,     // the torque about the closing axis, with the weight, exceeds what the pads hold
};

const char* failure_name(GraspFailure f);

struct GraspCheckResult {
  GraspFailure reason = GraspFailure::kNone;
  std::string message;  // one line; "" when the grasp holds
  double width = 0;     // object width between the contacts, metres (0 when unknown)
  // Contact of the +y plate [0] and the −y plate [1], base frame; normals point out of the
  // object towards the plate; angles between normal and closing axis, radians.
  Eigen::Vector3d contact[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  Eigen::Vector3d normal[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  double angle[2] = {0, 0};
  // Rule 7's figures, when the check reached it (else 0): the object's mass (kg) and centre of
  // mass (base frame), the grip's load share (the ellipse's left side: above 1 fails), the
  // torque about the closing axis and what the patches resist of it alone (N·m), the weight
  // across the closing axis and what the pads' friction carries (N), and the centre of mass's
  // distance from the closing axis (m).
  double mass = 0;
  Eigen::Vector3d centre_of_mass = Eigen::Vector3d::Zero();
  double load_share = 0, torque = 0, torque_capacity = 0, weight_across = 0, friction_capacity = 0;
  double lever = 0;
  bool ok() const { return reason == GraspFailure::kNone; }
};

// Throws kInvalidArgument for a scene without object, an invalid hand or a non-rigid pose.
GraspCheckResult check_grasp(const Scene& scene, const Hand& hand, const Eigen::Isometry3d& tool_pose);

// The object's material between the finger plates, sampled along lines parallel to the
// closing axis: y_min/y_max (tool frame) of the extreme surface, hit = false when nothing is
// between the plates' x–z extent. Used by the teacher to centre a hand on its object.
struct ClosingProfile {
  bool hit = false;
  double y_min = 0, y_max = 0;
};
ClosingProfile closing_profile(const Scene& scene, const Hand& hand, const Eigen::Isometry3d& tool_pose);

// How far the palm face can move along +z before it touches the object: the smallest tool-
// frame z of the object's surface over the palm face (palm_width x (max_aperture + 2
// finger_thickness)), exact over the mesh's triangles (a grid of sampled lines misses a rim or
// an edge between them, and a guarded approach could then stop with the palm inside the
// object); +inf when nothing is ahead of the palm.
double palm_clearance(const Scene& scene, const Hand& hand, const Eigen::Isometry3d& tool_pose);

// How far the open hand's finger plates can move along +z before either touches the object:
// the smallest tool-frame z of the object's surface over a plate's footprint (finger_width
// along x, finger_thickness beyond ±max_aperture/2 along y), less finger_length; exact over
// the triangles, as palm_clearance; +inf when nothing is ahead of them.
double fingers_clearance(const Scene& scene, const Hand& hand, const Eigen::Isometry3d& tool_pose);

// A guarded approach: the pose slid along its own z axis so that the hand stops `standoff`
// before its first contact — the palm face or a finger plate's tip on the object
// (palm_clearance, fingers_clearance), or, coming down, a corner of the palm or a finger
// within table_clearance of the table top — coming in from `back` metres behind `pose`
// (rotation and the line of approach kept), as an arm's guarded move stops at any contact
// (a rim grasp's fingers stop on the container's bottom or the table, not pushed through
// them by a palm still above the rim). Empty when neither the palm's nor the fingers' path
// meets the object. Used by the teacher, and by evaluation to execute a computed grasp the
// way an arm moving in until contact would.
std::optional<Eigen::Isometry3d> approach_until_contact(const Scene& scene, const Hand& hand,
                                                        const Eigen::Isometry3d& pose, double standoff,
                                                        double back = 0.5);
// The standoff evaluation executes a computed grasp with (grasp demo, grasp.eval; sim.h's
// GRASP_SIM_EXECUTE_STANDOFF), and the teacher its turned poses: an arm moving in until its
// palm is 5 mm from the object, metres.
inline constexpr double kExecuteStandoff = 0.005;

// Distance along the unit ray (origin, dir) to the first surface of the object, or a
// negative value when the ray misses. Base frame.
double ray_cast(const TriangleMesh& mesh, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir);

}  // namespace grasp::sim
