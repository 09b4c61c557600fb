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
double hit_part(const Part& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d);

struct Noise {
  double sigma = 0;        // metres along the ray
  double outliers = 0;     // fraction of pixels thrown along their ray by up to ±0.3 m
  uint64_t seed = 7;
};

// Renders the scene: organized xyz in the base frame, NaN where a ray hits nothing.
// In synthetic_scene.cpp, which sanitizer builds compile without instrumentation: the ray
// caster is the tests' input, not code under test, and instrumented it was 98% of the time of
// a training test under ASan+UBSan (Eigen's small fixed-size products no longer inlined).
Frame render(const SceneObject& obj, const Camera& cam = {}, const Noise& noise = {});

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
