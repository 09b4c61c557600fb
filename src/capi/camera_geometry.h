// grasp_camera_geometry ⇄ grasp::CameraGeometry, for the shims that measure, record and
// convert cameras (pipeline.cpp, dataset.cpp, context.cpp, sim.cpp).
#pragma once

#include <algorithm>
#include <cstring>

#include "capi/capi.h"
#include "core/camera_geometry.h"

namespace grasp::capi {

inline void matrix_to_c(const Eigen::Matrix4d& m, double* out) {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out[4 * r + c] = m(r, c);
}

inline Eigen::Matrix4d matrix_from_c(const double* in) {
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = in[4 * r + c];
  return m;
}

inline grasp_camera_geometry to_c(const CameraGeometry& g) {
  grasp_camera_geometry o;
  std::memset(&o, 0, sizeof o);
  o.struct_size = sizeof o;
  o.source = static_cast<uint32_t>(g.source);
  if (g.source == CameraSource::kNone) return o;
  o.width = g.width;
  o.height = g.height;
  o.fx = g.fx;
  o.fy = g.fy;
  o.cx = g.cx;
  o.cy = g.cy;
  o.skew = g.skew;
  o.reprojection_rms = g.reprojection_rms;
  o.height_above_table = g.height_above_table;
  o.pitch = g.pitch;
  o.roll = g.roll;
  o.object_distance = g.object_distance;
  o.min_depth = g.min_depth;
  o.max_depth = g.max_depth;
  matrix_to_c(g.camera_in_object.matrix(), o.camera_in_object);
  matrix_to_c(g.camera_pose.matrix(), o.camera_pose);
  for (int i = 0; i < 4; ++i) o.table_plane[i] = g.table_plane[i];
  for (int i = 0; i < 3; ++i) o.object_mean[i] = g.object_mean[i];
  return o;
}

// The recorded fields of a caller's geometry (read_versioned first); validated.
inline CameraGeometry recorded_from_c(const grasp_camera_geometry& c) {
  require(c.source <= 2, "camera->source " + std::to_string(c.source) + " is not a GRASP_CAMERA_SOURCE_*");
  CameraGeometry g;
  g.source = static_cast<CameraSource>(c.source);
  if (g.source == CameraSource::kNone) return g;
  g.width = c.width;
  g.height = c.height;
  g.fx = c.fx;
  g.fy = c.fy;
  g.cx = c.cx;
  g.cy = c.cy;
  g.skew = c.skew;
  g.reprojection_rms = c.reprojection_rms;
  g.height_above_table = c.height_above_table;
  g.pitch = c.pitch;
  g.roll = c.roll;
  g.object_distance = c.object_distance;
  g.min_depth = c.min_depth;
  g.max_depth = c.max_depth;
  g.camera_in_object.matrix() = matrix_from_c(c.camera_in_object);
  validate_recorded(g);
  return g;
}

}  // namespace grasp::capi
