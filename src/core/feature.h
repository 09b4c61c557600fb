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

// Length of the grid feature for grid size g.
inline size_t feature_length(uint32_t grid_size) { return size_t(3) * grid_size * grid_size; }

// Writes feature_length(grid_size) floats to `out` for the canonical view of an object.
// `counts` is scratch (resized to G², reused across calls).
void grid_feature(const CanonicalView& object, uint32_t grid_size, float* out, std::vector<uint32_t>& counts);

// The metric-size extension (TrainOptions::size_weight > 0; not the paper's). The grid
// feature is laid over the object's own box, so two objects of one shape and different sizes
// give features that differ by a scale factor, which a polynomial kernel with coef0 near 0
// hardly tells apart (the cracker box taken for the sugar box on every camera tried). Appended
// after the grid, in metres times the weight: the height of the object's top above the table
// (PreprocessResult::height: the outlier rule trims a box's side faces from the points, not
// its top), and its width across the view (y) and depth along it (x), max − min of its
// offsets in the canonical view (the camera looking along +x).
inline constexpr size_t kSizeFeatures = 3;

// Length of layer 1's feature: the grid's, and the size block when size_weight > 0.
inline size_t feature_length(uint32_t grid_size, double size_weight) {
  return feature_length(grid_size) + (size_weight > 0 ? kSizeFeatures : 0);
}

// Writes the kSizeFeatures values of the size block to `out`; `height` is the object's top
// above the table, metres.
void size_feature(const CanonicalView& object, double height, double size_weight, float* out);

// Layer 1's feature of an object, what training and orient classify: the grid feature, then the
// size block when size_weight > 0 (feature_length(grid_size, size_weight) floats to `out`).
void object_feature(const CanonicalView& object, double height, uint32_t grid_size, double size_weight, float* out,
                    std::vector<uint32_t>& counts);

}  // namespace grasp
