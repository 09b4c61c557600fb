// A simulated scene: a table, one object standing on it at (x, y, θ_z), a camera, and where
// the arm's base sits.
//
// Base frame (ARCHITECTURE §2): z up, x forward, y left, metres; by default its origin is the
// arm's mounting point on the table top (table_height 0). A Scene is a value: copying it is
// cheap (the object model is shared, immutable). Const methods may run on many threads.
#pragma once

#include <memory>
#include <string>

#include "grasp/sim.h"
#include "sim/camera.h"
#include "sim/object.h"

namespace grasp::sim {

struct Table {
  double height = 0.0;                                // z of the table top, base frame
  Eigen::Vector2d center = Eigen::Vector2d(0.6, 0.0);  // x, y of the table top's centre
  Eigen::Vector2d size = Eigen::Vector2d(1.0, 1.4);    // extent along x and y
  Rgb color{176, 128, 82};                            // wood; modulated by a grain texture
  void validate() const;
};

// Where an arm's own base frame (frame 0 of its kinematic chain) sits in the base frame.
struct ArmPlacement {
  std::string preset = "wam";
  Eigen::Isometry3d base_pose = Eigen::Isometry3d::Identity();
  double reach = 1.0;  // metres from base_pose's origin the tool can reach (rough)
};

// Presets matching data/arms/README.md, each mounted at the base-frame origin:
// "wam" — Barrett WAM 7-DOF: DH frame 0 (the shoulder) 0.346 m above its base_link;
// "panda" — Franka Panda: DH frame 0 at its base (reach 0.855 m);
// "ur5" — UR5 CB3: DH frame 0 at its base_link rotated 180° about z (ur_kin.h), reach 0.85 m.
// Throws kInvalidArgument for another name.
ArmPlacement arm_preset(const std::string& name);

class Scene {
 public:
  Table table;
  Camera camera = camera_preset("bumblebee2_head");
  ArmPlacement arm = arm_preset("wam");

  // Stand `object` on the table with its object-frame origin at (x, y) and rotated by theta
  // about z. Throws kInvalidArgument when the pose is not finite, the mesh is empty or the
  // footprint centre is off the table.
  void set_object(std::shared_ptr<const ObjectModel> object, double x, double y, double theta);
  // Put `object` at an arbitrary rigid pose (a physics state to render): no table check; the
  // placement (object_x/y/theta) is the pose's origin and the heading of its x axis.
  void set_object_pose(std::shared_ptr<const ObjectModel> object, const Eigen::Isometry3d& pose);
  void clear_object();

  bool has_object() const { return object_ != nullptr; }
  // Requires has_object().
  const ObjectModel& object() const;
  const std::shared_ptr<const ObjectModel>& object_ptr() const { return object_; }
  // Object frame in the base frame.
  const Eigen::Isometry3d& object_pose() const { return object_pose_; }
  double object_x() const { return x_; }
  double object_y() const { return y_; }
  double object_theta() const { return theta_; }
  // The object's mesh in the base frame (empty without an object).
  const TriangleMesh& world_mesh() const { return world_; }
  // The object as a solid of uniform density (sim/solid.h, the physics judge's formula): its
  // centre of mass in the base frame, and the volume its mesh encloses (m³, >= 0). A mesh
  // whose solid is implausible (solid_trusted: wound inconsistently, not closed) has its
  // vertices' mean as its centre. Requires has_object().
  Eigen::Vector3d centre_of_mass() const;
  double enclosed_volume() const;
  // kg: the object's own mass (ObjectModel::mass), else `density` × enclosed_volume().
  double object_mass(double density = GRASP_SIM_ASSUMED_DENSITY) const;

 private:
  std::shared_ptr<const ObjectModel> object_;
  Eigen::Isometry3d object_pose_ = Eigen::Isometry3d::Identity();
  double x_ = 0, y_ = 0, theta_ = 0;
  TriangleMesh world_;
  // The object's solid, object frame (computed when another object is placed).
  void update_solid();
  const ObjectModel* solid_of_ = nullptr;
  Eigen::Vector3d centroid_ = Eigen::Vector3d::Zero();
  double volume_ = 0;
};

}  // namespace grasp::sim
