// extern "C" shims of include/grasp/sim.h over grasp::sim (src/sim): argument checks,
// struct conversions and the catch-all; no simulation logic.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "capi/handles.h"
#include "capi/camera_geometry.h"
#include "capi/sim_hand.h"
#include "capi/sim_handles.h"
#include "capi/structs.h"
#include "core/evaluation.h"
#include "grasp/sim.h"
#include "sim/grasp_check.h"
#include "sim/mesh_folder.h"
#include "sim/mesh_io.h"
#include "sim/render.h"
#include "sim/teacher.h"
#include "sim/training_set.h"

struct grasp_sim_mesh_folder {
  std::string dir;
  std::vector<grasp::sim::MeshFolderEntry> entries;
};

namespace {

namespace sim = grasp::sim;
using grasp::capi::from_hand;
using grasp::capi::read_versioned;
using grasp::capi::require_arg;

constexpr grasp_sim_builtin_info kDefaultBuiltinInfo = GRASP_SIM_BUILTIN_INFO_INIT;
constexpr grasp_sim_camera kDefaultCamera = GRASP_SIM_CAMERA_INIT;
constexpr grasp_sim_scene_options kDefaultSceneOptions = GRASP_SIM_SCENE_OPTIONS_INIT;
constexpr grasp_sim_noise kDefaultNoise = GRASP_SIM_NOISE_INIT;
constexpr grasp_sim_image kDefaultImage = GRASP_SIM_IMAGE_INIT;
constexpr grasp_sim_hand kDefaultHand = GRASP_SIM_HAND_INIT;
constexpr grasp_sim_grasp_result kDefaultGraspResult = GRASP_SIM_GRASP_RESULT_INIT;
constexpr grasp_sim_teacher_options kDefaultTeacherOptions = GRASP_SIM_TEACHER_OPTIONS_INIT;
static_assert(GRASP_SIM_EXECUTE_STANDOFF == grasp::sim::kExecuteStandoff);
constexpr grasp_sim_dataset_options kDefaultDatasetOptions = GRASP_SIM_DATASET_OPTIONS_INIT;

using RowMajor4 = Eigen::Matrix<double, 4, 4, Eigen::RowMajor>;

Eigen::Matrix4d read_matrix(const double* m) { return Eigen::Map<const RowMajor4>(m); }
void write_matrix(const Eigen::Matrix4d& in, double* out) {
  Eigen::Map<RowMajor4> m(out);
  m = in;
}

Eigen::Isometry3d read_rigid(const double* m, const char* what) {
  const Eigen::Matrix4d p = read_matrix(m);
  grasp::validate_rigid_pose(p, what);
  Eigen::Isometry3d t;
  t.matrix() = p;
  return t;
}

// The caller's demonstration filter as the teacher's keep judge: the C callback sees the
// taught scene wrapped (a copy per call, small beside a physics trial) and the pose.
std::function<bool(const sim::Scene&, const Eigen::Isometry3d&)> keep_of(grasp_sim_demo_filter_fn fn, void* user) {
  if (!fn) return {};
  return [fn, user](const sim::Scene& scene, const Eigen::Isometry3d& pose) {
    const grasp_sim_scene wrapped{scene};
    double m[16];
    write_matrix(pose.matrix(), m);
    const int rc = fn(user, &wrapped, m);
    if (rc < 0) {
      const bool known = rc >= int(grasp::Status::kUnknownObject);
      grasp::fail(known ? grasp::Status(rc) : grasp::Status::kInternal,
                  std::string("the demonstration filter failed with ") + grasp::status_name(rc));
    }
    return rc > 0;
  };
}

void require_reserved(uint32_t v, const char* name) {
  grasp::require(v == 0, std::string(name) + "->reserved must be 0");
}

sim::Camera to_camera(const grasp_sim_camera* in) {
  const grasp_sim_camera c = read_versioned(in, kDefaultCamera, "camera");
  require_reserved(c.reserved, "camera");
  sim::Camera out;
  out.width = c.width;
  out.height = c.height;
  out.fx = c.fx;
  out.fy = c.fy;
  out.cx = c.cx;
  out.cy = c.cy;
  out.baseline = c.baseline;
  out.pose = read_rigid(c.pose, "camera->pose");
  out.min_depth = c.min_depth;
  out.max_depth = c.max_depth;
  out.validate();
  return out;
}

grasp_sim_camera from_camera(const sim::Camera& c) {
  grasp_sim_camera out = kDefaultCamera;
  out.width = c.width;
  out.height = c.height;
  out.fx = c.fx;
  out.fy = c.fy;
  out.cx = c.cx;
  out.cy = c.cy;
  out.baseline = c.baseline;
  write_matrix(c.pose.matrix(), out.pose);
  out.min_depth = c.min_depth;
  out.max_depth = c.max_depth;
  return out;
}

// The grasp_sim_noise fields that are sim::NoiseParams fields of the same name and type; the
// flags (enabled, occlusion) and the model are converted by hand.
#define GRASP_SIM_NOISE_SAME_FIELDS(X)                                                             \
  X(sigma_disparity) X(grazing_start) X(grazing_end) X(dropout) X(edge_threshold) X(mixed_pixel) \
  X(speckle) X(speckle_min) X(speckle_max) X(max_disparity) X(window_border) X(disparity_step)   \
  X(depth_unit) X(dark_dropout) X(dark_threshold)
#define GRASP_COPY_FIELD(f) out.f = n.f;

sim::NoiseParams to_noise(const grasp_sim_noise* in) {
  const grasp_sim_noise n = read_versioned(in, kDefaultNoise, "noise");
  grasp::require(n.enabled <= 1, "noise->enabled must be 0 or 1");
  grasp::require(n.occlusion <= 1, "noise->occlusion must be 0 or 1");
  grasp::require(n.model <= GRASP_SIM_NOISE_ACTIVE_STEREO, "noise->model must be GRASP_SIM_NOISE_PASSIVE_STEREO or _ACTIVE_STEREO");
  grasp::require(n.reserved == 0, "noise->reserved must be 0");
  sim::NoiseParams out;
  GRASP_SIM_NOISE_SAME_FIELDS(GRASP_COPY_FIELD)
  out.enabled = n.enabled != 0;
  out.occlusion = n.occlusion != 0;
  out.model = static_cast<sim::NoiseModel>(n.model);
  out.validate();
  return out;
}

grasp_sim_noise from_noise(const sim::NoiseParams& n) {
  grasp_sim_noise out = kDefaultNoise;
  GRASP_SIM_NOISE_SAME_FIELDS(GRASP_COPY_FIELD)
  out.enabled = n.enabled ? 1u : 0u;
  out.occlusion = n.occlusion ? 1u : 0u;
  out.model = static_cast<uint32_t>(n.model);
  return out;
}
#undef GRASP_COPY_FIELD
#undef GRASP_SIM_NOISE_SAME_FIELDS

sim::Hand to_hand(const grasp_sim_hand* in) { return grasp::capi::read_hand(in); }

// Table and arm of scene options (NULL: defaults).
void apply_scene_options(const grasp_sim_scene_options* in, sim::Table* table, sim::ArmPlacement* arm) {
  const grasp_sim_scene_options o = in ? read_versioned(in, kDefaultSceneOptions, "options") : kDefaultSceneOptions;
  require_reserved(o.reserved, "options");
  table->height = o.table_height;
  table->center = Eigen::Vector2d(o.table_center[0], o.table_center[1]);
  table->size = Eigen::Vector2d(o.table_size[0], o.table_size[1]);
  table->validate();
  *arm = sim::arm_preset(o.arm ? o.arm : "wam");
}

const sim::Scene& checked(const grasp_sim_scene* scene) {
  require_arg(scene, "scene");
  return scene->impl;
}

void require_object(const sim::Scene& scene) {
  if (!scene.has_object()) grasp::fail(grasp::Status::kNoObject, "the scene has no object (grasp_sim_scene_set_object)");
}

// Writes `value` into the caller's versioned output struct (its struct_size decides how much).
template <class T>
void write_out(T* out, const T& value, const char* name) {
  require_arg(out, name);
  grasp::capi::check_out_size<T>(out->struct_size, name);
  grasp::capi::write_versioned(value, out, out->struct_size);
}

void copy_message(const std::string& msg, char* out, size_t size) {
  const size_t n = std::min(msg.size(), size - 1);
  std::memcpy(out, msg.data(), n);
  out[n] = '\0';
}

}  // namespace

grasp::sim::Hand grasp::capi::read_hand(const grasp_sim_hand* in) {
  if (in == nullptr) in = &kDefaultHand;
  const grasp_sim_hand h = read_versioned(in, kDefaultHand, "hand");
  require_reserved(h.reserved, "hand");
  grasp::sim::Hand out = hand_of(h);
  out.validate();
  return out;
}

extern "C" {

// ---- objects ------------------------------------------------------------------------------

GRASP_API int grasp_sim_builtin_info_init(grasp_sim_builtin_info* info, uint32_t struct_size) {
  GRASP_CAPI_BEGIN
  grasp::capi::init_versioned(info, struct_size, kDefaultBuiltinInfo, "info");
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_builtin_count(uint32_t* out_count) {
  GRASP_CAPI_BEGIN
  require_arg(out_count, "out_count");
  *out_count = static_cast<uint32_t>(sim::builtin_names().size());
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API double grasp_sim_rotation_error(double estimate, double truth, uint32_t symmetry) {
  return grasp::rotation_error(estimate, truth, symmetry);  // cannot throw
}

GRASP_API int grasp_sim_builtin_info_get(uint32_t index, grasp_sim_builtin_info* out_info) {
  GRASP_CAPI_BEGIN
  require_arg(out_info, "out_info");
  grasp::capi::check_out_size<grasp_sim_builtin_info>(out_info->struct_size, "out_info");
  const auto& names = sim::builtin_names();
  grasp::require(index < names.size(), "builtin index " + std::to_string(index) + " is out of range (there are " +
                                           std::to_string(names.size()) + ")");
  // Static per-process descriptions, so that the strings outlive every call.
  static const std::vector<sim::ObjectModel> models = [] {
    std::vector<sim::ObjectModel> m;
    for (const auto& n : sim::builtin_names()) m.push_back(sim::make_builtin(n));
    return m;
  }();
  const sim::ObjectModel& m = models[index];
  grasp_sim_builtin_info info = kDefaultBuiltinInfo;
  info.set = static_cast<uint32_t>(m.set);
  info.name = m.name.c_str();
  info.similar_to = m.similar_to.c_str();
  info.demos_per_view = m.demos_per_view;
  info.symmetry = m.symmetry;
  write_out(out_info, info, "out_info");
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_object_create_builtin(grasp_sim_object** out, const char* name) {
  GRASP_CAPI_BEGIN
  require_arg(out, "out");
  require_arg(name, "name");
  auto obj = std::make_unique<grasp_sim_object>();
  obj->model = std::make_shared<const sim::ObjectModel>(sim::make_builtin(name));
  *out = obj.release();
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_object_load(grasp_sim_object** out, const char* path, const char* name,
                                    const double correction[16], uint32_t flags) {
  GRASP_CAPI_BEGIN
  require_arg(out, "out");
  require_arg(path, "path");
  grasp::require((flags & ~GRASP_SIM_LOAD_RECENTER) == 0, "unknown flags " + std::to_string(flags));
  sim::MeshLoadOptions o;
  if (correction) {
    const Eigen::Matrix4d m = read_matrix(correction);
    grasp::require(m.allFinite() && m(3, 0) == 0 && m(3, 1) == 0 && m(3, 2) == 0 && m(3, 3) == 1,
                   "correction must be finite with the last row 0 0 0 1");
    o.correction.matrix() = m;
  }
  o.recenter = (flags & GRASP_SIM_LOAD_RECENTER) != 0;
  std::string object_name = name ? name : "";
  if (!name) {
    std::string p = path;
    const size_t slash = p.find_last_of('/');
    if (slash != std::string::npos) p = p.substr(slash + 1);
    const size_t dot = p.find_last_of('.');
    object_name = dot == std::string::npos || dot == 0 ? p : p.substr(0, dot);
  }
  grasp::require(!object_name.empty() && object_name.size() <= GRASP_MAX_NAME_LENGTH,
                 "object name must be 1.." + std::to_string(GRASP_MAX_NAME_LENGTH) + " bytes");
  auto obj = std::make_unique<grasp_sim_object>();
  obj->model = std::make_shared<const sim::ObjectModel>(sim::make_mesh_object(object_name, sim::load_mesh(path, o)));
  *out = obj.release();
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_object_create_mesh(grasp_sim_object** out, const char* name, const double* vertices,
                                           uint32_t vertex_count, const uint32_t* triangles,
                                           uint32_t triangle_count) {
  GRASP_CAPI_BEGIN
  require_arg(out, "out");
  require_arg(name, "name");
  require_arg(vertices, "vertices");
  require_arg(triangles, "triangles");
  grasp::require(vertex_count >= 3 && triangle_count >= 1, "a mesh needs at least 3 vertices and 1 triangle");
  const size_t len = std::strlen(name);
  grasp::require(len >= 1 && len <= GRASP_MAX_NAME_LENGTH,
                 "name must be 1.." + std::to_string(GRASP_MAX_NAME_LENGTH) + " bytes");
  sim::TriangleMesh mesh;
  mesh.vertices.reserve(vertex_count);
  for (uint32_t i = 0; i < vertex_count; ++i)
    mesh.vertices.emplace_back(vertices[3 * i], vertices[3 * i + 1], vertices[3 * i + 2]);
  mesh.triangles.reserve(triangle_count);
  for (uint32_t i = 0; i < triangle_count; ++i)
    mesh.triangles.push_back({triangles[3 * i], triangles[3 * i + 1], triangles[3 * i + 2]});
  auto obj = std::make_unique<grasp_sim_object>();
  obj->model = std::make_shared<const sim::ObjectModel>(sim::make_mesh_object(name, std::move(mesh)));
  *out = obj.release();
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API void grasp_sim_object_destroy(grasp_sim_object* object) { delete object; }

GRASP_API int grasp_sim_object_name(const grasp_sim_object* object, const char** out_name) {
  GRASP_CAPI_BEGIN
  require_arg(object, "object");
  require_arg(out_name, "out_name");
  *out_name = object->model->name.c_str();
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_object_geometry(const grasp_sim_object* object, uint32_t* out_triangles, double out_min[3],
                                        double out_max[3]) {
  GRASP_CAPI_BEGIN
  require_arg(object, "object");
  const Eigen::AlignedBox3d b = object->model->mesh.bounds();
  if (out_triangles) *out_triangles = static_cast<uint32_t>(object->model->mesh.triangle_count());
  for (int i = 0; i < 3; ++i) {
    if (out_min) out_min[i] = b.min()[i];
    if (out_max) out_max[i] = b.max()[i];
  }
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_object_save_obj(const grasp_sim_object* object, const char* path) {
  GRASP_CAPI_BEGIN
  require_arg(object, "object");
  require_arg(path, "path");
  sim::save_obj(object->model->mesh, path);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_object_set_mass(grasp_sim_object* object, double kg) {
  GRASP_CAPI_BEGIN
  require_arg(object, "object");
  object->model = sim::with_mass(*object->model, kg);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_object_mass(const grasp_sim_object* object, double* out_kg) {
  GRASP_CAPI_BEGIN
  require_arg(object, "object");
  require_arg(out_kg, "out_kg");
  *out_kg = object->model->mass;
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_mesh_folder_open(grasp_sim_mesh_folder** out, const char* dir) {
  GRASP_CAPI_BEGIN
  require_arg(out, "out");
  require_arg(dir, "dir");
  auto folder = std::make_unique<grasp_sim_mesh_folder>();
  folder->dir = dir;
  folder->entries = sim::read_mesh_folder(dir);
  *out = folder.release();
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API void grasp_sim_mesh_folder_close(grasp_sim_mesh_folder* folder) { delete folder; }

GRASP_API int grasp_sim_mesh_folder_count(const grasp_sim_mesh_folder* folder, uint32_t* out_count) {
  GRASP_CAPI_BEGIN
  require_arg(folder, "folder");
  require_arg(out_count, "out_count");
  *out_count = static_cast<uint32_t>(folder->entries.size());
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_mesh_folder_name(const grasp_sim_mesh_folder* folder, uint32_t index, const char** out_name) {
  GRASP_CAPI_BEGIN
  require_arg(folder, "folder");
  require_arg(out_name, "out_name");
  grasp::require(index < folder->entries.size(), "mesh index " + std::to_string(index) + " is out of range (" +
                                                     folder->dir + " holds " +
                                                     std::to_string(folder->entries.size()) + ")");
  *out_name = folder->entries[index].name.c_str();
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_mesh_folder_load(const grasp_sim_mesh_folder* folder, const char* name,
                                         grasp_sim_object** out) {
  GRASP_CAPI_BEGIN
  require_arg(folder, "folder");
  require_arg(name, "name");
  require_arg(out, "out");
  auto obj = std::make_unique<grasp_sim_object>();
  obj->model = sim::load_mesh_entry(sim::find_mesh(folder->entries, name, folder->dir));
  *out = obj.release();
  return GRASP_OK;
  GRASP_CAPI_END
}

// ---- cameras ------------------------------------------------------------------------------

GRASP_API int grasp_sim_camera_init(grasp_sim_camera* camera, uint32_t struct_size) {
  GRASP_CAPI_BEGIN
  grasp::capi::init_versioned(camera, struct_size, kDefaultCamera, "camera");
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_camera_preset(grasp_sim_camera* camera, const char* name) {
  GRASP_CAPI_BEGIN
  require_arg(camera, "camera");
  require_arg(name, "name");
  write_out(camera, from_camera(sim::camera_preset(name)), "camera");
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_camera_look_at(grasp_sim_camera* camera, const double eye[3], const double target[3]) {
  GRASP_CAPI_BEGIN
  require_arg(camera, "camera");
  require_arg(eye, "eye");
  require_arg(target, "target");
  grasp_sim_camera c = read_versioned(camera, kDefaultCamera, "camera");
  const Eigen::Vector3d e(eye[0], eye[1], eye[2]), t(target[0], target[1], target[2]);
  grasp::require(e.allFinite() && t.allFinite(), "eye and target must be finite");
  write_matrix(sim::look_at(e, t).matrix(), c.pose);
  grasp::capi::write_versioned(c, camera, camera->struct_size);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_camera_like(const grasp_camera_geometry* geometry, const grasp_sim_scene_options* scene,
                                    const double position[2], grasp_sim_camera* camera) {
  GRASP_CAPI_BEGIN
  require_arg(geometry, "geometry");
  require_arg(camera, "camera");
  const grasp_camera_geometry defaults = grasp::capi::to_c(grasp::CameraGeometry());
  const grasp::CameraGeometry g =
      grasp::capi::recorded_from_c(read_versioned(geometry, defaults, "geometry"));
  const sim::Camera base = to_camera(camera);
  sim::Table table;
  sim::ArmPlacement arm;
  apply_scene_options(scene, &table, &arm);
  const Eigen::Vector2d at = position ? Eigen::Vector2d(position[0], position[1]) : Eigen::Vector2d(0.6, 0.0);
  write_out(camera, from_camera(sim::camera_like(g, at, table.height, base)), "camera");
  return GRASP_OK;
  GRASP_CAPI_END
}

// ---- scenes -------------------------------------------------------------------------------

GRASP_API int grasp_sim_scene_options_init(grasp_sim_scene_options* options, uint32_t struct_size) {
  GRASP_CAPI_BEGIN
  grasp::capi::init_versioned(options, struct_size, kDefaultSceneOptions, "options");
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_scene_create(grasp_sim_scene** out, const grasp_sim_scene_options* options) {
  GRASP_CAPI_BEGIN
  require_arg(out, "out");
  auto scene = std::make_unique<grasp_sim_scene>();
  apply_scene_options(options, &scene->impl.table, &scene->impl.arm);
  *out = scene.release();
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API void grasp_sim_scene_destroy(grasp_sim_scene* scene) { delete scene; }

GRASP_API int grasp_sim_scene_set_object(grasp_sim_scene* scene, const grasp_sim_object* object, double x, double y,
                                         double theta) {
  GRASP_CAPI_BEGIN
  require_arg(scene, "scene");
  if (object == nullptr) {
    scene->impl.clear_object();
    return GRASP_OK;
  }
  scene->impl.set_object(object->model, x, y, theta);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_scene_object_pose(const grasp_sim_scene* scene, double out_pose[16]) {
  GRASP_CAPI_BEGIN
  const sim::Scene& s = checked(scene);
  require_arg(out_pose, "out_pose");
  require_object(s);
  write_matrix(s.object_pose().matrix(), out_pose);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_scene_set_object_pose(grasp_sim_scene* scene, const grasp_sim_object* object,
                                              const double pose[16]) {
  GRASP_CAPI_BEGIN
  require_arg(scene, "scene");
  require_arg(object, "object");
  require_arg(pose, "pose");
  scene->impl.set_object_pose(object->model, read_rigid(pose, "pose"));
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_scene_object_mass(const grasp_sim_scene* scene, double* out_kg) {
  GRASP_CAPI_BEGIN
  const sim::Scene& s = checked(scene);
  require_object(s);
  require_arg(out_kg, "out_kg");
  *out_kg = s.object().mass;
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_scene_object_mesh(const grasp_sim_scene* scene, const double** out_vertices,
                                          uint32_t* out_vertex_count, const uint32_t** out_triangles,
                                          uint32_t* out_triangle_count) {
  GRASP_CAPI_BEGIN
  const sim::Scene& s = checked(scene);
  require_object(s);
  const sim::TriangleMesh& mesh = s.object().mesh;
  static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double) && sizeof(std::array<uint32_t, 3>) == 3 * sizeof(uint32_t));
  if (out_vertices) *out_vertices = mesh.vertices.empty() ? nullptr : mesh.vertices.front().data();
  if (out_vertex_count) *out_vertex_count = static_cast<uint32_t>(mesh.vertices.size());
  if (out_triangles) *out_triangles = mesh.triangles.empty() ? nullptr : mesh.triangles.front().data();
  if (out_triangle_count) *out_triangle_count = static_cast<uint32_t>(mesh.triangles.size());
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_scene_table(const grasp_sim_scene* scene, double* out_height, double out_center[2],
                                    double out_size[2]) {
  GRASP_CAPI_BEGIN
  const sim::Scene& s = checked(scene);
  if (out_height) *out_height = s.table.height;
  if (out_center) std::copy(s.table.center.data(), s.table.center.data() + 2, out_center);
  if (out_size) std::copy(s.table.size.data(), s.table.size.data() + 2, out_size);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_scene_set_camera(grasp_sim_scene* scene, const grasp_sim_camera* camera) {
  GRASP_CAPI_BEGIN
  require_arg(scene, "scene");
  scene->impl.camera = to_camera(camera);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_scene_get_camera(const grasp_sim_scene* scene, grasp_sim_camera* out_camera) {
  GRASP_CAPI_BEGIN
  const sim::Scene& s = checked(scene);
  write_out(out_camera, from_camera(s.camera), "out_camera");
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_scene_arm(const grasp_sim_scene* scene, const char** out_preset, double out_base_pose[16]) {
  GRASP_CAPI_BEGIN
  const sim::Scene& s = checked(scene);
  if (out_preset) *out_preset = s.arm.preset.c_str();
  if (out_base_pose) write_matrix(s.arm.base_pose.matrix(), out_base_pose);
  return GRASP_OK;
  GRASP_CAPI_END
}

// ---- rendering ----------------------------------------------------------------------------

GRASP_API int grasp_sim_noise_init(grasp_sim_noise* noise, uint32_t struct_size) {
  GRASP_CAPI_BEGIN
  grasp::capi::init_versioned(noise, struct_size, kDefaultNoise, "noise");
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_noise_preset(grasp_sim_noise* noise, const char* name) {
  GRASP_CAPI_BEGIN
  require_arg(noise, "noise");
  require_arg(name, "name");
  // A struct without the model fields would silently turn every preset into the passive model.
  if (noise->struct_size < sizeof(grasp_sim_noise))
    grasp::fail(grasp::Status::kVersion, "noise->struct_size " + std::to_string(noise->struct_size) +
                                             " cannot hold a preset (API minor 7's " +
                                             std::to_string(sizeof(grasp_sim_noise)) + " bytes)");
  write_out(noise, from_noise(sim::noise_preset(name)), "noise");
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_image_init(grasp_sim_image* image, uint32_t struct_size) {
  GRASP_CAPI_BEGIN
  grasp::capi::init_versioned(image, struct_size, kDefaultImage, "image");
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_render(const grasp_sim_scene* scene, const grasp_sim_noise* noise, uint64_t seed,
                               grasp_sim_image* image, grasp_frame* out_frame) {
  GRASP_CAPI_BEGIN
  const sim::Scene& s = checked(scene);
  const grasp_sim_image img = read_versioned(image, kDefaultImage, "image");
  require_reserved(img.reserved, "image");
  if (out_frame) grasp::capi::check_out_size<grasp_frame>(out_frame->struct_size, "out_frame");
  const uint32_t W = s.camera.width, H = s.camera.height;
  grasp::require(img.width == W && img.height == H,
                 "image is " + std::to_string(img.width) + "x" + std::to_string(img.height) + ", the camera " +
                     std::to_string(W) + "x" + std::to_string(H));
  require_arg(img.xyz, "image->xyz");
  auto check_plane = [](const void* p, size_t stride, size_t row, size_t align, const char* name) {
    if (p == nullptr) return;
    grasp::require(stride == 0 || stride >= row, std::string("image->") + name + "_stride " + std::to_string(stride) +
                                                     " is smaller than a row (" + std::to_string(row) + " bytes)");
    grasp::require(reinterpret_cast<uintptr_t>(p) % align == 0 && stride % align == 0,
                   std::string("image->") + name + " or its stride is not aligned to " + std::to_string(align) +
                       " bytes");
  };
  check_plane(img.xyz, img.xyz_stride, size_t(W) * 12, alignof(float), "xyz");
  check_plane(img.rgb, img.rgb_stride, size_t(W) * 3, 1, "rgb");
  check_plane(img.label, img.label_stride, size_t(W), 1, "label");
  check_plane(img.depth, img.depth_stride, size_t(W) * 4, alignof(float), "depth");
  sim::NoiseParams params;
  const bool noisy = noise != nullptr;
  if (noisy) params = to_noise(noise);
  sim::RenderTargets t;
  t.xyz = img.xyz;
  t.xyz_stride = img.xyz_stride;
  t.rgb = img.rgb;
  t.rgb_stride = img.rgb_stride;
  t.label = img.label;
  t.label_stride = img.label_stride;
  t.depth = img.depth;
  t.depth_stride = img.depth_stride;
  sim::render_into(s, noisy ? &params : nullptr, seed, t);
  if (out_frame) {
    grasp_frame f = GRASP_FRAME_INIT;
    f.width = W;
    f.height = H;
    f.coords = GRASP_COORDS_BASE;
    f.xyz = img.xyz;
    f.xyz_stride = img.xyz_stride ? img.xyz_stride : size_t(W) * 12;
    f.rgb = img.rgb;
    f.rgb_stride = img.rgb ? (img.rgb_stride ? img.rgb_stride : size_t(W) * 3) : 0;
    grasp::capi::write_versioned(f, out_frame, out_frame->struct_size);
  }
  return GRASP_OK;
  GRASP_CAPI_END
}

// ---- grasp check --------------------------------------------------------------------------

GRASP_API int grasp_sim_hand_init(grasp_sim_hand* hand, uint32_t struct_size) {
  GRASP_CAPI_BEGIN
  grasp::capi::init_versioned(hand, struct_size, kDefaultHand, "hand");
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_hand_preset(grasp_sim_hand* hand, const char* name) {
  GRASP_CAPI_BEGIN
  require_arg(hand, "hand");
  require_arg(name, "name");
  write_out(hand, from_hand(sim::hand_preset(name)), "hand");
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API const char* grasp_sim_grasp_reason_name(int reason) {
  if (reason < 0 || reason > GRASP_SIM_GRASP_TURNS) return "unknown";
  return sim::failure_name(static_cast<sim::GraspFailure>(reason));
}

GRASP_API int grasp_sim_grasp_result_init(grasp_sim_grasp_result* result, uint32_t struct_size) {
  GRASP_CAPI_BEGIN
  grasp::capi::init_versioned(result, struct_size, kDefaultGraspResult, "result");
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_check_grasp(const grasp_sim_scene* scene, const grasp_sim_hand* hand, const double pose[16],
                                    grasp_sim_grasp_result* out_result) {
  GRASP_CAPI_BEGIN
  const sim::Scene& s = checked(scene);
  require_arg(pose, "pose");
  require_arg(out_result, "out_result");
  grasp::capi::check_out_size<grasp_sim_grasp_result>(out_result->struct_size, "out_result");
  const sim::Hand h = to_hand(hand);
  const Eigen::Isometry3d T = read_rigid(pose, "pose");
  require_object(s);
  const sim::GraspCheckResult r = sim::check_grasp(s, h, T);
  grasp_sim_grasp_result o = kDefaultGraspResult;
  o.reason = static_cast<int32_t>(r.reason);
  o.width = r.width;
  for (int k = 0; k < 2; ++k) {
    for (int i = 0; i < 3; ++i) {
      o.contact[k][i] = r.contact[k][i];
      o.normal[k][i] = r.normal[k][i];
    }
    o.normal_angle[k] = r.angle[k];
  }
  copy_message(r.message, o.message, sizeof(o.message));
  o.mass = r.mass;
  for (int i = 0; i < 3; ++i) o.centre_of_mass[i] = r.centre_of_mass[i];
  o.load_share = r.load_share;
  o.torque = r.torque;
  o.torque_capacity = r.torque_capacity;
  write_out(out_result, o, "out_result");
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_approach(const grasp_sim_scene* scene, const grasp_sim_hand* hand, const double pose[16],
                                 double standoff, double out_pose[16]) {
  GRASP_CAPI_BEGIN
  const sim::Scene& s = checked(scene);
  require_arg(pose, "pose");
  require_arg(out_pose, "out_pose");
  const sim::Hand h = to_hand(hand);
  const Eigen::Isometry3d T = read_rigid(pose, "pose");
  require_object(s);
  const std::optional<Eigen::Isometry3d> placed = sim::approach_until_contact(s, h, T, standoff);
  if (!placed) grasp::fail(grasp::Status::kNoObject, "the palm's path along the approach axis misses the object");
  write_matrix(placed->matrix(), out_pose);
  return GRASP_OK;
  GRASP_CAPI_END
}

// ---- teacher ------------------------------------------------------------------------------

GRASP_API int grasp_sim_teacher_options_init(grasp_sim_teacher_options* options, uint32_t struct_size) {
  GRASP_CAPI_BEGIN
  grasp::capi::init_versioned(options, struct_size, kDefaultTeacherOptions, "options");
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_teach(const grasp_sim_scene* scene, const grasp_sim_teacher_options* options,
                              double* out_poses, uint32_t capacity, uint32_t* out_count) {
  GRASP_CAPI_BEGIN
  const sim::Scene& s = checked(scene);
  require_arg(out_poses, "out_poses");
  require_arg(out_count, "out_count");
  grasp::require(capacity >= 1, "capacity must be at least 1");
  const grasp_sim_teacher_options o =
      options ? read_versioned(options, kDefaultTeacherOptions, "options") : kDefaultTeacherOptions;
  require_reserved(o.reserved, "options");
  sim::TeacherOptions t;
  t.count = o.count;
  t.seed = o.seed;
  t.max_attempts = o.max_attempts;
  t.max_heading = o.max_heading;
  t.cone_share = o.cone_share;
  t.yaw_margin = o.yaw_margin;
  t.hand = to_hand(o.hand);
  t.keep = keep_of(o.demo_filter, o.demo_filter_user_data);
  require_reserved(o.reserved2, "options");
  t.certain_load = o.demo_filter_certain_load;
  t.keep_calls = o.demo_filter_calls;
  require_object(s);
  const uint32_t wanted = t.count ? t.count : s.object().demos_per_view;
  t.count = std::min(wanted, capacity);
  const std::vector<Eigen::Isometry3d> poses = sim::teach(s, t);
  for (size_t i = 0; i < poses.size(); ++i) write_matrix(poses[i].matrix(), out_poses + 16 * i);
  *out_count = static_cast<uint32_t>(poses.size());
  return GRASP_OK;
  GRASP_CAPI_END
}

// ---- training sets ------------------------------------------------------------------------

GRASP_API int grasp_sim_dataset_options_init(grasp_sim_dataset_options* options, uint32_t struct_size) {
  GRASP_CAPI_BEGIN
  grasp::capi::init_versioned(options, struct_size, kDefaultDatasetOptions, "options");
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_sim_generate_dataset(grasp_dataset* dataset, const grasp_sim_object* const* objects,
                                         const char* const* class_names, uint32_t object_count,
                                         const grasp_sim_dataset_options* options, uint32_t* out_views,
                                         uint32_t* out_demonstrations) {
  GRASP_CAPI_BEGIN
  require_arg(dataset, "dataset");
  grasp::require((objects == nullptr) == (object_count == 0),
                 "objects must be NULL exactly when object_count is 0 (the built-in training objects)");
  const grasp_sim_dataset_options o =
      options ? read_versioned(options, kDefaultDatasetOptions, "options") : kDefaultDatasetOptions;
  grasp::require(o.noisy <= 1, "options->noisy must be 0 or 1");
  require_reserved(o.reserved, "options");
  sim::TrainingSetOptions t;
  t.views = o.view_count;
  t.demo_stride = o.demo_stride;
  t.noisy = o.noisy != 0;
  t.position = Eigen::Vector2d(o.position[0], o.position[1]);
  t.seed = o.seed;
  t.demo_scale = o.demo_scale;
  t.noise = to_noise(o.noise ? o.noise : &kDefaultNoise);
  t.camera = to_camera(o.camera ? o.camera : &kDefaultCamera);
  apply_scene_options(o.scene, &t.table, &t.arm);
  t.hand = to_hand(o.hand);
  t.threads = o.threads;
  t.keep = keep_of(o.demo_filter, o.demo_filter_user_data);
  require_reserved(o.reserved2, "options");
  t.certain_load = o.demo_filter_certain_load;
  t.keep_calls = o.demo_filter_calls;
  if (o.progress) {
    const grasp_sim_progress_fn fn = o.progress;
    void* user = o.progress_user_data;
    t.progress = [fn, user](uint32_t done, uint32_t total) { return fn(done, total, user) == 0; };
  }
  std::vector<sim::TrainingObject> list;
  if (object_count == 0) {
    list = sim::builtin_training_objects();
  } else {
    for (uint32_t i = 0; i < object_count; ++i) {
      grasp::require(objects[i] != nullptr, "objects[" + std::to_string(i) + "] is NULL");
      std::string name;
      if (class_names) {
        grasp::require(class_names[i] != nullptr && class_names[i][0] != '\0',
                       "class_names[" + std::to_string(i) + "] is NULL or empty");
        name = class_names[i];
      }
      list.push_back({objects[i]->model, name});
    }
  }
  if (object_count == 0 && class_names)
    for (size_t i = 0; i < list.size(); ++i) {
      grasp::require(class_names[i] != nullptr && class_names[i][0] != '\0',
                     "class_names[" + std::to_string(i) + "] is NULL or empty");
      list[i].class_name = class_names[i];
    }
  const sim::TrainingSetSummary summary = sim::generate_training_set(dataset->impl, list, t);
  if (out_views) *out_views = summary.views;
  if (out_demonstrations) *out_demonstrations = summary.demonstrations;
  return GRASP_OK;
  GRASP_CAPI_END
}

}  // extern "C"
