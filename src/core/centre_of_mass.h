// Where the observed object's weight acts: an estimate of its centre of mass from one view.
//
// The camera sees the near side of the object; its far side is hidden. The estimate assumes
// the object is as deep along the line of sight as it is wide across it (a footprint as round
// as it is broad: true of cans, bottles and a box seen face-on or corner-on): horizontally, the
// middle of the observed points across the line of sight, and `depth_share` × half that width
// beyond the nearest observed point along it; vertically, halfway between the lowest and the
// highest observed point (a camera above the table sees the top: the points' mean height lies
// above the centre — seed 1's views, vertical error median 3.3 cm built-in, 2.6 cm YCB, against
// 2.2 and 2.0 cm halfway). Without a viewpoint the estimate is the points' mean. Working frame (z up), metres. The
// error of the estimate against the simulated objects' true centres (the mesh's solid,
// sim/solid.h) is measured by scripts/centre_of_mass_error.py.
#pragma once

#include <Eigen/Core>
#include <cstddef>

namespace grasp {

// The share of half the observed width the centre lies beyond the nearest point: 1, as deep as
// wide — chosen on seed 1's views (scripts/centre_of_mass_error.py tune: horizontal error
// median 1.4 cm for both the built-in objects and the YCB scans, against 1.7 at 0.8 and 1.5 at
// 1.2). On seeds 2-6, held out (`check`, 720 views each): horizontal median 1.5 / 1.4 cm, 90th
// percentile 5.1 / 4.5 cm (built-in / YCB); 3-D median 2.6 / 3.2 cm, p90 5.5 / 5.0 cm. The
// points' mean does worse at the median (2.4 / 2.3 cm) and better at the 90th percentile
// (4.3 / 3.2 cm): objects long along the line of sight (a drill side-on) are deeper than wide.
inline constexpr double kCentreDepthShare = 1.0;

// `points`: the object's observed points (count > 0), working frame; `viewpoint`: the camera
// centre in the working frame, or null when unknown. Allocation-free.
Eigen::Vector3d estimate_centre_of_mass(const Eigen::Vector3f* points, size_t count, const Eigen::Vector3d* viewpoint,
                                        double depth_share = kCentreDepthShare);

}  // namespace grasp
