// Test fixture: exact ray-cast renderings of simple scenes whose geometry is known — a table
// (z = 0, |x − 0.6| < 0.5, |y| < 0.6) over a floor (z = −0.75), an object made of boxes and
// vertical cylinders standing on it, and a pinhole camera looking down at it. Used by the
// pipeline's unit tests; the product's simulator lives in src/sim.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "core/frame.h"
#include "core/random.h"

namespace grasp::test {

struct Part {
  bool cylinder = false;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // object frame; z from the table
  Eigen::Vector3d half = Eigen::Vector3d::Constant(0.03);  // box half extents; cylinder: (r, r, h/2)
};

struct SceneObject {
  std::vector<Part> parts;
  double x = 0.6, y = 0.0, theta = 0.0;  // placement on the table
};

struct Camera {
  uint32_t width = 320, height = 240;
  double focal = 280;  // pixels
  Eigen::Vector3d eye = Eigen::Vector3d(0.05, 0.0, 0.65);
  Eigen::Vector3d target = Eigen::Vector3d(0.6, 0.0, 0.05);
  // Base-from-camera (optical frame: x right, y down, z forward).
  Eigen::Isometry3d pose() const {
    const Eigen::Vector3d z = (target - eye).normalized();
    const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
    const Eigen::Vector3d y = z.cross(x);
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear().col(0) = x;
    t.linear().col(1) = y;
    t.linear().col(2) = z;
    t.translation() = eye;
    return t;
  }
};

inline SceneObject can() { return {{Part{true, {0, 0, 0.07}, {0.05, 0.05, 0.07}}}}; }
inline SceneObject box() { return {{Part{false, {0, 0, 0.05}, {0.08, 0.03, 0.05}}}}; }
// A mug: a cylinder with a box handle on its +x side (asymmetric).
inline SceneObject mug() {
  return {{Part{true, {0, 0, 0.05}, {0.04, 0.04, 0.05}}, Part{false, {0.055, 0, 0.05}, {0.015, 0.008, 0.03}}}};
}
// An L-shaped block (no symmetry at all).
inline SceneObject ell() {
  return {{Part{false, {0, 0, 0.04}, {0.07, 0.02, 0.04}}, Part{false, {0.05, 0.05, 0.04}, {0.02, 0.04, 0.04}}}};
}

// Distance along the ray (origin o, unit direction d, object frame) to a part, or +inf.
inline double hit_part(const Part& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const Eigen::Vector3d lo = p.center - p.half, hi = p.center + p.half;
  if (!p.cylinder) {
    double t0 = -INFINITY, t1 = INFINITY;
    for (int a = 0; a < 3; ++a) {
      if (std::abs(d[a]) < 1e-12) {
        if (o[a] < lo[a] || o[a] > hi[a]) return INFINITY;
        continue;
      }
      double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    return (t0 <= t1 && t0 > 0) ? t0 : INFINITY;
  }
  double best = INFINITY;
  const double r = p.half.x();
  const double ox = o.x() - p.center.x(), oy = o.y() - p.center.y();
  const double a = d.x() * d.x() + d.y() * d.y(), b = 2 * (ox * d.x() + oy * d.y()),
               c = ox * ox + oy * oy - r * r;
  const double disc = b * b - 4 * a * c;
  if (a > 1e-12 && disc >= 0) {
    const double t = (-b - std::sqrt(disc)) / (2 * a);
    const double z = o.z() + t * d.z();
    if (t > 0 && z >= lo.z() && z <= hi.z()) best = t;
  }
  if (std::abs(d.z()) > 1e-12) {
    const double t = (hi.z() - o.z()) / d.z();
    const double x = o.x() + t * d.x() - p.center.x(), y = o.y() + t * d.y() - p.center.y();
    if (t > 0 && x * x + y * y <= r * r) best = std::min(best, t);
  }
  return best;
}

struct Noise {
  double sigma = 0;        // metres along the ray
  double outliers = 0;     // fraction of pixels thrown along their ray by up to ±0.3 m
  uint64_t seed = 7;
};

// Renders the scene: organized xyz in the base frame, NaN where a ray hits nothing.
inline Frame render(const SceneObject& obj, const Camera& cam = {}, const Noise& noise = {}) {
  const Eigen::Isometry3d pose = cam.pose();
  const Eigen::Matrix3d rz = Eigen::AngleAxisd(obj.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d place(obj.x, obj.y, 0);
  Rng rng(noise.seed);
  std::vector<float> xyz(size_t(cam.width) * cam.height * 3, NAN);
  for (uint32_t v = 0; v < cam.height; ++v)
    for (uint32_t u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d dc((u + 0.5 - cam.width / 2.0) / cam.focal, (v + 0.5 - cam.height / 2.0) / cam.focal, 1);
      const Eigen::Vector3d d = (pose.linear() * dc).normalized(), o = pose.translation();
      double t = INFINITY;
      // Object (in its own frame).
      const Eigen::Vector3d oo = rz.transpose() * (o - place), od = rz.transpose() * d;
      for (const Part& p : obj.parts) t = std::min(t, hit_part(p, oo, od));
      // Table top, then floor.
      if (d.z() < 0) {
        const double tt = -o.z() / d.z();
        const Eigen::Vector3d q = o + tt * d;
        if (std::abs(q.x() - 0.6) < 0.5 && std::abs(q.y()) < 0.6) t = std::min(t, tt);
        else t = std::min(t, (-0.75 - o.z()) / d.z());
      }
      if (!std::isfinite(t)) continue;
      if (noise.sigma > 0) {
        const double u1 = std::max(rng.uniform(), 1e-300), u2 = rng.uniform();
        t += noise.sigma * std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
      }
      if (noise.outliers > 0 && rng.uniform() < noise.outliers) t += (rng.uniform() - 0.5) * 0.6;
      const Eigen::Vector3d p = o + t * d;
      float* out = &xyz[(size_t(v) * cam.width + u) * 3];
      out[0] = float(p.x());
      out[1] = float(p.y());
      out[2] = float(p.z());
    }
  return Frame(cam.width, cam.height, Coords::kBase, std::move(xyz));
}

// The same frame with every point moved by `t` (e.g. into a sensor frame).
inline Frame transformed(const Frame& f, const Eigen::Isometry3d& t, Coords coords) {
  std::vector<float> xyz = f.xyz();
  for (size_t i = 0; i < xyz.size(); i += 3) {
    const Eigen::Vector3d p(xyz[i], xyz[i + 1], xyz[i + 2]);
    if (!p.allFinite()) continue;
    const Eigen::Vector3d q = t * p;
    for (int k = 0; k < 3; ++k) xyz[i + size_t(k)] = float(q[k]);
  }
  return Frame(f.width(), f.height(), coords, std::move(xyz));
}

// |a − b| / |a| of two features (vectors of one length).
inline double relative_difference(const std::vector<float>& a, const std::vector<float>& b) {
  double num = 0, den = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    num += double(a[i] - b[i]) * double(a[i] - b[i]);
    den += double(a[i]) * double(a[i]);
  }
  return std::sqrt(num / den);
}

}  // namespace grasp::test
