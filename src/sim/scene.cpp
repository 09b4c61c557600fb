#include "sim/scene.h"

#include <cmath>

#include "core/error.h"
#include "sim/solid.h"

namespace grasp::sim {

void Table::validate() const {
  require(std::isfinite(height) && center.allFinite() && size.allFinite(), "table geometry is not finite");
  require(size.x() > 0 && size.y() > 0, "table size must be positive");
}

ArmPlacement arm_preset(const std::string& name) {
  ArmPlacement a;
  a.preset = name;
  if (name == "wam") {
    a.base_pose.translation() = Eigen::Vector3d(0, 0, 0.346);
    a.reach = 1.0;
  } else if (name == "panda") {
    a.reach = 0.855;
  } else if (name == "ur5") {
    a.base_pose.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    a.reach = 0.85;
  } else {
    fail(Status::kInvalidArgument, "no arm preset named \"" + name + "\" (there are: wam, panda, ur5)");
  }
  return a;
}

void Scene::set_object(std::shared_ptr<const ObjectModel> object, double x, double y, double theta) {
  require(object != nullptr, "object is NULL");
  require(!object->mesh.empty(), "object \"" + object->name + "\" has no triangles");
  require(std::isfinite(x) && std::isfinite(y) && std::isfinite(theta), "object placement is not finite");
  const Eigen::Vector2d rel = Eigen::Vector2d(x, y) - table.center;
  require(std::abs(rel.x()) <= table.size.x() / 2 && std::abs(rel.y()) <= table.size.y() / 2,
          "object placement (" + std::to_string(x) + ", " + std::to_string(y) + ") is off the table");
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(x, y, table.height);
  TriangleMesh world = object->mesh;
  world.transform(pose);
  object_ = std::move(object);
  object_pose_ = pose;
  x_ = x;
  y_ = y;
  theta_ = theta;
  world_ = std::move(world);
  update_solid();
}

void Scene::set_object_pose(std::shared_ptr<const ObjectModel> object, const Eigen::Isometry3d& pose) {
  require(object != nullptr, "object is NULL");
  require(!object->mesh.empty(), "object \"" + object->name + "\" has no triangles");
  require(pose.matrix().allFinite(), "object pose is not finite");
  TriangleMesh world = object->mesh;
  world.transform(pose);
  object_ = std::move(object);
  object_pose_ = pose;
  x_ = pose.translation().x();
  y_ = pose.translation().y();
  theta_ = std::atan2(pose.linear()(1, 0), pose.linear()(0, 0));
  world_ = std::move(world);
  update_solid();
}

void Scene::update_solid() {
  if (solid_of_ == object_.get()) return;
  const TriangleMesh& m = object_->mesh;
  const SolidProperties solid = solid_properties(m.vertices, m.triangles);
  // An inward-wound mesh encloses a negative volume with the same centroid and inertia.
  SolidProperties unsigned_solid = solid;
  unsigned_solid.volume = std::abs(solid.volume);
  volume_ = unsigned_solid.volume;
  if (solid_trusted(m.vertices, unsigned_solid)) {
    centroid_ = solid.centroid;
  } else {
    centroid_ = Eigen::Vector3d::Zero();
    for (const auto& v : m.vertices) centroid_ += v;
    centroid_ /= double(m.vertices.size());
  }
  solid_of_ = object_.get();
}

Eigen::Vector3d Scene::centre_of_mass() const {
  require(has_object(), "the scene has no object");
  return object_pose_ * centroid_;
}

double Scene::enclosed_volume() const {
  require(has_object(), "the scene has no object");
  return volume_;
}

double Scene::object_mass(double density) const {
  require(has_object(), "the scene has no object");
  return object_->mass > 0 ? object_->mass : density * volume_;
}

void Scene::clear_object() {
  object_.reset();
  solid_of_ = nullptr;
  world_ = TriangleMesh();
  object_pose_ = Eigen::Isometry3d::Identity();
}

const ObjectModel& Scene::object() const {
  if (!object_) fail(Status::kInvalidArgument, "the scene has no object (set one first)");
  return *object_;
}

}  // namespace grasp::sim
