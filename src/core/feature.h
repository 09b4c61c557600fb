// Layer 1's input (paper Algorithm 1): the object's points, mean-subtracted, averaged over a
// gridSize × gridSize grid laid on the object's bounding box in its canonical view
// (core/view.h: a virtual camera looking straight at the object, offsets turned to the
// camera's bearing; the paper's pixel box and base-frame offsets when the viewpoint is unknown).
//
// Cell (r, c) of the grid holds the points with floor((y − y_min)·G / H_box) = r and
// floor((x − x_min)·G / W_box) = c, clamped to G − 1, (x, y) a point's canonical image
// coordinates. With pixels this is the paper's Δ = box/G without its two edge cases:
// Algorithm 1 takes floor(Δ), which is 0 for an object narrower than G pixels (a division by
// zero), and its last column index reaches G (one past the grid). Here every point maps into
// 0..G−1, and a box narrower than G pixels leaves some cells empty. The feature is row-major
// over cells, xyz per cell:
//   f[3·(r·G + c) + k] = mean over the cell's points of offset_k, 0 for an empty cell.
// Its length is 3·G² (7500 for the paper's G = 50).
#pragma once

#include <cstdint>
#include <vector>

#include "core/view.h"

namespace grasp {

inline constexpr uint32_t kMaxGridSize = 256;

// Length of the feature for grid size g.
inline size_t feature_length(uint32_t grid_size) { return size_t(3) * grid_size * grid_size; }

// Writes feature_length(grid_size) floats to `out` for the canonical view of an object.
// `counts` is scratch (resized to G², reused across calls).
void grid_feature(const CanonicalView& object, uint32_t grid_size, float* out, std::vector<uint32_t>& counts);

}  // namespace grasp
