// Organized frames: one xyz point (metres, float) per pixel, NaN where nothing was measured,
// with an optional RGB image of the same size.
//
// FrameRef borrows caller memory (what grasp_orient works on, without copying); Frame owns a
// packed copy (what a Dataset keeps). Both index pixels as (u = column, v = row).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace grasp {

// Largest width or height of a frame (GRASP_MAX_FRAME_SIDE in grasp.h).
inline constexpr uint32_t kMaxFrameSide = 8192;

enum class Coords : uint32_t {
  kBase = 0,    // base frame, z up
  kSensor = 1,  // sensor frame, up unknown: estimated from the dominant plane
};

// A non-owning, validated description of an organized frame.
class FrameRef {
 public:
  FrameRef() = default;
  // Validates sizes and strides; throws Error(kInvalidArgument) naming the problem.
  // Strides are in bytes; 0 means packed.
  FrameRef(uint32_t width, uint32_t height, Coords coords, const float* xyz, size_t xyz_stride,
            const uint8_t* rgb = nullptr, size_t rgb_stride = 0);

  uint32_t width() const { return width_; }
  uint32_t height() const { return height_; }
  size_t pixel_count() const { return size_t(width_) * height_; }
  Coords coords() const { return coords_; }
  bool has_rgb() const { return rgb_ != nullptr; }
  size_t xyz_stride() const { return xyz_stride_; }
  size_t rgb_stride() const { return rgb_stride_; }

  // Pointer to the 3 floats of pixel (u, v); no bounds check.
  const float* point(uint32_t u, uint32_t v) const {
    return reinterpret_cast<const float*>(reinterpret_cast<const char*>(xyz_) + v * xyz_stride_) +
           3 * size_t(u);
  }
  // First float of row v.
  const float* row(uint32_t v) const { return point(0, v); }
  // Pointer to the 3 bytes of pixel (u, v); requires has_rgb().
  const uint8_t* color(uint32_t u, uint32_t v) const { return rgb_ + v * rgb_stride_ + 3 * size_t(u); }

  const float* xyz_data() const { return xyz_; }
  const uint8_t* rgb_data() const { return rgb_; }

 private:
  uint32_t width_ = 0, height_ = 0;
  Coords coords_ = Coords::kBase;
  const float* xyz_ = nullptr;
  size_t xyz_stride_ = 0;
  const uint8_t* rgb_ = nullptr;
  size_t rgb_stride_ = 0;
};

// A packed, owned copy of a frame.
class Frame {
 public:
  Frame() = default;
  // Copies the view's pixels (rgb too when present) into packed storage.
  explicit Frame(const FrameRef& view);
  // Takes ownership of packed buffers; validates their sizes (rgb may be empty).
  Frame(uint32_t width, uint32_t height, Coords coords, std::vector<float> xyz,
        std::vector<uint8_t> rgb = {});

  FrameRef view() const;
  uint32_t width() const { return width_; }
  uint32_t height() const { return height_; }
  Coords coords() const { return coords_; }
  const std::vector<float>& xyz() const { return xyz_; }
  const std::vector<uint8_t>& rgb() const { return rgb_; }

 private:
  uint32_t width_ = 0, height_ = 0;
  Coords coords_ = Coords::kBase;
  std::vector<float> xyz_;
  std::vector<uint8_t> rgb_;
};

// A point is measured when all three coordinates are finite.
inline bool is_measured(const float* p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

}  // namespace grasp
