// ROS 1 serialized messages checked before they are deserialized. roscpp's deserializer sizes a
// vector from the length the message claims before it checks that the bytes are there: a
// 158-byte PointCloud2 whose data claims 1.5 GB makes it allocate 1.5 GB, then fail. These walks
// read every length field of the message types grasp reads and check it against the bytes
// present, allocating nothing; a message that passes deserializes within its own size.
// ROS-free (bytes only): used by the grasp_ros node and by the camera_rosbag driver.
// Errors: check_wire throws WireError naming the field that claims more than is there.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>

namespace grasp_orienter {

struct WireError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The message types whose serialized form check_wire knows.
enum class Wire {
  kPointCloud2,     // sensor_msgs/PointCloud2
  kImage,           // sensor_msgs/Image
  kCameraInfo,      // sensor_msgs/CameraInfo
  kTFMessage,       // tf2_msgs/TFMessage
  kPointStamped,    // geometry_msgs/PointStamped
  kOrientRequest,   // grasp_ros/Orient's request: a PointCloud2, a PointStamped
};

// Checks that `size` bytes at `data` hold one serialized message of type `type`: every string's
// and array's claimed length within what remains. Throws WireError otherwise.
void check_wire(const uint8_t* data, size_t size, Wire type);

}  // namespace grasp_orienter
