// Layer 2: the object's rotation about the vertical (paper §III-C, Eq. 5–7).
//
// Every training view keeps a shape signature: the normal of its best-fit plane (orthogonal
// distance regression: the direction of least spread of the centred object points) and the
// central moments of the left and right halves of its binary pixel mask. For a query, the views
// of the predicted class are ranked by the angle between normals (normals have no sign: the
// angle uses |cos|), the `candidates` nearest are kept, and among them the view whose moments
// differ least in RMS gives α_g.
//
// Moments: the mask is split at the middle column of the object's pixel bounding box. The
// paper compares μ00 and μ11 of each half. By default they are normalised so that the
// comparison does not depend on the object's distance from the camera (which changes between
// training and use): μ00 becomes the half's share of the object's pixels, and μ11 the
// correlation μ11 / sqrt(μ20 μ02) of the half — both dimensionless and of one scale.
// `normalize_moments = false` compares the paper's raw μ00 and μ11.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/preprocess.h"

namespace grasp {

inline constexpr uint32_t kMaxCandidates = 16;

struct RotationOptions {
  uint32_t candidates = 6;        // paper: 6
  bool normalize_moments = true;  // see above
  void validate() const;
};

struct ShapeSignature {
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();  // unit, sign arbitrary
  float moments[4] = {0, 0, 0, 0};                    // left μ00, left μ11, right μ00, right μ11
};

// Signature of a preprocessed object in a frame `frame_width` pixels wide.
ShapeSignature shape_signature(const PreprocessResult& object, uint32_t frame_width,
                               bool normalize_moments);

struct RotationCandidate {
  uint32_t view = 0;      // index into the views given to estimate_rotation
  float normal_angle = 0; // radians
  float moment_rms = 0;
};

struct RotationEstimate {
  uint32_t view = 0;   // the chosen view (index into the given views)
  double alpha = 0;    // its α, radians in [0, 2π)
  uint32_t candidate_count = 0;
  RotationCandidate candidates[kMaxCandidates];  // nearest normals first
};

// Chooses among `count` views (signatures and α) of one class. count ≥ 1.
RotationEstimate estimate_rotation(const ShapeSignature& query, const ShapeSignature* views,
                                   const double* alphas, uint32_t count,
                                   const RotationOptions& options);

}  // namespace grasp
