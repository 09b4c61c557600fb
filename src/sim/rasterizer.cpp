#include "sim/rasterizer.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace grasp::sim {
namespace {

constexpr double kNear = 0.01;  // near clipping plane, metres

}  // namespace

void GeometryBuffer::reset(uint32_t w, uint32_t h) {
  width = w;
  height = h;
  const size_t n = size_t(w) * h;
  depth.assign(n, std::numeric_limits<float>::infinity());
  face.assign(n, -1);
  cos_incidence.resize(n);
  label.resize(n);
  rgb.resize(3 * n);
}

Rasterizer::Rasterizer(const Camera& camera, GeometryBuffer& out)
    : camera_(camera), out_(out), cam_from_base_(camera.pose.inverse()), face_of_pixel_(out.face) {
  out_.reset(camera.width, camera.height);
}

void Rasterizer::draw(const TriangleMesh& mesh, const Material& material) {
  std::vector<Eigen::Vector3d> cam(mesh.vertices.size());
  for (size_t i = 0; i < cam.size(); ++i) cam[i] = cam_from_base_ * mesh.vertices[i];
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    Eigen::Vector3d v[3] = {cam[tri[0]], cam[tri[1]], cam[tri[2]]};
    Eigen::Vector3d n = (v[1] - v[0]).cross(v[2] - v[0]);
    const double len = n.norm();
    if (!(len > 0)) continue;
    const int behind = (v[0].z() < kNear) + (v[1].z() < kNear) + (v[2].z() < kNear);
    if (behind == 3) continue;
    const int32_t face = static_cast<int32_t>(faces_.size());
    faces_.push_back({n / len, mesh.colors[t], material});
    if (behind == 0) {
      draw_triangle(v, face);
      continue;
    }
    // Clip the polygon against z >= kNear (Sutherland–Hodgman, one plane) and fan it.
    Eigen::Vector3d poly[4];
    int count = 0;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d& a = v[i];
      const Eigen::Vector3d& b = v[(i + 1) % 3];
      const bool a_in = a.z() >= kNear, b_in = b.z() >= kNear;
      if (a_in) poly[count++] = a;
      if (a_in != b_in) poly[count++] = a + (b - a) * ((kNear - a.z()) / (b.z() - a.z()));
    }
    for (int i = 1; i + 1 < count; ++i) {
      Eigen::Vector3d f[3] = {poly[0], poly[i], poly[i + 1]};
      draw_triangle(f, face);
    }
  }
}

void Rasterizer::draw_triangle(const Eigen::Vector3d* v, int32_t face) {
  const double fx = camera_.fx, fy = camera_.fy, cx = camera_.cx, cy = camera_.cy;
  double pu[3], pv[3], iz[3];
  for (int i = 0; i < 3; ++i) {
    iz[i] = 1.0 / v[i].z();
    pu[i] = fx * v[i].x() * iz[i] + cx;
    pv[i] = fy * v[i].y() * iz[i] + cy;
  }
  const double area = (pu[1] - pu[0]) * (pv[2] - pv[0]) - (pv[1] - pv[0]) * (pu[2] - pu[0]);
  if (std::abs(area) < 1e-12) return;
  const int W = int(out_.width), H = int(out_.height);
  const int u0 = std::max(0, int(std::ceil(std::min({pu[0], pu[1], pu[2]}))));
  const int u1 = std::min(W - 1, int(std::floor(std::max({pu[0], pu[1], pu[2]}))));
  const int v0 = std::max(0, int(std::ceil(std::min({pv[0], pv[1], pv[2]}))));
  const int v1 = std::min(H - 1, int(std::floor(std::max({pv[0], pv[1], pv[2]}))));
  if (u0 > u1 || v0 > v1) return;
  // Edge function of edge (a, b) at P, normalised by the area: barycentric weight of the
  // opposite vertex. Affine in (u, v): e = A u + B v + C.
  double A[3], B[3], C[3];
  const double inv_area = 1.0 / area;
  for (int i = 0; i < 3; ++i) {
    const int a = (i + 1) % 3, b = (i + 2) % 3;
    A[i] = -(pv[b] - pv[a]) * inv_area;
    B[i] = (pu[b] - pu[a]) * inv_area;
    C[i] = ((pu[b] - pu[a]) * (-pv[a]) - (pv[b] - pv[a]) * (-pu[a])) * inv_area;
  }
  // 1/z as an affine function of (u, v).
  const double Az = A[0] * iz[0] + A[1] * iz[1] + A[2] * iz[2];
  const double Bz = B[0] * iz[0] + B[1] * iz[1] + B[2] * iz[2];
  const double Cz = C[0] * iz[0] + C[1] * iz[1] + C[2] * iz[2];
  const double eps = -1e-9;
  float* depth = out_.depth.data();
  int32_t* faces = face_of_pixel_.data();
  for (int y = v0; y <= v1; ++y) {
    // The covered span of this row: where all three edge functions are >= eps.
    double lo = u0, hi = u1;
    for (int i = 0; i < 3; ++i) {
      const double c = B[i] * y + C[i];
      if (A[i] > 0) {
        lo = std::max(lo, std::ceil((eps - c) / A[i]));
      } else if (A[i] < 0) {
        hi = std::min(hi, std::floor((eps - c) / A[i]));
      } else if (c < eps) {
        lo = hi + 1;
      }
    }
    if (lo > hi) continue;
    const size_t row = size_t(y) * out_.width;
    for (int x = int(lo); x <= int(hi); ++x) {
      const double inv_z = Az * x + Bz * y + Cz;
      if (!(inv_z > 0)) continue;
      const float z = float(1.0 / inv_z);
      const size_t i = row + size_t(x);
      if (z < depth[i]) {
        depth[i] = z;
        faces[i] = face;
      }
    }
  }
}

void Rasterizer::finish() {
  const double fx = camera_.fx, fy = camera_.fy, cx = camera_.cx, cy = camera_.cy;
  const Eigen::Matrix3d rot = camera_.pose.linear();
  const Eigen::Vector3d trans = camera_.pose.translation();
  const uint32_t W = out_.width, H = out_.height;
  for (uint32_t y = 0; y < H; ++y) {
    const double ry = (y - cy) / fy;
    for (uint32_t x = 0; x < W; ++x) {
      const size_t i = size_t(y) * W + x;
      const int32_t f = face_of_pixel_[i];
      uint8_t* rgb = &out_.rgb[3 * i];
      if (f < 0) {
        out_.cos_incidence[i] = 0;
        out_.label[i] = kLabelBackground;
        rgb[0] = rgb[1] = rgb[2] = 0;
        continue;
      }
      const Face& face = faces_[size_t(f)];
      const double rx = (x - cx) / fx;
      const Eigen::Vector3d& n = face.normal;
      const double cosi = std::abs(n.x() * rx + n.y() * ry + n.z()) / std::sqrt(rx * rx + ry * ry + 1.0);
      out_.cos_incidence[i] = float(cosi);
      out_.label[i] = face.material.label;
      // Headlight shading (the light sits at the camera), plus ambient.
      double shade = 0.35 + 0.65 * cosi;
      if (face.material.wood_grain) {
        const double z = out_.depth[i];
        const Eigen::Vector3d p = rot * Eigen::Vector3d(rx * z, ry * z, z) + trans;
        // Planks 11 cm wide along x with a triangle-wave grain across them.
        const double g = 8.8 * p.x() + 0.37 * std::floor(p.y() * 9.0);
        shade *= 0.82 + 0.18 * std::abs(2.0 * (g - std::floor(g)) - 1.0);
      }
      for (int c = 0; c < 3; ++c) rgb[c] = uint8_t(std::min(255.0, face.color[c] * shade + 0.5));
    }
  }
}

}  // namespace grasp::sim
