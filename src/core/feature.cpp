#include "core/feature.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/error.h"

namespace grasp {

void grid_feature(const ObjectView& object, uint32_t grid_size, float* out, std::vector<uint32_t>& counts) {
  if (!(grid_size >= 1 && grid_size <= kMaxGridSize))
    fail(Status::kInvalidArgument, "grid_size must be in 1.." + std::to_string(kMaxGridSize));
  require(!object.image.empty() && object.image.size() == object.offsets.size(), "feature of an empty object");
  const size_t cells = size_t(grid_size) * grid_size;
  counts.assign(cells, 0);
  std::memset(out, 0, sizeof(float) * 3 * cells);
  // Exact for the pixel box: (x − x_min)·G is an integer and the quotient is correctly rounded,
  // so floor gives the integer division's cell.
  const double x0 = object.box_min.x(), y0 = object.box_min.y(), last = grid_size - 1;
  for (size_t i = 0; i < object.image.size(); ++i) {
    const double fx = std::floor((double(object.image[i].x()) - x0) * grid_size / object.box_size.x());
    const double fy = std::floor((double(object.image[i].y()) - y0) * grid_size / object.box_size.y());
    const size_t c = size_t(std::clamp(fx, 0.0, last)), r = size_t(std::clamp(fy, 0.0, last));
    const size_t cell = r * grid_size + c;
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

}  // namespace grasp
