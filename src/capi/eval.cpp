// extern "C" shims of include/grasp/eval.h over grasp::eval (src/eval): argument checks,
// struct conversions and the catch-all; the protocol itself lives in src/eval.
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "capi/handles.h"
#include "capi/sim_handles.h"
#include "capi/structs.h"
#include "core/captures.h"
#include "core/evaluation.h"
#include "core/hand_fit.h"
#include "eval/experiments.h"
#include "eval/real_captures.h"
#include "grasp/eval.h"
#include "plugins/host.h"

struct grasp_eval_runner {
  grasp_sim_scene scene;  // the runner's copy; the judge callback sees this handle
  std::unique_ptr<grasp::eval::TrialRunner> impl;
};

struct grasp_eval_document {
  std::string json;
};

namespace {

namespace ev = grasp::eval;
using grasp::capi::read_versioned;
using grasp::capi::require_arg;

constexpr grasp_eval_runner_options kDefaultRunnerOptions = GRASP_EVAL_RUNNER_OPTIONS_INIT;

static_assert(offsetof(grasp_eval_verdict, held) == 4);
static_assert(offsetof(grasp_eval_verdict, mass) == 16);
static_assert(offsetof(grasp_eval_verdict, held_name) == 24);
static_assert(offsetof(grasp_eval_verdict, closed_name) == 56);
static_assert(offsetof(grasp_eval_verdict, message) == 88);
static_assert(sizeof(grasp_eval_verdict) == 280);
static_assert(offsetof(grasp_eval_runner_options, seed) == 8);
static_assert(offsetof(grasp_eval_runner_options, arm) == 16);
static_assert(offsetof(grasp_eval_runner_options, judge) == 24);
static_assert(offsetof(grasp_eval_runner_options, hand) == 40);
static_assert(offsetof(grasp_eval_runner_options, prefer_centred) == 48);
static_assert(offsetof(grasp_eval_runner_options, plan_judge) == 56);
static_assert(sizeof(grasp_eval_runner_options) == 64);
static_assert(offsetof(grasp_eval_plan, pose) == 8);
static_assert(offsetof(grasp_eval_plan, width) == 136);
static_assert(offsetof(grasp_eval_plan, depth) == 144);
static_assert(sizeof(grasp_eval_plan) == 152);
static_assert(offsetof(grasp_eval_trial, x) == 16);
static_assert(offsetof(grasp_eval_trial, render_seed) == 40);
static_assert(offsetof(grasp_eval_trial, class_name) == 48);
static_assert(offsetof(grasp_eval_trial, pose) == 88);
static_assert(offsetof(grasp_eval_trial, ik_status) == 216);
static_assert(offsetof(grasp_eval_trial, failure) == 240);
static_assert(sizeof(grasp_eval_trial) == 248);

// A NUL-terminated copy of a fixed-size C string field.
std::string field(const char* s, size_t size) { return std::string(s, strnlen(s, size)); }

// The caller's judge as the runner's: the callback sees the runner's scene handle, and the
// plan (plan_fn) or its pose (fn).
ev::PhysicsJudge judge_of(grasp_eval_judge_fn fn, grasp_eval_plan_judge_fn plan_fn, void* user,
                          const grasp_sim_scene* handle) {
  if (!fn && !plan_fn) return {};
  return [fn, plan_fn, user, handle](const grasp::sim::Scene&, const ev::Plan& plan) {
    grasp_eval_plan p = GRASP_EVAL_PLAN_INIT;
    for (int i = 0; i < 16; ++i) p.pose[i] = plan.pose(i / 4, i % 4);
    p.fits = plan.fits ? 1u : 0u;
    p.width = plan.width;
    p.depth = plan.depth;
    grasp_eval_verdict v = GRASP_EVAL_VERDICT_INIT;
    const int rc = plan_fn ? plan_fn(user, handle, &p, &v) : fn(user, handle, p.pose, &v);
    if (rc < 0) {
      const bool known = rc >= int(grasp::Status::kUnknownObject);
      grasp::fail(known ? grasp::Status(rc) : grasp::Status::kInternal,
                  std::string("the physics judge failed with ") + grasp::status_name(rc));
    }
    ev::PhysicsVerdict out;
    out.held = v.held;
    out.closed = v.closed;
    out.mass = v.mass;
    out.held_name = field(v.held_name, sizeof v.held_name);
    out.closed_name = field(v.closed_name, sizeof v.closed_name);
    out.message = field(v.message, sizeof v.message);
    return out;
  };
}

ev::TrialRunner& checked(grasp_eval_runner* runner) {
  require_arg(runner, "runner");
  return *runner->impl;
}

// The objects of an experiment, checked (none: count 0, objects may then be NULL).
std::vector<ev::NamedObject> objects_of(const grasp_eval_object* objects, uint32_t count) {
  if (count > 0) require_arg(objects, "objects");
  std::vector<ev::NamedObject> out;
  for (uint32_t i = 0; i < count; ++i) {
    const std::string at = "objects[" + std::to_string(i) + "]";
    grasp::require(objects[i].object != nullptr, at + ".object is NULL");
    grasp::require(objects[i].name != nullptr && objects[i].name[0] != '\0', at + ".name is NULL or empty");
    out.push_back({objects[i].object->model, objects[i].name, objects[i].similar_to ? objects[i].similar_to : ""});
  }
  return out;
}

void give(const nlohmann::json& doc, grasp_eval_document** out) {
  auto d = std::make_unique<grasp_eval_document>();
  d->json = doc.dump();
  *out = d.release();
}

}  // namespace

extern "C" {

GRASP_API int grasp_eval_runner_options_init(grasp_eval_runner_options* options, uint32_t struct_size) {
  GRASP_CAPI_BEGIN
  grasp::capi::init_versioned(options, struct_size, kDefaultRunnerOptions, "options");
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_eval_runner_create(grasp_eval_runner** out, const grasp_ctx* ctx, const grasp_sim_scene* scene,
                                       const grasp_eval_runner_options* options) {
  GRASP_CAPI_BEGIN
  require_arg(out, "out");
  require_arg(ctx, "ctx");
  require_arg(scene, "scene");
  const grasp_eval_runner_options o =
      options ? read_versioned(options, kDefaultRunnerOptions, "options") : kDefaultRunnerOptions;
  grasp::require(o.fit_check <= 1, "options->fit_check must be 0 or 1");
  auto model = ctx->trained();
  auto r = std::make_unique<grasp_eval_runner>();
  r->scene.impl = scene->impl;
  r->scene.impl.clear_object();
  ev::RunnerOptions ro;
  ro.seed = o.seed;
  ro.fit_check = o.fit_check != 0;
  ro.arm = o.arm ? &grasp::plugins::arm_impl(o.arm) : nullptr;
  ro.hand = grasp::capi::read_hand(o.hand);
  // At most the fit check's candidates (HandFit's default, the runner's).
  grasp::require(o.prefer_centred <= grasp::HandFit().candidates,
                 "options->prefer_centred must be 0.." + std::to_string(grasp::HandFit().candidates));
  grasp::require(o.reserved == 0, "options->reserved must be 0");
  ro.prefer_centred = o.prefer_centred;
  grasp::require(!(o.judge && o.plan_judge), "options->judge and options->plan_judge are both set: give one");
  ro.physics = judge_of(o.judge, o.plan_judge, o.judge_user_data, &r->scene);
  r->impl = std::make_unique<ev::TrialRunner>(std::move(model), r->scene.impl, std::move(ro));
  *out = r.release();
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API void grasp_eval_runner_destroy(grasp_eval_runner* runner) { delete runner; }

GRASP_API const char* grasp_eval_document_json(const grasp_eval_document* document) {
  return document ? document->json.c_str() : nullptr;
}

GRASP_API void grasp_eval_document_destroy(grasp_eval_document* document) { delete document; }

GRASP_API int grasp_eval_leave_one_out(const grasp_ctx* ctx, const grasp_dataset* dataset, double view_step_deg,
                                       grasp_eval_document** out) {
  GRASP_CAPI_BEGIN
  require_arg(ctx, "ctx");
  require_arg(dataset, "dataset");
  require_arg(out, "out");
  grasp::require(view_step_deg > 0 && view_step_deg <= 360, "view_step_deg must be in (0, 360]");
  give(ev::leave_one_out(dataset->impl, grasp::TrainOptions(), ctx->impl.options().seed, view_step_deg), out);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_eval_random_placements(grasp_eval_runner* runner, const grasp_eval_object* objects, uint32_t count,
                                           uint32_t placements, double view_step_deg, grasp_eval_document** out) {
  GRASP_CAPI_BEGIN
  ev::TrialRunner& r = checked(runner);
  require_arg(out, "out");
  const auto named = objects_of(objects, count);
  grasp::require(placements >= 1, "placements must be at least 1");
  grasp::require(view_step_deg > 0 && view_step_deg <= 360, "view_step_deg must be in (0, 360]");
  give(ev::random_placements(r, named, int(placements), view_step_deg), out);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_eval_novel_objects(grasp_eval_runner* runner, const grasp_eval_object* objects, uint32_t count,
                                       uint32_t trials, grasp_eval_document** out) {
  GRASP_CAPI_BEGIN
  ev::TrialRunner& r = checked(runner);
  require_arg(out, "out");
  const auto named = objects_of(objects, count);
  grasp::require(trials >= 1, "trials must be at least 1");
  give(ev::novel_objects(r, named, int(trials)), out);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_eval_grasp_trials(grasp_eval_runner* runner, uint32_t group, const grasp_eval_object* objects,
                                      uint32_t count,
                                      uint32_t rotations, grasp_eval_trial_fn observer, void* user_data,
                                      grasp_eval_document** out) {
  GRASP_CAPI_BEGIN
  ev::TrialRunner& r = checked(runner);
  require_arg(out, "out");
  const auto named = objects_of(objects, count);
  grasp::require(rotations >= 1 && rotations <= 3600, "rotations must be 1..3600");
  grasp::require(group <= GRASP_EVAL_COMPLETELY_NOVEL,
                 "group must be GRASP_EVAL_TRAINED, _SIMILAR_NOVEL or _COMPLETELY_NOVEL");
  ev::TrialObserver watch;
  if (observer)
    watch = [&](size_t object, int k, const ev::Trial& t) {
      grasp_eval_trial c;
      std::memset(&c, 0, sizeof c);
      c.struct_size = sizeof c;
      c.object = uint32_t(object);
      c.index = uint32_t(k);
      c.oriented = t.oriented ? 1 : 0;
      c.x = t.x, c.y = t.y, c.theta = t.theta;
      c.render_seed = t.render_seed;
      c.class_name = t.cls.c_str();
      c.alpha_g = t.alpha_g;
      std::copy(t.p_g, t.p_g + 3, c.grasp_point);
      std::copy(t.pose, t.pose + 16, c.pose);
      c.ik_status = int32_t(t.ik);
      c.grasp = t.grasp;
      c.held = t.physics.held;
      c.closed = t.physics.closed;
      c.success = t.success() ? 1 : 0;
      c.failure = t.failure.c_str();
      if (observer(user_data, &c) != 0) grasp::fail(grasp::Status::kCancelled, "the trial observer stopped the run");
    };
  give(ev::grasp_trials(r, ev::Group(group), named, int(rotations), watch), out);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_eval_timing(const grasp_eval_runner* runner, grasp_eval_document** out) {
  GRASP_CAPI_BEGIN
  require_arg(runner, "runner");
  require_arg(out, "out");
  give(ev::timing(*runner->impl), out);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_eval_capture_point(const grasp_ctx* ctx, const grasp_frame* frame, double out_point[3]) {
  GRASP_CAPI_BEGIN
  require_arg(ctx, "ctx");
  require_arg(out_point, "out_point");
  const grasp::FrameRef view = grasp::capi::frame_view(frame);
  const Eigen::Vector3d p = grasp::capture_grasp_point(view, ctx->preprocess_options(), ctx->impl.options().seed);
  for (int i = 0; i < 3; ++i) out_point[i] = p[i];
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_eval_labelled_captures(const char* dir, grasp_eval_document** out) {
  GRASP_CAPI_BEGIN
  require_arg(dir, "dir");
  require_arg(out, "out");
  std::vector<std::string> unlabelled;
  nlohmann::json captures = nlohmann::json::array();
  for (const grasp::LabelledCapture& c : grasp::labelled_captures(dir, &unlabelled))
    captures.push_back({{"name", c.name},
                        {"path", c.path},
                        {"label", c.label},
                        {"grasp_point", c.has_point ? nlohmann::json({c.point[0], c.point[1], c.point[2]})
                                                    : nlohmann::json(nullptr)}});
  give({{"captures", captures}, {"unlabelled", unlabelled}}, out);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_eval_real_captures(const grasp_ctx* ctx, const char* dir, double min_class_probability,
                                       grasp_eval_document** out) {
  GRASP_CAPI_BEGIN
  require_arg(ctx, "ctx");
  require_arg(dir, "dir");
  require_arg(out, "out");
  grasp::require(min_class_probability >= 0 && min_class_probability < 1, "min_class_probability must be in [0, 1)");
  give(ev::real_captures(*ctx->trained(), dir, min_class_probability, ctx->impl.options().seed), out);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API uint32_t grasp_eval_symmetry_order(const char* name) {
  try {
    return name ? uint32_t(ev::symmetry_order(name)) : 1u;
  } catch (...) {
    return 1u;
  }
}

GRASP_API double grasp_eval_rotation_error_deg(const char* name, double estimate, double truth) {
  try {
    return ev::rotation_error_deg(name ? name : "", estimate, truth);
  } catch (...) {
    return -1;
  }
}

GRASP_API int grasp_eval_within_step(double error_deg, double step_deg) {
  return ev::within_one_step(error_deg, step_deg) ? 1 : 0;
}

}  // extern "C"
