// The middleware-free half of grasp_ros_teach (teach_node.cpp): a teaching session on a dataset
// folder (grasp.h's grasp_teach_*: every step on disk when it returns, the folder locked for the
// session) and where the tool is — from a transform the node looks up, or from joint angles
// through the configured arm driver's forward kinematics — with the user's fixed tool offset.
// A ROS 2 node would reuse it unchanged.
//
// Threading: one thread at a time (the node's single spinner).
// Errors: every function throws OrientError (cloud.h) with a one-line message; a refused step
// changes neither the session nor the folder.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "cloud.h"
#include "grasp/grasp.h"

namespace grasp_orienter {

struct TeachOptions {
  std::string dataset;          // the folder (created if missing; an existing dataset is continued)
  std::string arm;              // arm driver for poses from joint angles; "" for poses from tf
  std::string arm_config = "{}";
  // The fixed transform from the frame the pose is read in (the tf tool frame, or the arm
  // driver's tool frame) to grasp's tool frame on the user's gripper (docs/ros.md: z the
  // approach, y the closing axis, the origin at the palm's centre): x y z (m) qx qy qz qw.
  std::vector<double> tool_offset = {0, 0, 0, 0, 0, 0, 1};
};

// One view of the session, for listing.
struct TaughtView {
  std::string class_name;
  double alpha = 0;              // radians, [0, 2π)
  uint32_t demonstrations = 0;
};

class Teacher {
 public:
  explicit Teacher(const TeachOptions& options);  // opens the session (and the arm)
  ~Teacher();
  Teacher(const Teacher&) = delete;
  Teacher& operator=(const Teacher&) = delete;

  // Capture a view of `class_name` at `alpha` (radians): `frame` in base coordinates.
  uint32_t capture(const std::string& class_name, double alpha, const Frame& frame);
  // Record a demonstration of the current view: `read` is the pose of the frame the pose is
  // read in (base frame); the tool offset is applied. Returns the recorded tool pose.
  Eigen::Matrix4d record(const Eigen::Matrix4d& read);
  // The pose the arm driver's FK gives for the named joints (any order; every joint of the arm
  // must be there, others are ignored): the "read" pose for record().
  Eigen::Matrix4d forward_kinematics(const std::vector<std::string>& names, const std::vector<double>& positions) const;
  // grasp_teach_undo: GRASP_TEACH_UNDID_*.
  uint32_t undo();
  // Reads the folder back (grasp_dataset_load) and checks it holds what the session does.
  void verify_on_disk() const;

  std::vector<TaughtView> views() const;
  uint32_t demonstrations() const;
  int current_view() const;  // -1: none
  // The current view's points (base frame, measured pixels only, every `stride`-th) and its
  // demonstrations' tool poses: what the node draws in RViz.
  std::vector<Eigen::Vector3f> current_points(uint32_t stride) const;
  std::vector<Eigen::Matrix4d> current_poses() const;

  bool uses_arm() const { return arm_ != nullptr; }
  const std::string& dataset() const { return options_.dataset; }

 private:
  const grasp_dataset* ds() const;
  TeachOptions options_;
  Eigen::Matrix4d offset_;
  grasp_teach* teach_ = nullptr;
  grasp_arm* arm_ = nullptr;
  std::vector<std::string> joint_names_;
};

}  // namespace grasp_orienter
