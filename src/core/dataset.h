// The training dataset: views (class, α, frame) for layers 1 and 2, demonstrations (class, α,
// tool pose, reference object) for layer 3 — the two kinds of records of the paper.
//
// A Dataset owns copies of everything added to it. Storage is stable: references to class
// names, views and demonstrations stay valid until the Dataset is destroyed, whatever is
// appended later (the C ABI hands out borrowed pointers on that promise). Not internally
// locked: concurrent const access is safe, writes need exclusive access.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <string>
#include <string_view>

#include "core/angles.h"
#include "grasp/grasp.h"
#include "core/camera_geometry.h"
#include "core/frame.h"

namespace grasp {

// Limits (GRASP_MAX_* in grasp.h).
inline constexpr uint32_t kMaxClasses = 1024;
inline constexpr uint32_t kMaxViews = 100000;
inline constexpr uint32_t kMaxDemonstrations = 10000000;
inline constexpr size_t kMaxNameLength = 255;
inline constexpr double kMaxDemoDistance = GRASP_MAX_DEMO_DISTANCE;

// Throws kInvalidArgument unless `name` is a class name (grasp.h GRASP_MAX_NAME_LENGTH): not
// empty, at most kMaxNameLength bytes, valid UTF-8, no control character.
void validate_class_name(std::string_view name);

struct ViewRecord {
  uint32_t class_id = 0;
  double alpha = 0.0;  // radians, in [0, 2π)
  Frame frame;
};

enum class DemoReference : uint32_t {
  kView = 0,  // the object of the view with the same class and α (mean computed at training)
  kMean = 1,  // an explicit object mean
};

struct Demonstration {
  uint32_t class_id = 0;
  double alpha = 0.0;                                   // radians, in [0, 2π)
  Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();  // T_E, tool in base frame
  DemoReference reference = DemoReference::kView;
  Eigen::Vector3d object_mean = Eigen::Vector3d::Zero();  // base frame, used for kMean
};


class Dataset {
 public:
  // Append a view; copies the frame. Returns its index. Throws kInvalidArgument (bad name,
  // non-finite alpha, frame not in base coords, limits) leaving the dataset unchanged.
  uint32_t add_view(std::string_view class_name, double alpha, const FrameRef& frame);
  // Append a view, taking an owned frame (no copy).
  uint32_t add_view(std::string_view class_name, double alpha, Frame frame);

  // Append a demonstration; `class_name` is interned. Validates the pose (rigid transform),
  // finiteness of alpha and mean. Returns its index.
  uint32_t add_demonstration(std::string_view class_name, double alpha, const Eigen::Matrix4d& pose,
                             DemoReference reference, const Eigen::Vector3d& object_mean);

  // Declare a class (name checked as for views) without a record; returns its index. An
  // existing name returns its index. Throws kInvalidArgument (bad name, limits).
  uint32_t add_class(std::string_view class_name);

  // Remove the last view, or the last demonstration (teaching's undo); the class it named goes
  // too when no other record names it and it was the last class added, so that a class is
  // always some record's (what a saved index must hold). Throws kInvalidArgument when there is
  // none.
  void remove_last_view();
  void remove_last_demonstration();

  size_t class_count() const { return classes_.size(); }
  size_t view_count() const { return views_.size(); }
  size_t demonstration_count() const { return demos_.size(); }

  const std::string& class_name(size_t id) const { return classes_.at(id); }
  // Index of a class name, or -1.
  int find_class(std::string_view name) const;
  const ViewRecord& view(size_t i) const { return views_.at(i); }
  const Demonstration& demonstration(size_t i) const { return demos_.at(i); }
  const std::deque<ViewRecord>& views() const { return views_; }
  const std::deque<Demonstration>& demonstrations() const { return demos_; }

  // The camera the views were taken with (source kNone when unknown). set_camera validates
  // (validate_recorded) and keeps the recorded part.
  void set_camera(const CameraGeometry& camera);
  const CameraGeometry& camera() const { return camera_; }

 private:
  // Validates a name and returns its id, creating the class if new and `create` is true;
  // checks limits before anything changes.
  uint32_t intern(std::string_view name, bool* created);
  void rollback_class(bool created);
  // Removes class `id` when it is the last class and no record names it.
  void drop_class_if_unused(uint32_t id);

  std::deque<std::string> classes_;
  std::deque<ViewRecord> views_;
  std::deque<Demonstration> demos_;
  CameraGeometry camera_;
};

// Throws kInvalidArgument unless `pose` is a rigid transform: finite, orthonormal rotation
// (|RᵀR − I|∞ < 1e-6), det +1, last row 0 0 0 1. `what` names the pose in the message.
void validate_rigid_pose(const Eigen::Matrix4d& pose, const std::string& what);

}  // namespace grasp
