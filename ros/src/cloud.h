// An organized cloud as ROS's PointCloud2 lays it out (fields, point_step, row_step, data
// bytes) → packed float xyz (+ rgb) for a grasp_frame. ROS-free and libgrasp-free (only
// grasp.h's types): used by the grasp_ros node and by the camera_rosbag driver, and unchanged
// by a ROS 2 port (sensor_msgs/msg/PointCloud2 has the same layout).
// Errors: convert throws OrientError with a one-line message.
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
// (driver_support.h's transform_point, camera_files' arithmetic); base_coords says whether
// the target frame is the robot's base (z up), else the pipeline finds "up" from the table.
Frame convert(const CloudView& cloud, const Eigen::Matrix4d& to_target, bool base_coords);

}  // namespace grasp_orienter
