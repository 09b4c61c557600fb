// Isolated mode: a driver run in a child process (grasp-driver-host), so that a driver that
// crashes, aborts, calls exit() or hangs cannot take its host down.
//
// The child loads the driver with the same handshake checks as in-process loading and serves
// one handle; the library reaches it through the proxy function tables below, which have the
// driver's own table's shape, so PluginCamera and PluginArm check every value the same way in
// both modes. Frames cross by shared memory (one copy per capture, in the child); joint
// vectors and poses by the socket. A child that dies (a signal, exit) or does not answer
// within its timeout (then it is killed) turns the call into GRASP_PLUGIN_E_FAILED, whose
// message names the driver, the call and the signal or exit status; every later call on that
// handle fails the same way, and the host goes on (a new open starts a new child).
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <memory>
#include <string>

#include "grasp/plugin.h"
#include "plugins/isolation_protocol.h"

namespace grasp::plugins {

enum class Kind;

// How long the library waits for the child (milliseconds). The defaults are generous bounds,
// not expectations: a driver that takes longer is treated as hung.
struct IsolationOptions {
  uint32_t open_timeout_ms = 30000;     // loading the driver and open(): a camera may read files
  uint32_t call_timeout_ms = 10000;     // describe, capture, fk, ik, read_joints, teach
  uint32_t motion_timeout_ms = 300000;  // move_to: an arm's motion may take minutes
};

// One child process serving one driver handle.
class DriverProcess {
 public:
  // Starts grasp-driver-host (found beside the plugins, or at GRASP_DRIVER_HOST) for `file` and
  // waits for its handshake. Throws Error: kPlugin (no helper, cannot start, the child died or
  // did not answer while loading), or the handshake's refusal (kPlugin / kVersion, its message).
  static std::unique_ptr<DriverProcess> start(const std::string& file, Kind kind, const IsolationOptions& options);
  ~DriverProcess();  // shutdown()

  // Closes the driver's handle in the child and ends the child (killing it when it has not
  // exited 1 s after its socket closed). Later calls fail with "the handle was closed".
  void shutdown();
  DriverProcess(const DriverProcess&) = delete;
  DriverProcess& operator=(const DriverProcess&) = delete;

  const isolation::Hello& hello() const { return hello_; }
  pid_t pid() const { return pid_; }

  // The driver's open(config) in the child. Throws Error (the driver's status and message, or
  // kPlugin when the child died or hung).
  void open(const std::string& config_json, const std::string& who);

  // One request: sends it (with `payload` of request.length bytes), waits for the reply within
  // `timeout_ms`, copies up to `out_size` bytes of a success's payload to `out`. Returns the
  // driver's status; a failure's text is then last_error(). A dead or hung child returns
  // GRASP_PLUGIN_E_FAILED, and so does every later call.
  int call(const isolation::Request& request, const void* payload, void* out, size_t out_size,
           uint32_t timeout_ms, const char* entry);
  const char* last_error() const { return error_.c_str(); }
  const IsolationOptions& options() const { return options_; }

  // Camera: after a description of width x height (each within GRASP_PLUGIN_MAX_FRAME_SIDE),
  // shares a frame buffer of width x height x 15 bytes (xyz floats, then rgb) with the child.
  // Returns the driver-style status (GRASP_PLUGIN_E_FAILED with last_error() when it cannot).
  int share_frames(uint32_t width, uint32_t height);
  // The shared buffer and the size it was made for (nullptr / 0 before share_frames).
  const unsigned char* frames() const { return frame_; }
  uint32_t frame_width() const { return frame_width_; }
  uint32_t frame_height() const { return frame_height_; }

  // Arm: the joint count of the last description (0 before); the last joint_name answer.
  uint32_t dof = 0;
  std::string joint_name;

 private:
  DriverProcess() = default;
  bool write_all(const void* data, size_t n, int fd_to_pass);
  bool read_all(void* data, size_t n, int64_t deadline_ms);
  void reap(const char* entry, bool timed_out, uint32_t timeout_ms);
  void end_child();

  pid_t pid_ = -1;
  int socket_ = -1;
  bool dead_ = false;
  std::string file_, error_, death_;  // death_: how the child ended, when it died
  isolation::Hello hello_{};
  IsolationOptions options_;
  unsigned char* frame_ = nullptr;
  uint64_t frame_bytes_ = 0;
  uint32_t frame_width_ = 0, frame_height_ = 0;
};

// The proxy tables: each entry forwards to the DriverProcess given as the handle. Their
// headers carry the child's driver name, version and API minor only through the Library.
const grasp_camera_plugin_api& isolated_camera_table();
const grasp_arm_plugin_api& isolated_arm_table();

}  // namespace grasp::plugins
