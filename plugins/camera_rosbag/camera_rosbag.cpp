// camera_rosbag: plays a ROS 1 bag file as a grasp camera (plugin.h): organized
// sensor_msgs/PointCloud2 messages, or depth sensor_msgs/Image messages with their
// sensor_msgs/CameraInfo. No ROS master is needed: the bag is read by bag_reader.h.
//
// Configuration (JSON):
//   "path":       the .bag file (required)
//   "topic":      a PointCloud2 topic or a depth Image topic; default: the bag's only
//                 PointCloud2 topic, else its only depth Image topic (16UC1/32FC1 beside a
//                 camera_info topic)
//   "info_topic": the CameraInfo of a depth Image topic; default: the image topic's namespace
//                 + "/camera_info" (/camera/depth/image_rect_raw → /camera/depth/camera_info)
//   "base_frame": the frame the camera's pose is looked up in, in the bag's /tf_static
//                 (default "base_link"); when the chain from base_frame to the message's frame
//                 is in /tf_static, frames are delivered in base coordinates (has_extrinsics),
//                 else in the camera's (GRASP_PLUGIN_COORDS_SENSOR, "up" found from the table)
//   "loop":       true (default): start again after the last message; false: then refuse
// Every cloud must be organized, little-endian, FLOAT32 x y z (optional rgb/rgba), of one size.
// The bag is read by bag_reader.h, which checks every length the file claims, and each
// message's lengths are checked (wire.h) before it is deserialized: a bad message fails its
// capture with the reason, and the next capture plays the next message.
// Depth images follow REP 118: 16UC1 (or mono16) in millimetres with 0 for no measurement, or
// 32FC1 in metres with NaN (or 0) for none; little-endian, one size. They are deprojected with
// the pinhole K of the first CameraInfo on info_topic (described as the camera's intrinsics),
// as camera_files deprojects an RGB-D capture (driver_support.h's deproject): the image is taken
// as rectified — its distortion D is not applied, as for the registered and rectified depth
// images RealSense and Kinect drivers publish. No colour is read with a depth image.
#include <ros/serialization.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "bag_reader.h"
#include "checked_message.h"
#include "ros_messages.h"
#include "common/driver_support.h"
#include "common/driver_config.h"
#include "grasp/plugin.h"

namespace {

using grasp::driver::Failure;
using grasp::rosbag_reader::BagReader;
using grasp::rosbag_reader::Entry;
using grasp_orienter::Wire;

constexpr const char* kCloudType = "sensor_msgs/PointCloud2";
constexpr const char* kImageType = "sensor_msgs/Image";
constexpr const char* kInfoType = "sensor_msgs/CameraInfo";

struct Camera {
  std::unique_ptr<BagReader> bag;
  std::vector<Entry> messages;  // on `topic`, in time order
  size_t next = 0;
  std::string topic;
  bool depth = false;                 // depth Images (else PointCloud2)
  double fx = 0, fy = 0, cx = 0, cy = 0;  // depth: the CameraInfo's K
  bool loop = true;
  uint32_t width = 0, height = 0, count = 0;
  bool has_extrinsics = false;
  Eigen::Matrix4d extrinsics = Eigen::Matrix4d::Identity();
  grasp_orienter::Frame frame;
  uint64_t sequence = 0;
  std::string error;
};

thread_local std::string t_open_error;

int fail(Camera& cam, int code, const std::string& message) { return grasp::driver::record(cam.error, code, message); }

template <class F>
int guarded(void* handle, F&& body) {
  return grasp::driver::guarded_on<Camera>(handle, t_open_error, body);
}

std::string strip_slash(std::string frame) { return !frame.empty() && frame[0] == '/' ? frame.substr(1) : frame; }

// Whether `e` came through a connection of Message's type and definition (its md5sum).
template <class Message>
bool is(const BagReader& bag, const Entry& e) {
  const grasp::rosbag_reader::Connection& c = bag.connection(e);
  return c.type == ros::message_traits::DataType<Message>::value() &&
         c.md5sum == ros::message_traits::MD5Sum<Message>::value();
}

// The message at `e`, its lengths checked before it is deserialized (checked_message.h).
template <class Message, Wire W>
Message message_at(BagReader& bag, const Entry& e) {
  const char* type = ros::message_traits::DataType<Message>::value();
  const std::string& topic = bag.connection(e).topic;
  if (!is<Message>(bag, e)) throw Failure(GRASP_PLUGIN_E_IO, "a message on " + topic + " is not a " + type);
  try {
    size_t size = 0;
    const uint8_t* data = bag.read(e, size);
    grasp_orienter::Checked<Message, W> m;
    ros::serialization::IStream stream(const_cast<uint8_t*>(data), uint32_t(size));
    ros::serialization::deserialize(stream, m);
    return std::move(m.message);
  } catch (const grasp::rosbag_reader::BagError& err) {
    throw Failure(GRASP_PLUGIN_E_IO, err.what());
  } catch (const std::exception& err) {  // WireError, ros::serialization's StreamOverrunException
    throw Failure(GRASP_PLUGIN_E_IO, std::string("a ") + type + " on " + topic + " is malformed: " + err.what());
  }
}

// Topic → datatype of every connection in the bag.
std::map<std::string, std::string> topic_types(const BagReader& bag) {
  std::map<std::string, std::string> types;
  for (const grasp::rosbag_reader::Connection& c : bag.connections()) types[c.topic] = c.type;
  return types;
}

// The pose of `frame` in `base` from the bag's /tf_static (parent → child edges), if the chain
// from base down to frame is there.
bool static_pose(BagReader& bag, const std::string& base, const std::string& frame, Eigen::Matrix4d& out) {
  std::map<std::string, std::pair<std::string, Eigen::Matrix4d>> parent;  // child → (parent, pose in parent)
  for (const Entry& e : bag.messages("/tf_static")) {
    if (!is<tf2_msgs::TFMessage>(bag, e)) continue;
    const tf2_msgs::TFMessage msg = message_at<tf2_msgs::TFMessage, Wire::kTFMessage>(bag, e);
    for (const auto& t : msg.transforms) {
      // A rotation's quaternion has norm 1 (tf2 refuses one further off than 1 % in its
      // square); a zero one would be normalized to nothing and taken as the identity.
      const auto& r = t.transform.rotation;
      const double n2 = r.x * r.x + r.y * r.y + r.z * r.z + r.w * r.w;
      const auto& p = t.transform.translation;
      if (!std::isfinite(n2) || std::abs(n2 - 1) > 0.01 || !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw Failure(GRASP_PLUGIN_E_IO, "the bag's /tf_static transform '" + t.header.frame_id + "' -> '" + t.child_frame_id +
                                             "' is no rigid transform: its quaternion's norm is " +
                                             std::to_string(std::sqrt(n2)) + " (a rotation's is 1), or it is not finite");
      parent[strip_slash(t.child_frame_id)] = {strip_slash(t.header.frame_id), grasp_orienter::matrix(t.transform)};
    }
  }
  Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();
  std::string f = frame;
  for (size_t hops = 0; f != base; ++hops) {
    const auto it = parent.find(f);
    if (it == parent.end() || hops > parent.size()) return false;
    pose = it->second.second * pose;
    f = it->second.first;
  }
  out = pose;
  return true;
}


// "/camera/depth/image_rect_raw" → "/camera/depth/camera_info".
std::string sibling_info_topic(const std::string& image_topic) {
  const size_t slash = image_topic.rfind('/');
  return (slash == std::string::npos ? std::string() : image_topic.substr(0, slash)) + "/camera_info";
}

// Bytes per pixel of a REP 118 depth encoding, 0 for any other encoding.
int depth_bytes(const std::string& encoding) {
  if (encoding == "16UC1" || encoding == "mono16") return 2;
  if (encoding == "32FC1") return 4;
  return 0;
}

bool is_depth_image_topic(BagReader& bag, const std::string& topic) {
  const std::vector<Entry> messages = bag.messages(topic);
  if (messages.empty() || !is<sensor_msgs::Image>(bag, messages[0])) return false;
  return depth_bytes(message_at<sensor_msgs::Image, Wire::kImage>(bag, messages[0]).encoding) != 0;
}

// Checks a depth image (encoding, size, layout) and fills cam.frame with its points in the
// camera's optical frame (NaN where nothing was measured).
void depth_points(Camera& cam, const sensor_msgs::Image& image) {
  const std::string where = "a depth image on " + cam.topic;
  const int bytes = depth_bytes(image.encoding);
  if (bytes == 0)
    throw Failure(GRASP_PLUGIN_E_IO, where + " has encoding '" + image.encoding +
                                         "'; depth images are 16UC1 (millimetres) or 32FC1 (metres), REP 118");
  if (image.is_bigendian) throw Failure(GRASP_PLUGIN_E_IO, where + " is big-endian; little-endian images are read");
  if (image.width == 0 || image.height <= 1 || image.width > GRASP_PLUGIN_MAX_FRAME_SIDE ||
      image.height > GRASP_PLUGIN_MAX_FRAME_SIDE)
    throw Failure(GRASP_PLUGIN_E_IO, where + " is " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                                         " (need 1..8192 by 2..8192 pixels)");
  if (uint64_t(image.step) < uint64_t(image.width) * bytes)
    throw Failure(GRASP_PLUGIN_E_IO, where + ": step " + std::to_string(image.step) + " is smaller than width × " +
                                         std::to_string(bytes));
  if (image.data.size() < uint64_t(image.step) * image.height)
    throw Failure(GRASP_PLUGIN_E_IO, where + ": its data (" + std::to_string(image.data.size()) +
                                         " bytes) is shorter than height × step");
  grasp_orienter::Frame& f = cam.frame;
  f.width = image.width;
  f.height = image.height;
  f.xyz.resize(size_t(image.width) * image.height * 3);
  f.rgb.clear();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (uint32_t v = 0; v < image.height; ++v) {
    const uint8_t* row = image.data.data() + size_t(v) * image.step;
    for (uint32_t u = 0; u < image.width; ++u) {
      float* p = &f.xyz[(size_t(v) * image.width + u) * 3];
      double z;
      if (bytes == 2) {
        uint16_t mm;
        std::memcpy(&mm, row + size_t(u) * 2, 2);
        z = mm * 0.001;  // 0 → 0: no measurement
      } else {
        float metres;
        std::memcpy(&metres, row + size_t(u) * 4, 4);
        z = std::isfinite(metres) ? metres : 0.0;
      }
      if (!(z > 0)) {
        p[0] = p[1] = p[2] = nan;
        continue;
      }
      grasp::driver::deproject(u, v, z, cam.fx, cam.fy, cam.cx, cam.cy, p);
    }
  }
}

// The depth image's intrinsics: K of the first CameraInfo on `info_topic`, checked against
// the image's size.
void read_intrinsics(Camera& cam, const std::string& info_topic, const sensor_msgs::Image& image) {
  const std::vector<Entry> infos = cam.bag->messages(info_topic);
  if (infos.empty())
    throw std::invalid_argument("depth images need their sensor_msgs/CameraInfo: the bag has no message on '" +
                                info_topic + "' (say where it is with 'info_topic')");
  const sensor_msgs::CameraInfo message = message_at<sensor_msgs::CameraInfo, Wire::kCameraInfo>(*cam.bag, infos[0]);
  const sensor_msgs::CameraInfo* info = &message;
  const std::string where = "the CameraInfo on " + info_topic;
  if ((info->width != 0 || info->height != 0) && (info->width != image.width || info->height != image.height))
    throw Failure(GRASP_PLUGIN_E_IO, where + " is for " + std::to_string(info->width) + "x" +
                                         std::to_string(info->height) + " images, the depth images are " +
                                         std::to_string(image.width) + "x" + std::to_string(image.height));
  if (info->binning_x > 1 || info->binning_y > 1 ||
      (info->roi.width != 0 && (info->roi.width != image.width || info->roi.height != image.height)))
    throw Failure(GRASP_PLUGIN_E_IO, where + " describes a binned or cropped image (binning, roi): not supported");
  cam.fx = info->K[0];
  cam.fy = info->K[4];
  cam.cx = info->K[2];
  cam.cy = info->K[5];
  if (!(cam.fx > 0 && cam.fy > 0 && std::isfinite(cam.fx) && std::isfinite(cam.fy) && std::isfinite(cam.cx) &&
        std::isfinite(cam.cy)))
    throw Failure(GRASP_PLUGIN_E_IO, where + " has no usable K (fx, fy must be positive, cx, cy finite)");
}

extern "C" {

int camera_open(const char* config_json, void** out_handle) {
  if (out_handle == nullptr) return grasp::driver::record(t_open_error, GRASP_PLUGIN_E_INVALID_ARGUMENT, "out_handle is NULL");
  return grasp::driver::guarded(t_open_error, [&] {
    const nlohmann::json config = grasp::driver::parse_config(config_json ? config_json : "");
    grasp::driver::only_keys(config, {"path", "topic", "info_topic", "base_frame", "loop"}, "the configuration");
    auto text = [&](const char* key, const std::string& fallback) { return grasp::driver::text(config, key, fallback); };
    const std::string path = text("path", "");
    if (path.empty()) throw std::invalid_argument("camera_rosbag needs 'path' (a .bag file)");
    const std::string problem = grasp::driver::path_problem(path);
    if (!problem.empty()) throw Failure(GRASP_PLUGIN_E_IO, "bag '" + path + "' " + problem);
    auto cam = std::make_unique<Camera>();
    cam->loop = grasp::driver::flag(config, "loop", cam->loop);
    try {
      cam->bag = std::make_unique<BagReader>(path);
    } catch (const grasp::rosbag_reader::BagError& e) {
      throw Failure(GRASP_PLUGIN_E_IO, e.what());
    }
    const std::map<std::string, std::string> types = topic_types(*cam->bag);
    cam->topic = text("topic", "");
    if (cam->topic.empty()) {
      std::set<std::string> clouds, depths;
      for (const auto& [topic, type] : types) {
        if (type == kCloudType) clouds.insert(topic);
        const auto info = types.find(sibling_info_topic(topic));
        if (type == kImageType && info != types.end() && info->second == kInfoType &&
            is_depth_image_topic(*cam->bag, topic))
          depths.insert(topic);
      }
      const std::set<std::string>& pick = clouds.empty() ? depths : clouds;
      if (pick.size() != 1)
        throw std::invalid_argument("bag '" + path + "' has " + std::to_string(clouds.size()) + " " + kCloudType +
                                    " topics and " + std::to_string(depths.size()) +
                                    " depth image topics with a camera_info: say which with 'topic'");
      cam->topic = *pick.begin();
    }
    const auto type = types.find(cam->topic);
    if (type != types.end() && type->second != kCloudType && type->second != kImageType)
      throw std::invalid_argument("topic '" + cam->topic + "' carries " + type->second + ", not a " + kCloudType +
                                  " or a depth " + kImageType);
    cam->depth = type != types.end() && type->second == kImageType;
    if (config.contains("info_topic") && !cam->depth)
      throw std::invalid_argument("'info_topic' is for depth image topics; '" + cam->topic + "' is a " + kCloudType);
    cam->messages = cam->bag->messages(cam->topic);
    cam->count = uint32_t(cam->messages.size());
    if (cam->count == 0) throw std::invalid_argument("bag '" + path + "' has no message on '" + cam->topic + "'");
    // The first message is checked now, so that a bad bag fails at open.
    std::string frame;
    if (cam->depth) {
      const sensor_msgs::Image first = message_at<sensor_msgs::Image, Wire::kImage>(*cam->bag, cam->messages[0]);
      read_intrinsics(*cam, text("info_topic", sibling_info_topic(cam->topic)), first);
      depth_points(*cam, first);
      cam->width = first.width;
      cam->height = first.height;
      frame = first.header.frame_id;
    } else {
      const sensor_msgs::PointCloud2 first =
          message_at<sensor_msgs::PointCloud2, Wire::kPointCloud2>(*cam->bag, cam->messages[0]);
      grasp_orienter::convert(grasp_orienter::cloud_view(first), Eigen::Matrix4d::Identity(), false);
      cam->width = first.width;
      cam->height = first.height;
      frame = first.header.frame_id;
    }
    frame = strip_slash(frame);
    cam->has_extrinsics = static_pose(*cam->bag, text("base_frame", "base_link"), frame, cam->extrinsics);
    cam->next = 0;
    *out_handle = cam.release();
    return GRASP_PLUGIN_OK;
  });
}

void camera_close(void* handle) { delete static_cast<Camera*>(handle); }

const char* camera_last_error(void* handle) {
  if (handle == nullptr) return t_open_error.c_str();
  return static_cast<Camera*>(handle)->error.c_str();
}

int camera_describe(void* handle, grasp_plugin_camera_info* info) {
  return guarded(handle, [&](Camera& cam) {
    if (info == nullptr) return fail(cam, GRASP_PLUGIN_E_INVALID_ARGUMENT, "info is NULL");
    grasp_plugin_camera_info full;
    std::memset(&full, 0, sizeof(full));
    full.width = cam.width;
    full.height = cam.height;
    full.coords = cam.has_extrinsics ? GRASP_PLUGIN_COORDS_BASE : GRASP_PLUGIN_COORDS_SENSOR;
    full.has_extrinsics = cam.has_extrinsics ? 1 : 0;
    if (cam.depth) {
      full.has_intrinsics = 1;
      full.fx = cam.fx;
      full.fy = cam.fy;
      full.cx = cam.cx;
      full.cy = cam.cy;
    }
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) full.extrinsics[4 * r + c] = cam.extrinsics(r, c);
    grasp::driver::write_within_size(full, info);
    return GRASP_PLUGIN_OK;
  });
}

int camera_capture(void* handle, grasp_plugin_frame* out) {
  return guarded(handle, [&](Camera& cam) {
    if (out == nullptr) return fail(cam, GRASP_PLUGIN_E_INVALID_ARGUMENT, "frame is NULL");
    if (cam.next == cam.messages.size()) {
      if (!cam.loop)
        return fail(cam, GRASP_PLUGIN_E_STATE,
                    "all " + std::to_string(cam.count) + " messages on " + cam.topic + " were played (\"loop\": false)");
      cam.next = 0;
    }
    // Taken before it is read: a bad message fails this capture, and the next plays the next one.
    const Entry& message = cam.messages[cam.next++];
    auto same_size = [&](uint32_t width, uint32_t height, const char* what) {
      if (width != cam.width || height != cam.height)
        throw Failure(GRASP_PLUGIN_E_IO, std::string("a ") + what + " on " + cam.topic + " is " + std::to_string(width) +
                                             "x" + std::to_string(height) + ", the first was " +
                                             std::to_string(cam.width) + "x" + std::to_string(cam.height) +
                                             "; a sequence must keep one size");
    };
    double stamp = 0;
    if (cam.depth) {
      const sensor_msgs::Image image = message_at<sensor_msgs::Image, Wire::kImage>(*cam.bag, message);
      same_size(image.width, image.height, "depth image");
      depth_points(cam, image);
      if (cam.has_extrinsics) {
        double m[16];
        for (int k = 0; k < 16; ++k) m[k] = cam.extrinsics(k / 4, k % 4);
        grasp::driver::transform_points(m, cam.frame.xyz.data(), size_t(cam.width) * cam.height);
      }
      stamp = image.header.stamp.toSec();
    } else {
      const sensor_msgs::PointCloud2 c = message_at<sensor_msgs::PointCloud2, Wire::kPointCloud2>(*cam.bag, message);
      same_size(c.width, c.height, "cloud");
      try {
        cam.frame = grasp_orienter::convert(grasp_orienter::cloud_view(c), cam.extrinsics, cam.has_extrinsics);
      } catch (const grasp_orienter::OrientError& e) {
        throw Failure(GRASP_PLUGIN_E_IO, "a cloud on " + cam.topic + ": " + e.what());
      }
      stamp = c.header.stamp.toSec();
    }
    grasp::driver::write_frame(cam.width, cam.height,
                               cam.has_extrinsics ? GRASP_PLUGIN_COORDS_BASE : GRASP_PLUGIN_COORDS_SENSOR,
                               cam.frame.xyz.data(), cam.frame.rgb.empty() ? nullptr : cam.frame.rgb.data(), stamp,
                               cam.sequence++, out);
    return GRASP_PLUGIN_OK;
  });
}

}  // extern "C"

const grasp_camera_plugin_api kTable = {
    {sizeof(grasp_camera_plugin_api), GRASP_PLUGIN_ABI_VERSION, GRASP_PLUGIN_API_MINOR, 0, "camera_rosbag", "1.0.0"},
    camera_open,
    camera_close,
    camera_last_error,
    camera_describe,
    camera_capture,
};

}  // namespace

extern "C" GRASP_PLUGIN_EXPORT const grasp_camera_plugin_api* grasp_camera_plugin_v1(uint32_t host_abi_major,
                                                                                  uint32_t /*host_api_minor*/) {
  if (host_abi_major != GRASP_PLUGIN_ABI_VERSION) return nullptr;
  return &kTable;
}
