// camera_files: a grasp camera driver (plugin.h) that replays real captures.
//
// Configuration (JSON):
//   {"path": "...",              required: a .pcd file, an RGB-D capture folder (depth.png,
//                                intrinsics.json, optional color.png), or a folder of those
//                                (.pcd files and capture subfolders, played in name order)
//    "extrinsics": [16 numbers], optional camera-to-base pose, 4x4 row-major (rigid). With it,
//                                frames come in the base frame (GRASP_PLUGIN_COORDS_BASE);
//                                without, in the camera frame (GRASP_PLUGIN_COORDS_SENSOR), and
//                                the pipeline estimates "up" from the dominant plane.
//    "intrinsics": {"width", "height", "fx", "fy", "cx", "cy"},
//                                optional, for .pcd files: the camera's pinhole intrinsics
//                                (pixels; an RGB-D capture's intrinsics.json holds the same
//                                keys). An unorganized cloud (HEIGHT 1) is projected through
//                                them into their image and cannot be read without them; an
//                                organized one must have their size. An RGB-D folder has its
//                                own intrinsics.json: with one in the path they are refused.
//    "loop": true}               after the last capture start again (default); false: capture
//                                fails with GRASP_PLUGIN_E_STATE after the last one.
// Every capture of a sequence must have the same size (checked at open from the headers).
// A frame's buffers are the handle's own and are reused by the next capture.
#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "capture.h"
#include "common/driver_config.h"
#include "grasp/plugin.h"

namespace {

using grasp::camera_files::CaptureHeader;
using grasp::camera_files::CapturePixels;
using grasp::camera_files::FormatError;
using grasp::camera_files::ReadError;

struct Recording {
  std::string path;
  bool pcd = false;
};

struct CameraFiles {
  std::vector<Recording> recordings;
  CaptureHeader header;
  CaptureHeader config_intrinsics;  // "intrinsics", for .pcd files (has_intrinsics: given)
  const CaptureHeader* pcd_intrinsics() const { return config_intrinsics.has_intrinsics ? &config_intrinsics : nullptr; }
  bool has_extrinsics = false;
  double extrinsics[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  bool loop = true;
  size_t next = 0;
  uint64_t sequence = 0;
  CapturePixels pixels;
  std::string error;
};

thread_local std::string t_open_error;

bool is_dir(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}
bool is_file(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}
bool ends_with_pcd(const std::string& s) {
  if (s.size() < 4) return false;
  std::string tail = s.substr(s.size() - 4);
  std::transform(tail.begin(), tail.end(), tail.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return tail == ".pcd";
}

std::vector<Recording> find_recordings(const std::string& path) {
  if (is_file(path)) {
    if (!ends_with_pcd(path)) throw FormatError("'" + path + "' is not a .pcd file");
    return {{path, true}};
  }
  if (!is_dir(path)) {
    const std::string problem = grasp::driver::path_problem(path);
    throw ReadError("'" + path + "' " + (problem.empty() ? "cannot be read" : problem));
  }
  if (is_file(path + "/depth.png")) return {{path, false}};
  std::vector<std::string> names;
  DIR* dir = ::opendir(path.c_str());
  if (dir == nullptr) throw ReadError("cannot list '" + path + "'");
  while (const dirent* e = ::readdir(dir)) {
    const std::string name = e->d_name;
    if (name != "." && name != "..") names.push_back(name);
  }
  ::closedir(dir);
  std::sort(names.begin(), names.end());
  std::vector<Recording> out;
  for (const std::string& name : names) {
    const std::string full = path + "/" + name;
    if (is_file(full) && ends_with_pcd(name)) out.push_back({full, true});
    else if (is_dir(full) && is_file(full + "/depth.png")) out.push_back({full, false});
  }
  if (out.empty())
    throw FormatError("'" + path + "' holds no captures (.pcd files or folders with depth.png)");
  return out;
}

CameraFiles* open_camera(const std::string& config_text) {
  const nlohmann::json config = grasp::driver::parse_config(config_text);
  grasp::driver::only_keys(config, {"path", "extrinsics", "intrinsics", "loop"}, "the configuration");
  if (!config.contains("path") || !config["path"].is_string() || config["path"].get<std::string>().empty())
    throw std::invalid_argument("the configuration needs \"path\": a .pcd file or a capture folder");
  auto cam = std::make_unique<CameraFiles>();
  cam->loop = grasp::driver::flag(config, "loop", cam->loop);
  if (config.contains("extrinsics")) {
    const auto& e = config["extrinsics"];
    if (!e.is_array() || e.size() != 16) throw std::invalid_argument("'extrinsics' must have 16 numbers (4x4 row-major)");
    for (int k = 0; k < 16; ++k) {
      if (!e[k].is_number()) throw std::invalid_argument("'extrinsics' must hold numbers");
      cam->extrinsics[k] = e[k].get<double>();
      if (!std::isfinite(cam->extrinsics[k])) throw std::invalid_argument("'extrinsics' must be finite");
    }
    const double* m = cam->extrinsics;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        double dot = 0;
        for (int k = 0; k < 3; ++k) dot += m[4 * k + a] * m[4 * k + b];
        if (std::abs(dot - (a == b ? 1.0 : 0.0)) > 1e-6)
          throw std::invalid_argument("'extrinsics' is not a rigid transform (rotation not orthonormal)");
      }
    const double det = m[0] * (m[5] * m[10] - m[6] * m[9]) - m[1] * (m[4] * m[10] - m[6] * m[8]) +
                       m[2] * (m[4] * m[9] - m[5] * m[8]);
    if (det < 0 || m[12] != 0 || m[13] != 0 || m[14] != 0 || m[15] != 1)
      throw std::invalid_argument("'extrinsics' is not a rigid transform (det -1 or last row not 0 0 0 1)");
    cam->has_extrinsics = true;
  }
  if (config.contains("intrinsics")) {
    cam->config_intrinsics = grasp::camera_files::intrinsics_from_json(config["intrinsics"], "'intrinsics'");
  }
  cam->recordings = find_recordings(config["path"].get<std::string>());
  const CaptureHeader* intrinsics = cam->pcd_intrinsics();
  for (const Recording& r : cam->recordings)
    if (!r.pcd && intrinsics)
      throw std::invalid_argument("'intrinsics' is for .pcd files; '" + r.path +
                                  "' is an RGB-D capture with its own intrinsics.json");
  bool same_intrinsics = true;
  for (size_t i = 0; i < cam->recordings.size(); ++i) {
    const Recording& r = cam->recordings[i];
    const CaptureHeader h = r.pcd ? grasp::camera_files::read_pcd_header(r.path, intrinsics)
                                  : grasp::camera_files::read_rgbd_header(r.path);
    if (i == 0) {
      cam->header = h;
      continue;
    }
    if (h.width != cam->header.width || h.height != cam->header.height)
      throw FormatError("'" + r.path + "' is " + std::to_string(h.width) + "x" + std::to_string(h.height) +
                        " but '" + cam->recordings[0].path + "' is " + std::to_string(cam->header.width) + "x" +
                        std::to_string(cam->header.height) + "; a sequence must keep one size");
    same_intrinsics = same_intrinsics && h.has_intrinsics == cam->header.has_intrinsics && h.fx == cam->header.fx &&
                      h.fy == cam->header.fy && h.cx == cam->header.cx && h.cy == cam->header.cy;
  }
  if (!same_intrinsics) cam->header.has_intrinsics = false;
  return cam.release();
}


int fail(CameraFiles* cam, int code, const std::string& message) {
  return grasp::driver::record(cam->error, code, message);
}

template <class F>
int guarded(void* handle, F&& body) {
  return grasp::driver::guarded_on<CameraFiles>(handle, t_open_error, body);
}

extern "C" {

int camera_open(const char* config_json, void** out_handle) {
  if (out_handle == nullptr) return grasp::driver::record(t_open_error, GRASP_PLUGIN_E_INVALID_ARGUMENT, "out_handle is NULL");
  return grasp::driver::guarded(t_open_error, [&] {
    *out_handle = open_camera(config_json ? config_json : "{}");
    return GRASP_PLUGIN_OK;
  });
}

void camera_close(void* handle) { delete static_cast<CameraFiles*>(handle); }

const char* camera_last_error(void* handle) {
  if (handle == nullptr) return t_open_error.c_str();
  return static_cast<CameraFiles*>(handle)->error.c_str();
}

int camera_describe(void* handle, grasp_plugin_camera_info* info) {
  return guarded(handle, [&](CameraFiles& cam) {
    if (info == nullptr) return fail(&cam, GRASP_PLUGIN_E_INVALID_ARGUMENT, "info is NULL");
    grasp_plugin_camera_info full;
    std::memset(&full, 0, sizeof(full));
    full.width = cam.header.width;
    full.height = cam.header.height;
    full.coords = cam.has_extrinsics ? GRASP_PLUGIN_COORDS_BASE : GRASP_PLUGIN_COORDS_SENSOR;
    full.has_intrinsics = cam.header.has_intrinsics ? 1 : 0;
    full.has_extrinsics = cam.has_extrinsics ? 1 : 0;
    full.fx = cam.header.fx;
    full.fy = cam.header.fy;
    full.cx = cam.header.cx;
    full.cy = cam.header.cy;
    std::memcpy(full.extrinsics, cam.extrinsics, sizeof(full.extrinsics));
    grasp::driver::write_within_size(full, info);
    return GRASP_PLUGIN_OK;
  });
}

int camera_capture(void* handle, grasp_plugin_frame* frame) {
  return guarded(handle, [&](CameraFiles& cam) {
    if (frame == nullptr) return fail(&cam, GRASP_PLUGIN_E_INVALID_ARGUMENT, "frame is NULL");
    if (cam.next >= cam.recordings.size()) {
      if (!cam.loop)
        return fail(&cam, GRASP_PLUGIN_E_STATE,
                    "all " + std::to_string(cam.recordings.size()) + " captures were played (\"loop\": false)");
      cam.next = 0;
    }
    const Recording& r = cam.recordings[cam.next];
    if (r.pcd) grasp::camera_files::read_pcd(r.path, cam.pcd_intrinsics(), cam.pixels);
    else grasp::camera_files::read_rgbd(r.path, cam.pixels);
    if (cam.pixels.width != cam.header.width || cam.pixels.height != cam.header.height)
      throw FormatError("'" + r.path + "' changed size since the camera was opened");
    if (cam.has_extrinsics)
      grasp::driver::transform_points(cam.extrinsics, cam.pixels.xyz.data(), size_t(cam.pixels.width) * cam.pixels.height);
    ++cam.next;
    grasp::driver::write_frame(cam.pixels.width, cam.pixels.height,
                               cam.has_extrinsics ? GRASP_PLUGIN_COORDS_BASE : GRASP_PLUGIN_COORDS_SENSOR,
                               cam.pixels.xyz.data(), cam.pixels.rgb.empty() ? nullptr : cam.pixels.rgb.data(), 0,
                               cam.sequence++, frame);
    return GRASP_PLUGIN_OK;
  });
}

}  // extern "C"

const grasp_camera_plugin_api kTable = {
    {sizeof(grasp_camera_plugin_api), GRASP_PLUGIN_ABI_VERSION, GRASP_PLUGIN_API_MINOR, 0, "camera_files", "1.0.0"},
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
