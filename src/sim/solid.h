// An object's mesh as a solid of uniform density: its volume, centre of mass and inertia.
//
// One formula for both judges of a grasp: the geometric check (grasp_check.h: the weight the
// grip carries and its torque about the closing axis) and the physics judge (src/physics: the
// mass properties MuJoCo simulates). Header-only (Eigen alone), because the physics judge's
// core links no part of libgrasp.
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <array>
#include <cstdint>
#include <vector>

namespace grasp::sim {

// What a mesh's triangles enclose, as a solid of uniform density: its volume (m³, signed:
// negative for inward-wound triangles), centroid (the mesh's frame, m) and inertia about the
// centroid per kilogram (m²), by the divergence theorem over the tetrahedra the triangles span
// with the vertices' mean. The centroid and inertia do not depend on the winding's sign. A
// physics engine's convex hull would put a drill's centre of mass in its filled-in trigger
// guard; this is the solid's.
struct SolidProperties {
  double volume = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_per_kg = Eigen::Matrix3d::Zero();
};

inline SolidProperties solid_properties(const std::vector<Eigen::Vector3d>& vertices,
                                        const std::vector<std::array<uint32_t, 3>>& triangles) {
  SolidProperties out;
  if (vertices.empty()) return out;
  // Each triangle (a, b, c), with the vertices' mean o at the origin (less cancellation),
  // spans a tetrahedron of signed volume a·(b×c)/6; its first moment is v (a + b + c) / 4 and
  // its second moment ∫ x xᵀ = v/20 (a aᵀ + b bᵀ + c cᵀ + s sᵀ), s = a + b + c.
  Eigen::Vector3d o = Eigen::Vector3d::Zero();
  for (const auto& p : vertices) o += p;
  o /= double(vertices.size());
  double volume = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (const auto& t : triangles) {
    const Eigen::Vector3d a = vertices[t[0]] - o, b = vertices[t[1]] - o, c = vertices[t[2]] - o, sum = a + b + c;
    const double v = a.dot(b.cross(c)) / 6;
    volume += v;
    first += v * sum / 4;
    second += v / 20 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + sum * sum.transpose());
  }
  out.volume = volume;
  if (volume == 0) return out;
  const Eigen::Vector3d centre = first / volume;  // relative to o
  const Eigen::Matrix3d about_centre = second / volume - centre * centre.transpose();
  out.centroid = o + centre;
  out.inertia_per_kg = about_centre.trace() * Eigen::Matrix3d::Identity() - about_centre;
  return out;
}

// Whether `solid` is plausibly the solid of a mesh with these vertices: a positive volume,
// the centroid within the vertices' box, principal moments positive and each at most the sum
// of the other two. A mesh wound inconsistently or not closed can fail it.
inline bool solid_trusted(const std::vector<Eigen::Vector3d>& vertices, const SolidProperties& solid) {
  if (vertices.empty() || !(solid.volume > 0) || !solid.centroid.allFinite() || !solid.inertia_per_kg.allFinite())
    return false;
  Eigen::Vector3d lo = vertices.front(), hi = vertices.front();
  for (const auto& v : vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  if ((solid.centroid.array() < lo.array()).any() || (solid.centroid.array() > hi.array()).any()) return false;
  const Eigen::Vector3d e = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(solid.inertia_per_kg).eigenvalues();
  return e.minCoeff() > 0 && e(2) <= e(0) + e(1) * (1 + 1e-9);
}

}  // namespace grasp::sim
