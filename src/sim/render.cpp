#include "sim/render.h"

#include <cmath>
#include <cstring>
#include <limits>

namespace grasp::sim {

TriangleMesh table_mesh(const Table& table) {
  TriangleMesh m;
  const double x0 = table.center.x() - table.size.x() / 2, x1 = table.center.x() + table.size.x() / 2;
  const double y0 = table.center.y() - table.size.y() / 2, y1 = table.center.y() + table.size.y() / 2;
  const double z = table.height;
  m.vertices = {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.set_color(table.color);
  return m;
}

void rasterize_scene(const Scene& scene, GeometryBuffer& out) { rasterize_scene(scene, scene.camera, out, true); }

void rasterize_scene(const Scene& scene, const Camera& camera, GeometryBuffer& out, bool shade) {
  camera.validate();
  scene.table.validate();
  Rasterizer r(camera, out);
  Material table;
  table.label = kLabelTable;
  table.wood_grain = true;
  r.draw(table_mesh(scene.table), table);
  if (scene.has_object()) {
    Material object;
    object.label = kLabelObject;
    r.draw(scene.world_mesh(), object);
  }
  if (shade) r.finish();
}

namespace {

template <class T>
T* row_ptr(T* base, size_t stride, uint32_t v) {
  return reinterpret_cast<T*>(reinterpret_cast<char*>(base) + stride * v);
}

}  // namespace

void render_into(const Scene& scene, const NoiseParams* noise, uint64_t seed, const RenderTargets& t) {
  if (noise) noise->validate();
  // Scratch reused across calls on this thread: fresh multi-megabyte buffers cost more in
  // page faults than the rendering itself.
  thread_local GeometryBuffer ideal, right;
  thread_local std::vector<float> depth;
  rasterize_scene(scene, ideal);
  const Camera& cam = scene.camera;
  const bool occlusion = noise && noise->enabled && noise->occlusion;
  if (occlusion) rasterize_scene(scene, right_camera(cam), right, false);
  const uint32_t W = ideal.width, H = ideal.height;
  depth.resize(size_t(W) * H);
  measure_depth(ideal, cam, noise, seed, depth.data(), occlusion ? &right : nullptr);

  const size_t xs = t.xyz_stride ? t.xyz_stride : size_t(W) * 3 * sizeof(float);
  const size_t cs = t.rgb_stride ? t.rgb_stride : size_t(W) * 3;
  const size_t ls = t.label_stride ? t.label_stride : size_t(W);
  const size_t ds = t.depth_stride ? t.depth_stride : size_t(W) * sizeof(float);
  const Eigen::Matrix3d R = cam.pose.linear();
  const Eigen::Vector3d tr = cam.pose.translation();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (uint32_t v = 0; v < H; ++v) {
    const float* drow = depth.data() + size_t(v) * W;
    if (t.xyz) {
      float* out = row_ptr(t.xyz, xs, v);
      const double ry = (v - cam.cy) / cam.fy;
      for (uint32_t u = 0; u < W; ++u) {
        const double z = drow[u];
        if (!std::isfinite(z)) {
          out[3 * u] = out[3 * u + 1] = out[3 * u + 2] = nan;
          continue;
        }
        const Eigen::Vector3d p = R * Eigen::Vector3d((u - cam.cx) / cam.fx * z, ry * z, z) + tr;
        out[3 * u + 0] = float(p.x());
        out[3 * u + 1] = float(p.y());
        out[3 * u + 2] = float(p.z());
      }
    }
    if (t.rgb) std::memcpy(row_ptr(t.rgb, cs, v), ideal.rgb.data() + size_t(v) * W * 3, size_t(W) * 3);
    if (t.label) std::memcpy(row_ptr(t.label, ls, v), ideal.label.data() + size_t(v) * W, W);
    if (t.depth) std::memcpy(row_ptr(t.depth, ds, v), drow, size_t(W) * sizeof(float));
  }
}

RenderedFrame render(const Scene& scene, const NoiseParams* noise, uint64_t seed) {
  scene.camera.validate();
  RenderedFrame f;
  f.width = scene.camera.width;
  f.height = scene.camera.height;
  const size_t n = size_t(f.width) * f.height;
  f.xyz.resize(3 * n);
  f.rgb.resize(3 * n);
  f.label.resize(n);
  f.depth.resize(n);
  RenderTargets t;
  t.xyz = f.xyz.data();
  t.rgb = f.rgb.data();
  t.label = f.label.data();
  t.depth = f.depth.data();
  render_into(scene, noise, seed, t);
  return f;
}

}  // namespace grasp::sim
