// Layer 3's fit check: which of the nearest demonstrations the hand fits around.
//
// Layer 3's fit check (not in the paper; off unless a hand is given): a novel object is
// oriented with the demonstrations of the class it resembles, and the nearest of them may
// close the hand across a face the hand cannot span (the YCB cracker box, 16 cm wide, taken
// for the can whose demonstrations close from every side). With HandFit::max_aperture > 0,
// of the `candidates` demonstrations of the chosen view nearest p_p − p_m (approach.h's
// ApproachTable::nearest, nearest first) it takes the first around which the hand fits the
// observed object:
//   - the hand at the demonstration's pose, brought back, moved along its approach axis (tool
//     z) until its palm face meets the observed points ahead of it (as a guarded approach
//     would; a pose whose palm path meets no point does not fit);
//   - the observed points then between the finger plates' x–z extent (|x| ≤ finger_width/2,
//     0 ≤ z ≤ finger_length from the palm face) lie within ±max_aperture/2 along y;
//   - with HandFit::friction > 0, each plate's contact patch (those points within
//     kContactDepth of the extreme along y whose normal is not edge-on to y, within 80°, and
//     faces that plate) faces it within atan(μ) at its median normal; a patch with fewer than
//     3 such normals is not seen and not judged.
// A candidate that passes the palm test, is no wider than the aperture and passes the normal
// test where it was demonstrated is then shifted along y and measured again: centred on the
// points seen between the plates when the line of sight (camera → object mean, when the
// viewpoint is known) is across the closing axis; as far as it runs along it, with the
// camera-side plate kNearClearance from the near extreme, leaving the rest of the aperture to
// the far side the camera does not see (a box's depth).
// A candidate that fits only unshifted is taken unshifted.
// When none fits as demonstrated, the kYawCandidates nearest are tried turned about the
// vertical through the object's mean (as a demonstration would be for the object turned),
// kYawStep at a time, +kYawStep before −kYawStep, out to ±kMaxYaw; a turned pose is tried only
// where the line of sight is at least acos(kYawSightLimit) off its closing axis, so that the
// width it relies on is one the camera measures, not the unseen depth. (A novel object taken
// for a round class, the YCB cracker box for the can, has no rotation to speak of; grasp demo
// on the YCB scans, 30 per object: completely novel 75.00 % without the turns, 90.00 % with.)
// When none of those fits either, the nearest demonstration is returned and `fits` is false.
// The cloud is one view: a width along a line the camera looks down is not seen, so a fit is
// necessary, not sufficient.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/approach.h"
#include "core/frame.h"
#include "core/preprocess.h"

namespace grasp {

// The hand layer 3's fit check measures against, tool frame (ARCHITECTURE §2: z the approach,
// y the closing direction), metres.
struct HandFit {
  double max_aperture = 0;      // widest the open fingers pass around; 0: no fit check
  double finger_length = 0.07;  // palm face to finger tips
  double finger_width = 0.025;  // along x
  double palm_width = 0.06;     // along x; the palm face spans max_aperture along y
  // Coulomb μ of the finger pads; 0: contact normals are not checked. Else the observed
  // surface where each plate first touches (the points within kContactDepth of the extreme
  // along y, with a normal) must face the plate within atan(μ) at its median normal.
  double friction = 0;
  uint32_t candidates = 32;     // demonstrations tried, nearest first (1..kMaxFitCandidates)
  // 0 (default): the first candidate that fits. N > 0: of the first N candidates that fit as
  // demonstrated (unturned), the one whose closing axis passes nearest the object's estimated
  // centre of mass (core/centre_of_mass.h): the least horizontal lever for gravity's torque
  // about the closing axis, through the middle of the plates (finger_length / 2 from the palm).
  // Off by default: on `grasp demo`'s held-out seeds 2-6 with N = 4 (chosen on seed 1) physics
  // held built-in 88.3 / 83.7 / 98.0 % -> 88.3 / 84.3 / 98.0 %, YCB 86.0 / 84.0 / 88.0 % ->
  // 84.0 / 84.7 / 90.0 % (trained / similar / completely novel), and the check's YCB similar
  // novel fell 80.7 -> 72.0 %: farther demonstrations meet the surface off the friction cone.
  uint32_t prefer_centred = 0;
  static constexpr uint32_t kMaxFitCandidates = uint32_t(NearestDemonstrations::kMax);
  bool enabled() const { return max_aperture > 0; }
  // Throws Error(kInvalidArgument) naming the first bad field (non-finite, negative, a zero
  // finger or palm size with max_aperture > 0, candidates outside 1..kMaxFitCandidates,
  // prefer_centred above candidates).
  void validate() const;
};

// Points the fit check reads: at most this many of the object's, evenly strided (all of them
// for objects of up to this many points: a plate's contact patch, 5 mm deep, holds a handful
// of 2048 strided points, too few to judge its normals; grasp demo on the YCB scans, 30 per
// object: completely novel 65.00 % with 2048, 75.00 % with all).
inline constexpr uint32_t kFitPoints = 16384;
// Of those, the palm contact and the width between the plates read at most this many,
// evenly strided (the contact patches read all).
inline constexpr uint32_t kFitShapePoints = 2048;
// Depth of a plate's contact patch along the closing axis, metres.
inline constexpr float kContactDepth = 0.005f;
// The camera-side plate's clearance from the near extreme when the hand is shifted, metres.
inline constexpr double kNearClearance = 0.01;
// The turned candidates (see the top of this file): how many, the step and the farthest turn
// (radians), and the largest |cos| between the line of sight and a turned closing axis.
inline constexpr size_t kYawCandidates = 4;
inline constexpr double kYawStep = M_PI / 12;  // 15°
inline constexpr double kMaxYaw = M_PI / 2;
inline constexpr double kYawSightLimit = 0.6;  // 53° off the line of sight or more

// The surface normals the fit check reads (working frame, unit; zero where unknown), point by
// point: only those of the points in a plate's contact patch are read.
class FitNormals {
 public:
  virtual Eigen::Vector3f at(size_t i) const = 0;

 protected:
  ~FitNormals() = default;
};

// Normals held in an array: normals[i] is point i's.
class ArrayNormals final : public FitNormals {
 public:
  explicit ArrayNormals(const Eigen::Vector3f* normals) : normals_(normals) {}
  Eigen::Vector3f at(size_t i) const override { return normals_[i]; }

 private:
  const Eigen::Vector3f* normals_;
};

// The fit check's points from one capture (working frame) and their pixels.
struct FitCloud {
  const Eigen::Vector3f* points;
  const uint32_t* pixels;
  size_t count;
};
// At most kFitPoints of the object's points: the object's own arrays when it has no more
// (nothing copied), else every stride-th of them copied into `points` and `pixels`.
// Allocation-free once the vectors hold kFitPoints (orient reserves that on a thread's first
// call). The result points into `object` or the vectors, whichever holds it.
FitCloud fit_samples(const PreprocessResult& object, std::vector<Eigen::Vector3f>& points,
                     std::vector<uint32_t>& pixels);

// The normals of fit_samples' points, each computed when read from its organized neighbours
// in `frame` (two pixels away in u and v, within 2 cm), facing `viewpoint` when known, else
// away from the object's mean; zero when a neighbour is missing. (Computing all of them
// first was two thirds of the check's time with all of an object's points.) Holds the
// pointers: frame, object, viewpoint, points and pixels must outlive it.
class FrameNormals final : public FitNormals {
 public:
  FrameNormals(const FrameRef& frame, const PreprocessResult& object, const Eigen::Vector3d* viewpoint,
               const Eigen::Vector3f* points, const uint32_t* pixels);
  Eigen::Vector3f at(size_t i) const override;

 private:
  const FrameRef& frame_;
  const Eigen::Vector3f* points_;
  const uint32_t* pixels_;
  Eigen::Matrix3f rotate_;
  Eigen::Vector3f mean_, viewpoint_;
  bool has_viewpoint_;
};

// What the fit check reads of the observed object (working frame): its points (fit_samples),
// their normals (read when HandFit::friction > 0; may be null otherwise), and the camera
// centre when known (the line of sight: null when unknown).
struct ObservedSurface {
  const Eigen::Vector3f* points = nullptr;
  size_t count = 0;
  const FitNormals* normals = nullptr;
  const Eigen::Vector3d* viewpoint = nullptr;
};

// Chooses among `nearest` (ApproachTable::nearest of the query whose object mean is
// `object_mean`, nearest first) the first the hand fits around, as described above, and fills
// the result's fit fields; none fitting, the nearest, fits false. With !hand.enabled(), or no
// observed points, the nearest, the check off. Allocation-free.
ApproachResult choose_fitting(const HandFit& hand, const NearestDemonstrations& nearest,
                              const Eigen::Vector3d& object_mean, const ObservedSurface& surface);

// The fit check at one pose, unshifted and unturned (a person placing the hand: grasp_fit_check,
// `grasp teach`): the hand at (rotation, position) moved along its approach until the palm
// face meets the observed points, and the test above there. Off (!hand.enabled()) or no
// points: nothing touches, nothing fits.
struct PoseFit {
  bool touches = false;  // the palm path meets an observed point
  bool fits = false;     // touches, the points between the plates within ±max_aperture/2, facing
  bool facing = true;    // with friction: every contact patch seen faces its plate within the cone
  double advance = 0;    // m along the approach from `position` to where the palm meets the points
                         // (negative: points within the palm's footprint behind the palm face)
  double y_min = 0, y_max = 0;  // m, tool y: the points between the plates (0, 0 when none)
  uint32_t between = 0;  // how many points are between the plates
};
PoseFit fit_at_pose(const HandFit& hand, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& position,
                    const ObservedSurface& surface);

// Layer 3 with the fit check: ApproachTable::nearest (hand.candidates of them when the check
// is on, else the paper's one) and choose_fitting.
ApproachResult approach(const ApproachTable& table, const ApproachQuery& query, const HandFit& hand = {},
                        const ObservedSurface& surface = {});

}  // namespace grasp
