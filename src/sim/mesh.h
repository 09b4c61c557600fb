// Triangle meshes: the one geometric representation of the simulated world.
//
// A TriangleMesh holds vertices (metres), triangles (vertex indices) and one colour per
// triangle. Built-in objects are composed of the primitives below (each centred on the origin
// unless stated, then placed with a rigid transform); meshes read from files arrive in the same
// form (mesh_io.h). Winding is not relied upon anywhere: rendering draws both sides and the
// grasp check uses |n · axis|.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

namespace grasp::sim {

using Rgb = std::array<uint8_t, 3>;

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<uint32_t, 3>> triangles;
  std::vector<Rgb> colors;  // one per triangle

  size_t triangle_count() const { return triangles.size(); }
  bool empty() const { return triangles.empty(); }
  // Appends `other`, transformed by `pose`, keeping its colours.
  void append(const TriangleMesh& other, const Eigen::Isometry3d& pose = Eigen::Isometry3d::Identity());
  // Applies `pose` to every vertex.
  void transform(const Eigen::Isometry3d& pose);
  void set_color(const Rgb& c);
  // Axis-aligned bounds; zero when empty.
  Eigen::AlignedBox3d bounds() const;
  // Unit normal of triangle i (zero for a degenerate triangle).
  Eigen::Vector3d normal(size_t i) const;
};

// Primitives. `segments` is the number of facets around a circle.
// Closed cylinder, axis z, z from -h/2 to h/2.
TriangleMesh make_cylinder(double radius, double height, int segments, const Rgb& color);
// Closed frustum (cone section), axis z: radius r_bottom at z = -h/2, r_top at z = +h/2.
TriangleMesh make_frustum(double r_bottom, double r_top, double height, int segments, const Rgb& color);
// Box with edge lengths sx, sy, sz, centred on the origin.
TriangleMesh make_box(double sx, double sy, double sz, const Rgb& color);
// Open-topped cup (a mug's body): outer radius, wall thickness, height, bottom thickness;
// z from 0 (bottom) to height.
TriangleMesh make_cup(double outer_radius, double wall, double height, double bottom, int segments,
                      const Rgb& color);
// Arc of a torus whose ring lies in the x–z plane around the origin: major radius R (ring
// centre line), minor radius r (tube), angles a0..a1 measured from +x towards +z.
TriangleMesh make_torus_arc(double major_radius, double minor_radius, double a0, double a1,
                            int major_segments, int minor_segments, const Rgb& color);

// Rigid transform helpers.
Eigen::Isometry3d translation(double x, double y, double z);
Eigen::Isometry3d rotation_x(double a);
Eigen::Isometry3d rotation_y(double a);
Eigen::Isometry3d rotation_z(double a);

}  // namespace grasp::sim
