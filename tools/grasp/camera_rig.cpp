#include "camera_rig.h"

#include <cmath>
#include <cstdio>

namespace cli {

Camera open_file_camera(const std::string& path, const grasp_driver_options* drivers) {
  const std::string config = nlohmann::json{{"path", path}}.dump();
  grasp_camera* cam = nullptr;
  const grasp_driver_options defaults = GRASP_DRIVER_OPTIONS_INIT;
  check(grasp_camera_open_v2("camera_files", config.c_str(), drivers ? drivers : &defaults, &cam),
        "cannot open capture " + path);
  return Camera(cam);
}

grasp_camera_geometry measure_capture_camera(const std::string& path) {
  Camera cam = open_file_camera(path);
  grasp_frame f = GRASP_FRAME_INIT;
  check(grasp_camera_capture(cam.get(), &f), "cannot read capture " + path);
  Ctx ctx = make_context(1);
  grasp_camera_geometry g;
  check(grasp_camera_geometry_init(&g, sizeof g), "camera geometry");
  check(grasp_measure_camera(ctx.get(), &f, nullptr, &g), "cannot measure the camera of " + path);
  return g;
}

std::string camera_line(const grasp_camera_geometry& g) {
  if (g.source == GRASP_CAMERA_SOURCE_NONE) return "unknown";
  char buf[256];
  std::snprintf(buf, sizeof buf, "%ux%u, f %.1f px, %.2f m above the table, %.1f° down, roll %.1f°, object at %.2f m (%s)",
                g.width, g.height, 0.5 * (g.fx + g.fy), g.height_above_table, g.pitch * 180 / M_PI,
                g.roll * 180 / M_PI, g.object_distance,
                g.source == GRASP_CAMERA_SOURCE_GIVEN ? "simulated" : "measured");
  return buf;
}

nlohmann::json camera_json(const grasp_camera_geometry& g) {
  if (g.source == GRASP_CAMERA_SOURCE_NONE) return nullptr;
  return {{"source", g.source == GRASP_CAMERA_SOURCE_GIVEN ? "given" : "measured"},
          {"image_size", {g.width, g.height}},
          {"intrinsics", {{"fx", g.fx}, {"fy", g.fy}, {"cx", g.cx}, {"cy", g.cy}, {"skew", g.skew}}},
          {"reprojection_rms", g.reprojection_rms},
          {"height_above_table", g.height_above_table},
          {"pitch_deg", g.pitch * 180 / M_PI},
          {"roll_deg", g.roll * 180 / M_PI},
          {"object_distance", g.object_distance},
          {"depth_range", {g.min_depth, g.max_depth}},
          {"camera_in_object", std::vector<double>(g.camera_in_object, g.camera_in_object + 16)}};
}

std::string camera_mismatch(const grasp_camera_geometry& trained, const grasp_camera_geometry& capture) {
  char note[512];
  check(grasp_camera_mismatch(&trained, &capture, note, sizeof note), "comparing the cameras");
  return note;
}

grasp_sim_camera sim_camera_from_file(const std::string& path) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_text(path));
  } catch (const nlohmann::json::exception& e) {
    throw UsageError(path + ": not JSON: " + e.what());
  }
  if (!j.is_object()) throw UsageError(path + ": must hold a JSON object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    static const char* known[] = {"width", "height", "fx", "fy", "cx", "cy", "baseline", "min_depth",
                                  "max_depth", "eye", "target", "camera_to_base"};
    bool ok = false;
    for (const char* k : known) ok = ok || it.key() == k;
    if (!ok) throw UsageError(path + ": unknown key \"" + it.key() + "\"");
  }
  grasp_sim_camera c = GRASP_SIM_CAMERA_INIT;
  auto number = [&](const char* key, double* out, bool required) {
    if (!j.contains(key)) {
      if (required) throw UsageError(path + ": needs \"" + key + "\"");
      return;
    }
    if (!j[key].is_number()) throw UsageError(path + ": \"" + key + "\" must be a number");
    *out = j[key].get<double>();
  };
  auto vec = [&](const char* key, size_t n) {
    const nlohmann::json& a = j[key];
    if (!a.is_array() || a.size() != n) throw UsageError(path + ": \"" + key + "\" must hold " + std::to_string(n) + " numbers");
    std::vector<double> v;
    for (const auto& x : a) {
      if (!x.is_number()) throw UsageError(path + ": \"" + key + "\" must hold numbers");
      v.push_back(x.get<double>());
    }
    return v;
  };
  double w = 0, h = 0;
  number("width", &w, true);
  number("height", &h, true);
  if (w < 1 || h < 1 || w > GRASP_MAX_FRAME_SIDE || h > GRASP_MAX_FRAME_SIDE || w != std::floor(w) || h != std::floor(h))
    throw UsageError(path + ": width and height must be whole numbers 1.." + std::to_string(GRASP_MAX_FRAME_SIDE));
  c.width = uint32_t(w);
  c.height = uint32_t(h);
  number("fx", &c.fx, true);
  number("fy", &c.fy, true);
  number("cx", &c.cx, true);
  number("cy", &c.cy, true);
  number("baseline", &c.baseline, false);
  number("min_depth", &c.min_depth, false);
  number("max_depth", &c.max_depth, false);
  const bool look = j.contains("eye") || j.contains("target"), matrix = j.contains("camera_to_base");
  if (look == matrix) throw UsageError(path + ": give the pose as \"eye\" and \"target\", or as \"camera_to_base\"");
  if (look) {
    if (!j.contains("eye") || !j.contains("target")) throw UsageError(path + ": \"eye\" and \"target\" go together");
    const std::vector<double> eye = vec("eye", 3), target = vec("target", 3);
    check(grasp_sim_camera_look_at(&c, eye.data(), target.data()), path);
  } else {
    const std::vector<double> m = vec("camera_to_base", 16);
    std::copy(m.begin(), m.end(), c.pose);
  }
  // The scene validates the rest (focal lengths, rigid pose, depth range) with a message.
  grasp_sim_scene* s = nullptr;
  check(grasp_sim_scene_create(&s, nullptr), "scene");
  const int rc = grasp_sim_scene_set_camera(s, &c);
  grasp_sim_scene_destroy(s);
  if (rc != GRASP_OK) throw UsageError(path + ": " + grasp_error_message());
  return c;
}

// The camera a command line names: --cloud FILE.pcd, --capture DIR, or --camera PLUGIN with
// --camera-config FILE (JSON). --extrinsics FILE (JSON 4x4, camera-to-base) and --intrinsics
// FILE (JSON: width, height, fx, fy, cx, cy, as an RGB-D capture's intrinsics.json; what an
// unorganized PCD is projected through) apply to the file camera (--cloud, --capture) only:
// with --camera they are refused, not ignored.
Camera open_camera(const Args& a) {
  const int sources = int(a.has("--cloud")) + int(a.has("--capture")) + int(a.has("--camera"));
  if (sources != 1) throw UsageError("give exactly one of --cloud FILE.pcd, --capture DIR, --camera PLUGIN");
  std::string plugin = "camera_files", config;
  if (a.has("--camera")) {
    if (a.has("--extrinsics"))
      throw UsageError("--extrinsics is for --cloud and --capture; a --camera driver takes its pose in --camera-config "
                       "(camera_files: \"extrinsics\")");
    if (a.has("--intrinsics"))
      throw UsageError("--intrinsics is for --cloud and --capture; a --camera driver takes them in --camera-config "
                       "(camera_files: \"intrinsics\")");
    plugin = a.get("--camera");
    config = config_argument(a, "--camera-config");
  } else {
    nlohmann::json c = {{"path", a.has("--cloud") ? a.get("--cloud") : a.get("--capture")}};
    if (a.has("--extrinsics")) c["extrinsics"] = nlohmann::json::parse(read_text(a.get("--extrinsics")));
    if (a.has("--intrinsics")) c["intrinsics"] = nlohmann::json::parse(read_text(a.get("--intrinsics")));
    config = c.dump();
  }
  grasp_camera* cam = nullptr;
  const grasp_driver_options drivers = driver_options(a);
  check(grasp_camera_open_v2(plugin.c_str(), config.c_str(), &drivers, &cam), "cannot open camera " + plugin);
  return Camera(cam);
}


const std::vector<std::string> kCameraFlags = {"--cloud",         "--capture",    "--camera",
                                               "--camera-config", "--extrinsics", "--intrinsics"};

}  // namespace cli
