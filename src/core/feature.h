// Layer 1's input (paper Algorithm 1): the object's points, mean-subtracted, averaged over a
// gridSize × gridSize grid laid on the object's pixel bounding box.
//
// Cell (r, c) of the grid covers pixel rows v with floor((v − v_min)·G / H_box) = r and columns
// u with floor((u − u_min)·G / W_box) = c (H_box, W_box: box size in pixels, inclusive). This is
// the paper's Δ = box/G without its two edge cases: Algorithm 1 takes floor(Δ), which is 0 for
// an object narrower than G pixels (a division by zero), and its last column index reaches G
// (one past the grid). Here every pixel maps into 0..G−1, and a box narrower than G pixels
// leaves some cells empty. The feature is row-major over cells, xyz per cell:
//   f[3·(r·G + c) + k] = mean over the cell's points of (p_k − mean_k), 0 for an empty cell.
// Its length is 3·G² (7500 for the paper's G = 50).
#pragma once

#include <cstdint>
#include <vector>

#include "core/preprocess.h"

namespace grasp {

inline constexpr uint32_t kMaxGridSize = 256;

// Length of the feature for grid size g.
inline size_t feature_length(uint32_t grid_size) { return size_t(3) * grid_size * grid_size; }

// Writes feature_length(grid_size) floats to `out`. `object` is a preprocessing result of a
// frame `frame_width` pixels wide. `counts` is scratch (resized to G², reused across calls).
void grid_feature(const PreprocessResult& object, uint32_t frame_width, uint32_t grid_size,
                  float* out, std::vector<uint32_t>& counts);

}  // namespace grasp
