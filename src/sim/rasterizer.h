// Z-buffer rasterisation of triangles into an ideal (noise-free) depth image.
//
// Depth is the optical-frame z of the nearest surface through each pixel centre, exact for
// planar triangles (1/z is interpolated, which is affine in image coordinates). Both sides of
// every triangle are drawn; triangles crossing the near plane are clipped.
#pragma once

#include <vector>

#include "sim/camera.h"
#include "sim/mesh.h"

namespace grasp::sim {

enum Label : uint8_t {
  kLabelBackground = 0,  // nothing (or something the scene does not model)
  kLabelTable = 1,
  kLabelObject = 2,
};

struct GeometryBuffer {
  uint32_t width = 0, height = 0;
  std::vector<float> depth;          // optical-frame z, +inf where nothing was hit
  std::vector<float> cos_incidence;  // |cos| of the angle between the pixel ray and the surface normal
  std::vector<uint8_t> label;        // Label per pixel
  std::vector<uint8_t> rgb;          // shaded colour, black where nothing was hit
  std::vector<int32_t> face;         // scratch of the rasteriser: nearest face per pixel, -1 none

  // Sizes the buffers; clears depth (to +inf) and face (to -1) only: the rest is written by
  // Rasterizer::finish().
  void reset(uint32_t w, uint32_t h);
};

// How a batch of triangles is coloured.
struct Material {
  uint8_t label = kLabelObject;
  bool wood_grain = false;  // modulate colours by a procedural wood texture (the table)
};

// Draw meshes, then finish(): the z-buffer pass keeps only depth and the nearest triangle per
// pixel; finish() shades each pixel once (deferred shading).
class Rasterizer {
 public:
  // Starts a frame for `camera` (validated by the caller).
  Rasterizer(const Camera& camera, GeometryBuffer& out);
  // Draws the triangles of `mesh` (base-frame vertices) with their per-triangle colours.
  void draw(const TriangleMesh& mesh, const Material& material);
  // Fills out.cos_incidence, out.label and out.rgb from the nearest triangles.
  void finish();

 private:
  struct Face {
    Eigen::Vector3d normal;  // optical frame, unit
    Rgb color;
    Material material;
  };
  void draw_triangle(const Eigen::Vector3d* v, int32_t face);
  const Camera& camera_;
  GeometryBuffer& out_;
  Eigen::Isometry3d cam_from_base_;
  std::vector<Face> faces_;
  std::vector<int32_t>& face_of_pixel_;
};

}  // namespace grasp::sim
