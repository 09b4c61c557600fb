// The middleware-free half of grasp_ros: a converted cloud (cloud.h) → grasp_orient. The ROS 1 node
// (node.cpp) only moves messages and transforms in and out of this; a ROS 2 node would reuse it
// unchanged (sensor_msgs/msg/PointCloud2 has the same layout).
//
// Threading: an Orienter is used by one thread at a time (the node's single spinner).
// Errors: every function throws OrientError with a one-line message; nothing aborts.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "cloud.h"
#include "grasp/grasp.h"

namespace grasp_orienter {

// Throws OrientError "what: STATUS: message" unless `status` is GRASP_OK (the grasp C ABI's
// status and thread-local message).
void check(int status, const std::string& what);

// Opens arm driver `name` with its JSON configuration into *arm (the caller closes it) and
// returns its joint names (grasp_arm_joint_name), one per joint. Throws OrientError; *arm is
// then closed and null.
std::vector<std::string> open_arm(const std::string& name, const std::string& config, grasp_arm** arm);

struct Options {
  std::string model;            // model file (grasp_model_load)
  uint64_t seed = 1;            // the context's seed (as `grasp orient --seed`)
  std::string arm;              // arm driver name or path; "" for none
  std::string arm_config = "{}";
  double hand_aperture = 0;     // grasp_orient_options.hand_aperture (0: the fit check is off)
  double hand_friction = 0;
  double min_class_probability = 0;
};

struct Result {
  grasp_orient_result r;
  std::string class_name;       // copied out of the context
  std::vector<Eigen::Vector3f> object_points;  // the isolated object's points (want_points)
  double node_seconds = 0;
};

class Orienter {
 public:
  explicit Orienter(const Options& options);  // loads the model, opens the arm
  ~Orienter();
  Orienter(const Orienter&) = delete;
  Orienter& operator=(const Orienter&) = delete;

  // Orients the object at `point` (target-frame coordinates, metres) in `frame`. With
  // want_points, also returns the isolated object's points (one grasp_preprocess more).
  Result orient(const Frame& frame, const Eigen::Vector3d& point, bool want_points) const;

  uint32_t dof() const { return dof_; }
  // The arm driver's joint names (grasp_arm_joint_name), dof of them.
  const std::vector<std::string>& joint_names() const { return joint_names_; }

 private:
  grasp_ctx* ctx_ = nullptr;
  grasp_arm* arm_ = nullptr;
  uint32_t dof_ = 0;
  std::vector<std::string> joint_names_;
  Options options_;
};

}  // namespace grasp_orienter
