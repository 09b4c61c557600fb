// The object as a canonical camera sees it: what layers 1 and 2 read instead of raw pixels.
//
// The paper lays its grid on the object's pixel bounding box and uses the points as measured in
// the base frame. Both change when the object is moved on the table even though the object
// does not: off the image centre the tilted camera's perspective rolls and shears the object's
// silhouette (vertical edges converge towards the nadir), and the camera's bearing as seen from
// the object turns the visible surface about the vertical. Measured on the simulator (the
// paper's model, a plastic bottle — a solid of revolution — moved 10 cm sideways): the pixel
// grid feature moved 2.8× farther from its own training views than the noise does, past the
// mouthwash's, and random placements were 78% right.
//
// So every object (training view or query) is described in one canonical view:
//  - image coordinates: the points projected into a virtual camera at the real camera's centre
//    C, looking straight at the object's mean with its image "up" along the table's up. This is
//    a rotation of the real camera about its own centre, so exactly the same surface is seen;
//    only the perspective roll and shear of an off-centre object go.
//  - point offsets: p − mean rotated about the vertical by −φ, φ the bearing (azimuth) of the
//    viewing direction C → mean, so the camera always looks along +x of the offsets.
// A view at bearing φ of the object turned by θ is then (up to the camera's elevation, which
// changes what is seen) a view of the object turned by θ − φ: layer 2 matches on that
// "apparent" rotation and adds the query's φ back.
//
// C is the origin for a sensor-frame capture. For a base-frame capture it is not given, and is
// recovered from the organized cloud itself: in a pinhole image every pixel row's points lie
// on one plane through C (the rays of a row span a plane), and so do every column's; depth
// noise moves a point along its ray, inside those planes. C is the least-squares intersection
// of the planes of the rows and columns crossing the object. When that fails (too few usable
// rows or columns, inconsistent planes: not a pinhole image), the view falls back to the
// paper's pixel grid and base-frame offsets (`from_viewpoint` false).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/frame.h"
#include "core/preprocess.h"

namespace grasp {

struct CanonicalView {
  bool from_viewpoint = false;  // false: the paper's pixel grid (viewpoint unknown)
  Eigen::Vector3d viewpoint = Eigen::Vector3d::Zero();  // camera centre, working frame
  double bearing = 0;  // azimuth of the horizontal viewing direction C → mean, radians (0 unknown)
  // Per object point (the PreprocessResult's order): canonical image coordinates (pixels u, v
  // in the fallback; tangents of the virtual camera's angles otherwise — x right, y down) and
  // the offset from the mean turned by −bearing.
  std::vector<Eigen::Vector2f> image;
  std::vector<Eigen::Vector3f> offsets;
  // The grid's box: a point's column is floor((x − box_min.x) · G / box_size.x), clamped to
  // G − 1, its row likewise. In the fallback the box is the inclusive pixel box (size + 1).
  Eigen::Vector2d box_min = Eigen::Vector2d::Zero(), box_size = Eigen::Vector2d::Ones();
  uint32_t row_planes = 0, column_planes = 0;  // planes the viewpoint estimate used
};

// Camera centre of a base-frame pinhole capture from its rows and columns that cross `bbox`
// (u_min, v_min, u_max, v_max). False when the planes do not pin down one point: fewer than 3
// usable rows or columns, a singular system, or planes more than 5 mm from the solution on
// average (RMS). Reads the frame only; allocates nothing.
bool estimate_viewpoint(const FrameRef& frame, const uint32_t bbox[4], Eigen::Vector3d* centre,
                        uint32_t* row_planes = nullptr, uint32_t* column_planes = nullptr);

// The canonical view of a preprocessed object found in `frame` (the frame preprocess was given).
// After the first call for an object size, allocates nothing (`out`'s vectors are reused).
void object_view(const FrameRef& frame, const PreprocessResult& object, CanonicalView& out);

}  // namespace grasp
