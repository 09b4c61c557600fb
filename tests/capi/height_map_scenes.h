// Test scenes for the C ABI tests and fuzzers: height maps seen straight from above
// (orthographic), every pixel a point of the table (z = 0) or of the top of an object footprint —
// enough geometry to train on. Public headers only (grasp.h), no src/ include.
#pragma once

#include <grasp/grasp.h>

#include <cmath>
#include <cstring>
#include <vector>

namespace grasp_test {

constexpr uint32_t kW = 200, kH = 150;
constexpr double kPixel = 0.002;  // metres per pixel; the view is 0.4 × 0.3 m around (0.6, 0)

struct Shape {
  const char* name;
  double length, width, height;  // a box footprint rotated by α about its centre
  bool round;                    // a cylinder of diameter `length` instead
  bool notch;                    // a 3 cm notch in one end (breaks the box's symmetry)
};
inline constexpr Shape kShapes[] = {{"slab", 0.16, 0.05, 0.04, false, true},
                         {"tower", 0.06, 0.06, 0.12, false, false},
                         {"drum", 0.09, 0.09, 0.08, true, false}};

inline double height_at(const Shape& s, double alpha, double x, double y) {
  const double dx = x - 0.6, dy = y;
  if (s.round) return dx * dx + dy * dy <= s.length * s.length / 4 ? s.height : 0.0;
  const double c = std::cos(alpha), sn = std::sin(alpha);
  const double lx = c * dx + sn * dy, ly = -sn * dx + c * dy;
  if (std::abs(lx) <= s.length / 2 && std::abs(ly) <= s.width / 2 && !(s.notch && lx > s.length / 2 - 0.03 && ly > 0))
    return s.height;
  return 0.0;
}

struct Scene {
  std::vector<float> xyz;
  grasp_frame frame = GRASP_FRAME_INIT;
  Scene(const Shape& s, double alpha) : xyz(size_t(kW) * kH * 3) {
    for (uint32_t v = 0; v < kH; ++v)
      for (uint32_t u = 0; u < kW; ++u) {
        const double x = 0.6 + (double(v) - kH / 2.0) * kPixel, y = (double(u) - kW / 2.0) * kPixel;
        float* p = &xyz[(size_t(v) * kW + u) * 3];
        p[0] = float(x);
        p[1] = float(y);
        p[2] = float(height_at(s, alpha, x, y));
      }
    frame.width = kW;
    frame.height = kH;
    frame.xyz = xyz.data();
  }
};

struct Ctx {
  grasp_ctx* ctx = nullptr;
  Ctx() { grasp_ctx_create(&ctx, GRASP_API_VERSION, nullptr); }  // ctx stays NULL on failure
  ~Ctx() { grasp_ctx_destroy(ctx); }
};

struct Ds {
  grasp_dataset* ds = nullptr;
  Ds() { grasp_dataset_create(&ds); }  // ds stays NULL on failure
  ~Ds() { grasp_dataset_destroy(ds); }
};

// 3 classes × 12 views at 30°, 4 demonstrations per view (top grasps across the footprint).
// Returns GRASP_OK or the status of the first call that failed.
inline int fill(grasp_dataset* ds) {
  for (const Shape& s : kShapes)
    for (int i = 0; i < 12; ++i) {
      const double alpha = i * M_PI / 6;
      Scene scene(s, alpha);
      if (const int rc = grasp_dataset_add_view(ds, s.name, alpha, &scene.frame, nullptr)) return rc;
      for (int k = 0; k < 4; ++k) {
        grasp_demonstration d = GRASP_DEMONSTRATION_INIT;
        d.class_name = s.name;
        d.alpha = alpha;
        const double yaw = alpha + k * M_PI / 2;
        // Tool z straight down, closing direction along yaw.
        const double c = std::cos(yaw), sn = std::sin(yaw);
        // Columns: y = (c, sn, 0), z = (0, 0, −1), x = y × z = (−sn, c, 0).
        const double pose[16] = {-sn, c, 0, 0.6 + 0.02 * c, c, sn, 0, 0.02 * sn, 0, 0, -1, s.height, 0, 0, 0, 1};
        std::memcpy(d.pose, pose, sizeof pose);
        if (const int rc = grasp_dataset_add_demonstration(ds, &d, nullptr)) return rc;
      }
    }
  return GRASP_OK;
}

// Trains `ctx` on fill()'s dataset with fixed SVM parameters (no model selection: fast).
// Returns GRASP_OK or the status of the first call that failed.
inline int train_fixed(grasp_ctx* ctx) {
  grasp_dataset* ds = nullptr;
  int rc = grasp_dataset_create(&ds);
  if (rc == GRASP_OK) rc = fill(ds);
  grasp_train_options to = GRASP_TRAIN_OPTIONS_INIT;
  to.svm_select = 0;
  if (rc == GRASP_OK) rc = grasp_train(ctx, ds, &to, nullptr, nullptr);
  grasp_dataset_destroy(ds);
  return rc;
}

}  // namespace grasp_test
