// The physics judge's C++ core: the MuJoCo model of a grasp trial (MJCF text) and the trial.
// Shared by libgrasp_physics's C ABI (capi.cpp, include/grasp/physics.h) and the Python
// module (grasp.sim.PhysicsJudge). The only code in the project that includes MuJoCo is
// src/physics/*.cpp; this header does not. It uses no part of libgrasp: the callers give it
// the scene's geometry.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "grasp/physics.h"
#include "sim/solid.h"

namespace grasp::physics {

// A status (GRASP_E_*) and a message: what the core throws, the C ABI returns and keeps for
// grasp_physics_error_message, and the Python module raises as grasp's error of that status.
struct Failure {
  int status;
  std::string message;
};
[[noreturn]] void fail(int status, const std::string& message);

// What the model is built from: the object's mesh (object frame), its mass and the table.
struct SceneGeometry {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<uint32_t, 3>> triangles;
  double mass = 0;  // kg, the object's own (grasp_sim_object_mass); 0: density × enclosed volume
  double table_height = 0;
  Eigen::Vector2d table_center = Eigen::Vector2d::Zero(), table_size = Eigen::Vector2d::Zero();
  bool same_as(const SceneGeometry& o) const {
    return vertices == o.vertices && triangles == o.triangles && mass == o.mass && table_height == o.table_height &&
           table_center == o.table_center && table_size == o.table_size;
  }
};

// One convex piece of an object (decompose): points whose convex hull is the piece.
struct ConvexPart {
  std::vector<Eigen::Vector3d> vertices;
};

// An approximate convex decomposition of the closed mesh `g` into at most `parts` pieces:
// the solid voxelised (about 48 voxels along its longest side, at least 2 mm; inside by the
// parity of vertical rays, so face orientation does not matter), the inside voxels clustered
// by k-means (seeded by farthest points from the centre), each piece the convex hull of its
// cluster's boundary voxel centres and of the mesh vertices nearest to it. A mug's handle and
// a drill's trigger guard keep their openings where the single hull fills them. Empty when
// nothing is inside. Deterministic.
std::vector<ConvexPart> decompose(const SceneGeometry& g, uint32_t parts);

// Symbolic name of a trial's reason (GRASP_PHYSICS_*: "ok", "no_contact", ...; "unknown"),
// and of its closed_reason (GRASP_PHYSICS_CLOSED*: "closed", "one_side", ...).
const char* reason_name(int reason);
const char* closed_reason_name(int closed_reason);

// The trial's procedure (include/grasp/physics.h), its fixed parts.
// The object settles on the table this long before the hand moves: critically damped soft
// contacts of 0.004 s come to rest within a few time constants.
constexpr double kSettleTime = 0.05;
// The free-space part of the approach ends this far (m) before the hand's first touch on its
// way in, found by sweeping the hand along its approach in kSweepStep steps, then kSweepFine
// (m): no part of it is thinner than a coarse step along the approach. The guarded move takes
// it from there.
constexpr double kGuardDistance = 0.002;
constexpr double kSweepStep = 0.004;
constexpr double kSweepFine = 0.0005;
// A finger presses on the object when its contact force with it is at least this share of
// grip_force: a finger stopped by something else (the table, its limit) and brushing the
// object does not count as closing on it.
constexpr double kPressingShare = 0.25;
// Object–table Coulomb μ: cardboard or plastic on wood or laminate, 0.3–0.5.
constexpr double kTableFriction = 0.5;
// MuJoCo's ratio of frictional to normal impedance (elliptic cones): 1 is its default, at
// which a box held at 80 % of its friction limit crept down the pads (tests/physics).
constexpr double kImpratio = 10;

// The inertia a jaw finger's drive adds to its slide, kg: a geared finger carries its motor's
// rotor inertia times the square of the reduction (the BH8's 125:1 makes a rotor of about
// 1e-6 kg m² weigh about 1 kg at its fingertip). Without it a 50 g plate chatters on a stiff
// contact at 2 ms steps and a box held at half its friction limit crept 5 mm in the hold;
// with 0.1 kg (twice the plate) 0.1 mm, and more changes little (tests/physics).
constexpr double kJawArmature = 0.1;

// A pad: small spheres standing kPadProud (m) proud of a finger's inner face, one at the
// centre of each of `across` × `along` equal cells of the face (width × length), so that a
// flat face pressed on the pad loads every sphere alike, as a uniform pressure loads each
// cell. Offsets from the face's centre, (across, along), m.
constexpr double kPadProud = 0.001;
struct PadGrid {
  int across, along;
};
// 2 × 2 on the jaw's 2.5 × 7 cm plate: a lever of 18.6 mm against the continuous pad's 19.4 mm
// (2 × 3: 18.2 mm, and a trial a quarter dearer: each sphere is a contact pair to test).
constexpr PadGrid kJawPad{2, 2};
constexpr PadGrid kBarrettPad{2, 2};  // each Barrett link (2.5 × 7 and 2.5 × 5.5 cm)
std::vector<Eigen::Vector2d> pad_cells(PadGrid grid, double width, double length);
// The spheres' radius on a face `width` wide: 4 mm, or less on a narrow finger.
double pad_radius(PadGrid grid, double width);
// The mean distance of a pad's spheres from its centre, m: its torsional lever. The pad
// resists pad_friction × (normal force) × this about its normal before it turns.
double pad_lever(PadGrid grid, double width, double length);
// The object's mass properties are its mesh's as a solid of uniform density (sim/solid.h, the
// grasp check's formula too), whichever shape it collides as: the convex hull's own would put
// a drill's centre of mass in its filled-in trigger guard. A solid that is not to be trusted
// (sim::solid_trusted: a mesh wound inconsistently or not closed) weighs as its hull
// (MuJoCo's mass properties of the convex shapes it collides as).
using sim::SolidProperties;

// The options checked (fail(GRASP_E_INVALID_ARGUMENT) naming the first bad field, GRASP_E_VERSION
// for a struct_size this library does not know) and the hand filled in (GRASP_SIM_HAND_INIT
// for NULL).
struct Options {
  grasp_physics_options o;
  grasp_sim_hand hand;
};
Options checked_options(const grasp_physics_options* options);
// The jaw's torsional capacity with these options (grasp_physics_pad_capacity), N·m.
double pad_capacity(const Options& o);

// The angle (rad) an object whose vertices are `vertices` (in a frame whose z is up), standing
// on its lowest points (within 2 mm of them), can be tilted before its centre of mass `com`
// (the same frame) passes over the edge of what it stands on: atan(the centre's horizontal
// distance to the nearest edge of those points' convex hull / its height). 0 when the centre
// is not over them. The trial takes the vertices as the object rests on the table: a scan
// whose base is not level in its own frame stands on its rim, not on its lowest points there.
double tipping_angle(const std::vector<Eigen::Vector3d>& vertices, const Eigen::Vector3d& com);

// MuJoCo's preallocated contact and constraint-row capacity (<size nconmax njmax>). MuJoCo
// 2.2 sizes dense constraint matrices by njmax² and clears them on every mj_resetData, so
// the capacity is a cost on every trial: at njmax 3000 that clearing was a third of a trial's
// time (perf, the YCB mug bench). A trial needs far fewer (the hull on the table, four pads
// and a plate per finger, the palm); one that runs out is reported unstable, not simulated
// with contacts dropped.
constexpr int kMaxContacts = 100;
constexpr int kMaxConstraintRows = 500;

// The Barrett BH8-280's finger (GraspIt's Barrett.xml, data/arms/README.md): the proximal
// link 5° above the palm plane at angle 0 (θ = d1 + 5°: the flat, fully open hand), the
// distal link 40° further closed, turning a third of the proximal angle (θ = d1/3 + 40°),
// the proximal range to 144°; the motor's torque is grip_force at the fingertip of the
// straight finger (70 + 55 mm). A trial's hand is pre-shaped — the proximal joints at 45°
// and opening no further, the fingertips then about 16 cm apart and 11 cm out from the palm —
// as an operator pre-shapes the BH8 before an approach (a flat hand's fingers would sweep
// the table). Radians, metres.
constexpr double kBarrettOpenTilt = 5.0 * M_PI / 180.0;
constexpr double kBarrettDistalOffset = 40.0 * M_PI / 180.0;
constexpr double kBarrettProximalRange = 144.0 * M_PI / 180.0;
constexpr double kBarrettPreshape = 45.0 * M_PI / 180.0;
constexpr double kBarrettLever = 0.125;
constexpr double kBarrettFingerWidth = 0.025;
// The finger's proximal joint kBarrettBase from the palm's centre in the palm plane; its
// links kBarrettProximal and kBarrettDistal long, kBarrettLinkThickness / 2 from the link's
// centre line to its inner face (the pads stand kPadProud proud of it).
constexpr double kBarrettBase = 0.05;
constexpr double kBarrettProximal = 0.070;
constexpr double kBarrettDistal = 0.055;
constexpr double kBarrettLinkThickness = 0.018;

// What the executor is told beyond the tool pose (grasp/eval.h's grasp_eval_plan): the
// object's observed width between the fingers (m, along the closing axis) and depth over the
// palm (m, along the approach beyond where the palm meets it); 0: not known.
struct TrialPlan {
  double width = 0, depth = 0;
};

// The Barrett pre-shaped for an object (grasp_physics_barrett_spread). At spread 0 the
// opposing fingertips meet at the palm's centre line, their inner faces 8.5 cm from the palm,
// with the proximal links' inner faces barrett_meeting_gap() apart (8.0 cm; both from the
// kinematics above). An object narrower than that gap and ending before that depth, gripped
// with the palm on it, lies between the proximal links; the distal links close behind it and
// the fingers stop against each other without pressing on it (a recorded trial of the
// 6.4 cm water bottle). Such an object is gripped with fingers 1 and 2 spread
// kBarrettThinSpread, where they close past finger 3 and wrap it. Spread on a deep object the
// hand does worse than at 0, so the depth decides too; one view sees the near part of it, and
// the plan's depth is what was seen: below kBarrettShallowSeen it is taken as shallow.
// Both constants were chosen on seed 1's end-to-end grasps (grasp demo's placements):
//   - kBarrettThinSpread on the built-in plastic and water bottles (20 trials): held 1 of 20
//     at spread 0, 9 at 0.6, 11 at 0.7, 18 at 0.75, 20 at 0.8, 16 at 0.85, 14 at 0.9, 8 at
//     1.0, 0 at 1.2 rad;
//   - kBarrettShallowSeen on 11 built-in and 7 YCB objects (180 trials, each judged at spread
//     0 and 0.8 and the rule applied): held 128 at spread 0 always, 138 with the kinematic
//     depth (8.5 cm), 145 at 7 cm, 147 at 6.5 cm, 145 at 6 cm, 140 at 5.5 cm. The built-in
//     bottles were seen 3.7-5.8 cm deep (6.4-6.8 cm round), the YCB bleach, windex and
//     mustard bottles, held at spread 0, 6.3 cm and more.
// A width or depth of 0 (not observed), or an object wider or seen deeper, keeps
// options.spread.
constexpr double kBarrettThinSpread = 0.8;
constexpr double kBarrettShallowSeen = 0.065;
double barrett_meeting_gap();
double barrett_spread(const Options& o, const TrialPlan& plan);
// A plan of that width and depth, checked (fail(GRASP_E_INVALID_ARGUMENT) naming the figure
// not in [0, 10] m).
TrialPlan checked_plan(double width, double depth);

// The MJCF text of the trial model: table, object (mass `mass`), the hand at the origin (its
// pose is set per trial). Names the trial uses: bodies "object", "hand", "target"; joints
// "object", "hand"; geoms "table", "object"; per finger K (1, 2; the Barrett's 3 too) the
// closing joint "fK_close" (the jaw's slide, the Barrett's proximal hinge) driven by motor
// "fK" (ctrl −1 open, +1 closing), the finger's bodies named "fK..." and sites "fK_base",
// "fK_knuckle", "fK_tip" along its inner face; the Barrett's spread joint "f1_spread" held by
// position actuator "spread".
// `parts` not empty: the object collides as those convex pieces instead of its hull. Either
// way its mass properties are its solid's (solid_properties).
std::string trial_mjcf(const SceneGeometry& g, const Options& opt, double mass, const SolidProperties& solid,
                       const std::vector<ConvexPart>& parts = {});

// Rigid transform from a row-major 4x4 (fail(GRASP_E_INVALID_ARGUMENT) naming `what` otherwise).
Eigen::Isometry3d rigid_pose(const double m[16], const char* what);

// A judge: the options, and the MuJoCo model of the last scene geometry it was given, built on
// first use and rebuilt only when the geometry changes. Not thread-safe: one per thread.
class Judge {
 public:
  explicit Judge(const Options& options);
  ~Judge();
  Judge(const Judge&) = delete;
  Judge& operator=(const Judge&) = delete;

  // One trial (include/grasp/physics.h): the object at `object_pose`, the planned `tool` pose,
  // both in the base frame. A failed grasp is a result with its reason; bad input fail()s.
  // With `record`: the states of the trial (include/grasp/physics.h, grasp_physics_state) at
  // its start, every `interval` seconds (at least one step) and at the end of each phase,
  // appended; recording does not change the trial.
  // `plan`: what the executor knows of the object (the Barrett's spread follows from it).
  grasp_physics_result trial(const SceneGeometry& g, const Eigen::Isometry3d& object_pose, const Eigen::Isometry3d& tool,
                             const TrialPlan& plan = {}, std::vector<grasp_physics_state>* record = nullptr,
                             double interval = 0.02);
  // The MJCF of the model for `g` (built if needed, so that its mass is known).
  std::string mjcf(const SceneGeometry& g);

 private:
  struct Model;
  void build(const SceneGeometry& g);
  Options options_;
  std::unique_ptr<Model> model_;
};

// Judges for many threads at once (the teacher's filter, include/grasp/physics.h's
// grasp_physics_filter and grasp.sim.PhysicsFilter): each trial takes an idle judge (a new one
// when none is) and gives it back, so a judge keeps the model of the object it last saw.
// Thread-safe.
class JudgePool {
 public:
  explicit JudgePool(const Options& options) : options_(options) {}
  grasp_physics_result trial(const SceneGeometry& g, const Eigen::Isometry3d& object_pose, const Eigen::Isometry3d& tool);
  // Trials run and how many held, since the pool was made.
  uint64_t trials() const { return trials_.load(); }
  uint64_t held() const { return held_.load(); }

 private:
  const Options options_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<Judge>> idle_;
  std::atomic<uint64_t> trials_{0}, held_{0};
};

}  // namespace grasp::physics
