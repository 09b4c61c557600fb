// libgrasp_physics internals: the MuJoCo model of a grasp trial (MJCF text) and the trial.
// The only place in the project that includes MuJoCo is src/physics/*.cpp; this header does
// not. Reads scenes through libgrasp's public C ABI only (grasp/sim.h).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "grasp/physics.h"

namespace grasp::physics {

// A status and a message: what the C ABI returns and keeps for grasp_physics_error_message.
struct Failure {
  int status;
  std::string message;
};
[[noreturn]] void fail(int status, const std::string& message);

// What the model is built from: the scene's object mesh (object frame) and table.
struct SceneGeometry {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<uint32_t, 3>> triangles;
  double table_height = 0;
  Eigen::Vector2d table_center = Eigen::Vector2d::Zero(), table_size = Eigen::Vector2d::Zero();
  bool same_as(const SceneGeometry& o) const {
    return vertices == o.vertices && triangles == o.triangles && table_height == o.table_height &&
           table_center == o.table_center && table_size == o.table_size;
  }
};

// Reads the scene's object mesh and table (fail()s with the scene's error).
SceneGeometry read_scene(const grasp_sim_scene* scene);

// Volume the mesh's triangles enclose (signed: negative for inward-wound triangles), m³.
double enclosed_volume(const SceneGeometry& g);

// The options checked (fail(GRASP_E_INVALID_ARGUMENT) naming the first bad field) and the hand
// filled in (GRASP_SIM_HAND_INIT for NULL).
struct Options {
  grasp_physics_options o;
  grasp_sim_hand hand;
};
Options checked_options(const grasp_physics_options* options);

// The MJCF text of the trial model: table, object (mass `mass`), the hand at the origin (its
// pose is set per trial). Names used by the trial: bodies "object", "hand"; joints "object",
// "finger_pos", "finger_neg"; geoms "table", "object", "palm", "finger_pos", "finger_neg";
// actuators "finger_pos", "finger_neg".
std::string trial_mjcf(const SceneGeometry& g, const Options& opt, double mass);

}  // namespace grasp::physics
