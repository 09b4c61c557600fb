// camera_rosbag: plays organized sensor_msgs/PointCloud2 messages from a ROS 1 bag file as a
// grasp camera (plugin.h). No ROS master is needed: the bag is read with rosbag_storage.
//
// Configuration (JSON):
//   "path":       the .bag file (required)
//   "topic":      the PointCloud2 topic; default: the bag's only PointCloud2 topic
//   "base_frame": the frame the camera's pose is looked up in, in the bag's /tf_static
//                 (default "base_link"); when the chain from base_frame to the cloud's frame is
//                 in /tf_static, frames are delivered in base coordinates (has_extrinsics),
//                 else in the camera's (GRASP_PLUGIN_COORDS_SENSOR, "up" found from the table)
//   "loop":       true (default): start again after the last message; false: then refuse
// Every cloud must be organized, little-endian, FLOAT32 x y z (optional rgb/rgba), of one size.
// Depth Image + CameraInfo topics are not read (a PointCloud2 is what ROS camera drivers and
// depth_image_proc publish).
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>

#include <cstring>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "ros_messages.h"
#include "common/driver_support.h"
#include "common/strict_json.h"
#include "grasp/plugin.h"

namespace {

using grasp::driver::Failure;

struct Camera {
  std::unique_ptr<rosbag::Bag> bag;
  std::unique_ptr<rosbag::View> view;
  rosbag::View::iterator next;
  std::string topic;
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

// The pose of `frame` in `base` from the bag's /tf_static (parent → child edges), if the chain
// from base down to frame is there.
bool static_pose(rosbag::Bag& bag, const std::string& base, const std::string& frame, Eigen::Matrix4d& out) {
  std::map<std::string, std::pair<std::string, Eigen::Matrix4d>> parent;  // child → (parent, pose in parent)
  rosbag::View tf(bag, rosbag::TopicQuery("/tf_static"));
  for (const rosbag::MessageInstance& m : tf) {
    const tf2_msgs::TFMessage::ConstPtr msg = m.instantiate<tf2_msgs::TFMessage>();
    if (!msg) continue;
    for (const auto& t : msg->transforms) {
      auto strip = [](std::string s) { return !s.empty() && s[0] == '/' ? s.substr(1) : s; };
      parent[strip(t.child_frame_id)] = {strip(t.header.frame_id), grasp_orienter::matrix(t.transform)};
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

sensor_msgs::PointCloud2::ConstPtr cloud_at(const rosbag::MessageInstance& m) {
  const sensor_msgs::PointCloud2::ConstPtr c = m.instantiate<sensor_msgs::PointCloud2>();
  if (!c) throw Failure(GRASP_PLUGIN_E_IO, "a message on " + m.getTopic() + " is not a sensor_msgs/PointCloud2");
  return c;
}

extern "C" {

int camera_open(const char* config_json, void** out_handle) {
  if (out_handle == nullptr) return grasp::driver::record(t_open_error, GRASP_PLUGIN_E_INVALID_ARGUMENT, "out_handle is NULL");
  return grasp::driver::guarded(t_open_error, [&] {
    nlohmann::json config;
    try {
      config = grasp::json::parse_strict(config_json && *config_json ? config_json : "{}");
    } catch (const nlohmann::json::exception& e) {
      throw std::invalid_argument(std::string("configuration is not valid JSON: ") + e.what());
    }
    if (!config.is_object()) throw std::invalid_argument("the configuration must be a JSON object");
    for (auto it = config.begin(); it != config.end(); ++it)
      if (it.key() != "path" && it.key() != "topic" && it.key() != "base_frame" && it.key() != "loop")
        throw std::invalid_argument("unknown key '" + it.key() + "' (known: path, topic, base_frame, loop)");
    auto text = [&](const char* key, const char* fallback) {
      if (!config.contains(key)) return std::string(fallback);
      if (!config[key].is_string() || config[key].get<std::string>().empty())
        throw std::invalid_argument(std::string("'") + key + "' must be a non-empty string");
      return config[key].get<std::string>();
    };
    const std::string path = text("path", "");
    if (path.empty()) throw std::invalid_argument("camera_rosbag needs 'path' (a .bag file)");
    const std::string problem = grasp::driver::path_problem(path);
    if (!problem.empty()) throw Failure(GRASP_PLUGIN_E_IO, "bag '" + path + "' " + problem);
    auto cam = std::make_unique<Camera>();
    if (config.contains("loop")) {
      if (!config["loop"].is_boolean()) throw std::invalid_argument("'loop' must be true or false");
      cam->loop = config["loop"].get<bool>();
    }
    cam->bag = std::make_unique<rosbag::Bag>();
    try {
      cam->bag->open(path, rosbag::bagmode::Read);
    } catch (const rosbag::BagException& e) {
      throw Failure(GRASP_PLUGIN_E_IO, "bag '" + path + "' cannot be read: " + e.what());
    }
    cam->topic = text("topic", "");
    if (cam->topic.empty()) {
      rosbag::View all(*cam->bag);
      std::set<std::string> clouds;
      for (const rosbag::ConnectionInfo* c : all.getConnections())
        if (c->datatype == "sensor_msgs/PointCloud2") clouds.insert(c->topic);
      if (clouds.size() != 1)
        throw std::invalid_argument("bag '" + path + "' has " + std::to_string(clouds.size()) +
                                    " sensor_msgs/PointCloud2 topics: say which with 'topic'");
      cam->topic = *clouds.begin();
    }
    cam->view = std::make_unique<rosbag::View>(*cam->bag, rosbag::TopicQuery(cam->topic));
    cam->count = cam->view->size();
    if (cam->count == 0) throw std::invalid_argument("bag '" + path + "' has no message on '" + cam->topic + "'");
    const sensor_msgs::PointCloud2::ConstPtr first = cloud_at(*cam->view->begin());
    // The first cloud's layout is checked now, so that a bad bag fails at open.
    grasp_orienter::convert(grasp_orienter::cloud_view(*first), Eigen::Matrix4d::Identity(), false);
    cam->width = first->width;
    cam->height = first->height;
    std::string frame = first->header.frame_id;
    if (!frame.empty() && frame[0] == '/') frame = frame.substr(1);
    cam->has_extrinsics = static_pose(*cam->bag, text("base_frame", "base_link"), frame, cam->extrinsics);
    cam->next = cam->view->begin();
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
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) full.extrinsics[4 * r + c] = cam.extrinsics(r, c);
    grasp::driver::write_within_size(full, info);
    return GRASP_PLUGIN_OK;
  });
}

int camera_capture(void* handle, grasp_plugin_frame* out) {
  return guarded(handle, [&](Camera& cam) {
    if (out == nullptr) return fail(cam, GRASP_PLUGIN_E_INVALID_ARGUMENT, "frame is NULL");
    if (cam.next == cam.view->end()) {
      if (!cam.loop)
        return fail(cam, GRASP_PLUGIN_E_STATE,
                    "all " + std::to_string(cam.count) + " clouds on " + cam.topic + " were played (\"loop\": false)");
      cam.next = cam.view->begin();
    }
    const sensor_msgs::PointCloud2::ConstPtr c = cloud_at(*cam.next);
    if (c->width != cam.width || c->height != cam.height)
      throw Failure(GRASP_PLUGIN_E_IO, "a cloud on " + cam.topic + " is " + std::to_string(c->width) + "x" +
                                           std::to_string(c->height) + ", the first was " + std::to_string(cam.width) +
                                           "x" + std::to_string(cam.height) + "; a sequence must keep one size");
    try {
      cam.frame = grasp_orienter::convert(grasp_orienter::cloud_view(*c), cam.extrinsics, cam.has_extrinsics);
    } catch (const grasp_orienter::OrientError& e) {
      throw Failure(GRASP_PLUGIN_E_IO, "a cloud on " + cam.topic + ": " + e.what());
    }
    const double stamp = c->header.stamp.toSec();
    ++cam.next;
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
