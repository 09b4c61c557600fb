#include "sim/mesh.h"

#include <cmath>

namespace grasp::sim {

void TriangleMesh::append(const TriangleMesh& other, const Eigen::Isometry3d& pose) {
  const uint32_t base = static_cast<uint32_t>(vertices.size());
  vertices.reserve(vertices.size() + other.vertices.size());
  for (const auto& v : other.vertices) vertices.push_back(pose * v);
  for (const auto& t : other.triangles) triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  colors.insert(colors.end(), other.colors.begin(), other.colors.end());
}

void TriangleMesh::transform(const Eigen::Isometry3d& pose) {
  for (auto& v : vertices) v = pose * v;
}

void TriangleMesh::set_color(const Rgb& c) { colors.assign(triangles.size(), c); }

Eigen::AlignedBox3d TriangleMesh::bounds() const {
  Eigen::AlignedBox3d box;
  if (vertices.empty()) return Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  for (const auto& v : vertices) box.extend(v);
  return box;
}

Eigen::Vector3d TriangleMesh::normal(size_t i) const {
  const auto& t = triangles[i];
  const Eigen::Vector3d n = (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]);
  const double len = n.norm();
  return len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
}

namespace {

void add_tri(TriangleMesh& m, uint32_t a, uint32_t b, uint32_t c) { m.triangles.push_back({a, b, c}); }
void add_quad(TriangleMesh& m, uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
  add_tri(m, a, b, c);
  add_tri(m, a, c, d);
}

}  // namespace

TriangleMesh make_frustum(double r_bottom, double r_top, double height, int segments, const Rgb& color) {
  TriangleMesh m;
  const double h2 = height / 2;
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * M_PI * i / segments;
    m.vertices.emplace_back(r_bottom * std::cos(a), r_bottom * std::sin(a), -h2);
    m.vertices.emplace_back(r_top * std::cos(a), r_top * std::sin(a), h2);
  }
  const uint32_t cb = static_cast<uint32_t>(m.vertices.size());
  m.vertices.emplace_back(0, 0, -h2);
  m.vertices.emplace_back(0, 0, h2);
  for (int i = 0; i < segments; ++i) {
    const uint32_t j = static_cast<uint32_t>((i + 1) % segments);
    const uint32_t b0 = 2 * uint32_t(i), t0 = b0 + 1, b1 = 2 * j, t1 = b1 + 1;
    add_quad(m, b0, b1, t1, t0);  // side, outward
    add_tri(m, cb, b1, b0);       // bottom, facing -z
    add_tri(m, cb + 1, t0, t1);   // top, facing +z
  }
  m.set_color(color);
  return m;
}

TriangleMesh make_cylinder(double radius, double height, int segments, const Rgb& color) {
  return make_frustum(radius, radius, height, segments, color);
}

TriangleMesh make_box(double sx, double sy, double sz, const Rgb& color) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back((i & 1 ? 0.5 : -0.5) * sx, (i & 2 ? 0.5 : -0.5) * sy, (i & 4 ? 0.5 : -0.5) * sz);
  add_quad(m, 0, 2, 3, 1);  // -z
  add_quad(m, 4, 5, 7, 6);  // +z
  add_quad(m, 0, 1, 5, 4);  // -y
  add_quad(m, 2, 6, 7, 3);  // +y
  add_quad(m, 0, 4, 6, 2);  // -x
  add_quad(m, 1, 3, 7, 5);  // +x
  m.set_color(color);
  return m;
}

TriangleMesh make_cup(double outer_radius, double wall, double height, double bottom, int segments,
                      const Rgb& color) {
  TriangleMesh m;
  const double ri = outer_radius - wall;
  // Rings: 0 outer bottom, 1 outer top, 2 inner top, 3 inner bottom (at z = bottom).
  const double rz[4][2] = {{outer_radius, 0}, {outer_radius, height}, {ri, height}, {ri, bottom}};
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * M_PI * i / segments;
    for (const auto& r : rz) m.vertices.emplace_back(r[0] * std::cos(a), r[0] * std::sin(a), r[1]);
  }
  const uint32_t c0 = static_cast<uint32_t>(m.vertices.size());
  m.vertices.emplace_back(0, 0, 0);
  m.vertices.emplace_back(0, 0, bottom);
  for (int i = 0; i < segments; ++i) {
    const uint32_t a = 4 * uint32_t(i), b = 4 * uint32_t((i + 1) % segments);
    add_quad(m, a + 0, b + 0, b + 1, a + 1);  // outer wall
    add_quad(m, a + 1, b + 1, b + 2, a + 2);  // rim
    add_quad(m, a + 2, b + 2, b + 3, a + 3);  // inner wall
    add_tri(m, c0, b + 0, a + 0);             // outer bottom
    add_tri(m, c0 + 1, a + 3, b + 3);         // inner floor
  }
  m.set_color(color);
  return m;
}

TriangleMesh make_torus_arc(double major_radius, double minor_radius, double a0, double a1,
                            int major_segments, int minor_segments, const Rgb& color) {
  TriangleMesh m;
  for (int i = 0; i <= major_segments; ++i) {
    const double a = a0 + (a1 - a0) * i / major_segments;
    const Eigen::Vector3d radial(std::cos(a), 0, std::sin(a));
    const Eigen::Vector3d centre = major_radius * radial;
    for (int j = 0; j < minor_segments; ++j) {
      const double b = 2.0 * M_PI * j / minor_segments;
      m.vertices.push_back(centre + minor_radius * (std::cos(b) * radial + std::sin(b) * Eigen::Vector3d::UnitY()));
    }
  }
  const uint32_t n = static_cast<uint32_t>(minor_segments);
  for (uint32_t i = 0; i < uint32_t(major_segments); ++i)
    for (uint32_t j = 0; j < n; ++j) {
      const uint32_t k = (j + 1) % n;
      add_quad(m, i * n + j, i * n + k, (i + 1) * n + k, (i + 1) * n + j);
    }
  // Close both ends with fans so the tube is watertight.
  for (int end = 0; end < 2; ++end) {
    const uint32_t ring = end == 0 ? 0 : uint32_t(major_segments) * n;
    const double a = end == 0 ? a0 : a1;
    const uint32_t c = static_cast<uint32_t>(m.vertices.size());
    m.vertices.push_back(major_radius * Eigen::Vector3d(std::cos(a), 0, std::sin(a)));
    for (uint32_t j = 0; j < n; ++j) add_tri(m, c, ring + (j + 1) % n, ring + j);
  }
  m.set_color(color);
  return m;
}

Eigen::Isometry3d translation(double x, double y, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}
Eigen::Isometry3d rotation_x(double a) { return Eigen::Isometry3d(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX())); }
Eigen::Isometry3d rotation_y(double a) { return Eigen::Isometry3d(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY())); }
Eigen::Isometry3d rotation_z(double a) { return Eigen::Isometry3d(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ())); }

}  // namespace grasp::sim
