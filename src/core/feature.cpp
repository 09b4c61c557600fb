#include "core/feature.h"

#include <algorithm>
#include <cstring>

#include "core/error.h"

namespace grasp {

void grid_feature(const PreprocessResult& object, uint32_t frame_width, uint32_t grid_size,
                  float* out, std::vector<uint32_t>& counts) {
  if (!(grid_size >= 1 && grid_size <= kMaxGridSize))
    fail(Status::kInvalidArgument, "grid_size must be in 1.." + std::to_string(kMaxGridSize));
  require(!object.points.empty(), "feature of an empty object");
  const size_t cells = size_t(grid_size) * grid_size;
  counts.assign(cells, 0);
  std::memset(out, 0, sizeof(float) * 3 * cells);
  const uint32_t u0 = object.bbox[0], v0 = object.bbox[1];
  const uint64_t wb = uint64_t(object.bbox[2]) - u0 + 1, hb = uint64_t(object.bbox[3]) - v0 + 1;
  const Eigen::Vector3f mean = object.mean.cast<float>();
  // Pixels are ascending: follow the row instead of dividing (64-bit) each index by the width,
  // and compute a pixel's grid row only when the image row changes (same cells as before).
  uint64_t v = uint64_t(object.pixels.front() / frame_width), row_start = v * frame_width;
  uint64_t r = std::min<uint64_t>(grid_size - 1, (v - v0) * grid_size / hb);
  for (size_t i = 0; i < object.pixels.size(); ++i) {
    const uint32_t px = object.pixels[i];
    if (px - row_start >= frame_width) {
      while (px - row_start >= frame_width) ++v, row_start += frame_width;
      r = std::min<uint64_t>(grid_size - 1, (v - v0) * grid_size / hb);
    }
    const uint64_t u = px - row_start;
    const uint64_t c = std::min<uint64_t>(grid_size - 1, (u - u0) * grid_size / wb);
    const size_t cell = size_t(r * grid_size + c);
    const Eigen::Vector3f d = object.points[i] - mean;
    out[3 * cell + 0] += d.x();
    out[3 * cell + 1] += d.y();
    out[3 * cell + 2] += d.z();
    ++counts[cell];
  }
  for (size_t cell = 0; cell < cells; ++cell)
    if (counts[cell] > 1) {
      const float inv = 1.0f / float(counts[cell]);
      for (int k = 0; k < 3; ++k) out[3 * cell + k] *= inv;
    }
}

}  // namespace grasp
