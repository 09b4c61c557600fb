// Layer 2: the object's rotation about the vertical (paper §III-C, Eq. 5–7).
//
// Every training view keeps a shape signature: the normal of its best-fit plane (orthogonal
// distance regression: the direction of least spread of the centred object points) and the
// central moments of the left and right halves of its binary mask. For a query, the views
// of the predicted class are ranked by the angle between normals (normals have no sign: the
// angle uses |cos|), the `candidates` nearest are kept, and among them the view whose moments
// differ least in RMS gives α_g.
//
// Both are taken in the object's canonical view (core/view.h): the offsets turned to the
// camera's bearing and the mask in the virtual camera's image. The views' rotations are then
// apparent ones (α − bearing): the caller adds the query's bearing back.
//
// Moments: the mask is split at the middle column of the object's bounding box. The
// paper compares μ00 and μ11 of each half. By default they are normalised so that the
// comparison does not depend on the object's distance from the camera (which changes between
// training and use): μ00 becomes the half's share of the object's pixels, and μ11 the
// correlation μ11 / sqrt(μ20 μ02) of the half — both dimensionless and of one scale.
// `normalize_moments = false` compares the paper's raw μ00 and μ11.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/view.h"

namespace grasp {

inline constexpr uint32_t kMaxCandidates = 16;

// How the candidates (the views with the nearest plane normals) are compared with the query.
enum class RotationMethod : uint32_t {
  kMoments = 0,  // the paper: least RMS difference of the halves' moments
  kFeature = 1,  // least Euclidean distance between the layer-1 grid features (an extension)
};

struct RotationOptions {
  uint32_t candidates = 6;        // paper: 6
  bool normalize_moments = true;  // see above
  // Default kFeature, chosen by measurement: leave-one-out on the simulated paper training set
  // (`grasp simulate --out D && grasp eval --dataset D`), share of views whose rotation is
  // within one 10° step (modulo 180° for the half-turn-symmetric mouthwash and detergent):
  //             drill   mug    mouthwash  detergent
  //   moments   88.9%   69.4%  100%       88.9%
  //   feature   100%    77.8%  100%       100%
  // (the mug's misses are views whose handle is hidden behind the body; 16 candidates instead
  // of 6 change nothing).
  RotationMethod method = RotationMethod::kFeature;
  void validate() const;
};

struct ShapeSignature {
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();  // unit, sign arbitrary
  float moments[4] = {0, 0, 0, 0};                    // left μ00, left μ11, right μ00, right μ11
};

// Signature of an object's canonical view (core/view.h).
ShapeSignature shape_signature(const ObjectView& object, bool normalize_moments);

struct RotationCandidate {
  uint32_t view = 0;      // index into the views given to estimate_rotation
  float normal_angle = 0; // radians
  float score = 0;        // what the method compares: moment RMS difference or feature distance
};

struct RotationEstimate {
  uint32_t view = 0;   // the chosen view (index into the given views)
  double alpha = 0;    // its entry of RotationViews::alphas
  uint32_t candidate_count = 0;
  RotationCandidate candidates[kMaxCandidates];  // nearest normals first
};

// The views of one class a query is compared with: `count` ≥ 1 signatures and α, and for
// RotationMethod::kFeature their grid features (`features[i]` → dim floats).
struct RotationViews {
  const ShapeSignature* shapes = nullptr;
  const double* alphas = nullptr;  // apparent rotations (α − bearing), radians
  const float* const* features = nullptr;
  uint32_t count = 0;
  size_t dim = 0;
};

// Chooses among the views. `query_feature` (dim floats) is needed for kFeature.
RotationEstimate estimate_rotation(const ShapeSignature& query, const float* query_feature,
                                   const RotationViews& views, const RotationOptions& options);

}  // namespace grasp
