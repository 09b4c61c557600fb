#include "wire.h"

#include <string>

namespace grasp_orienter {
namespace {

// Reads a serialized message front to back; every step checks the bytes left first.
class Walk {
 public:
  Walk(const uint8_t* data, size_t size) : p_(data), left_(size) {}

  void skip(uint64_t n, const char* what) {
    if (n > left_)
      throw WireError(std::string(what) + " claims " + std::to_string(n) + " bytes; the message has " +
                      std::to_string(left_) + " left");
    p_ += n;
    left_ -= size_t(n);
  }
  uint32_t u32(const char* what) {
    if (left_ < 4) skip(4, what);
    const uint32_t v = uint32_t(p_[0]) | uint32_t(p_[1]) << 8 | uint32_t(p_[2]) << 16 | uint32_t(p_[3]) << 24;
    skip(4, what);
    return v;
  }
  void string(const char* what) { skip(u32(what), what); }
  // An array of `count` elements of `bytes` each, the count first.
  void array(uint64_t bytes, const char* what) { skip(u32(what) * bytes, what); }
  // std_msgs/Header: seq, stamp, frame_id.
  void header() {
    skip(12, "the header");
    string("the header's frame_id");
  }
  void done(const char* type) const {
    if (left_ != 0)
      throw WireError(std::string("a ") + type + " message has " + std::to_string(left_) + " bytes after its end");
  }

  void point_cloud2() {
    header();
    skip(8, "height, width");
    const uint32_t fields = u32("the fields array");
    for (uint32_t i = 0; i < fields; ++i) {  // each field takes at least 13 bytes: bounded by the message
      string("a field's name");
      skip(9, "a field's offset, datatype, count");
    }
    skip(9, "is_bigendian, point_step, row_step");
    array(1, "the cloud's data");
    skip(1, "is_dense");
  }
  void point_stamped() {
    header();
    skip(24, "the point");
  }

 private:
  const uint8_t* p_;
  size_t left_;
};

}  // namespace

void check_wire(const uint8_t* data, size_t size, Wire type) {
  Walk w(data, size);
  switch (type) {
    case Wire::kPointCloud2:
      w.point_cloud2();
      return w.done("sensor_msgs/PointCloud2");
    case Wire::kImage:
      w.header();
      w.skip(8, "height, width");
      w.string("the encoding");
      w.skip(5, "is_bigendian, step");
      w.array(1, "the image's data");
      return w.done("sensor_msgs/Image");
    case Wire::kCameraInfo:
      w.header();
      w.skip(8, "height, width");
      w.string("the distortion model");
      w.array(8, "the distortion coefficients D");
      w.skip((9 + 9 + 12) * 8, "K, R, P");
      w.skip(8 + 17, "binning, roi");
      return w.done("sensor_msgs/CameraInfo");
    case Wire::kTFMessage: {
      const uint32_t n = w.u32("the transforms array");
      for (uint32_t i = 0; i < n; ++i) {  // each transform takes at least 76 bytes
        w.header();
        w.string("a transform's child_frame_id");
        w.skip(7 * 8, "a transform");
      }
      return w.done("tf2_msgs/TFMessage");
    }
    case Wire::kPointStamped:
      w.point_stamped();
      return w.done("geometry_msgs/PointStamped");
    case Wire::kOrientRequest:
      w.point_cloud2();
      w.point_stamped();
      return w.done("grasp_ros/Orient request");
  }
  throw WireError("unknown message type");
}

}  // namespace grasp_orienter
