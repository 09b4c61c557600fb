// camera_sim: a camera driver over the built-in simulator, so a robot stack (or `grasp
// orient --camera camera_sim`) can run against a simulated table scene exactly as it would
// against a real camera. Built with the simulator's static library; never links libgrasp.
//
// Configuration (JSON object, every key optional):
//   {"object": "mug" | "path/to/mesh.obj",   built-in name or mesh file (default "mug")
//    "stand_up": false,                       rotate a mesh +90° about x first (YCB drill)
//    "x": 0.6, "y": 0.0, "theta": 0.0,        placement on the table, metres / radians
//    "turntable_step": 0.0,                   added to theta after every capture (radians), like
//                                             the paper's turntable views
//    "camera": "bumblebee2_head",             camera preset
//    "noise": true,                           the stereo noise model (false: ideal depth)
//    "seed": 1}                               noise seed; capture k uses seed + k
// Frames are in base coordinates (the simulated camera knows its extrinsics).
#include <cmath>
#include <cstring>
#include <exception>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <vector>

#include "common/driver_config.h"
#include "grasp/plugin.h"
#include "sim/mesh_io.h"
#include "sim/render.h"
#include "sim/scene.h"

namespace {

thread_local std::string t_open_error;

struct SimCamera {
  grasp::sim::Scene scene;
  grasp::sim::NoiseParams noise;
  bool noisy = true;
  uint64_t seed = 1, sequence = 0;
  double x = 0.6, y = 0.0, theta = 0.0, step = 0.0;
  std::shared_ptr<const grasp::sim::ObjectModel> object;
  std::vector<float> xyz;
  std::vector<uint8_t> rgb;
  std::string error;
};

// The value of `key`, or `fallback` when absent; a value of another JSON type is a bad
// configuration naming the key (std::invalid_argument → GRASP_PLUGIN_E_INVALID_ARGUMENT).
template <class T>
T get(const nlohmann::json& j, const char* key, T fallback) {
  const auto it = j.find(key);
  if (it == j.end()) return fallback;
  bool ok;
  const char* expected;
  if constexpr (std::is_same_v<T, std::string>) {
    ok = it->is_string();
    expected = "a string";
  } else if constexpr (std::is_same_v<T, bool>) {
    ok = it->is_boolean();
    expected = "true or false";
  } else if constexpr (std::is_same_v<T, uint64_t>) {
    ok = it->is_number_unsigned();
    expected = "a non-negative integer";
  } else {
    ok = it->is_number();
    expected = "a number";
  }
  if (!ok) throw std::invalid_argument(std::string("'") + key + "' must be " + expected);
  return it->get<T>();
}

int open_camera(const char* config_json, void** out_handle) {
  try {
    const nlohmann::json j = grasp::driver::parse_config(config_json ? config_json : "");
    grasp::driver::only_keys(j, {"object", "stand_up", "x", "y", "theta", "turntable_step", "camera", "noise", "seed"},
                             "the configuration");
    auto cam = std::make_unique<SimCamera>();
    const std::string object = get<std::string>(j, "object", "mug");
    const bool stand_up = get<bool>(j, "stand_up", false);  // checked even where unused
    const bool is_builtin = object.find('/') == std::string::npos && object.find('.') == std::string::npos;
    if (is_builtin) {
      cam->object = std::make_shared<const grasp::sim::ObjectModel>(grasp::sim::make_builtin(object));
    } else {
      grasp::sim::MeshLoadOptions lo;
      if (stand_up)
        lo.correction = Eigen::Affine3d(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
      cam->object = std::make_shared<const grasp::sim::ObjectModel>(
          grasp::sim::make_mesh_object(object, grasp::sim::load_mesh(object, lo)));
    }
    cam->scene.camera = grasp::sim::camera_preset(get<std::string>(j, "camera", "bumblebee2_head"));
    cam->x = get<double>(j, "x", 0.6);
    cam->y = get<double>(j, "y", 0.0);
    cam->theta = get<double>(j, "theta", 0.0);
    cam->step = get<double>(j, "turntable_step", 0.0);
    cam->noisy = get<bool>(j, "noise", true);
    cam->seed = get<uint64_t>(j, "seed", 1);
    if (!std::isfinite(cam->step)) throw std::invalid_argument("turntable_step must be finite");
    cam->scene.set_object(cam->object, cam->x, cam->y, cam->theta);  // validates the placement
    const size_t n = size_t(cam->scene.camera.width) * cam->scene.camera.height;
    cam->xyz.resize(n * 3);
    cam->rgb.resize(n * 3);
    *out_handle = cam.release();
    return GRASP_PLUGIN_OK;
  } catch (const std::exception& e) {
    t_open_error = std::string("camera_sim: ") + e.what();
    return GRASP_PLUGIN_E_INVALID_ARGUMENT;
  }
}

void close_camera(void* handle) { delete static_cast<SimCamera*>(handle); }

const char* last_error(void* handle) {
  return handle ? static_cast<SimCamera*>(handle)->error.c_str() : t_open_error.c_str();
}

int describe(void* handle, grasp_plugin_camera_info* info) {
  const SimCamera* cam = static_cast<const SimCamera*>(handle);
  const grasp::sim::Camera& c = cam->scene.camera;
  grasp_plugin_camera_info full;
  std::memset(&full, 0, sizeof full);
  full.width = c.width;
  full.height = c.height;
  full.coords = GRASP_PLUGIN_COORDS_BASE;
  full.has_intrinsics = 1;
  full.has_extrinsics = 1;
  full.fx = c.fx;
  full.fy = c.fy;
  full.cx = c.cx;
  full.cy = c.cy;
  const Eigen::Matrix4d pose = c.pose.matrix();
  for (int r = 0; r < 4; ++r)
    for (int k = 0; k < 4; ++k) full.extrinsics[4 * r + k] = pose(r, k);
  const size_t size = info->struct_size < sizeof full ? info->struct_size : sizeof full;
  if (size > sizeof(uint32_t))
    std::memcpy(reinterpret_cast<char*>(info) + sizeof(uint32_t), reinterpret_cast<const char*>(&full) + sizeof(uint32_t),
                size - sizeof(uint32_t));
  return GRASP_PLUGIN_OK;
}

int capture(void* handle, grasp_plugin_frame* frame) {
  SimCamera* cam = static_cast<SimCamera*>(handle);
  try {
    cam->scene.set_object(cam->object, cam->x, cam->y, cam->theta + cam->step * double(cam->sequence));
    grasp::sim::RenderTargets t;
    t.xyz = cam->xyz.data();
    t.rgb = cam->rgb.data();
    grasp::sim::render_into(cam->scene, cam->noisy ? &cam->noise : nullptr, cam->seed + cam->sequence, t);
    grasp_plugin_frame f;
    std::memset(&f, 0, sizeof f);
    f.width = cam->scene.camera.width;
    f.height = cam->scene.camera.height;
    f.coords = GRASP_PLUGIN_COORDS_BASE;
    f.xyz = cam->xyz.data();
    f.xyz_stride = size_t(f.width) * 12;
    f.rgb = cam->rgb.data();
    f.rgb_stride = size_t(f.width) * 3;
    f.timestamp = 0.0;
    f.sequence = cam->sequence++;
    const size_t size = frame->struct_size < sizeof f ? frame->struct_size : sizeof f;
    if (size > sizeof(uint32_t))
      std::memcpy(reinterpret_cast<char*>(frame) + sizeof(uint32_t), reinterpret_cast<const char*>(&f) + sizeof(uint32_t),
                  size - sizeof(uint32_t));
    return GRASP_PLUGIN_OK;
  } catch (const std::exception& e) {
    cam->error = std::string("camera_sim: ") + e.what();
    return GRASP_PLUGIN_E_FAILED;
  }
}

const grasp_camera_plugin_api kTable = {
    {uint32_t(sizeof(grasp_camera_plugin_api)), GRASP_PLUGIN_ABI_VERSION, GRASP_PLUGIN_API_MINOR, 0, "camera_sim",
     "1.0.0"},
    open_camera, close_camera, last_error, describe, capture};

}  // namespace

extern "C" GRASP_PLUGIN_EXPORT const grasp_camera_plugin_api* grasp_camera_plugin_v1(uint32_t host_abi_major,
                                                                                    uint32_t host_api_minor) {
  (void)host_api_minor;
  return host_abi_major == GRASP_PLUGIN_ABI_VERSION ? &kTable : nullptr;
}
