// Rendering a scene: organized xyz in the base frame, colour and labels, as the simulated
// stereo camera sees it.
//
// render_into() writes into caller memory (what the C API and the camera_sim plugin use);
// render() allocates a RenderedFrame. Scratch buffers are kept per thread and reused, so
// rendering many frames on one thread allocates nothing after the first. Both are safe to call
// from several threads at once on the same (const) Scene.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/noise.h"
#include "sim/scene.h"

namespace grasp::sim {

// Caller-owned, strided output images of camera.width × camera.height pixels; any pointer may
// be null (that image is not written). Strides are in bytes; 0 means packed.
struct RenderTargets {
  float* xyz = nullptr;  // 3 floats per pixel: base frame, NaN where nothing was measured
  size_t xyz_stride = 0;
  uint8_t* rgb = nullptr;  // 3 bytes per pixel (left camera image)
  size_t rgb_stride = 0;
  uint8_t* label = nullptr;  // 1 byte per pixel, Label: what the pixel's ray truly hits
  size_t label_stride = 0;
  float* depth = nullptr;  // 1 float per pixel: measured optical-frame z, NaN where none
  size_t depth_stride = 0;
};

struct RenderedFrame {
  uint32_t width = 0, height = 0;
  std::vector<float> xyz;      // 3 per pixel, base frame, NaN where nothing was measured
  std::vector<uint8_t> rgb;    // 3 per pixel
  std::vector<uint8_t> label;  // 1 per pixel
  std::vector<float> depth;    // 1 per pixel
};

// The table top as two base-frame triangles.
TriangleMesh table_mesh(const Table& table);

// Ideal geometry of the scene (table + object) through the scene's camera, or through
// `camera` (shade false: depth and faces only, no colour, labels or incidence).
void rasterize_scene(const Scene& scene, GeometryBuffer& out);
void rasterize_scene(const Scene& scene, const Camera& camera, GeometryBuffer& out, bool shade);

// Renders the scene; `noise` nullptr (or disabled) gives the ideal frame. Deterministic for a
// seed. Throws kInvalidArgument for an invalid camera, table or noise parameters, before
// writing anything.
void render_into(const Scene& scene, const NoiseParams* noise, uint64_t seed, const RenderTargets& targets);
RenderedFrame render(const Scene& scene, const NoiseParams* noise, uint64_t seed);

}  // namespace grasp::sim
