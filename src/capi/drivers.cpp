// extern "C" shims of the Drivers section of grasp.h: argument checks, then the plugin host.
#include <cstring>

#include "capi/structs.h"
#include "plugins/checks.h"
#include "plugins/host.h"

// plugin.h and grasp.h describe the same frames and joint counts.
static_assert(GRASP_PLUGIN_COORDS_BASE == GRASP_COORDS_BASE);
static_assert(GRASP_PLUGIN_COORDS_SENSOR == GRASP_COORDS_SENSOR);
static_assert(GRASP_PLUGIN_MAX_DOF == GRASP_MAX_DOF);
static_assert(GRASP_MAX_DOF == grasp::kMaxDof);
static_assert(sizeof(grasp_plugin_frame) >= sizeof(grasp_frame));

namespace {

using grasp::plugins::Kind;
using grasp::plugins::Library;

constexpr grasp_camera_info kDefaultCameraInfo = GRASP_CAMERA_INFO_INIT;
constexpr grasp_arm_info kDefaultArmInfo = GRASP_ARM_INFO_INIT;
constexpr grasp_driver_options kDefaultDriverOptions = GRASP_DRIVER_OPTIONS_INIT;
constexpr grasp::plugins::IsolationOptions kCoreIsolation{};

// The driver options' mode and timeouts (0: the core's defaults, plugins/isolated.h).
std::shared_ptr<Library> load_driver(const char* path_or_name, Kind kind, const grasp_driver_options* options) {
  const grasp_driver_options o =
      options ? grasp::capi::read_versioned(options, kDefaultDriverOptions, "options") : kDefaultDriverOptions;
  grasp::require(o.mode == GRASP_DRIVER_IN_PROCESS || o.mode == GRASP_DRIVER_ISOLATED,
                 "options->mode must be GRASP_DRIVER_IN_PROCESS or GRASP_DRIVER_ISOLATED");
  if (o.mode == GRASP_DRIVER_IN_PROCESS) return Library::load(path_or_name, kind);
  auto timeout = [](uint32_t v, uint32_t fallback, const char* name) {
    grasp::require(v <= 86400000u, std::string("options->") + name + " must be at most 86400000 ms (a day)");
    return v == 0 ? fallback : v;
  };
  grasp::plugins::IsolationOptions iso;
  iso.open_timeout_ms = timeout(o.open_timeout_ms, kCoreIsolation.open_timeout_ms, "open_timeout_ms");
  iso.call_timeout_ms = timeout(o.call_timeout_ms, kCoreIsolation.call_timeout_ms, "call_timeout_ms");
  iso.motion_timeout_ms = timeout(o.motion_timeout_ms, kCoreIsolation.motion_timeout_ms, "motion_timeout_ms");
  return Library::load_isolated(path_or_name, kind, iso);
}

std::string config_text(const char* config_json) {
  if (config_json == nullptr) return "{}";
  const size_t n = ::strnlen(config_json, GRASP_MAX_CONFIG_LENGTH + 1);
  grasp::require(n <= GRASP_MAX_CONFIG_LENGTH,
                 "config_json is longer than GRASP_MAX_CONFIG_LENGTH (" +
                     std::to_string(GRASP_MAX_CONFIG_LENGTH) + " bytes)");
  return std::string(config_json, n);
}

void check_count(const grasp_arm* arm, uint32_t count) {
  const uint32_t dof = grasp::plugins::arm_impl(arm).dof();
  grasp::require(count == dof, "q_count " + std::to_string(count) + " does not match the arm's dof " +
                                   std::to_string(dof));
}


// The bodies of grasp_camera_open(_v2) and grasp_arm_open(_v2) (each export names itself in
// its messages).
int open_camera(const char* path_or_name, const char* config_json, const grasp_driver_options* options,
                grasp_camera** out) {
  grasp::capi::require_arg(path_or_name, "path_or_name");
  grasp::capi::require_arg(out, "out");
  const std::string config = config_text(config_json);
  auto library = load_driver(path_or_name, Kind::kCamera, options);
  auto camera = std::make_unique<grasp_camera>();
  camera->name = library->name();
  camera->version = library->version();
  camera->path = library->path();
  camera->impl = std::make_unique<grasp::plugins::PluginCamera>(std::move(library), config);
  *out = camera.release();
  return GRASP_OK;
}

int open_arm(const char* path_or_name, const char* config_json, const grasp_driver_options* options,
             grasp_arm** out) {
  grasp::capi::require_arg(path_or_name, "path_or_name");
  grasp::capi::require_arg(out, "out");
  const std::string config = config_text(config_json);
  auto library = load_driver(path_or_name, Kind::kArm, options);
  auto arm = std::make_unique<grasp_arm>();
  arm->name = library->name();
  arm->version = library->version();
  arm->path = library->path();
  arm->impl = std::make_unique<grasp::plugins::PluginArm>(std::move(library), config);
  *out = arm.release();
  return GRASP_OK;
}

}  // namespace

extern "C" {

GRASP_API int grasp_camera_info_init(grasp_camera_info* info, uint32_t struct_size) {
  GRASP_CAPI_BEGIN
  grasp::capi::init_versioned(info, struct_size, kDefaultCameraInfo, "info");
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_driver_options_init(grasp_driver_options* options, uint32_t struct_size) {
  GRASP_CAPI_BEGIN
  grasp::capi::init_versioned(options, struct_size, kDefaultDriverOptions, "options");
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_camera_open(const char* path_or_name, const char* config_json, grasp_camera** out) {
  GRASP_CAPI_BEGIN
  return open_camera(path_or_name, config_json, nullptr, out);
  GRASP_CAPI_END
}

GRASP_API int grasp_camera_open_v2(const char* path_or_name, const char* config_json,
                                   const grasp_driver_options* options, grasp_camera** out) {
  GRASP_CAPI_BEGIN
  return open_camera(path_or_name, config_json, options, out);
  GRASP_CAPI_END
}

GRASP_API int grasp_camera_describe(grasp_camera* camera, grasp_camera_info* out_info) {
  GRASP_CAPI_BEGIN
  const auto& cam = grasp::plugins::plugin_camera(camera);
  grasp::capi::require_arg(out_info, "out_info");
  grasp::capi::check_out_size<grasp_camera_info>(out_info->struct_size, "out_info");
  const grasp_plugin_camera_info& d = cam.info();
  grasp_camera_info info = kDefaultCameraInfo;
  info.width = d.width;
  info.height = d.height;
  info.coords = d.coords;
  info.has_intrinsics = d.has_intrinsics;
  info.has_extrinsics = d.has_extrinsics;
  info.fx = d.fx;
  info.fy = d.fy;
  info.cx = d.cx;
  info.cy = d.cy;
  std::memcpy(info.extrinsics, d.extrinsics, sizeof(info.extrinsics));
  info.driver_name = camera->name.c_str();
  info.driver_version = camera->version.c_str();
  info.driver_path = camera->path.c_str();
  info.isolated = cam.library().isolated() ? 1u : 0u;
  info.driver_pid = int32_t(cam.library().process_id());
  grasp::capi::write_versioned(info, out_info, out_info->struct_size);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_camera_capture(grasp_camera* camera, grasp_frame* out_frame) {
  GRASP_CAPI_BEGIN
  auto& cam = grasp::plugins::plugin_camera(camera);
  grasp::capi::require_arg(out_frame, "out_frame");
  grasp::capi::check_out_size<grasp_frame>(out_frame->struct_size, "out_frame");
  const grasp_frame frame = cam.capture();
  grasp::capi::write_versioned(frame, out_frame, out_frame->struct_size);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API void grasp_camera_close(grasp_camera* camera) { delete camera; }

GRASP_API int grasp_arm_info_init(grasp_arm_info* info, uint32_t struct_size) {
  GRASP_CAPI_BEGIN
  grasp::capi::init_versioned(info, struct_size, kDefaultArmInfo, "info");
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_arm_open(const char* path_or_name, const char* config_json, grasp_arm** out) {
  GRASP_CAPI_BEGIN
  return open_arm(path_or_name, config_json, nullptr, out);
  GRASP_CAPI_END
}

GRASP_API int grasp_arm_open_v2(const char* path_or_name, const char* config_json,
                                const grasp_driver_options* options, grasp_arm** out) {
  GRASP_CAPI_BEGIN
  return open_arm(path_or_name, config_json, options, out);
  GRASP_CAPI_END
}

GRASP_API int grasp_arm_describe(grasp_arm* arm, grasp_arm_info* out_info) {
  GRASP_CAPI_BEGIN
  const auto& impl = grasp::plugins::plugin_arm(arm);
  grasp::capi::require_arg(out_info, "out_info");
  grasp::capi::check_out_size<grasp_arm_info>(out_info->struct_size, "out_info");
  const grasp_plugin_arm_info& d = impl.info();
  grasp_arm_info info = kDefaultArmInfo;
  info.dof = d.dof;
  std::memcpy(info.lower, d.lower, sizeof(info.lower));
  std::memcpy(info.upper, d.upper, sizeof(info.upper));
  std::memcpy(info.base, d.base, sizeof(info.base));
  std::memcpy(info.tool, d.tool, sizeof(info.tool));
  info.driver_ik = impl.driver_ik() ? 1u : 0u;
  info.can_set_teach_joints = impl.can_set_teach_joints() ? 1u : 0u;
  info.driver_name = arm->name.c_str();
  info.driver_version = arm->version.c_str();
  info.driver_path = arm->path.c_str();
  info.isolated = impl.library().isolated() ? 1u : 0u;
  info.driver_pid = int32_t(impl.library().process_id());
  grasp::capi::write_versioned(info, out_info, out_info->struct_size);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_arm_joint_name(grasp_arm* arm, uint32_t index, const char** out_name) {
  GRASP_CAPI_BEGIN
  const auto& impl = grasp::plugins::plugin_arm(arm);
  grasp::capi::require_arg(out_name, "out_name");
  const auto& names = impl.joint_names();
  grasp::require(index < names.size(), "joint index " + std::to_string(index) + " is out of range (the arm has " +
                                           std::to_string(names.size()) + " joints)");
  *out_name = names[index].c_str();
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_arm_fk(grasp_arm* arm, const double* q, uint32_t q_count, double* out_pose) {
  GRASP_CAPI_BEGIN
  const auto& impl = grasp::plugins::plugin_arm(arm);
  grasp::capi::require_arg(q, "q");
  grasp::capi::require_arg(out_pose, "out_pose");
  check_count(arm, q_count);
  grasp::plugins::from_matrix(impl.forward_kinematics(q), out_pose);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_arm_ik(grasp_arm* arm, const double* pose, const double* seed, double* out_q,
                           uint32_t q_count) {
  GRASP_CAPI_BEGIN
  const auto& impl = grasp::plugins::plugin_arm(arm);
  grasp::capi::require_arg(pose, "pose");
  grasp::capi::require_arg(out_q, "out_q");
  check_count(arm, q_count);
  grasp::require(grasp::plugins::is_rigid(pose),
                 "pose is not a rigid transform (finite, orthonormal rotation with det +1 within "
                 "1e-6, last row 0 0 0 1)");
  double q[GRASP_MAX_DOF];
  impl.inverse_kinematics(grasp::plugins::to_matrix(pose), seed, q);
  std::memcpy(out_q, q, q_count * sizeof(double));
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_arm_read_joints(grasp_arm* arm, double* out_q, uint32_t q_count) {
  GRASP_CAPI_BEGIN
  const auto& impl = grasp::plugins::plugin_arm(arm);
  grasp::capi::require_arg(out_q, "out_q");
  check_count(arm, q_count);
  double q[GRASP_MAX_DOF];
  impl.read_joints(q);
  std::memcpy(out_q, q, q_count * sizeof(double));
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_arm_move_to(grasp_arm* arm, const double* q, uint32_t q_count) {
  GRASP_CAPI_BEGIN
  auto& impl = grasp::plugins::plugin_arm(arm);
  grasp::capi::require_arg(q, "q");
  check_count(arm, q_count);
  impl.move_to(q);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_arm_teach(grasp_arm* arm, int on) {
  GRASP_CAPI_BEGIN
  grasp::plugins::plugin_arm(arm).set_teach(on != 0);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_arm_teach_set_joints(grasp_arm* arm, const double* q, uint32_t q_count) {
  GRASP_CAPI_BEGIN
  auto& impl = grasp::plugins::plugin_arm(arm);
  grasp::capi::require_arg(q, "q");
  check_count(arm, q_count);
  impl.teach_set_joints(q);
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API void grasp_arm_close(grasp_arm* arm) { delete arm; }

}  // extern "C"
