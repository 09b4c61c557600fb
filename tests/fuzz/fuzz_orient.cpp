// Fuzz target: grasp_orient on arbitrary frames, on a context trained once at start-up on the
// height-map scenes of tests/capi/height_map_scenes.h. An input is
//   byte 0      shape (mod 3); bit 2: sensor coords; bit 3: paper_position; bit 4: layer 3's
//               fit check for the Barrett (μ = 0.5); bit 5 with it: a 1 cm hand (most fail);
//               bit 6: the context trained with the concavity cut (isolation in clutter) and
//               the metric-size block
//   byte 1      object rotation, × 2π/256
//   bytes 2–3   window width − 1 and height − 1 (mod the scene's; the row stride stays the
//               scene's, so windows exercise strides)
//   bytes 4–15  the grasp point as 3 floats (as given: NaN, ±Inf and 1e30 included)
//   then        edits of 14 bytes: u16 pixel index (mod the window), 3 floats written there.
// Orienting must give a documented status with a message, or a result that is a rotation and a
// rigid pose; the same input oriented twice gives the same result (no state leaks between
// calls, nothing uninitialised is read).
#include <cmath>

#include "../capi/height_map_scenes.h"
#include "fuzz_support.h"

namespace {

grasp_ctx* trained_context(bool clutter) {
  grasp_test::Ds d;
  grasp_ctx* ctx = nullptr;
  grasp_train_options o = GRASP_TRAIN_OPTIONS_INIT;
  o.svm_select = 0;  // fixed SVM parameters: start-up in seconds, not minutes
  grasp_preprocess_options pre = GRASP_PREPROCESS_OPTIONS_INIT;
  if (clutter) {
    pre.concavity_angle = GRASP_CLUTTER_CONCAVITY_ANGLE;
    o.preprocess = &pre;
    o.size_weight = 10;
  }
  if (d.ds == nullptr || grasp_test::fill(d.ds) != GRASP_OK || grasp_ctx_create(&ctx, GRASP_API_VERSION, nullptr) != GRASP_OK ||
      grasp_train(ctx, d.ds, &o, nullptr, nullptr) != GRASP_OK) {
    std::fprintf(stderr, "fuzz_orient: training failed: %s\n", grasp_error_message());
    std::abort();
  }
  return ctx;
}

bool is_rotation(const double* r) {
  for (int i = 0; i < 9; ++i)
    if (!std::isfinite(r[i])) return false;
  const double det = r[0] * (r[4] * r[8] - r[5] * r[7]) - r[1] * (r[3] * r[8] - r[5] * r[6]) +
                     r[2] * (r[3] * r[7] - r[4] * r[6]);
  return std::abs(det - 1) < 1e-6;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static grasp_ctx* const contexts[2] = {trained_context(false), trained_context(true)};
  if (size < 16) return -1;
  grasp_ctx* const ctx = contexts[(data[0] & 64) ? 1 : 0];
  using grasp_test::kH;
  using grasp_test::kW;
  grasp_test::Scene scene(grasp_test::kShapes[data[0] % 3], data[1] * (2 * M_PI / 256));
  const uint32_t w = 1 + data[2] % kW, h = 1 + data[3] % kH;
  grasp_frame frame = scene.frame;
  frame.width = w;
  frame.height = h;
  frame.xyz_stride = size_t(kW) * 12;
  frame.coords = (data[0] & 4) ? GRASP_COORDS_SENSOR : GRASP_COORDS_BASE;
  float gpf[3];
  std::memcpy(gpf, data + 4, sizeof gpf);
  const double gp[3] = {gpf[0], gpf[1], gpf[2]};
  for (size_t at = 16; at + 14 <= size; at += 14) {
    uint16_t pixel;
    std::memcpy(&pixel, data + at, 2);
    const size_t p = pixel % (size_t(w) * h);
    std::memcpy(&scene.xyz[((p / w) * kW + p % w) * 3], data + at + 2, 12);
  }
  grasp_orient_options o = GRASP_ORIENT_OPTIONS_INIT;
  o.paper_position = (data[0] & 8) ? 1 : 0;
  const bool fit_check = (data[0] & 16) != 0;
  if (fit_check) {
    o.hand_aperture = (data[0] & 32) ? 0.01 : 0.15;
    o.hand_friction = 0.5;
  }
  grasp_orient_result r[2];
  int rc[2];
  for (int k = 0; k < 2; ++k) {
    std::memset(&r[k], 0, sizeof r[k]);
    r[k].struct_size = sizeof r[k];
    rc[k] = grasp_orient(ctx, &frame, gp, &o, &r[k]);
    grasp_fuzz::check_status(rc[k], "grasp_orient");
  }
  if (rc[0] != rc[1]) std::abort();
  if (rc[0] != GRASP_OK) return 0;
  const grasp_orient_result& a = r[0];
  const grasp_orient_result& b = r[1];
  if (a.class_id >= 3 || a.class_name == nullptr || !(a.alpha_g >= 0 && a.alpha_g < 2 * M_PI) ||
      !is_rotation(a.rotation) || !(a.confidence > 0 && a.confidence <= 1) || a.kept_points == 0)
    std::abort();
  for (int i = 0; i < 16; ++i)
    if (!std::isfinite(a.pose[i])) std::abort();
  if (a.class_id != b.class_id || a.alpha_g != b.alpha_g || a.demonstration != b.demonstration ||
      std::memcmp(a.pose, b.pose, sizeof a.pose) != 0 || a.fit_tried != b.fit_tried || a.fits != b.fits ||
      a.fit_shift != b.fit_shift || a.fit_yaw != b.fit_yaw ||
      std::memcmp(&a.fit_width, &b.fit_width, sizeof a.fit_width) != 0)
    std::abort();
  // The fit check: off, nothing reported; on, 1..32 tried as demonstrated and up to 4 × 12
  // turned, a width that is not NaN, a finite shift, a turn within ±90°, a fit no wider than
  // the hand, and neither shift nor turn without a fit.
  if (!fit_check && (a.fit_tried != 0 || a.fits != 0 || a.fit_width != 0 || a.fit_shift != 0 || a.fit_yaw != 0))
    std::abort();
  if (fit_check && (a.fit_tried < 1 || a.fit_tried > 32 + 4 * 12 || !(a.fit_width >= 0) || !std::isfinite(a.fit_shift) ||
                    !(std::abs(a.fit_yaw) <= M_PI / 2 + 1e-9) || (a.fits && a.fit_width > o.hand_aperture + 1e-6) ||
                    (!a.fits && (a.fit_shift != 0 || a.fit_yaw != 0))))
    std::abort();
  return 0;
}
