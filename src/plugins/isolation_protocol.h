// The conversation between the library and grasp-driver-host, the child process that runs a
// driver in isolated mode (plugins/isolated.h). Both ends are built from this header, in one
// build, so the messages are plain structs.
//
// One stream socket (a socketpair; the child's end is its fd 3). The library sends a Request
// and waits (poll, with a deadline) for one Reply; nothing else is ever sent. A Request is
// followed by `length` bytes (the configuration text of kOpen); a Reply by `length` bytes: the
// payload of a success, or the driver's last_error text of a failure. Frames do not cross the
// socket: the library creates a shared memory file (memfd) sized for the described frame and
// passes it with kSetBuffer (SCM_RIGHTS); each capture copies the driver's pixels into it.
#pragma once

#include <cstdint>

#include "grasp/plugin.h"

namespace grasp::plugins::isolation {

// Command-line of the child: grasp-driver-host camera|arm DRIVER_FILE. Its fd 3 is the socket.
constexpr int kSocketFd = 3;
// The helper's file name, searched in the plugin folders (plugins/library.h).
constexpr const char* kHostProgram = "grasp-driver-host";

enum class Op : uint32_t {
  kHello = 1,       // reply: Hello (the handshake's outcome), sent once the driver is loaded
  kOpen,            // + configuration text; reply: nothing
  kDescribe,        // struct_size; reply: the driver's description (camera or arm info)
  kSetBuffer,       // the frame buffer's memfd (SCM_RIGHTS) and its size in `size`
  kCapture,         // reply: FrameReply; pixels in the buffer when copied
  kFk,              // a = q; reply: 16 doubles
  kIk,              // a = pose, b = seed; reply: GRASP_PLUGIN_MAX_DOF doubles
  kReadJoints,      // reply: GRASP_PLUGIN_MAX_DOF doubles
  kMoveTo,          // a = q
  kSetTeach,        // flag = on
  kTeachSetJoints,  // a = q
  kClose,           // the driver's close(handle); then the child exits
  kJointName,       // flag = joint index; reply: JointNameReply
};

struct Request {
  Op op;
  uint32_t struct_size;  // kDescribe
  uint64_t size;         // kSetBuffer: bytes of the buffer
  int32_t flag;          // kSetTeach
  uint32_t length;       // bytes following (kOpen: the configuration)
  double a[16];
  double b[16];
};

struct ReplyHeader {
  int32_t rc;       // the driver's GRASP_PLUGIN_* status (or the child's own failure)
  uint32_t length;  // bytes following
};

// The handshake's outcome (kHello): either the table's facts or the refusal.
struct Hello {
  int32_t status;          // 0: loaded; else a grasp::Status value of the refusal (text follows)
  uint32_t api_minor;
  uint32_t struct_size;
  uint32_t optional_entries;  // bit 0: arm ik, bit 1: arm teach_set_joints, bit 2: arm joint_name
  char name[256];
  char version[256];
};

// What a capture delivered. The pixels were copied (packed rows, xyz then rgb) only when the
// frame is the described size with a usable xyz; otherwise the facts let the library refuse
// it with its usual message.
struct FrameReply {
  uint32_t struct_size;  // as the driver left it
  uint32_t width, height, coords;
  uint32_t xyz_null, xyz_misaligned, has_rgb, copied;
  uint64_t xyz_stride, rgb_stride;  // the driver's, when not copied
  double timestamp;
  uint64_t sequence;
};

// What joint_name returned: NULL, or its text up to GRASP_PLUGIN_MAX_JOINT_NAME bytes (a longer
// one arrives cut there, without its NUL, and so is still refused as too long).
struct JointNameReply {
  uint32_t is_null;
  char text[GRASP_PLUGIN_MAX_JOINT_NAME + 1];  // NUL-terminated
};

}  // namespace grasp::plugins::isolation
