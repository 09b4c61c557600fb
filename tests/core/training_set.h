// Test fixture: a small paper-style training set from the synthetic scenes — classes × 36
// views at 10°, and side-grasp demonstrations at the 12 views 30° apart: at azimuths around
// the object, tool z pointing horizontally into the object, y (closing) horizontal.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/dataset.h"
#include "synthetic_scene.h"

namespace grasp::test {

inline std::vector<std::pair<std::string, SceneObject>> classes() {
  return {{"can", can()}, {"box", box()}, {"mug", mug()}, {"ell", ell()}};
}

// Tool pose of a side grasp at world azimuth phi, height h, `radius` from the object's axis.
inline Eigen::Matrix4d side_grasp(const SceneObject& o, double phi, double h, double radius) {
  const Eigen::Vector3d radial(std::cos(phi), std::sin(phi), 0);
  const Eigen::Vector3d z = -radial;                    // approach: into the object
  const Eigen::Vector3d y(-std::sin(phi), std::cos(phi), 0);  // closing: horizontal
  const Eigen::Vector3d x = y.cross(z);
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  t.block<3, 1>(0, 0) = x;
  t.block<3, 1>(0, 1) = y;
  t.block<3, 1>(0, 2) = z;
  t.block<3, 1>(0, 3) = Eigen::Vector3d(o.x, o.y, h) + radius * radial;
  return t;
}

// The paper's camera resolution: with a 50 × 50 grid, a 320 × 240 view leaves the object
// about one pixel per cell and the feature aliases (measured: 83% vs 95% on new placements).
inline Camera vga_camera() {
  Camera c;
  c.width = 640;
  c.height = 480;
  c.focal = 560;
  return c;
}

inline Dataset training_set(uint32_t views = 36, const Camera& cam = vga_camera()) {
  Dataset ds;
  for (auto& [name, shape] : classes()) {
    for (uint32_t i = 0; i < views; ++i) {
      SceneObject o = shape;
      o.theta = i * 2 * M_PI / views;
      ds.add_view(name, o.theta, render(o, cam, Noise{0.0015, 0.002, uint64_t(i + 1)}));
    }
    for (int i = 0; i < 12; ++i) {
      SceneObject o = shape;
      o.theta = i * M_PI / 6;
      for (int k = 0; k < 8; ++k)
        for (double h : {0.03, 0.06})
          ds.add_demonstration(name, o.theta, side_grasp(o, o.theta + k * M_PI / 4, h, 0.04),
                               DemoReference::kView, Eigen::Vector3d::Zero());
    }
  }
  return ds;
}

}  // namespace grasp::test
