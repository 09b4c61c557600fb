// What the physics tests build their trials from, through the public C ABI only: objects,
// scenes, judges and the poses of simple grasps.
#pragma once

#include <gtest/gtest.h>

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

// A box sx × sy × sz standing on z = 0, centred on the origin in x–y, triangles wound
// counter-clockwise seen from outside (or clockwise: `inverted`).
inline ObjectPtr box(double sx, double sy, double sz, bool inverted = false) {
  std::vector<double> v;
  for (int i = 0; i < 8; ++i) {
    v.push_back((i & 1 ? 0.5 : -0.5) * sx);
    v.push_back((i & 2 ? 0.5 : -0.5) * sy);
    v.push_back(i & 4 ? sz : 0.0);
  }
  // Outward faces: -z, +z, -y, +y, -x, +x.
  std::vector<uint32_t> t = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
                             2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
  if (inverted)
    for (size_t i = 0; i < t.size(); i += 3) std::swap(t[i + 1], t[i + 2]);
  grasp_sim_object* o = nullptr;
  EXPECT_EQ(grasp_sim_object_create_mesh(&o, "box", v.data(), 8, t.data(), 12), GRASP_OK) << grasp_error_message();
  return ObjectPtr(o);
}

inline ScenePtr scene_with(const grasp_sim_object* o) {
  grasp_sim_scene* s = nullptr;
  EXPECT_EQ(grasp_sim_scene_create(&s, nullptr), GRASP_OK) << grasp_error_message();
  EXPECT_EQ(grasp_sim_scene_set_object(s, o, 0.6, 0.0, 0.0), GRASP_OK) << grasp_error_message();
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
