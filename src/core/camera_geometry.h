// The camera a frame was taken with, measured from the frame itself: a pinhole projection
// fitted to the organized points (every measured point lies on its pixel's ray, so the
// projection that maps points to their pixels is the camera), and the camera's pose over the
// table that preprocessing finds. Used to train for a user's own rig (simulate with a camera
// like the capture's), to record what camera a dataset and a model were made for, and to warn
// when a capture is taken from far elsewhere.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>

#include "core/frame.h"
#include "core/preprocess.h"

namespace grasp {

// Where a geometry comes from (grasp.h's GRASP_CAMERA_SOURCE_*).
enum class CameraSource : uint32_t { kNone = 0, kMeasured = 1, kGiven = 2 };

struct CameraGeometry {
  CameraSource source = CameraSource::kNone;
  uint32_t width = 0, height = 0;  // image size, pixels
  double fx = 0, fy = 0, cx = 0, cy = 0;  // pinhole intrinsics, pixels
  double skew = 0;                        // fitted K(0, 1), pixels (≈ 0 for a real camera)
  double reprojection_rms = 0;            // pixels, over the points fitted
  uint32_t points = 0;                    // measured points fitted
  // Optical frame (x right, y down, z forward) in the frame's coordinates.
  Eigen::Isometry3d camera_pose = Eigen::Isometry3d::Identity();
  Eigen::Vector4d table_plane = Eigen::Vector4d(0, 0, 1, 0);  // frame coordinates, normal up
  Eigen::Vector3d object_mean = Eigen::Vector3d::Zero();      // frame coordinates
  double height_above_table = 0;  // camera centre above the table plane, metres
  double pitch = 0;            // optical axis below the table plane, radians (π/2: straight down)
  double roll = 0;             // about the optical axis, radians (0: image rows parallel to the table)
  double object_distance = 0;  // camera centre to the object's mean, metres
  // The optical frame in the object's table frame: origin the object mean's foot on the table,
  // z up, x along the table away from the camera. What a simulated camera copies.
  Eigen::Isometry3d camera_in_object = Eigen::Isometry3d::Identity();
  // Depth along the optical axis of the measured points: 1st and 99th percentiles, metres.
  double min_depth = 0, max_depth = 0;
};

// Throws Error(kInvalidArgument) naming the first of the recorded fields (source …
// camera_in_object) that is out of range: what datasets and models accept.
void validate_recorded(const CameraGeometry& g);

// The recorded fields of `g` alone (camera_pose, table_plane, object_mean reset): what a
// dataset or a model keeps.
CameraGeometry recorded_part(const CameraGeometry& g);

// "" when a capture's camera is like the training camera (either of source kNone: ""); else
// what differs, e.g. "taken from 0.30 m above the table (trained at 0.70 m)". Far means:
// heights apart by more than 5 cm and 20 %, pitches or rolls by more than 10°, or an object's
// apparent size (focal length over distance) by more than 25 % — judgement, not measurement:
// beyond these the views the model learned from look unlike the capture.
std::string camera_mismatch(const CameraGeometry& trained, const CameraGeometry& capture);

// Measures `frame`'s camera. The object is the one preprocessing keeps for `grasp_point`
// (frame coordinates; null: the largest cluster). Throws Error(kInvalidArgument) when fewer
// than 100 points are measured or the points do not fit one pinhole projection (rms > 2
// pixels: not a single camera's organized cloud, e.g. a merged or resampled one) or fit no
// plausible camera (validate_recorded: e.g. an orthographic height map), and
// Error(kNoObject) as preprocess() does.
CameraGeometry measure_camera(const FrameRef& frame, const Eigen::Vector3d* grasp_point,
                              const PreprocessOptions& options, uint64_t seed);

// The intrinsics alone (no table needed): the pinhole projection fitted to the frame's points.
// Fills width … points and camera_pose; throws as measure_camera.
CameraGeometry fit_projection(const FrameRef& frame);

// Completes `g` (from fit_projection) with the table plane and the object mean, both in the
// frame's coordinates: height, pitch, roll, object distance, camera_in_object.
void place_camera(CameraGeometry& g, const Eigen::Vector4d& table_plane, const Eigen::Vector3d& object_mean);

}  // namespace grasp
