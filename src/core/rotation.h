// Layer 2: the object's rotation about the vertical (paper §III-C, Eq. 5–7).
//
// Every training view keeps a shape signature: the normal of its best-fit plane (orthogonal
// distance regression: the direction of least spread of the centred object points) and the
// central moments of the left and right halves of its binary mask.
//
// Two methods (RotationOptions::method):
//  - kMoments, the paper's: the views of the predicted class are ranked by the angle between
//    normals (normals have no sign: the angle uses |cos|), the `candidates` nearest are kept,
//    and among them the view whose moments differ least in RMS gives α_g.
//  - kFeature (the default, an extension): every view of the class is compared with the query
//    by the Euclidean distance between their rotation features — the layer-1 grid feature
//    smoothed by a box of (2R+1)×(2R+1) cells and sampled every R cells (rotation_feature) —
//    and the nearest gives α_g. The `candidates` nearest are reported.
//
// Why smoothed: a thin part (a mug's handle, 1.3 cm across) turned by one 10° step moves by
// about its own width, so in the raw grid it differs in twice its area from the true
// neighbour — more than from a view where it is hidden altogether. Smoothed over about its
// width, the distance grows with how far a part moved rather than with whether it overlaps.
// Why every view: the plane normals of a round body barely depend on its rotation, so the
// nearest normals are a near-random subset of the views and often miss the true neighbours.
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

// How layer 2 picks the view (see above).
enum class RotationMethod : uint32_t {
  kMoments = 0,  // the paper: nearest normals, then least RMS difference of the halves' moments
  kFeature = 1,  // every view: least distance between the smoothed grid features (an extension)
};

struct RotationOptions {
  // kMoments: the views with the nearest normals that are compared (paper: 6). kFeature: how
  // many of the nearest views the estimate reports.
  uint32_t candidates = 6;
  bool normalize_moments = true;  // see above
  // Default kFeature, chosen by measurement: leave-one-out on the simulated paper training set
  // (`grasp simulate --out D && grasp eval --dataset D`), share of views whose rotation is
  // within one 10° step (modulo 180° for the half-turn-symmetric mouthwash and detergent):
  //                                        drill   mug    mouthwash  detergent
  //   moments, 6 nearest normals (paper)   91.7%   69.4%  100%       88.9%
  //   raw grid features, 6 nearest normals 100%    77.8%  100%       97.2%
  //   rotation features, every view        100%    91.7%  100%       100%
  // The rotation features' three misses on the mug are views with its handle hidden behind
  // the body (10°, 40°, 350°), which look alike; the raw features also took views with the
  // handle facing the camera (180–240°) for those.
  RotationMethod method = RotationMethod::kFeature;
  void validate() const;
};

// The rotation feature of a layer-1 grid feature (core/feature.h) of side G: each channel's
// mean over the (2R+1)×(2R+1) cells around (r, c) — cells off the grid left out of the mean —
// at r, c ∈ {0, R, 2R, …} < G, R = rotation_smoothing_radius(G); same xyz-per-cell row-major
// layout as the grid feature. For the paper's G = 50: R = 4, 13 × 13 × 3 = 507 floats.
uint32_t rotation_smoothing_radius(uint32_t grid_size);
size_t rotation_feature_length(uint32_t grid_size);
void rotation_feature(const float* grid, uint32_t grid_size, float* out);
using FeatureRows = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
// rotation_feature of each row of `grid` (one view's grid feature per row).
FeatureRows rotation_features(const FeatureRows& grid, uint32_t grid_size);

struct ShapeSignature {
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();  // unit, sign arbitrary
  float moments[4] = {0, 0, 0, 0};                    // left μ00, left μ11, right μ00, right μ11
};

// Signature of an object's canonical view (core/view.h).
ShapeSignature shape_signature(const CanonicalView& object, bool normalize_moments);

struct RotationCandidate {
  uint32_t view = 0;      // index into the views given to estimate_rotation
  float normal_angle = 0; // radians
  float score = 0;        // what the method compares: moment RMS difference or feature distance
};
// Candidates come nearest normal first for kMoments, least score first for kFeature.

struct RotationEstimate {
  uint32_t view = 0;   // the chosen view (index into the given views)
  double alpha = 0;    // its entry of ClassRotationViews::alphas
  uint32_t candidate_count = 0;
  RotationCandidate candidates[kMaxCandidates];  // in the method's order (above)
};

// The views of one class a query is compared with: `count` ≥ 1 signatures and α, and for
// RotationMethod::kFeature their rotation features (`features[i]` → dim floats, dim =
// rotation_feature_length(G)).
struct ClassRotationViews {
  const ShapeSignature* shapes = nullptr;
  const double* alphas = nullptr;  // apparent rotations (α − bearing), radians
  const float* const* features = nullptr;
  uint32_t count = 0;
  size_t dim = 0;
};

// Chooses among the views. `query_feature` (the query's rotation feature, dim floats) is
// needed for kFeature.
RotationEstimate estimate_rotation(const ShapeSignature& query, const float* query_feature,
                                   const ClassRotationViews& views, const RotationOptions& options);

}  // namespace grasp
