// A camera driven by a plugin: open, describe, capture and close over a driver's table.
//
// Calls into the driver are serialised by one mutex per camera; every description and frame
// the driver returns is checked (sizes against the description, strides, NULL buffers,
// infinite coordinates) before it reaches the caller.
#pragma once

#include <memory>
#include <mutex>
#include <string>

#include "grasp/grasp.h"
#include "grasp/plugin.h"
#include "plugins/library.h"

namespace grasp::plugins {

class PluginCamera {
 public:
  // Opens a camera with the driver's open(config_json) and reads its description.
  PluginCamera(std::shared_ptr<Library> library, const std::string& config_json);
  ~PluginCamera();
  PluginCamera(const PluginCamera&) = delete;
  PluginCamera& operator=(const PluginCamera&) = delete;

  const grasp_plugin_camera_info& info() const { return info_; }
  const Library& library() const { return *library_; }

  // Captures the next frame. The returned description borrows driver memory: valid until the
  // next capture, close() or the camera's destruction. Throws Error on a driver failure or a
  // frame that does not match the description, kInvalidArgument after close().
  grasp_frame capture();

  // Closes the driver's handle now (the destructor does it otherwise); a second close is a
  // no-op. Frames it delivered are released.
  void close();

 private:
  void check(int rc, const char* entry) const;

  std::shared_ptr<Library> library_;
  const grasp_camera_plugin_api* api_ = nullptr;
  void* handle_ = nullptr;
  grasp_plugin_camera_info info_{};
  std::mutex mutex_;
};

}  // namespace grasp::plugins
