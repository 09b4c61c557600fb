// What the physics tests build their trials from, through the public C ABI only: objects,
// scenes, judges and the poses of simple grasps.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <memory>
#include <vector>

#include "grasp/physics.h"

namespace physics_scenes {

struct ObjectDeleter {
  void operator()(grasp_sim_object* o) const { grasp_sim_object_destroy(o); }
};
struct SceneDeleter {
  void operator()(grasp_sim_scene* s) const { grasp_sim_scene_destroy(s); }
};
struct PhysicsDeleter {
  void operator()(grasp_physics* p) const { grasp_physics_destroy(p); }
};
using ObjectPtr = std::unique_ptr<grasp_sim_object, ObjectDeleter>;
using ScenePtr = std::unique_ptr<grasp_sim_scene, SceneDeleter>;
using PhysicsPtr = std::unique_ptr<grasp_physics, PhysicsDeleter>;

// A closed box's triangles over its 8 corners (corner i: x from bit 0, y from bit 1, z from
// bit 2), wound counter-clockwise seen from outside; faces -z, +z, -y, +y, -x, +x.
constexpr uint32_t kBoxFaces[36] = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
                                    2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};

// One mesh of closed boxes, each {x0, x1, y0, y1, z0, z1} (m); boxes that touch and do not
// overlap make their union. `inverted`: every triangle wound the other way.
inline ObjectPtr boxes(const std::vector<std::array<double, 6>>& parts, bool inverted = false) {
  std::vector<double> v;
  std::vector<uint32_t> t;
  for (const auto& b : parts) {
    const uint32_t base = uint32_t(v.size() / 3);
    for (int i = 0; i < 8; ++i) {
      v.push_back(i & 1 ? b[1] : b[0]);
      v.push_back(i & 2 ? b[3] : b[2]);
      v.push_back(i & 4 ? b[5] : b[4]);
    }
    for (const uint32_t f : kBoxFaces) t.push_back(base + f);
  }
  if (inverted)
    for (size_t i = 0; i < t.size(); i += 3) std::swap(t[i + 1], t[i + 2]);
  grasp_sim_object* o = nullptr;
  EXPECT_EQ(grasp_sim_object_create_mesh(&o, "boxes", v.data(), uint32_t(v.size() / 3), t.data(), uint32_t(t.size() / 3)),
            GRASP_OK)
      << grasp_error_message();
  return ObjectPtr(o);
}

// A box sx × sy × sz standing on z = 0, centred on the origin in x–y.
inline ObjectPtr box(double sx, double sy, double sz, bool inverted = false) {
  return boxes({{-sx / 2, sx / 2, -sy / 2, sy / 2, 0.0, sz}}, inverted);
}

// The default scene with `o` at (0.6, 0), turned `theta` radians (a training set's placement).
inline ScenePtr scene_with(const grasp_sim_object* o, double theta = 0.0) {
  grasp_sim_scene* s = nullptr;
  EXPECT_EQ(grasp_sim_scene_create(&s, nullptr), GRASP_OK) << grasp_error_message();
  EXPECT_EQ(grasp_sim_scene_set_object(s, o, 0.6, 0.0, theta), GRASP_OK) << grasp_error_message();
  return ScenePtr(s);
}

inline PhysicsPtr judge(const grasp_physics_options* o = nullptr) {
  grasp_physics* p = nullptr;
  EXPECT_EQ(grasp_physics_create(&p, o), GRASP_OK) << grasp_physics_error_message();
  return PhysicsPtr(p);
}

// A side grasp: the hand coming in along +x (the tool's z) toward the object at (0.6, y), the
// closing axis along the base's y, the palm face `back` metres before x = 0.6 − depth/2, at
// height z.
inline void side_pose(double depth, double y, double z, double back, double out[16]) {
  // tool x = y × z = (0,1,0) × (1,0,0) = (0,0,−1).
  const double m[16] = {0, 0, 1, 0.6 - depth / 2 - back,  //
                        0, 1, 0, y,                       //
                        -1, 0, 0, z,                      //
                        0, 0, 0, 1};
  std::memcpy(out, m, sizeof m);
}

inline grasp_physics_result run(grasp_physics* p, const grasp_sim_scene* s, const double pose[16]) {
  grasp_physics_result r = GRASP_PHYSICS_RESULT_INIT;
  EXPECT_EQ(grasp_physics_trial(p, s, pose, &r), GRASP_OK) << grasp_physics_error_message();
  return r;
}

}  // namespace physics_scenes
