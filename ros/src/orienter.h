// The middleware-free half of grasp_ros: an organized cloud as ROS's PointCloud2 lays it out
// (fields, point_step, row_step, data bytes) → a grasp_frame → grasp_orient. The ROS 1 node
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

#include "grasp/grasp.h"

namespace grasp_orienter {

struct OrientError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One PointCloud2 field (sensor_msgs/PointField): datatype 7 is FLOAT32, 8 FLOAT64, 6 UINT32.
struct Field {
  std::string name;
  uint32_t offset = 0;
  uint8_t datatype = 0;
  uint32_t count = 1;
};

// A PointCloud2's layout and bytes (borrowed: valid for the call).
struct CloudView {
  uint32_t width = 0, height = 0;
  std::vector<Field> fields;
  bool is_bigendian = false;
  uint32_t point_step = 0, row_step = 0;
  const uint8_t* data = nullptr;
  size_t size = 0;
};

// A cloud converted for grasp_orient: xyz in the target frame (float, packed), rgb when the
// cloud has an rgb or rgba field. Invalid pixels (NaN) stay NaN: the pipeline skips them.
struct Frame {
  uint32_t width = 0, height = 0;
  std::vector<float> xyz;
  std::vector<uint8_t> rgb;
  bool base_coords = false;
  grasp_frame view() const;
};

// Checks the layout (organized, little-endian, FLOAT32 x y z inside point_step, data as long as
// height × row_step) and converts. `to_target` maps cloud coordinates to the target frame
// (camera_files' arithmetic: double products, rounded to float once); base_coords says whether
// the target frame is the robot's base (z up), else the pipeline finds "up" from the table.
Frame convert(const CloudView& cloud, const Eigen::Matrix4d& to_target, bool base_coords);

struct Options {
  std::string model;            // model file (grasp_model_load)
  uint64_t seed = 1;            // the context's seed (as `grasp orient --seed`)
  std::string arm;              // arm driver name or path; "" for none
  std::string arm_config = "{}";
  double hand_aperture = 0;     // grasp_orient_options.hand_aperture (0: the fit check's default)
  double hand_friction = 0;
  double min_class_probability = 0;
};

struct Result {
  grasp_orient_result r;
  std::string class_name;       // copied out of the context
  std::vector<double> q;        // r.q[0..dof) when IK succeeded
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

 private:
  grasp_ctx* ctx_ = nullptr;
  grasp_arm* arm_ = nullptr;
  uint32_t dof_ = 0;
  Options options_;
};

}  // namespace grasp_orienter
