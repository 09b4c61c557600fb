// An approximate convex decomposition of a closed mesh (physics.h, decompose): the solid
// voxelised by ray parity, its voxels clustered by k-means, each part the hull of its voxels'
// centres and of the mesh vertices nearest them. Deterministic; no MuJoCo here.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "physics/physics.h"

namespace grasp::physics {

std::vector<ConvexPart> decompose(const SceneGeometry& g, uint32_t parts) {
  if (g.vertices.empty() || g.triangles.empty() || parts == 0) return {};
  Eigen::Vector3d lo = g.vertices.front(), hi = lo;
  for (const auto& p : g.vertices) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Eigen::Vector3d extent = hi - lo;
  // About 48 voxels along the longest side, no finer than 2 mm.
  const double v = std::max(0.002, extent.maxCoeff() / 48);
  const int nx = std::max(1, int(std::ceil(extent.x() / v))), ny = std::max(1, int(std::ceil(extent.y() / v))),
            nz = std::max(1, int(std::ceil(extent.z() / v)));
  auto centre = [&](int i, int j, int k) {
    // A tiny irrational offset keeps the rays off the mesh's vertices and edges.
    return Eigen::Vector3d(lo.x() + (i + 0.5) * v + 1.3e-7, lo.y() + (j + 0.5) * v + 0.7e-7, lo.z() + (k + 0.5) * v);
  };
  // Ray parity along z per column: every triangle adds the heights where it crosses the
  // columns whose centres fall inside its footprint.
  std::vector<std::vector<double>> crossings(size_t(nx) * ny);
  for (const auto& t : g.triangles) {
    const Eigen::Vector3d &a = g.vertices[t[0]], &b = g.vertices[t[1]], &c = g.vertices[t[2]];
    const double x0 = std::min({a.x(), b.x(), c.x()}), x1 = std::max({a.x(), b.x(), c.x()});
    const double y0 = std::min({a.y(), b.y(), c.y()}), y1 = std::max({a.y(), b.y(), c.y()});
    const int i0 = std::max(0, int(std::floor((x0 - lo.x()) / v - 0.5))), i1 = std::min(nx - 1, int(std::ceil((x1 - lo.x()) / v)));
    const int j0 = std::max(0, int(std::floor((y0 - lo.y()) / v - 0.5))), j1 = std::min(ny - 1, int(std::ceil((y1 - lo.y()) / v)));
    const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (std::abs(det) < 1e-18) continue;  // seen edge-on from above: no crossing
    for (int i = i0; i <= i1; ++i)
      for (int j = j0; j <= j1; ++j) {
        const Eigen::Vector3d p = centre(i, j, 0);
        const double u = ((b.x() - p.x()) * (c.y() - p.y()) - (c.x() - p.x()) * (b.y() - p.y())) / det;
        const double w = ((c.x() - p.x()) * (a.y() - p.y()) - (a.x() - p.x()) * (c.y() - p.y())) / det;
        const double s = 1 - u - w;
        if (u < 0 || w < 0 || s < 0) continue;
        crossings[size_t(i) * ny + j].push_back(u * a.z() + w * b.z() + s * c.z());
      }
  }
  std::vector<Eigen::Vector3d> inside;
  std::vector<int> index(size_t(nx) * ny * nz, -1);  // voxel → its place in `inside`
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      std::vector<double>& z = crossings[size_t(i) * ny + j];
      std::sort(z.begin(), z.end());
      for (size_t q = 0; q + 1 < z.size(); q += 2)
        for (int k = 0; k < nz; ++k) {
          const double zc = centre(i, j, k).z();
          if (zc >= z[q] && zc <= z[q + 1]) {
            index[(size_t(i) * ny + j) * nz + k] = int(inside.size());
            inside.push_back(centre(i, j, k));
          }
        }
    }
  if (inside.empty()) return {};
  // k-means, seeded by farthest-point sampling from the voxel nearest the centroid.
  const size_t K = std::min<size_t>(parts, inside.size());
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : inside) mean += p;
  mean /= double(inside.size());
  std::vector<Eigen::Vector3d> centres;
  std::vector<double> nearest(inside.size(), std::numeric_limits<double>::infinity());
  size_t first = 0;
  for (size_t q = 1; q < inside.size(); ++q)
    if ((inside[q] - mean).squaredNorm() < (inside[first] - mean).squaredNorm()) first = q;
  centres.push_back(inside[first]);
  while (centres.size() < K) {
    size_t far = 0;
    for (size_t q = 0; q < inside.size(); ++q) {
      nearest[q] = std::min(nearest[q], (inside[q] - centres.back()).squaredNorm());
      if (nearest[q] > nearest[far]) far = q;
    }
    centres.push_back(inside[far]);
  }
  std::vector<uint32_t> label(inside.size(), 0);
  for (int iteration = 0; iteration < 12; ++iteration) {
    for (size_t q = 0; q < inside.size(); ++q) {
      double best = std::numeric_limits<double>::infinity();
      for (size_t c = 0; c < K; ++c) {
        const double d = (inside[q] - centres[c]).squaredNorm();
        if (d < best) best = d, label[q] = uint32_t(c);
      }
    }
    std::vector<Eigen::Vector3d> sum(K, Eigen::Vector3d::Zero());
    std::vector<size_t> count(K, 0);
    for (size_t q = 0; q < inside.size(); ++q) sum[label[q]] += inside[q], ++count[label[q]];
    for (size_t c = 0; c < K; ++c)
      if (count[c]) centres[c] = sum[c] / double(count[c]);
  }
  // Each part: the centres of its voxels on the cluster's boundary (an interior voxel's centre
  // is inside the hull of the others), and the mesh vertices whose nearest inside voxel is its.
  std::vector<ConvexPart> out(K);
  std::vector<size_t> count(K, 0);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        const int q = index[(size_t(i) * ny + j) * nz + k];
        if (q < 0) continue;
        ++count[label[q]];
        bool boundary = false;
        const int di[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        for (const auto& d : di) {
          const int a = i + d[0], b = j + d[1], c = k + d[2];
          const int r = a < 0 || b < 0 || c < 0 || a >= nx || b >= ny || c >= nz ? -1 : index[(size_t(a) * ny + b) * nz + c];
          if (r < 0 || label[r] != label[q]) boundary = true;
        }
        if (boundary) out[label[q]].vertices.push_back(inside[q]);
      }
  for (const auto& p : g.vertices) {
    // The nearest inside voxel among the 5 × 5 × 5 around the vertex's own.
    const int i = std::clamp(int((p.x() - lo.x()) / v), 0, nx - 1), j = std::clamp(int((p.y() - lo.y()) / v), 0, ny - 1),
              k = std::clamp(int((p.z() - lo.z()) / v), 0, nz - 1);
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int a = std::max(0, i - 2); a <= std::min(nx - 1, i + 2); ++a)
      for (int b = std::max(0, j - 2); b <= std::min(ny - 1, j + 2); ++b)
        for (int c = std::max(0, k - 2); c <= std::min(nz - 1, k + 2); ++c) {
          const int q = index[(size_t(a) * ny + b) * nz + c];
          if (q >= 0 && (inside[q] - p).squaredNorm() < best_d) best_d = (inside[q] - p).squaredNorm(), best = q;
        }
    if (best >= 0) out[label[best]].vertices.push_back(p);
  }
  // A part MuJoCo could not make a hull of (fewer than 4 points, or all in one plane) is left
  // out (the object's mass properties are its solid's, whatever its parts).
  auto solid = [](const std::vector<Eigen::Vector3d>& pts) {
    if (pts.size() < 4) return false;
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    for (const auto& p : pts) m += p;
    m /= double(pts.size());
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (const auto& p : pts) C += (p - m) * (p - m).transpose();
    return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C / double(pts.size())).eigenvalues().minCoeff() > 1e-8;  // > 0.1 mm rms
  };
  std::vector<ConvexPart> kept;
  for (size_t c = 0; c < K; ++c)
    if (count[c] && solid(out[c].vertices)) kept.push_back(std::move(out[c]));
  return kept;
}

}  // namespace grasp::physics
