// One grasp trial of the paper's protocol, and the rules every experiment shares: where an
// object is placed, where the grasp point p_g is taken, which seeds a trial's frame is rendered
// with, how a grasp is judged. The C ABI (include/grasp/eval.h), `grasp demo` and Python's
// grasp.eval all run trials through TrialRunner, so each rule is written here once.
//
// A trial: place the object in the simulated scene, render a noisy stereo frame, take p_g as a
// user clicking the object would (grasp_point), orient on it (with the fit check for the hand
// the grasps are checked with, unless asked not to), and where asked execute the pose — IK on
// the arm, the hand moved in along its approach until contact, the geometric grasp check — and
// try the same planned pose in physics when a judge is given. A runner's one generator draws
// every placement and noise seed, so a run is a function of its seed.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/arm.h"
#include "grasp/eval.h"
#include "core/model.h"
#include "sim/grasp_check.h"
#include "sim/hand.h"
#include "sim/noise.h"
#include "sim/scene.h"

namespace grasp::eval {

// The protocol's placements, grasp/eval.h's GRASP_EVAL_* (there with their reasons): random
// placements at x ∈ [kPlaceX0, kPlaceX0 + kPlaceXSpan], y ∈ [kPlaceY0, kPlaceY0 + kPlaceYSpan],
// any θ, drawn again while under kInView of the object's pixels are measured (at most
// kMaxDraws draws); end-to-end grasps at (kGraspX, kGraspY), turned to evenly spaced angles.
inline constexpr double kInView = GRASP_EVAL_IN_VIEW_SHARE;
inline constexpr double kPlaceX0 = GRASP_EVAL_PLACE_X_MIN, kPlaceXSpan = GRASP_EVAL_PLACE_X_SPAN;
inline constexpr double kPlaceY0 = GRASP_EVAL_PLACE_Y_MIN, kPlaceYSpan = GRASP_EVAL_PLACE_Y_SPAN;
inline constexpr int kMaxDraws = GRASP_EVAL_MAX_DRAWS;
inline constexpr double kGraspX = GRASP_EVAL_GRASP_X, kGraspY = GRASP_EVAL_GRASP_Y;

// Rotational symmetry of an object about the vertical, by name: 0 a solid of revolution
// (rotation is meaningless), n ≥ 2 a turn by 360°/n maps it onto itself, 1 none. The built-ins
// report theirs; the YCB scans of data/meshes/ycb by inspection (trial.cpp); other names 1.
int symmetry_order(const std::string& name);
// Rotation error modulo the object's symmetry, degrees; -1 when rotation is meaningless.
double rotation_error_deg(const std::string& name, double estimate, double truth);
// A rotation estimate is right within one view step when its error is below 1.5 steps (the
// true view or a neighbour); count_within_step: how many of `errors_deg` are.
inline bool within_one_step(double error_deg, double step_deg) { return error_deg < 1.5 * step_deg; }
size_t count_within_step(const std::vector<double>& errors_deg, double step_deg);

// p_g as a user would click it on an organized frame of width × height pixels (`xyz` 3 floats
// per pixel, packed; `label` the renderer's truth, sim::kLabelObject on the object): the
// measured object pixel nearest the centre of the object's pixels (*pixel = v·width + u), its
// point read as a viewer reads the depth under a cursor — the per-axis median of the measured
// object points in the 5 × 5 pixels around it, so that a click on a stray stereo match (one
// point thrown far along its ray) still lands on the surface. False when no object pixel is
// measured.
bool grasp_point(const float* xyz, const uint8_t* label, uint32_t width, uint32_t height, double p[3],
                 uint32_t* pixel);

// Angle of end-to-end trial k of `rotations` (rad): evenly spaced, half a step off zero.
double grasp_angle(int k, int rotations);

// What a physics judge says of one planned pose: its reasons (0: held / closed) and their
// names, the object's mass (kg) and a one-line message.
struct PhysicsVerdict {
  int held = -1, closed = -1;
  std::string held_name, closed_name, message;
  double mass = 0;
};
// What the executing hand is told (grasp/eval.h's grasp_eval_plan): the planned tool pose
// (base frame), whether layer 3's fit check found the hand fits, and the observed object's
// width between the fingers and depth over the palm (m; 0: not known).
struct Plan {
  Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();
  bool fits = false;
  double width = 0, depth = 0;
};
// A judge: the scene (its object placed) and the plan. Throws grasp::Error when the trial
// cannot run.
using PhysicsJudge = std::function<PhysicsVerdict(const sim::Scene& scene, const Plan& plan)>;

struct RunnerOptions {
  uint64_t seed = 1;       // the run's seed: every placement and noise seed follows from it
  bool fit_check = true;   // layer 3's fit check for `hand` (grasp demo --no-fit-check: off)
  uint32_t prefer_centred = 0;  // with the fit check: HandFit::prefer_centred (grasp demo --prefer-centred)
  const Arm* arm = nullptr;  // borrowed: IK of executed trials; null: executed without IK
  sim::Hand hand;          // executes and checks the grasps (and the fit check's hand)
  sim::NoiseParams noise;  // the stereo noise frames are rendered with
  double standoff = sim::kExecuteStandoff;  // the executing arm stops this far before contact (m)
  PhysicsJudge physics;    // empty: the geometric check alone
};

// What one trial came to.
struct Trial {
  double x = 0, y = 0, theta = 0;  // the placement (m, m, rad)
  uint64_t render_seed = 0;        // the noise seed of its frame (sim::render)
  bool out_of_view = false;        // fewer than kInView of the object's pixels measured
  bool oriented = false;
  std::string cls;                 // the class orient gave ("" when not oriented)
  double confidence = 0, class_probability = -1;  // layer 1's (OrientResult)
  double alpha_g = 0;
  double ms_total = 0;             // orient's time
  uint32_t fit_tried = 0, fits = 0;  // layer 3's fit check (0 when off)
  double fit_width = 0, fit_depth = 0, fit_yaw = 0;
  double p_g[3] = {0, 0, 0};
  uint32_t pixel = 0;              // p_g's pixel, v·width + u
  double pose[16] = {0};           // the planned tool pose, row-major (when oriented)
  Status ik = Status::kInternal;   // kOk / kUnreachable when executed; kInternal: not executed
  int grasp = -1;                  // sim::GraspFailure of the check; -1: not checked
  std::string failure;             // why the trial failed ("" when the check holds)
  PhysicsVerdict physics;          // held/closed -1: not tried (no judge, not oriented, unreachable)
  // The check's verdict: oriented, reachable, and the grasp check holds.
  bool success() const { return oriented && ik == Status::kOk && grasp == int(sim::GraspFailure::kNone); }
};

// Orient-stage times of every trial a runner oriented (ms each).
struct Timings {
  std::vector<double> pre, cls, rot, app, ik, total;
};

class TrialRunner {
 public:
  // `model` trained; `scene` borrowed (its camera, table and arm placement; the runner places
  // its object), it must outlive the runner.
  TrialRunner(std::shared_ptr<const Model> model, sim::Scene& scene, RunnerOptions options);

  // The object at (x, y) m turned by theta rad. `execute`: with IK, executed, checked and
  // judged. `need_view`: give up (out_of_view) when fewer than kInView of the object's pixels
  // are measured.
  Trial run(std::shared_ptr<const sim::ObjectModel> object, double x, double y, double theta, bool execute,
            bool need_view = false);
  // A random placement the stereo camera sees (kPlace*, kMaxDraws), not executed.
  Trial placed(std::shared_ptr<const sim::ObjectModel> object);

  size_t redrawn() const { return redrawn_; }  // placements drawn again, outside the view
  bool judges_physics() const { return bool(options_.physics); }
  const Timings& timings() const { return timings_; }
  const Model& model() const { return *model_; }
  uint32_t image_width() const { return scene_.camera.width; }

 private:
  double measured_share() const;
  double next();

  std::shared_ptr<const Model> model_;
  sim::Scene& scene_;
  RunnerOptions options_;
  uint64_t state_;
  std::vector<float> xyz_;
  std::vector<uint8_t> rgb_, label_;
  OrientWorkspace ws_;
  OrientResult r_;
  Timings timings_;
  size_t redrawn_ = 0;
};

}  // namespace grasp::eval
