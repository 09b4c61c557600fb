// The stereo noise models: what a block-matching stereo camera does to an ideal depth image,
// passive (two cameras matching the scene's own texture, e.g. the paper's BumbleBee2) or
// active (an infrared projector's pattern matched between two imagers, e.g. a RealSense D4xx).
//
// Applied per pixel to the ideal depth z (optical-frame z, metres) of GeometryBuffer, in this
// order, each pixel drawing from its own SplitMix64 stream (derive_seed(seed, pixel index)), so a
// frame is a pure function of (scene, parameters, seed):
//  1. range: z outside the camera's [min_depth, max_depth] is not measured; with noise enabled
//     also, as a block matcher searching disparities 0..max_disparity with a window: the
//     leftmost max_disparity columns (their match would lie left of the right image), a
//     window_border-pixel frame around the image, and points closer than f b / max_disparity;
//     and, with `occlusion`, pixels whose surface point the right camera does not see (outside
//     its image, or hidden behind something nearer to it): the shadow beside objects;
//  2. grazing dropout: with θ the angle between the pixel ray and the surface normal, a pixel
//     is lost with probability (θ − grazing_start) / (grazing_end − grazing_start), clamped to
//     [0, 1] — matching fails on strongly foreshortened surfaces;
//  3. random dropout with probability `dropout` (low texture, specularities);
//  4. mixed pixels: a pixel whose 4-neighbourhood holds a depth jump larger than
//     edge_threshold (or an unmeasured neighbour) is, with probability `mixed_pixel`, replaced
//     by z + w (z_n − z), w ~ U(0, 1), z_n the neighbour across the largest jump; next to
//     nothing at all it is dropped instead — the matching window straddles the edge;
//  5. disparity noise: d = f b / z, d' = d + σ_d N(0, 1), z' = f b / d' (so that to first order
//     σ_z = z² σ_d / (f b), growing with z²); d' ≤ 0 is not measured;
//  6. speckle: with probability `speckle`, z' += ±U(speckle_min, speckle_max) (a wrong match).
//  7. quantisation: the disparity rounded to a multiple of disparity_step (the matcher's
//     sub-pixel resolution), the depth to a multiple of depth_unit (the sensor's output unit).
// The active model differs where the projector changes what is matched:
//  - step 1 keeps the left columns whose match lies inside the right imager's view (only the
//    pixels whose disparity would reach past the image's left edge are lost, not a fixed band
//    of max_disparity columns);
//  - step 3 adds dark dropout: the projected pattern is faint on dark surfaces; a pixel whose
//    shaded luminance L (0..1) is below dark_threshold is lost with probability
//    dark_dropout · (1 − L / dark_threshold);
//  - step 4 drops the pixels next to a depth jump (probability mixed_pixel) instead of mixing
//    them: the sensor invalidates what straddles an edge, leaving a band of holes there.
// The point is then placed on the pixel's ray at the measured z, so errors lie along the ray.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim/camera.h"
#include "sim/rasterizer.h"

namespace grasp::sim {

enum class NoiseModel : uint32_t { kPassiveStereo = 0, kActiveStereo = 1 };

struct NoiseParams {
  bool enabled = true;
  NoiseModel model = NoiseModel::kPassiveStereo;
  // σ_d: 0.2 px, a typical sub-pixel accuracy of SAD block matching on textured surfaces
  // (Point Grey quotes ~0.1–0.25 px for Triclops); gives σ_z ≈ 1.5 mm at 0.85 m.
  double sigma_disparity = 0.2;
  double grazing_start = 70.0 * M_PI / 180.0;  // radians
  double grazing_end = 85.0 * M_PI / 180.0;    // radians
  double dropout = 0.01;
  double edge_threshold = 0.02;  // metres
  double mixed_pixel = 0.5;
  double speckle = 0.002;
  double speckle_min = 0.05, speckle_max = 0.4;  // metres
  // Disparity search range in pixels (0: unlimited). 160 (a multiple of 16, as block matchers
  // require) keeps everything beyond f b / 160 = 0.61 m for the default camera; the real PCL
  // stereo capture shows the same unmeasured band over its leftmost ~130 columns.
  double max_disparity = 160;
  uint32_t window_border = 4;  // half the matching window, pixels
  bool occlusion = true;       // drop points the right camera cannot see
  double disparity_step = 0;   // pixels (0: continuous)
  double depth_unit = 0;       // metres (0: continuous)
  double dark_dropout = 0;     // active model: loss probability of a black pixel
  double dark_threshold = 0.15;  // active model: luminance below which dark_dropout applies

  // Throws kInvalidArgument naming the first bad parameter.
  void validate() const;
};

// "passive_stereo" (the defaults above: a BumbleBee2-like camera) or "active_stereo" (a
// RealSense D4xx-like camera, depth aligned to its colour image: the active model with values
// fitted to real captures, see noise.cpp). Throws kInvalidArgument for another name.
NoiseParams noise_preset(const std::string& name);

// The right camera of a stereo pair: the left camera moved by `baseline` along its optical x.
Camera right_camera(const Camera& left);

// Measured depth per pixel (NaN where nothing is measured) from the ideal buffer, written to
// out[0 .. width*height). With noise == nullptr or !noise->enabled only the camera's depth
// range applies. `right` is the ideal depth of right_camera(camera), needed when
// noise->occlusion is set (else it may be null).
void measure_depth(const GeometryBuffer& ideal, const Camera& camera, const NoiseParams* noise, uint64_t seed,
                   float* out, const GeometryBuffer* right = nullptr);

}  // namespace grasp::sim
