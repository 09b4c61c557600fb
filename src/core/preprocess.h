// Step 1 of the pipeline: from an organized frame to the object's points.
//
//  1. table removal (paper §III-A): fit planes to small pixel neighbourhoods; a plane whose
//     normal is within `table_tolerance` of "up" is a table candidate; the candidate with the
//     most points within `table_epsilon` of it (scored on a subsample) is the support surface;
//     drop every point within `table_epsilon` of it, and every point below it. The search stops
//     when a candidate explains `table_stop_fraction` of the measured points or
//     `table_neighbourhoods` neighbourhoods were tried — a RANSAC over neighbourhood fits,
//     constrained to near-horizontal planes.
//     Without "up" (a frame in sensor coordinates) the dominant plane is the support surface,
//     "up" is its normal turned towards the camera, and the frame it implies is reported.
//  2. object isolation (an extension of the paper): connected clusters over the pixel grid,
//     neighbours joined when closer than `cluster_distance`; keep the cluster of the point
//     nearest p_g (or the largest cluster when no p_g is given). With `concavity_angle` set
//     (for clutter), pixels on a concave fold sharper than it — where an object touches
//     another or stands on it — join no cluster, and the chosen cluster takes back the fold
//     pixels on its side of the seam.
//  3. outliers (paper §III-A): per axis, drop points outside [Q1 − k·IQR, Q3 + k·IQR],
//     k = `iqr_step`.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "core/frame.h"
#include "core/random.h"

namespace grasp {

// The concavity cut for cluttered tables (PreprocessOptions::concavity_angle), 40°: chosen
// with normal_radius 5 on the 33 objects of the 13 learn scenes of mOSD, real Kinect
// tabletops (make segment-scenes), by their mean IoU: 0.67 without the cut, 0.78 with it
// (0.73 to 0.78 over 30°–60° and radii 4–7; from 45° up the occluded objects merge again,
// their median 0.82 → 0.58; radius 3 at 50°–70° changed nothing), and judged on its 7
// held-out test scenes (README, "Isolation in clutter").
constexpr double kClutterConcavityAngle = 40.0 * M_PI / 180.0;

struct PreprocessOptions {
  // Largest angle between a table candidate's normal and "up", radians. 10° keeps tables
  // tilted by a badly known extrinsic calibration and refuses vertical faces.
  double table_tolerance = 10.0 * M_PI / 180.0;
  // ε_T: points closer than this to the table plane are table, metres. 1 cm is ~3σ of stereo
  // depth noise at 1 m for a 12 cm baseline (σ_z = z²σ_d/(f b) ≈ 3 mm).
  double table_epsilon = 0.01;
  // Side of the square pixel neighbourhood a plane is fitted to (pixels, odd, ≥ 3).
  uint32_t neighbourhood_size = 9;
  // Most neighbourhoods tried.
  uint32_t table_neighbourhoods = 200;
  // Stop once a candidate holds this share of the measured points.
  double table_stop_fraction = 0.6;
  // Also drop points below the table plane (the support surface hides nothing an object could
  // be grasped by).
  bool remove_below_table = true;
  // Isolation: neighbouring pixels closer than this (metres) are in one cluster.
  double cluster_distance = 0.015;
  // Isolation: pixels up to this many apart along a row, column or diagonal are neighbours, so
  // holes of up to gap − 1 unmeasured pixels inside an object do not split it (1..16).
  // Measured on the RealSense blue_mug capture of data/: recall of the reference
  // segmentation 0.77 with 2, 0.95 with 4; precision 1.00 with both.
  uint32_t cluster_gap = 4;
  // Isolation in clutter: a pixel where the surface folds concavely by more than this angle
  // (radians) is a seam between objects and joins no cluster; 0 turns the cut off. The fold
  // at a pixel is the angle between the normals `normal_radius` pixels either side of it
  // (along its row, its column and both diagonals), concave when they turn towards each
  // other. Off by default: it separates objects that touch, and it also cuts an object made of
  // parts meeting at concave edges (a drill's handle under its body, a mug's handle) at those
  // edges (see docs/ARCHITECTURE.md, "Isolation in clutter", for what that costs the
  // simulator's objects). For clutter: kClutterConcavityAngle.
  double concavity_angle = 0.0;
  // The pixels either side of a pixel its fold is measured between (1..16); the normals there
  // are cross products of the image's row and column tangents over the same reach.
  uint32_t normal_radius = 5;
  // Isolation: a p_g farther than this from every remaining point finds no object (metres).
  double max_grasp_point_distance = 0.05;
  // IQR rule step k (paper: 1.5).
  double iqr_step = 1.5;
  // The smallest object: fewer points, a lower top or a narrower pixel box than these left at
  // the end means no object (Error kNoObject), not a grasp of a sliver of noise. Measured on
  // the real clouds of data/: the objects of the PCL stereo cloud and of the ten
  // RealSense captures rise 0.051–0.265 m above their table and span 55 pixels or more each
  // way; YCB's flattest objects stand 0.030 m. What isolation finds around a grasp point on
  // the bare floor of the Kinect cloud (6,065 floor points tried) is a sliver 0.012–0.024 m
  // high and 3–31 pixels on its short side.
  uint32_t min_object_points = 30;
  // Highest object point above the table, metres.
  double min_object_height = 0.025;
  // Shorter side of the object's pixel box, pixels (a 3 cm object 2 m from a 525 px camera
  // spans 8).
  uint32_t min_object_pixels = 8;

  // Throws Error(kInvalidArgument) naming the first field out of range.
  void validate() const;
};

// Every option of PreprocessOptions, once: X(field, model format it first appears in). The C
// ABI copies them from grasp_preprocess_options (and checks its macro's defaults against the
// ones above), model files store them in this order, the Python binding exposes them. A new
// option: its field and default above, a line here, and the C struct and macro of grasp.h.
#define GRASP_PREPROCESS_OPTION_FIELDS(X) \
  X(table_tolerance, 2)                   \
  X(table_epsilon, 2)                     \
  X(neighbourhood_size, 2)                \
  X(table_neighbourhoods, 2)              \
  X(table_stop_fraction, 2)               \
  X(remove_below_table, 2)                \
  X(cluster_distance, 2)                  \
  X(cluster_gap, 2)                       \
  X(max_grasp_point_distance, 2)          \
  X(iqr_step, 2)                          \
  X(min_object_points, 2)                 \
  X(min_object_height, 3)                 \
  X(min_object_pixels, 3)                 \
  X(concavity_angle, 6)                   \
  X(normal_radius, 6)

struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit; points up (towards the object)
  double offset = 0.0;                                 // plane: normal · p + offset = 0
  double signed_distance(const Eigen::Vector3d& p) const { return normal.dot(p) + offset; }
};

struct PreprocessResult {
  Plane table;  // in the working frame (the base frame, or the implied frame for sensor input)
  // Working frame from the input frame: identity for base-frame input; for sensor input a
  // rigid transform whose z is the estimated up, x the camera's viewing direction projected on
  // the table, origin the camera centre's projection on the table.
  Eigen::Isometry3d working_from_input = Eigen::Isometry3d::Identity();
  uint32_t measured = 0;         // finite points in the frame
  uint32_t removed_table = 0;    // within ε_T of the table or below it
  uint32_t removed_isolation = 0;  // in other clusters
  uint32_t removed_outliers = 0;   // by the IQR rule
  uint32_t neighbourhoods_tried = 0;
  std::vector<uint32_t> pixels;        // kept pixel indices (v * width + u), ascending
  std::vector<Eigen::Vector3f> points;  // their points, working frame, same order
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();  // mean of `points`
  uint32_t bbox[4] = {0, 0, 0, 0};                 // u_min, v_min, u_max, v_max (inclusive)
  double height = 0;  // the highest object point above the table, metres
  // The object's pixel box touches the image border: the object may be cut by it, and its
  // class, rotation and grasp then rest on part of it. border_fraction is the share of the
  // box's outline lying on the border (0: inside the image; 1: the box is the whole image).
  bool truncated = false;
  double border_fraction = 0;
};

// The result's table plane (a, b, c, d: a x + b y + c z + d = 0, (a, b, c) the unit normal
// pointing up) and object mean in the input frame's own coordinates (for a sensor-frame
// capture the result holds them in the working frame).
Eigen::Vector4d table_plane_in_input(const PreprocessResult& result);
Eigen::Vector3d object_mean_in_input(const PreprocessResult& result);

// Scratch memory reused across calls (one per thread): after the first call on a frame size,
// preprocessing allocates nothing.
struct PreprocessWorkspace {
  std::vector<Eigen::Vector3f> transformed;  // sensor input: the kept points moved into the working
                                             // frame (written at those pixels only)
  std::vector<uint32_t> samples;             // subsample for plane scoring
  std::vector<double> sample_xyz;            // their points: all x, then all y, then all z
  std::vector<uint32_t> above;               // above-table pixels, then the object's, ascending
  std::vector<int32_t> labels;               // cluster label per pixel
  std::vector<float> normals;                // concavity cut: a pixel's unit normal, 3 floats,
  std::vector<uint8_t> normal_known;         //   computed when first needed (then 1 here)
  std::vector<uint32_t> folds;               // concavity cut: the fold pixels met
  std::vector<uint32_t> queue;
  std::vector<uint32_t> cluster_sizes;
  std::vector<float> axis;                   // IQR scratch
  std::vector<uint8_t> keep;
  std::vector<uint32_t> row_candidates;      // one row's kept and undecided pixels (table pass)
};

// The three steps, in the pipeline's order, each on the previous one's output; preprocess()
// runs them. Each throws Error(kNoObject) with the reason when nothing is left to work with.
//
// 1. remove_table: finds the support plane (and, for a sensor-frame input, the working frame
//    it implies: out.working_from_input), sets out.table, measured and removed_table, and
//    leaves the above-table pixels, ascending, in ws.above (ws.keep[i] = 1 for them). Returns
//    the points to go on with, in the working frame: `input` itself for base-frame input,
//    else a view of ws.transformed (valid at the above-table pixels only).
FrameRef remove_table(const FrameRef& input, const PreprocessOptions& options, Rng& rng, PreprocessWorkspace& ws,
                       PreprocessResult& out);
// 2. isolate_object: keeps the cluster of the above-table point nearest `grasp_point` (working
//    frame; null: the largest cluster) in ws.above, and sets out.removed_isolation. With the
//    concavity cut, normals and folds are computed only at the pixels the clusters grown
//    reach (for one object on a table, its own).
void isolate_object(const FrameRef& working, const Eigen::Vector3d* grasp_point, const PreprocessOptions& options,
                    PreprocessWorkspace& ws, PreprocessResult& out);
// 3. remove_outliers: the IQR rule per axis over ws.above's points (paper §III-A): drop a
//    point outside [Q1 − k·IQR, Q3 + k·IQR] on any axis, k = options.iqr_step. The object that
//    is left goes to out.pixels, points, mean and bbox; out.removed_outliers counts the rest.
void remove_outliers(const FrameRef& working, const PreprocessOptions& options, PreprocessWorkspace& ws,
                     PreprocessResult& out);

// Runs the three steps on `frame`, then reports truncation and refuses an object smaller than
// the options' smallest one. `grasp_point` (input-frame coordinates, metres) may be
// null: the largest cluster is kept. `seed` seeds the neighbourhood sampling: the same seed
// and input give the same result. Throws Error(kNoObject) with the reason when no support
// plane is found, when p_g is farther than max_grasp_point_distance from every point left, or
// when the object left is smaller than min_object_points, min_object_height or
// min_object_pixels; Error(kInvalidArgument) for invalid options.
void preprocess(const FrameRef& frame, const Eigen::Vector3d* grasp_point,
                const PreprocessOptions& options, uint64_t seed, PreprocessWorkspace& ws,
                PreprocessResult& out);

// Least-squares (orthogonal distance regression) plane through points: the normal is the
// eigenvector of the smallest eigenvalue of their covariance. Returns false for fewer than 3
// points or degenerate (collinear) sets. The normal's sign is arbitrary.
bool fit_plane(const Eigen::Vector3d& sum, const Eigen::Matrix3d& sum_outer, double count,
               Plane* plane);

}  // namespace grasp
