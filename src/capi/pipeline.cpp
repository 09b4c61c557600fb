#include <Eigen/Core>
#include <algorithm>
#include <cstring>

#include "capi/handles.h"
#include "capi/camera_geometry.h"
#include "capi/structs.h"
#include "core/evaluation.h"
#include "plugins/host.h"

namespace {

using grasp::capi::read_versioned;
using grasp::capi::require_arg;

constexpr grasp_preprocess_options kDefaultPreprocess = GRASP_PREPROCESS_OPTIONS_INIT;
constexpr grasp_train_options kDefaultTrain = GRASP_TRAIN_OPTIONS_INIT;
constexpr grasp_orient_options kDefaultOrient = GRASP_ORIENT_OPTIONS_INIT;

// The C defaults are the core's: each default is defined in src/core/preprocess.h and the
// C macro must say the same.
constexpr grasp::PreprocessOptions kCorePreprocess{};
#define GRASP_SAME_DEFAULT(field, since)                                              \
  static_assert(kDefaultPreprocess.field == decltype(kDefaultPreprocess.field)(kCorePreprocess.field), \
                "GRASP_PREPROCESS_OPTIONS_INIT's " #field " is not the core's default");
GRASP_PREPROCESS_OPTION_FIELDS(GRASP_SAME_DEFAULT)
#undef GRASP_SAME_DEFAULT
static_assert(GRASP_CLUTTER_CONCAVITY_ANGLE == grasp::kClutterConcavityAngle,
              "GRASP_CLUTTER_CONCAVITY_ANGLE is not the core's kClutterConcavityAngle");
// TrainOptions itself is not a literal type (its SVM grids are vectors): its literal parts here,
// the rest by tests/core/model_test.cpp (TrainOptions.CMacroDefaultsAreTheCores).
constexpr grasp::SvmParams kCoreSvm{};
constexpr grasp::RotationOptions kCoreRotation{};
static_assert(kDefaultTrain.svm_degree == kCoreSvm.degree);
static_assert(kDefaultTrain.svm_c == kCoreSvm.c);
static_assert(kDefaultTrain.svm_coef0 == kCoreSvm.coef0);
static_assert(kDefaultTrain.svm_gamma == kCoreSvm.gamma);
static_assert(kDefaultTrain.rotation_candidates == kCoreRotation.candidates);
static_assert((kDefaultTrain.normalize_moments != 0) == kCoreRotation.normalize_moments);
static_assert(kDefaultTrain.rotation_method == uint32_t(kCoreRotation.method));

grasp::PreprocessOptions to_core(const grasp_preprocess_options& o) {
  grasp::PreprocessOptions p;
#define GRASP_COPY_FIELD(field, since) p.field = o.field;
  GRASP_PREPROCESS_OPTION_FIELDS(GRASP_COPY_FIELD)
#undef GRASP_COPY_FIELD
  p.validate();
  return p;
}

grasp::TrainOptions to_core(const grasp_train_options& o) {
  grasp::TrainOptions t;
  t.preprocess = to_core(o.preprocess ? read_versioned(o.preprocess, kDefaultPreprocess, "options->preprocess")
                                      : kDefaultPreprocess);
  t.grid_size = o.grid_size;
  t.svm.select = o.svm_select != 0;
  t.svm.folds = o.svm_folds;
  t.svm.params.degree = o.svm_degree;
  t.svm.params.c = o.svm_c;
  t.svm.params.coef0 = o.svm_coef0;
  t.svm.params.gamma = o.svm_gamma;
  t.rotation.candidates = o.rotation_candidates;
  t.rotation.normalize_moments = o.normalize_moments != 0;
  t.rotation.method = static_cast<grasp::RotationMethod>(o.rotation_method);
  t.skip_unusable_views = o.skip_unusable_views != 0;
  t.size_weight = o.size_weight;
  grasp::require(o.reserved == 0, "options->reserved must be 0");
  t.validate();
  return t;
}

Eigen::Vector3d point3(const double* p) {
  const Eigen::Vector3d v(p[0], p[1], p[2]);
  grasp::require(v.allFinite(), "grasp_point has a non-finite coordinate");
  return v;
}

template <int R, int C>
void to_row_major(const Eigen::Matrix<double, R, C>& m, double* out) {
  Eigen::Map<Eigen::Matrix<double, R, C, Eigen::RowMajor>> dst(out);
  dst = m;
}

// The C result of an orient (its class name borrowed from `model`, which the caller keeps
// alive as long as the result is read).
grasp_orient_result to_c(const grasp::OrientResult& r, const grasp::Model& model) {
  grasp_orient_result o;
  std::memset(&o, 0, sizeof o);
  o.class_id = r.class_id;
  o.class_name = model.class_names[r.class_id].c_str();
  o.confidence = r.confidence;
  o.class_probability = r.class_probability;
  o.most_probable_class = r.most_probable_class;
  o.votes = r.votes;
  o.candidate_count = r.rotation.candidate_count;
  for (uint32_t c = 0; c < r.rotation.candidate_count; ++c) {
    o.candidate_view[c] = r.rotation.candidates[c].view;
    o.candidate_normal_angle[c] = r.rotation.candidates[c].normal_angle;
    o.candidate_score[c] = r.rotation.candidates[c].score;
  }
  o.rotation_view = r.rotation.view;
  o.demonstration = r.demonstration;
  o.alpha_g = r.alpha_g;
  o.view_alpha = r.view_alpha;
  o.alpha_t = r.alpha_t;
  o.demonstration_distance = r.demonstration_distance;
  for (int i = 0; i < 3; ++i) {
    o.projected_point[i] = r.projected_point[i];
    o.object_mean[i] = r.object_mean[i];
  }
  to_row_major<3, 3>(Eigen::Matrix3d(r.pose.topLeftCorner<3, 3>()), o.rotation);
  to_row_major<4, 4>(r.pose, o.pose);
  o.kept_points = r.kept_points;
  o.ns_preprocess = r.ns_preprocess;
  o.ns_classify = r.ns_classify;
  o.ns_rotation = r.ns_rotation;
  o.ns_approach = r.ns_approach;
  o.ns_total = r.ns_total;
  o.ik_status = static_cast<int32_t>(r.ik_status);
  o.dof = r.dof;
  for (uint32_t j = 0; j < r.dof && j < GRASP_MAX_DOF; ++j) o.q[j] = r.q[j];
  o.ns_ik = r.ns_ik;
  for (int i = 0; i < 3; ++i) {
    o.grasp_point[i] = r.grasp_point[i];
    o.demonstrated_position[i] = r.demonstrated_position[i];
  }
  o.fit_tried = r.fit_tried;
  o.fits = r.fits ? 1u : 0u;
  o.fit_width = r.fit_width;
  o.fit_depth = r.fit_depth;
  o.fit_shift = r.fit_shift;
  o.fit_yaw = r.fit_yaw;
  o.truncated = r.truncated ? 1u : 0u;
  o.border_fraction = r.border_fraction;
  return o;
}

// The fit check's hand of an orient options struct: the C struct's zeros mean the defaults.
grasp::HandFit hand_of(const grasp_orient_options& o) {
  grasp::HandFit hand;
  const auto or_default = [](double v, double d) { return v == 0 ? d : v; };
  hand.max_aperture = o.hand_aperture;
  hand.finger_length = or_default(o.hand_finger_length, hand.finger_length);
  hand.finger_width = or_default(o.hand_finger_width, hand.finger_width);
  hand.palm_width = or_default(o.hand_palm_width, hand.palm_width);
  hand.friction = o.hand_friction;
  if (o.fit_candidates != 0) hand.candidates = o.fit_candidates;
  return hand;
}

}  // namespace

extern "C" {

GRASP_API int grasp_preprocess_options_init(grasp_preprocess_options* options, uint32_t struct_size) {
  GRASP_CAPI_BEGIN
  grasp::capi::init_versioned(options, struct_size, kDefaultPreprocess, "options");
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_train_options_init(grasp_train_options* options, uint32_t struct_size) {
  GRASP_CAPI_BEGIN
  grasp::capi::init_versioned(options, struct_size, kDefaultTrain, "options");
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_orient_options_init(grasp_orient_options* options, uint32_t struct_size) {
  GRASP_CAPI_BEGIN
  grasp::capi::init_versioned(options, struct_size, kDefaultOrient, "options");
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_preprocess(grasp_ctx* ctx, const grasp_frame* frame, const double* grasp_point,
                               const grasp_preprocess_options* options,
                               grasp_preprocess_result* out, uint8_t* mask) {
  GRASP_CAPI_BEGIN
  require_arg(ctx, "ctx");
  require_arg(out, "out");
  grasp::capi::check_out_size<grasp_preprocess_result>(out->struct_size, "out");
  const grasp::FrameRef view = grasp::capi::frame_view(frame);
  const grasp::PreprocessOptions po =
      options ? to_core(read_versioned(options, kDefaultPreprocess, "options")) : ctx->preprocess_options();
  Eigen::Vector3d gp;
  if (grasp_point) gp = point3(grasp_point);
  thread_local grasp::PreprocessWorkspace ws;
  thread_local grasp::PreprocessResult r;
  grasp::preprocess(view, grasp_point ? &gp : nullptr, po, ctx->impl.options().seed, ws, r);

  grasp_preprocess_result o;
  std::memset(&o, 0, sizeof o);
  o.measured = r.measured;
  o.removed_table = r.removed_table;
  o.removed_isolation = r.removed_isolation;
  o.removed_outliers = r.removed_outliers;
  o.kept = uint32_t(r.points.size());
  o.neighbourhoods_tried = r.neighbourhoods_tried;
  std::copy(r.bbox, r.bbox + 4, o.bbox);
  const Eigen::Vector4d plane = grasp::table_plane_in_input(r);
  const Eigen::Vector3d mean = grasp::object_mean_in_input(r);
  for (int i = 0; i < 4; ++i) o.table_plane[i] = plane[i];
  for (int i = 0; i < 3; ++i) o.object_mean[i] = mean[i];
  to_row_major<4, 4>(r.working_from_input.matrix(), o.working_from_frame);
  o.truncated = r.truncated ? 1u : 0u;
  o.border_fraction = r.border_fraction;
  if (mask) {
    std::memset(mask, 0, view.pixel_count());
    for (uint32_t px : r.pixels) mask[px] = 1;
  }
  grasp::capi::write_versioned(o, out, out->struct_size);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_train(grasp_ctx* ctx, const grasp_dataset* dataset,
                          const grasp_train_options* options, grasp_progress_fn progress,
                          void* user_data) {
  GRASP_CAPI_BEGIN
  require_arg(ctx, "ctx");
  require_arg(dataset, "dataset");
  const grasp::TrainOptions to =
      to_core(options ? read_versioned(options, kDefaultTrain, "options") : kDefaultTrain);
  grasp::TrainProgress cb;
  if (progress)
    cb = [progress, user_data](grasp::TrainStage stage, double fraction) {
      return progress(static_cast<int>(stage), fraction, user_data) == 0;
    };
  grasp::TrainReport report;
  auto model = grasp::train(dataset->impl, to, ctx->impl.options().seed, cb, &report);
  ctx->replace(std::move(model));
  if (ctx->impl.logs(grasp::LogLevel::kInfo))
    ctx->impl.log(grasp::LogLevel::kInfo,
                  "grasp_train: " + std::to_string(report.classes) + " classes, " +
                      std::to_string(report.views) + " views, " + std::to_string(report.demonstrations) +
                      " demonstrations" +
                      (report.skipped_views.empty()
                           ? std::string()
                           : " (" + std::to_string(report.skipped_views.size()) + " unusable views and " +
                                 std::to_string(report.skipped_demonstrations) + " of their demonstrations left out)") +
                      "; SVM degree " + std::to_string(report.svm.chosen.degree) +
                      ", C " + std::to_string(report.svm.chosen.c) + ", coef0 " +
                      std::to_string(report.svm.chosen.coef0) + ", cross-validated accuracy " +
                      std::to_string(report.svm.cv_accuracy));
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_cross_validate(grasp_ctx* ctx, const grasp_dataset* dataset,
                                   const grasp_train_options* options, uint32_t folds,
                                   uint32_t* predicted_class, double* confidence,
                                   double* estimated_alpha, grasp_cv_result* out,
                                   grasp_progress_fn progress, void* user_data) {
  GRASP_CAPI_BEGIN
  require_arg(ctx, "ctx");
  require_arg(dataset, "dataset");
  require_arg(out, "out");
  grasp::capi::check_out_size<grasp_cv_result>(out->struct_size, "out");
  const grasp::TrainOptions to =
      to_core(options ? read_versioned(options, kDefaultTrain, "options") : kDefaultTrain);
  std::function<bool(double)> cb;
  if (progress)
    cb = [progress, user_data](double f) {
      return progress(GRASP_STAGE_CLASSIFIER, f, user_data) == 0;
    };
  const grasp::CrossValidation cv = grasp::cross_validate(dataset->impl, to, ctx->impl.options().seed, folds, cb);
  const size_t n = cv.true_class.size();
  for (size_t i = 0; i < n; ++i) {
    if (predicted_class) predicted_class[i] = cv.predicted_class[i];
    if (confidence) confidence[i] = cv.confidence[i];
    if (estimated_alpha) estimated_alpha[i] = cv.estimated_alpha[i];
  }
  grasp_cv_result o;
  std::memset(&o, 0, sizeof o);
  o.folds = cv.folds;
  o.views = uint32_t(n);
  o.svm_degree = cv.params.degree;
  o.svm_c = cv.params.c;
  o.svm_coef0 = cv.params.coef0;
  o.svm_gamma = cv.params.gamma;
  o.accuracy = cv.accuracy();
  grasp::capi::write_versioned(o, out, out->struct_size);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_ctx_model_info(const grasp_ctx* ctx, grasp_model_info* out) {
  GRASP_CAPI_BEGIN
  require_arg(ctx, "ctx");
  require_arg(out, "out");
  grasp::capi::check_out_size<grasp_model_info>(out->struct_size, "out");
  grasp_model_info o;
  std::memset(&o, 0, sizeof o);
  if (const auto m = ctx->current()) {
    o.trained = 1;
    o.classes = m->class_count();
    o.views = uint32_t(m->view_shapes.size());
    o.demonstrations = uint32_t(m->approach.records().size());
    o.grid_size = m->options.grid_size;
    const grasp::SvmParams& p = m->classifier.params();
    o.svm_degree = p.degree;
    o.svm_c = p.c;
    o.svm_coef0 = p.coef0;
    o.svm_gamma = p.gamma;
    o.support_vectors = uint32_t(m->classifier.support_vector_count());
    o.cv_accuracy = m->report.svm.cv_accuracy;
    o.class_probabilities = m->classifier.has_probability() ? 1u : 0u;
    o.skipped_views = uint32_t(m->report.skipped_views.size());
    o.skipped_demonstrations = m->report.skipped_demonstrations;
    o.concavity_angle = m->options.preprocess.concavity_angle;
    o.size_weight = m->options.size_weight;
  }
  grasp::capi::write_versioned(o, out, out->struct_size);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_ctx_class_name(const grasp_ctx* ctx, uint32_t index, const char** out_name) {
  GRASP_CAPI_BEGIN
  require_arg(ctx, "ctx");
  require_arg(out_name, "out_name");
  const auto m = ctx->trained();
  const grasp::Model& model = *m;
  grasp::require(index < model.class_count(), "class index " + std::to_string(index) +
                                                  " is out of range (the model has " +
                                                  std::to_string(model.class_count()) + ")");
  *out_name = model.class_names[index].c_str();
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_ctx_skipped_view(const grasp_ctx* ctx, uint32_t index, uint32_t* out_view,
                                     const char** out_reason) {
  GRASP_CAPI_BEGIN
  require_arg(ctx, "ctx");
  const auto m = ctx->trained();
  const std::vector<grasp::SkippedView>& skipped = m->report.skipped_views;
  grasp::require(index < skipped.size(), "skipped view index " + std::to_string(index) + " is out of range (" +
                                             std::to_string(skipped.size()) + " views were left out)");
  if (out_view) *out_view = skipped[index].view;
  if (out_reason) *out_reason = skipped[index].reason.c_str();
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_ctx_training_camera(const grasp_ctx* ctx, grasp_camera_geometry* out) {
  GRASP_CAPI_BEGIN
  require_arg(ctx, "ctx");
  require_arg(out, "out");
  grasp::capi::check_out_size<grasp_camera_geometry>(out->struct_size, "out");
  const grasp_camera_geometry o = grasp::capi::to_c(ctx->trained()->training_camera);
  grasp::capi::write_versioned(o, out, out->struct_size);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_camera_geometry_init(grasp_camera_geometry* geometry, uint32_t struct_size) {
  GRASP_CAPI_BEGIN
  const grasp_camera_geometry defaults = grasp::capi::to_c(grasp::CameraGeometry());
  grasp::capi::init_versioned(geometry, struct_size, defaults, "geometry");
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_measure_camera(grasp_ctx* ctx, const grasp_frame* frame, const double* grasp_point,
                                   grasp_camera_geometry* out) {
  GRASP_CAPI_BEGIN
  require_arg(ctx, "ctx");
  require_arg(out, "out");
  grasp::capi::check_out_size<grasp_camera_geometry>(out->struct_size, "out");
  const grasp::FrameRef view = grasp::capi::frame_view(frame);
  const grasp::PreprocessOptions po = ctx->preprocess_options();
  Eigen::Vector3d gp;
  if (grasp_point) gp = point3(grasp_point);
  const grasp::CameraGeometry g = grasp::measure_camera(view, grasp_point ? &gp : nullptr, po, ctx->impl.options().seed);
  grasp::capi::write_versioned(grasp::capi::to_c(g), out, out->struct_size);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_camera_mismatch(const grasp_camera_geometry* trained, const grasp_camera_geometry* capture,
                                    char* out, size_t size) {
  GRASP_CAPI_BEGIN
  require_arg(out, "out");
  grasp::require(size >= 1, "size must be at least 1");
  const grasp_camera_geometry defaults = grasp::capi::to_c(grasp::CameraGeometry());
  const grasp::CameraGeometry t = grasp::capi::recorded_from_c(read_versioned(trained, defaults, "trained"));
  const grasp::CameraGeometry c = grasp::capi::recorded_from_c(read_versioned(capture, defaults, "capture"));
  const std::string note = grasp::camera_mismatch(t, c);
  const size_t n = std::min(note.size(), size - 1);
  std::memcpy(out, note.data(), n);
  out[n] = '\0';
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_orient(grasp_ctx* ctx, const grasp_frame* frame, const double* grasp_point,
                           const grasp_orient_options* options, grasp_orient_result* out) {
  GRASP_CAPI_BEGIN
  require_arg(ctx, "ctx");
  require_arg(grasp_point, "grasp_point");
  require_arg(out, "out");
  grasp::capi::check_out_size<grasp_orient_result>(out->struct_size, "out");
  const grasp_orient_options oo_c = options ? read_versioned(options, kDefaultOrient, "options") : kDefaultOrient;
  const grasp::FrameRef view = grasp::capi::frame_view(frame);
  const Eigen::Vector3d gp = point3(grasp_point);
  const auto m = ctx->trained();
  const grasp::Model& model = *m;
  thread_local grasp::OrientWorkspace ws;
  thread_local grasp::OrientResult r;
  const grasp::HandFit hand = hand_of(oo_c);
  const grasp::Arm* arm = oo_c.arm ? &grasp::plugins::arm_impl(oo_c.arm) : nullptr;
  const grasp::OrientOptions oo = grasp::orient_options(arm, arm ? oo_c.ik_seed : nullptr, oo_c.ik_seed_count,
                                                        oo_c.paper_position != 0, hand, oo_c.min_class_probability);
  grasp::orient(model, view, gp, oo, ws, r);

  const grasp_orient_result o = to_c(r, model);
  grasp::capi::write_versioned(o, out, out->struct_size);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_model_save(const grasp_ctx* ctx, const char* path) {
  GRASP_CAPI_BEGIN
  require_arg(ctx, "ctx");
  require_arg(path, "path");
  grasp::save_model(*ctx->trained(), path);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_model_load(grasp_ctx* ctx, const char* path) {
  GRASP_CAPI_BEGIN
  require_arg(ctx, "ctx");
  require_arg(path, "path");
  ctx->replace(grasp::load_model(path));
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_fit_check(grasp_ctx* ctx, const grasp_frame* frame, const double pose[16],
                              const grasp_orient_options* hand, grasp_fit_result* out) {
  GRASP_CAPI_BEGIN
  require_arg(ctx, "ctx");
  require_arg(pose, "pose");
  require_arg(hand, "hand");
  require_arg(out, "out");
  grasp::capi::check_out_size<grasp_fit_result>(out->struct_size, "out");
  const grasp_orient_options h = read_versioned(hand, kDefaultOrient, "hand");
  const grasp::FrameRef view = grasp::capi::frame_view(frame);
  const Eigen::Matrix4d m = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(pose);
  thread_local grasp::OrientWorkspace ws;
  const grasp::PoseFit f = grasp::fit_check(view, m, hand_of(h), ctx->preprocess_options(), ctx->impl.options().seed, ws);
  grasp_fit_result o;
  std::memset(&o, 0, sizeof o);
  o.struct_size = out->struct_size;
  o.fits = f.fits ? 1u : 0u;
  o.touches = f.touches ? 1u : 0u;
  o.facing = f.facing ? 1u : 0u;
  o.points_between = f.between;
  o.object_points = uint32_t(ws.object.points.size());
  o.advance = f.advance;
  o.y_min = f.y_min;
  o.y_max = f.y_max;
  o.width = f.y_max - f.y_min;
  const Eigen::Vector3d mean = grasp::object_mean_in_input(ws.object);
  for (int i = 0; i < 3; ++i) o.object_mean[i] = mean[i];
  grasp::capi::write_versioned(o, out, out->struct_size);
  return GRASP_OK;
  GRASP_CAPI_END
}

}  // extern "C"
