#include "core/frame.h"

#include <cstdint>
#include <cstring>
#include <string>

#include "core/error.h"

namespace grasp {

FrameRef::FrameRef(uint32_t width, uint32_t height, Coords coords, const float* xyz,
                     size_t xyz_stride, const uint8_t* rgb, size_t rgb_stride) {
  if (!(width >= 1 && width <= kMaxFrameSide && height >= 1 && height <= kMaxFrameSide))
    fail(Status::kInvalidArgument, "frame size " + std::to_string(width) + "x" + std::to_string(height) +
              " is outside 1.." + std::to_string(kMaxFrameSide) + " per side");
  if (!(coords == Coords::kBase || coords == Coords::kSensor))
    fail(Status::kInvalidArgument, "frame coords " + std::to_string(static_cast<uint32_t>(coords)) +
              " is neither GRASP_COORDS_BASE nor GRASP_COORDS_SENSOR");
  require(xyz != nullptr, "frame xyz is NULL");
  const size_t xyz_row = size_t(width) * 3 * sizeof(float);
  if (xyz_stride == 0) xyz_stride = xyz_row;
  if (!(xyz_stride >= xyz_row))
    fail(Status::kInvalidArgument, "frame xyz_stride " + std::to_string(xyz_stride) +
                                     " is smaller than a row of " + std::to_string(width) +
                                     " points (" + std::to_string(xyz_row) + " bytes)");
  require(xyz_stride % alignof(float) == 0 && reinterpret_cast<uintptr_t>(xyz) % alignof(float) == 0,
          "frame xyz or xyz_stride is not aligned to 4 bytes");
  // The rows must fit in the address space (a wrapped-around negative or absurd stride).
  auto fits = [&](size_t stride, size_t row) { return stride <= (size_t(PTRDIFF_MAX) - row) / height; };
  if (!fits(xyz_stride, xyz_row))
    fail(Status::kInvalidArgument, "frame xyz_stride " + std::to_string(xyz_stride) + " times " +
                                       std::to_string(height) + " rows does not fit in memory");
  if (rgb != nullptr) {
    const size_t rgb_row = size_t(width) * 3;
    if (rgb_stride == 0) rgb_stride = rgb_row;
    if (!(rgb_stride >= rgb_row))
      fail(Status::kInvalidArgument, "frame rgb_stride " + std::to_string(rgb_stride) + " is smaller than a row of " +
                                         std::to_string(width) + " pixels (" + std::to_string(rgb_row) + " bytes)");
    if (!fits(rgb_stride, rgb_row))
      fail(Status::kInvalidArgument, "frame rgb_stride " + std::to_string(rgb_stride) + " times " +
                                         std::to_string(height) + " rows does not fit in memory");
  } else {
    rgb_stride = 0;
  }
  width_ = width;
  height_ = height;
  coords_ = coords;
  xyz_ = xyz;
  xyz_stride_ = xyz_stride;
  rgb_ = rgb;
  rgb_stride_ = rgb_stride;
}

Frame::Frame(const FrameRef& view)
    : width_(view.width()), height_(view.height()), coords_(view.coords()) {
  const size_t row_floats = size_t(width_) * 3;
  xyz_.resize(row_floats * height_);
  for (uint32_t v = 0; v < height_; ++v)
    std::memcpy(xyz_.data() + v * row_floats, view.row(v), row_floats * sizeof(float));
  if (view.has_rgb()) {
    rgb_.resize(row_floats * height_);
    for (uint32_t v = 0; v < height_; ++v)
      std::memcpy(rgb_.data() + v * row_floats, view.color(0, v), row_floats);
  }
}

Frame::Frame(uint32_t width, uint32_t height, Coords coords, std::vector<float> xyz,
             std::vector<uint8_t> rgb)
    : width_(width), height_(height), coords_(coords), xyz_(std::move(xyz)), rgb_(std::move(rgb)) {
  // Validate through a view (sizes, coords), then check the buffers hold exactly one image.
  (void)FrameRef(width, height, coords, xyz_.empty() ? nullptr : xyz_.data(), 0);
  const size_t n = size_t(width) * height * 3;
  require(xyz_.size() == n, "frame xyz holds " + std::to_string(xyz_.size()) + " floats, expected " +
                                std::to_string(n) + " for " + std::to_string(width) + "x" +
                                std::to_string(height));
  require(rgb_.empty() || rgb_.size() == n, "frame rgb holds " + std::to_string(rgb_.size()) +
                                                " bytes, expected " + std::to_string(n));
}

FrameRef Frame::view() const {
  return FrameRef(width_, height_, coords_, xyz_.data(), 0, rgb_.empty() ? nullptr : rgb_.data(), 0);
}

}  // namespace grasp
