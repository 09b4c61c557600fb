#include "core/feature.h"

#include <algorithm>
#include <cstring>

#include "core/error.h"

namespace grasp {

void grid_feature(const CanonicalView& object, uint32_t grid_size, float* out, std::vector<uint32_t>& counts) {
  if (!(grid_size >= 1 && grid_size <= kMaxGridSize))
    fail(Status::kInvalidArgument, "grid_size must be in 1.." + std::to_string(kMaxGridSize));
  require(!object.image.empty() && object.image.size() == object.offsets.size(), "feature of an empty object");
  const size_t cells = size_t(grid_size) * grid_size;
  counts.assign(cells, 0);
  std::memset(out, 0, sizeof(float) * 3 * cells);
  // The pixel box (no viewpoint): the paper's integer cells. The virtual camera's box: one
  // multiplication per axis (the division by the box size hoisted out of the loop).
  const bool pixels = !object.from_viewpoint;
  const uint64_t wb = uint64_t(object.box_size.x()), hb = uint64_t(object.box_size.y());
  const float x0 = float(object.box_min.x()), y0 = float(object.box_min.y());
  const float sx = float(grid_size / object.box_size.x()), sy = float(grid_size / object.box_size.y());
  const uint32_t last = grid_size - 1;
  for (size_t i = 0; i < object.image.size(); ++i) {
    uint32_t c, r;
    if (pixels) {
      c = uint32_t(std::min<uint64_t>(last, (uint64_t(object.image[i].x() - x0) * grid_size) / wb));
      r = uint32_t(std::min<uint64_t>(last, (uint64_t(object.image[i].y() - y0) * grid_size) / hb));
    } else {
      const float fx = (object.image[i].x() - x0) * sx, fy = (object.image[i].y() - y0) * sy;
      c = fx <= 0 ? 0 : std::min(last, uint32_t(fx));
      r = fy <= 0 ? 0 : std::min(last, uint32_t(fy));
    }
    const size_t cell = size_t(r) * grid_size + c;
    const Eigen::Vector3f& d = object.offsets[i];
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

void size_feature(const CanonicalView& object, double height, double size_weight, float* out) {
  require(!object.offsets.empty(), "feature of an empty object");
  Eigen::Vector3f lo = object.offsets[0], hi = object.offsets[0];
  for (const Eigen::Vector3f& d : object.offsets) {
    lo = lo.cwiseMin(d);
    hi = hi.cwiseMax(d);
  }
  const Eigen::Vector3f extent = hi - lo;
  const float w = float(size_weight);
  out[0] = w * float(height);
  out[1] = w * extent.y();
  out[2] = w * extent.x();
}

void object_feature(const CanonicalView& object, double height, uint32_t grid_size, double size_weight, float* out,
                    std::vector<uint32_t>& counts) {
  grid_feature(object, grid_size, out, counts);
  if (size_weight > 0) size_feature(object, height, size_weight, out + feature_length(grid_size));
}

}  // namespace grasp
