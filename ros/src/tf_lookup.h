// A transform from tf2 as a 4x4 matrix, for both nodes (header-only).
#pragma once

#include <ros/time.h>
#include <tf2_ros/buffer.h>

#include <Eigen/Core>
#include <string>

#include "cloud.h"
#include "ros_messages.h"

namespace grasp_orienter {

// The pose of frame `source` in frame `target` at `when` (ros::Time(0): the latest), waiting up
// to `timeout` s. Throws OrientError for an empty source frame or when tf2 has no transform.
inline Eigen::Matrix4d lookup(const tf2_ros::Buffer& tf, const std::string& target, const std::string& source,
                              const ros::Time& when, double timeout) {
  if (source.empty()) throw OrientError("a message has an empty frame_id");
  if (target == source) return Eigen::Matrix4d::Identity();
  try {
    return matrix(tf.lookupTransform(target, source, when, ros::Duration(timeout)).transform);
  } catch (const tf2::TransformException& e) {
    throw OrientError("no transform from '" + source + "' to '" + target + "': " + e.what());
  }
}

}  // namespace grasp_orienter
