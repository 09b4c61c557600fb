#include "plugins/camera.h"

#include <cmath>

#include "core/error.h"
#include "core/frame.h"
#include "plugins/driver_call.h"
#include "plugins/checks.h"

namespace grasp::plugins {

PluginCamera::PluginCamera(std::shared_ptr<Library> library, const std::string& config_json)
    : library_(std::move(library)), api_(&library_->camera()) {
  const std::string who = library_->describe();
  handle_ = library_->open_handle(config_json);
  try {
    grasp_plugin_camera_info info{};
    info.struct_size = sizeof(info);
    check(api_->describe(handle_, &info), "describe");
    if (info.struct_size != sizeof(info))
      fail(Status::kPlugin, who + " describe changed struct_size to " + std::to_string(info.struct_size));
    if (info.width < 1 || info.width > kMaxFrameSide || info.height < 1 || info.height > kMaxFrameSide)
      fail(Status::kPlugin, who + " describe: frame size " + std::to_string(info.width) + "x" +
                                std::to_string(info.height) + " is outside 1.." + std::to_string(kMaxFrameSide));
    if (info.coords != GRASP_PLUGIN_COORDS_BASE && info.coords != GRASP_PLUGIN_COORDS_SENSOR)
      fail(Status::kPlugin, who + " describe: unknown coords " + std::to_string(info.coords));
    if (info.has_intrinsics > 1 || info.has_extrinsics > 1)
      fail(Status::kPlugin, who + " describe: has_intrinsics / has_extrinsics must be 0 or 1");
    if (info.has_intrinsics &&
        !(std::isfinite(info.fx) && info.fx > 0 && std::isfinite(info.fy) && info.fy > 0 &&
          std::isfinite(info.cx) && std::isfinite(info.cy)))
      fail(Status::kPlugin, who + " describe: intrinsics need finite fx, fy > 0 and finite cx, cy");
    if (info.has_extrinsics) {
      if (!is_rigid(info.extrinsics)) fail(Status::kPlugin, who + " describe: extrinsics is not a rigid transform");
      if (info.coords != GRASP_PLUGIN_COORDS_BASE)
        fail(Status::kPlugin, who + " describe: a camera with extrinsics must deliver base-frame coords");
    } else {
      from_matrix(Eigen::Matrix4d::Identity(), info.extrinsics);
    }
    if (!info.has_intrinsics) info.fx = info.fy = info.cx = info.cy = 0;
    info_ = info;
  } catch (...) {
    api_->close(handle_);
    throw;
  }
}

PluginCamera::~PluginCamera() { close(); }

void PluginCamera::close() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (handle_ != nullptr) api_->close(handle_);
  handle_ = nullptr;
}

void PluginCamera::check(int rc, const char* entry) const {
  check_driver_call(*library_, api_->last_error, handle_, rc, entry);
}

grasp_frame PluginCamera::capture() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (handle_ == nullptr) fail(Status::kInvalidArgument, "the camera is closed");
  const std::string who = library_->describe() + " capture";
  grasp_plugin_frame f{};
  f.struct_size = sizeof(f);
  check(api_->capture(handle_, &f), "capture");
  if (f.struct_size != sizeof(f)) fail(Status::kPlugin, who + " changed struct_size");
  if (f.width != info_.width || f.height != info_.height)
    fail(Status::kPlugin, who + " delivered a " + std::to_string(f.width) + "x" + std::to_string(f.height) +
                              " frame but describe said " + std::to_string(info_.width) + "x" +
                              std::to_string(info_.height));
  if (f.coords != info_.coords)
    fail(Status::kPlugin, who + " delivered coords " + std::to_string(f.coords) + " but describe said " +
                              std::to_string(info_.coords));
  if (f.xyz == nullptr) fail(Status::kPlugin, who + " delivered a frame with xyz NULL");
  if (reinterpret_cast<uintptr_t>(f.xyz) % alignof(float) != 0)
    fail(Status::kPlugin, who + " delivered xyz at an address not aligned to 4 bytes (floats)");
  const size_t xyz_row = size_t(f.width) * 3 * sizeof(float);
  const size_t xyz_stride = f.xyz_stride == 0 ? xyz_row : f.xyz_stride;
  if (xyz_stride < xyz_row || xyz_stride % sizeof(float) != 0)
    fail(Status::kPlugin, who + " delivered xyz_stride " + std::to_string(f.xyz_stride) +
                              " (need 0 or a multiple of 4 of at least " + std::to_string(xyz_row) + ")");
  if (f.rgb != nullptr && f.rgb_stride != 0 && f.rgb_stride < size_t(f.width) * 3)
    fail(Status::kPlugin, who + " delivered rgb_stride " + std::to_string(f.rgb_stride) +
                              " (need 0 or at least " + std::to_string(size_t(f.width) * 3) + ")");
  for (uint32_t v = 0; v < f.height; ++v) {
    const float* row = reinterpret_cast<const float*>(reinterpret_cast<const char*>(f.xyz) + v * xyz_stride);
    for (size_t k = 0; k < size_t(f.width) * 3; ++k)
      if (std::isinf(row[k]))
        fail(Status::kPlugin, who + " delivered an infinite coordinate at pixel (" + std::to_string(k / 3) +
                                  ", " + std::to_string(v) + "); unmeasured pixels must be NaN");
  }
  grasp_frame out = GRASP_FRAME_INIT;
  out.width = f.width;
  out.height = f.height;
  out.coords = f.coords;
  out.xyz = f.xyz;
  out.xyz_stride = xyz_stride;
  out.rgb = f.rgb;
  out.rgb_stride = f.rgb == nullptr ? 0 : (f.rgb_stride == 0 ? size_t(f.width) * 3 : f.rgb_stride);
  return out;
}

}  // namespace grasp::plugins
