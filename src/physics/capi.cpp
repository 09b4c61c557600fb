// The C ABI of libgrasp_physics (include/grasp/physics.h) over the judge (physics.h): argument
// checks, the scene read through libgrasp's public C ABI, failures turned into statuses.
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <new>
#include <string>

#include "physics/physics.h"

using namespace grasp::physics;

struct grasp_physics {
  explicit grasp_physics(const Options& o) : judge(o) {}
  Judge judge;
};

// The teacher's filter: a pool of judges (JudgePool) that many threads call at once.
struct grasp_physics_filter {
  explicit grasp_physics_filter(const Options& o) : pool(o) {}
  JudgePool pool;
};

namespace {

thread_local std::string t_error;

void check(int rc, const char* what) {
  if (rc != GRASP_OK) fail(rc, std::string(what) + ": " + grasp_error_message());
}

// The scene's object mesh and table, through libgrasp's C ABI.
SceneGeometry read_scene(const grasp_sim_scene* scene) {
  if (!scene) fail(GRASP_E_INVALID_ARGUMENT, "scene is NULL");
  const double* v = nullptr;
  const uint32_t* t = nullptr;
  uint32_t nv = 0, nt = 0;
  check(grasp_sim_scene_object_mesh(scene, &v, &nv, &t, &nt), "the scene's object");
  SceneGeometry g;
  g.vertices.resize(nv);
  for (uint32_t i = 0; i < nv; ++i) g.vertices[i] = Eigen::Vector3d(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
  g.triangles.resize(nt);
  for (uint32_t i = 0; i < nt; ++i) g.triangles[i] = {t[3 * i], t[3 * i + 1], t[3 * i + 2]};
  check(grasp_sim_scene_object_mass(scene, &g.mass), "the scene's object mass");
  check(grasp_sim_scene_table(scene, &g.table_height, g.table_center.data(), g.table_size.data()), "the scene's table");
  return g;
}

template <typename F>
int guarded(F&& f) {
  t_error.clear();
  try {
    f();
    return GRASP_OK;
  } catch (const Failure& e) {
    t_error = e.message;
    return e.status;
  } catch (const std::bad_alloc&) {
    t_error = "out of memory";
    return GRASP_E_NO_MEMORY;
  } catch (const std::exception& e) {
    t_error = e.what();
    return GRASP_E_INTERNAL;
  } catch (...) {
    t_error = "unknown error";
    return GRASP_E_INTERNAL;
  }
}

Eigen::Isometry3d object_pose_of(const grasp_sim_scene* scene) {
  double m[16];
  check(grasp_sim_scene_object_pose(scene, m), "the scene's object");
  return rigid_pose(m, "the object's pose");
}

// grasp_physics_result up to API minor 5: it ended with message.
constexpr uint32_t kResultSizeMinor5 = offsetof(grasp_physics_result, message) + sizeof(grasp_physics_result::message);
static_assert(offsetof(grasp_physics_result, message) == 56 && kResultSizeMinor5 == 248,
              "grasp_physics_result's minor-5 layout is frozen");
static_assert(offsetof(grasp_physics_result, closed_reason) == kResultSizeMinor5, "minor-6 fields are appended");
static_assert(offsetof(grasp_physics_options, contact_force) == offsetof(grasp_physics_options, collision_parts) + sizeof(uint32_t),
              "minor-6 options are appended");

// What a trial call reads, checked: the scene's geometry and object pose, the tool pose
// (read_input); for grasp_physics_trial*, *out must be a result of this library's size too.
struct TrialInput {
  SceneGeometry geometry;
  Eigen::Isometry3d object, tool;
};
TrialInput read_input(const grasp_sim_scene* scene, const double tool_pose[16]) {
  TrialInput in;
  in.tool = rigid_pose(tool_pose, "tool_pose");
  in.geometry = read_scene(scene);
  in.object = object_pose_of(scene);
  return in;
}
TrialInput trial_input(const grasp_physics* physics, const grasp_sim_scene* scene, const double tool_pose[16],
                       const grasp_physics_result* out) {
  if (!physics) fail(GRASP_E_INVALID_ARGUMENT, "physics is NULL");
  if (!out) fail(GRASP_E_INVALID_ARGUMENT, "out is NULL");
  if (out->struct_size != kResultSizeMinor5 && out->struct_size != sizeof(grasp_physics_result))
    fail(GRASP_E_VERSION, "out->struct_size " + std::to_string(out->struct_size) + " is not " +
                              std::to_string(sizeof(grasp_physics_result)) + " (or API minor 5's " +
                              std::to_string(kResultSizeMinor5) + ")");
  return read_input(scene, tool_pose);
}

// A plan's trial input, checked: its pose as trial_input reads a tool pose, its width.
struct PlanInput {
  TrialInput trial;
  TrialPlan plan;
};
PlanInput plan_input(const grasp_physics* physics, const grasp_sim_scene* scene, const grasp_eval_plan* plan,
                     const grasp_physics_result* out) {
  if (!plan) fail(GRASP_E_INVALID_ARGUMENT, "plan is NULL");
  if (plan->struct_size != sizeof(grasp_eval_plan))
    fail(GRASP_E_VERSION, "plan->struct_size " + std::to_string(plan->struct_size) + " is not sizeof(grasp_eval_plan), " +
                              std::to_string(sizeof(grasp_eval_plan)));
  if (plan->fits > 1) fail(GRASP_E_INVALID_ARGUMENT, "plan->fits must be 0 or 1");
  PlanInput in{trial_input(physics, scene, plan->pose, out), checked_plan(plan->width, plan->depth)};
  return in;
}

// An eval verdict's struct checked, and a trial's result as its verdict.
void check_verdict(const grasp_eval_verdict* out) {
  if (!out) fail(GRASP_E_INVALID_ARGUMENT, "out is NULL");
  if (out->struct_size != sizeof(grasp_eval_verdict))
    fail(GRASP_E_VERSION, "out->struct_size " + std::to_string(out->struct_size) + " is not sizeof(grasp_eval_verdict), " +
                              std::to_string(sizeof(grasp_eval_verdict)));
}
grasp_eval_verdict verdict_of(const grasp_physics_result& r) {
  grasp_eval_verdict v = GRASP_EVAL_VERDICT_INIT;
  v.held = r.reason;
  v.closed = r.closed_reason;
  v.mass = r.mass;
  std::snprintf(v.held_name, sizeof v.held_name, "%s", reason_name(r.reason));
  std::snprintf(v.closed_name, sizeof v.closed_name, "%s", closed_reason_name(r.closed_reason));
  std::snprintf(v.message, sizeof v.message, "%s", r.message);
  return v;
}

// A result written into the caller's struct, as much of it as its struct_size holds.
void write_result(const grasp_physics_result& r, grasp_physics_result* out) {
  const uint32_t size = out->struct_size;
  std::memcpy(out, &r, size);
  out->struct_size = size;
}

}  // namespace

extern "C" {

GRASP_API const char* grasp_physics_reason_name(int reason) { return reason_name(reason); }

GRASP_API const char* grasp_physics_closed_reason_name(int closed_reason) { return closed_reason_name(closed_reason); }

GRASP_API int grasp_physics_pad_capacity(const grasp_physics_options* options, double* out_newton_metres) {
  return guarded([&] {
    if (!out_newton_metres) fail(GRASP_E_INVALID_ARGUMENT, "out_newton_metres is NULL");
    *out_newton_metres = pad_capacity(checked_options(options));
  });
}

GRASP_API const char* grasp_physics_error_message(void) { return t_error.c_str(); }

GRASP_API int grasp_physics_create(grasp_physics** out, const grasp_physics_options* options) {
  return guarded([&] {
    if (!out) fail(GRASP_E_INVALID_ARGUMENT, "out is NULL");
    *out = new grasp_physics(checked_options(options));
  });
}

GRASP_API void grasp_physics_destroy(grasp_physics* physics) { delete physics; }

GRASP_API int grasp_physics_trial(grasp_physics* physics, const grasp_sim_scene* scene, const double tool_pose[16],
                                  grasp_physics_result* out) {
  return guarded([&] {
    const TrialInput in = trial_input(physics, scene, tool_pose, out);
    write_result(physics->judge.trial(in.geometry, in.object, in.tool), out);
  });
}

GRASP_API int grasp_physics_trial_recorded(grasp_physics* physics, const grasp_sim_scene* scene,
                                           const double tool_pose[16], double interval, grasp_physics_state* states,
                                           uint32_t capacity, uint32_t* out_count, grasp_physics_result* out) {
  return guarded([&] {
    if (!out_count) fail(GRASP_E_INVALID_ARGUMENT, "out_count is NULL");
    if (!states && capacity > 0) fail(GRASP_E_INVALID_ARGUMENT, "states is NULL with a capacity of " + std::to_string(capacity));
    const TrialInput in = trial_input(physics, scene, tool_pose, out);
    std::vector<grasp_physics_state> record;
    const grasp_physics_result r = physics->judge.trial(in.geometry, in.object, in.tool, {}, &record, interval);
    std::copy_n(record.begin(), std::min<size_t>(capacity, record.size()), states);
    *out_count = uint32_t(record.size());
    write_result(r, out);
  });
}

GRASP_API int grasp_physics_filter_create(grasp_physics_filter** out, const grasp_physics_options* options) {
  return guarded([&] {
    if (!out) fail(GRASP_E_INVALID_ARGUMENT, "out is NULL");
    *out = new grasp_physics_filter(checked_options(options));
  });
}

GRASP_API void grasp_physics_filter_destroy(grasp_physics_filter* filter) { delete filter; }

GRASP_API int grasp_physics_filter_keep(void* user, const grasp_sim_scene* scene, const double tool_pose[16]) {
  auto* filter = static_cast<grasp_physics_filter*>(user);
  bool held = false;
  const int rc = guarded([&] {
    if (!filter) fail(GRASP_E_INVALID_ARGUMENT, "filter is NULL");
    const TrialInput in = read_input(scene, tool_pose);
    const grasp_physics_result r = filter->pool.trial(in.geometry, in.object, in.tool);
    held = r.reason == GRASP_PHYSICS_OK;
  });
  return rc != GRASP_OK ? rc : held ? 1 : 0;
}

GRASP_API int grasp_physics_eval_judge(void* physics, const grasp_sim_scene* scene, const double tool_pose[16],
                                       grasp_eval_verdict* out) {
  return guarded([&] {
    auto* p = static_cast<grasp_physics*>(physics);
    grasp_physics_result r = GRASP_PHYSICS_RESULT_INIT;
    const TrialInput in = trial_input(p, scene, tool_pose, &r);
    check_verdict(out);
    *out = verdict_of(p->judge.trial(in.geometry, in.object, in.tool));
  });
}

GRASP_API int grasp_physics_trial_plan(grasp_physics* physics, const grasp_sim_scene* scene, const grasp_eval_plan* plan,
                                       grasp_physics_result* out) {
  return guarded([&] {
    const PlanInput in = plan_input(physics, scene, plan, out);
    write_result(physics->judge.trial(in.trial.geometry, in.trial.object, in.trial.tool, in.plan), out);
  });
}

GRASP_API int grasp_physics_eval_plan_judge(void* physics, const grasp_sim_scene* scene, const grasp_eval_plan* plan,
                                            grasp_eval_verdict* out) {
  return guarded([&] {
    auto* p = static_cast<grasp_physics*>(physics);
    grasp_physics_result r = GRASP_PHYSICS_RESULT_INIT;
    const PlanInput in = plan_input(p, scene, plan, &r);
    check_verdict(out);
    *out = verdict_of(p->judge.trial(in.trial.geometry, in.trial.object, in.trial.tool, in.plan));
  });
}

GRASP_API int grasp_physics_barrett_spread(const grasp_physics_options* options, double width, double depth,
                                           double* out_spread) {
  return guarded([&] {
    if (!out_spread) fail(GRASP_E_INVALID_ARGUMENT, "out_spread is NULL");
    *out_spread = barrett_spread(checked_options(options), checked_plan(width, depth));
  });
}

GRASP_API int grasp_physics_filter_counts(const grasp_physics_filter* filter, uint64_t* out_trials, uint64_t* out_held) {
  return guarded([&] {
    if (!filter) fail(GRASP_E_INVALID_ARGUMENT, "filter is NULL");
    if (out_trials) *out_trials = filter->pool.trials();
    if (out_held) *out_held = filter->pool.held();
  });
}

GRASP_API int grasp_physics_save_mjcf(grasp_physics* physics, const grasp_sim_scene* scene, const char* path) {
  return guarded([&] {
    if (!physics) fail(GRASP_E_INVALID_ARGUMENT, "physics is NULL");
    if (!path || !*path) fail(GRASP_E_INVALID_ARGUMENT, "path is NULL or empty");
    const std::string xml = physics->judge.mjcf(read_scene(scene));
    const std::string tmp = std::string(path) + ".tmp";
    {
      std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
      f << xml;
      if (!f.flush()) {
        std::remove(tmp.c_str());
        fail(GRASP_E_IO, std::string("cannot write ") + tmp);
      }
    }
    if (std::rename(tmp.c_str(), path) != 0) {
      std::remove(tmp.c_str());
      fail(GRASP_E_IO, std::string("cannot rename ") + tmp + " to " + path);
    }
  });
}

}  // extern "C"
