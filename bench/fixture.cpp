#include "fixture.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sys/stat.h>

#include "core/frame.h"

namespace bench {

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

void check(int status, const char* what) {
  if (status == GRASP_OK) return;
  std::fprintf(stderr, "grasp_bench: %s failed: %s (%s)\n", what, grasp_status_name(status),
               grasp_error_message());
  std::exit(2);
}

grasp_frame Query::frame() const {
  grasp_frame f = GRASP_FRAME_INIT;
  f.width = width;
  f.height = height;
  f.coords = coords;
  f.xyz = xyz.data();
  f.rgb = rgb.empty() ? nullptr : rgb.data();
  return f;
}

grasp::FrameRef Query::view() const {
  return grasp::FrameRef(width, height, coords == GRASP_COORDS_BASE ? grasp::Coords::kBase : grasp::Coords::kSensor,
                          xyz.data(), 0, rgb.empty() ? nullptr : rgb.data(), 0);
}

bool render_query(const char* object, double alpha, uint32_t width, uint32_t height, uint64_t seed,
                  Query* out) {
  grasp_sim_object* obj = nullptr;
  grasp_sim_scene* scene = nullptr;
  if (grasp_sim_object_create_builtin(&obj, object) != GRASP_OK) return false;
  bool ok = grasp_sim_scene_create(&scene, nullptr) == GRASP_OK &&
            grasp_sim_scene_set_object(scene, obj, 0.6, 0.0, alpha) == GRASP_OK;
  grasp_sim_camera cam = GRASP_SIM_CAMERA_INIT;
  const double s = double(width) / cam.width;
  cam.fx *= s;
  cam.fy *= double(height) / cam.height;
  cam.cx = (cam.cx + 0.5) * s - 0.5;
  cam.cy = (cam.cy + 0.5) * (double(height) / cam.height) - 0.5;
  cam.width = width;
  cam.height = height;
  ok = ok && grasp_sim_scene_set_camera(scene, &cam) == GRASP_OK;
  std::vector<uint8_t> label(size_t(width) * height);
  out->name = object;
  out->width = width;
  out->height = height;
  out->coords = GRASP_COORDS_BASE;
  out->xyz.assign(size_t(width) * height * 3, 0.f);
  out->rgb.assign(size_t(width) * height * 3, 0);
  grasp_sim_image img = GRASP_SIM_IMAGE_INIT;
  img.width = width;
  img.height = height;
  img.xyz = out->xyz.data();
  img.rgb = out->rgb.data();
  img.label = label.data();
  // The stereo matcher scaled with the image as well: its disparity search range and window are
  // in pixels, and disparities grow with fx. Unscaled, the default 160-pixel range drops every
  // point nearer than fx·b/160 — 0.61 m at 640x480 but 0.91 m at 960x720 (the near half of the
  // objects, which sit ~0.85 m away) and 1.22 m at 1280x960 (all of them).
  grasp_sim_noise noise = GRASP_SIM_NOISE_INIT;
  noise.max_disparity *= s;
  noise.window_border = uint32_t(std::lround(noise.window_border * s));
  ok = ok && grasp_sim_render(scene, &noise, seed, &img, nullptr) == GRASP_OK;
  grasp_sim_scene_destroy(scene);
  grasp_sim_object_destroy(obj);
  if (!ok) {
    std::fprintf(stderr, "render_query: the simulator failed for %s at %ux%u: %s\n", object, width, height,
                 grasp_error_message());
    return false;
  }
  // Grasp point: the measured object pixel nearest the object's pixel centroid.
  double su = 0, sv = 0;
  size_t n = 0;
  for (uint32_t v = 0; v < height; ++v)
    for (uint32_t u = 0; u < width; ++u)
      if (label[size_t(v) * width + u] == GRASP_SIM_LABEL_OBJECT) su += u, sv += v, ++n;
  if (n == 0) {
    std::fprintf(stderr, "render_query: %s at %ux%u: no object pixel in the image\n", object, width, height);
    return false;
  }
  su /= double(n);
  sv /= double(n);
  double best = std::numeric_limits<double>::infinity();
  for (uint32_t v = 0; v < height; ++v)
    for (uint32_t u = 0; u < width; ++u) {
      const size_t i = size_t(v) * width + u;
      const float* p = &out->xyz[3 * i];
      if (label[i] != GRASP_SIM_LABEL_OBJECT || !grasp::is_measured(p)) continue;
      // Inside the object: a 5x5 window of measured object pixels (not a mixed pixel or
      // speckle at an edge).
      bool inside = u >= 2 && v >= 2 && u + 2 < width && v + 2 < height;
      for (int dv = -2; inside && dv <= 2; ++dv)
        for (int du = -2; inside && du <= 2; ++du) {
          const size_t j = size_t(int(v) + dv) * width + size_t(int(u) + du);
          inside = label[j] == GRASP_SIM_LABEL_OBJECT && grasp::is_measured(&out->xyz[3 * j]) &&
                   std::abs(out->xyz[3 * j + 2] - p[2]) < 0.01f;
        }
      if (!inside) continue;
      const double d = (u - su) * (u - su) + (v - sv) * (v - sv);
      if (d < best) {
        best = d;
        for (int k = 0; k < 3; ++k) out->grasp_point[k] = p[k];
      }
    }
  if (!std::isfinite(best))
    std::fprintf(stderr, "render_query: %s at %ux%u: no measured object pixel inside a 5x5 window of them (%zu object pixels)\n",
                 object, width, height, n);
  return std::isfinite(best);
}

Paper& paper() {
  static Paper* p = [] {
    auto* pp = new Paper;
    check(grasp_dataset_create(&pp->dataset), "grasp_dataset_create");
    grasp_sim_dataset_options so = GRASP_SIM_DATASET_OPTIONS_INIT;
    double t0 = now_s();
    check(grasp_sim_generate_dataset(pp->dataset, nullptr, nullptr, 0, &so, &pp->views, &pp->demonstrations),
          "grasp_sim_generate_dataset");
    pp->generate_seconds = now_s() - t0;
    check(grasp_ctx_create(&pp->ctx, GRASP_API_VERSION, nullptr), "grasp_ctx_create");
    t0 = now_s();
    check(grasp_train(pp->ctx, pp->dataset, nullptr, nullptr, nullptr), "grasp_train");
    pp->train_seconds = now_s() - t0;
    const char* dir = std::getenv("GRASP_BENCH_OUT");
    pp->model_path = std::string(dir ? dir : GRASP_BENCH_BUILD_DIR) + "/paper.model";
    check(grasp_model_save(pp->ctx, pp->model_path.c_str()), "grasp_model_save");
    pp->model = grasp::load_model(pp->model_path);
    // Query frames: the training objects at rotations between the training views (5° off).
    const char* objects[] = {"mug", "drill", "detergent", "coffee_can", "mouthwash", "plastic_bottle"};
    for (int i = 0; i < 6; ++i) {
      Query q;
      if (!render_query(objects[i], (35.0 + 50.0 * i) * M_PI / 180.0, 640, 480, 1000 + uint64_t(i), &q)) {
        std::fprintf(stderr, "grasp_bench: rendering the %s query failed\n", objects[i]);
        std::exit(2);
      }
      pp->queries.push_back(std::move(q));
    }
    return pp;
  }();
  return *p;
}

std::string real_cloud_path() {
  const char* env = std::getenv("GRASP_BENCH_REAL_CLOUD");
  return env ? env : GRASP_BENCH_SOURCE_DIR "/data/clouds/pcl/table_scene_mug_stereo_textured.pcd";
}

bool capture_query(const std::string& path, const std::string& name, Query* out, std::string* why) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) {
    *why = "absent: " + path;
    return false;
  }
  grasp_camera* cam = nullptr;
  const std::string cfg = "{\"path\": \"" + path + "\"}";
  if (grasp_camera_open("camera_files", cfg.c_str(), &cam) != GRASP_OK) {
    *why = std::string("camera_files: ") + grasp_error_message();
    return false;
  }
  grasp_frame f = GRASP_FRAME_INIT;
  if (grasp_camera_capture(cam, &f) != GRASP_OK) {
    *why = std::string("capture: ") + grasp_error_message();
    grasp_camera_close(cam);
    return false;
  }
  out->name = name;
  out->width = f.width;
  out->height = f.height;
  out->coords = f.coords;
  out->xyz.resize(size_t(f.width) * f.height * 3);
  for (uint32_t v = 0; v < f.height; ++v) {
    const float* row = reinterpret_cast<const float*>(reinterpret_cast<const char*>(f.xyz) +
                                                       v * (f.xyz_stride ? f.xyz_stride : f.width * 12));
    std::copy(row, row + 3 * f.width, out->xyz.begin() + 3 * size_t(v) * f.width);
  }
  out->rgb.clear();
  if (f.rgb) {
    out->rgb.resize(size_t(f.width) * f.height * 3);
    for (uint32_t v = 0; v < f.height; ++v) {
      const uint8_t* row = f.rgb + v * (f.rgb_stride ? f.rgb_stride : f.width * 3);
      std::copy(row, row + 3 * f.width, out->rgb.begin() + 3 * size_t(v) * f.width);
    }
  }
  grasp_camera_close(cam);
  return true;
}

const Query* real_cloud(std::string* why) {
  static std::string reason;
  static Query* q = []() -> Query* {
    auto* out = new Query;
    if (!capture_query(real_cloud_path(), "table_scene_mug_stereo_textured", out, &reason)) {
      delete out;
      return nullptr;
    }
    // Grasp point: the object point nearest the mean of the largest object.
    grasp_ctx* ctx = nullptr;
    check(grasp_ctx_create(&ctx, GRASP_API_VERSION, nullptr), "grasp_ctx_create");
    grasp_preprocess_result r;
    r.struct_size = sizeof r;
    std::vector<uint8_t> mask(size_t(out->width) * out->height);
    const grasp_frame qf = out->frame();
    const int st2 = grasp_preprocess(ctx, &qf, nullptr, nullptr, &r, mask.data());
    grasp_ctx_destroy(ctx);
    if (st2 != GRASP_OK) {
      reason = std::string("no object: ") + grasp_error_message();
      delete out;
      return nullptr;
    }
    // The mask's points are in frame (sensor) coordinates, as is object_mean.
    double best = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < mask.size(); ++i) {
      if (!mask[i]) continue;
      const float* p = &out->xyz[3 * i];
      double d = 0;
      for (int k = 0; k < 3; ++k) d += (p[k] - r.object_mean[k]) * (p[k] - r.object_mean[k]);
      if (d < best) {
        best = d;
        for (int k = 0; k < 3; ++k) out->grasp_point[k] = p[k];
      }
    }
    return out;
  }();
  if (why) *why = reason;
  return q;
}

}  // namespace bench
