// A ROS message received as bytes, its lengths checked (wire.h) before roscpp deserializes it.
// roscpp sizes a vector from the length a message claims before it checks the bytes are there
// (a 158-byte PointCloud2 claiming 1.5 GB of data grew the node to 1.5 GB before "Buffer
// Overrun"); subscribed or served as Checked<M, wire>, a message whose lengths do not fit is
// refused by the deserializer, which roscpp logs (ROS_ERROR) and drops, allocating nothing.
// On the wire a Checked<M> is M: the same datatype, md5sum and definition, so publishers and
// clients of M connect unchanged. The camera_rosbag driver deserializes a bag's messages as
// Checked<M> too: one place checks a message before roscpp reads it.
#pragma once

#include <ros/message_traits.h>
#include <ros/serialization.h>
#include <ros/service_traits.h>

#include "wire.h"

namespace grasp_orienter {

template <class M, Wire W>
struct Checked {
  M message;
};

}  // namespace grasp_orienter

namespace grasp_orienter {

// A trait of Checked<M, W> that is M's trait `Trait` (its static value()).
template <template <class> class Trait, class M>
struct SameAs {
  static const char* value() { return Trait<M>::value(); }
  template <class T>
  static const char* value(const T&) {
    return value();
  }
};

}  // namespace grasp_orienter

namespace ros {
namespace message_traits {

template <class M, grasp_orienter::Wire W>
struct IsMessage<grasp_orienter::Checked<M, W>> : TrueType {};
template <class M, grasp_orienter::Wire W>
struct MD5Sum<grasp_orienter::Checked<M, W>> : grasp_orienter::SameAs<MD5Sum, M> {};
template <class M, grasp_orienter::Wire W>
struct DataType<grasp_orienter::Checked<M, W>> : grasp_orienter::SameAs<DataType, M> {};
template <class M, grasp_orienter::Wire W>
struct Definition<grasp_orienter::Checked<M, W>> : grasp_orienter::SameAs<Definition, M> {};

}  // namespace message_traits

namespace service_traits {

// A Checked service request or response is the service's own.
template <class M, grasp_orienter::Wire W>
struct MD5Sum<grasp_orienter::Checked<M, W>> : grasp_orienter::SameAs<MD5Sum, M> {};
template <class M, grasp_orienter::Wire W>
struct DataType<grasp_orienter::Checked<M, W>> : grasp_orienter::SameAs<DataType, M> {};

}  // namespace service_traits

namespace serialization {

template <class M, grasp_orienter::Wire W>
struct Serializer<grasp_orienter::Checked<M, W>> {
  template <typename Stream>
  static void read(Stream& stream, grasp_orienter::Checked<M, W>& c) {
    grasp_orienter::check_wire(stream.getData(), stream.getLength(), W);  // throws WireError
    deserialize(stream, c.message);
  }
  template <typename Stream>
  static void write(Stream& stream, const grasp_orienter::Checked<M, W>& c) {
    serialize(stream, c.message);
  }
  static uint32_t serializedLength(const grasp_orienter::Checked<M, W>& c) { return serializationLength(c.message); }
};

}  // namespace serialization
}  // namespace ros
