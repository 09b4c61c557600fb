// Shared fixtures of the simulator's C++ tests.
#pragma once

#include <memory>
#include <string>

#include "sim/mesh.h"
#include "sim/object.h"
#include "sim/scene.h"

namespace grasp::sim::testing {

// A vertical cylinder of radius r and height h standing on z = 0 (a mesh object).
inline std::shared_ptr<const ObjectModel> cylinder_object(double r, double h) {
  TriangleMesh m;
  m.append(make_cylinder(r, h, 48, {200, 200, 200}), translation(0, 0, h / 2));
  return std::make_shared<const ObjectModel>(make_mesh_object("cylinder", std::move(m)));
}

// An axis-aligned box standing on z = 0.
inline std::shared_ptr<const ObjectModel> box_object(double sx, double sy, double sz) {
  TriangleMesh m;
  m.append(make_box(sx, sy, sz, {200, 200, 200}), translation(0, 0, sz / 2));
  return std::make_shared<const ObjectModel>(make_mesh_object("box", std::move(m)));
}

// A file of the repository's real data (data/).
inline std::string real_data(const std::string& rel) { return std::string(GRASP_REAL_DATA) + "/" + rel; }

}  // namespace grasp::sim::testing
