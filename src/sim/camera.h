// A pinhole stereo camera: intrinsics of the (left, reference) image, the stereo baseline the
// noise model needs, and the pose of its optical frame in the base frame.
//
// Optical frame: x right, y down, z forward (the OpenCV / ROS "_optical_frame" convention).
// Pixel (u, v) has its centre at image coordinates (u, v); a point (x, y, z) in the optical
// frame projects to (fx x / z + cx, fy y / z + cy).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>

#include "core/camera_geometry.h"

namespace grasp::sim {

struct Camera {
  uint32_t width = 640, height = 480;
  double fx = 810.8, fy = 810.8, cx = 319.5, cy = 239.5;  // pixels
  double baseline = 0.12;                                 // metres, left to right camera
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // optical frame in the base frame
  double min_depth = 0.3, max_depth = 4.0;                 // matcher's range along z, metres

  // Throws kInvalidArgument naming the first bad field.
  void validate() const;
};

// "bumblebee2_head" (the default): a Point Grey BumbleBee2 BB2-03S2C-60 — 640x480, 6 mm lens
// with 7.4 µm pixels (f = 810.8 px, 43° horizontal field of view), 12 cm baseline — mounted on
// the robot's head 0.70 m above the table, above the arm base, pitched 45° down: its optical
// axis meets the table-top scene at (0.60, 0, 0.10), 0.85 m away.
// "bumblebee2_wide_head": the same with the 3.8 mm lens (f = 513.5 px, 66°).
// "realsense_d435": an Intel RealSense D435 with depth aligned to its colour image at 640x480
// (f = 615 px, 55° horizontal; 50 mm stereo baseline; range 0.17..3 m, the D435's minimum
// depth at that resolution), 0.30 m above the table and 0.46 m before the object, looking at
// (0.60, 0, 0.05): 28.5° down, 0.52 m from it — the geometry grasp_measure_camera finds in the
// RealSense captures of data/captures (0.30–0.36 m high, 21–34° down). Pair it with the
// noise preset "active_stereo".
// Throws kInvalidArgument for another name.
Camera camera_preset(const std::string& name);

// Optical-frame pose of a camera at `eye` looking at `target` with the image's "up" towards
// +z of the base frame. Throws when eye == target or the view is vertical.
Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);

// A camera like `geometry`'s (a measured capture's, or a recorded one) for an object standing
// at `position` (x, y) on a table top at z = table_height: its image size and intrinsics (skew
// dropped), its pose relative to the object as measured (geometry.camera_in_object with the
// object's table frame at the position, x along base +x: the camera looks along +x, as the
// head camera does), and a matching range around the measured depths (half the nearest, twice
// the farthest; a GIVEN geometry's range as it is). The baseline and anything else the
// geometry does not describe come from `base`. Throws kInvalidArgument for source kNone or an
// invalid geometry.
Camera camera_like(const CameraGeometry& geometry, const Eigen::Vector2d& position, double table_height,
                   const Camera& base);

// The geometry (source kGiven) of `camera` seen from an object whose mean is `object_mean`
// (base frame) on a table top at z = table_height: what a simulated dataset records.
CameraGeometry geometry_of(const Camera& camera, const Eigen::Vector3d& object_mean, double table_height);

}  // namespace grasp::sim
