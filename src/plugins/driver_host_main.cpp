// grasp-driver-host camera|arm DRIVER_FILE — the child process of isolated mode
// (plugins/isolated.h). It loads one driver with the library's own handshake checks, answers
// the library's requests on fd 3 (plugins/isolation_protocol.h), and exits when the library
// closes the socket or dies (it asks the kernel to kill it with its parent). Whatever the
// driver does — crash, abort, exit, hang — happens in this process only.
#include <signal.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <string>

#include "core/error.h"
#include "plugins/isolation_protocol.h"
#include "plugins/library.h"

namespace {

using grasp::plugins::Kind;
using grasp::plugins::Library;
using namespace grasp::plugins::isolation;

constexpr int kSocket = kSocketFd;

bool write_all(const void* data, size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t k = ::send(kSocket, p, n, MSG_NOSIGNAL);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k;
    n -= size_t(k);
  }
  return true;
}

// Reads n bytes; a file descriptor passed with them (SCM_RIGHTS) goes to *fd.
bool read_all(void* data, size_t n, int* fd = nullptr) {
  char* p = static_cast<char*>(data);
  while (n > 0) {
    struct iovec iov = {p, n};
    alignas(struct cmsghdr) char control[CMSG_SPACE(sizeof(int))];
    struct msghdr msg;
    std::memset(&msg, 0, sizeof msg);
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t k = ::recvmsg(kSocket, &msg, MSG_CMSG_CLOEXEC);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    for (struct cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c))
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_RIGHTS) {
        int received = -1;
        std::memcpy(&received, CMSG_DATA(c), sizeof(int));
        if (fd != nullptr && *fd < 0) *fd = received;
        else ::close(received);
      }
    p += k;
    n -= size_t(k);
  }
  return true;
}

// One write per reply (header and payload together): the library wakes once for it.
bool reply(int rc, const void* payload = nullptr, size_t length = 0) {
  const ReplyHeader h = {rc, uint32_t(length)};
  char small[512];
  if (sizeof h + length > sizeof small) return write_all(&h, sizeof h) && write_all(payload, length);
  std::memcpy(small, &h, sizeof h);
  if (length > 0) std::memcpy(small + sizeof h, payload, length);
  return write_all(small, sizeof h + length);
}

bool reply_error(int rc, const char* text) {
  const std::string t = text ? text : "";
  return reply(rc, t.data(), t.size());
}

struct Served {
  std::shared_ptr<Library> library;
  Kind kind = Kind::kCamera;
  void* handle = nullptr;
  unsigned char* frames = nullptr;
  uint64_t frame_bytes = 0;
  uint32_t width = 0, height = 0;  // the last description (camera)
  uint32_t dof = 0;                // the last description (arm)
};

// The driver's describe into a buffer of the library's struct_size (the driver writes within
// it), sent back whole; `seen` reads the description first.
template <class Info, class Api, class Seen>
bool describe(const Api& api, void* handle, uint32_t struct_size, Seen&& seen) {
  alignas(8) unsigned char buffer[4096] = {};
  if (struct_size < sizeof(uint32_t) || struct_size > sizeof buffer) return reply_error(GRASP_PLUGIN_E_FAILED, "bad struct_size");
  std::memcpy(buffer, &struct_size, sizeof(uint32_t));
  auto* info = reinterpret_cast<Info*>(buffer);
  const int rc = api.describe(handle, info);
  if (rc != GRASP_PLUGIN_OK) return reply_error(rc, api.last_error(handle));
  seen(*info);
  return reply(rc, buffer, struct_size);
}

bool serve_camera(Served& s, const Request& r) {
  const grasp_camera_plugin_api& api = s.library->camera();
  switch (r.op) {
    case Op::kDescribe:
      return describe<grasp_plugin_camera_info>(api, s.handle, r.struct_size, [&](const grasp_plugin_camera_info& info) {
        if (r.struct_size >= offsetof(grasp_plugin_camera_info, coords)) {
          s.width = info.width;
          s.height = info.height;
        }
      });
    case Op::kCapture: {
      grasp_plugin_frame f;
      std::memset(&f, 0, sizeof f);
      f.struct_size = sizeof f;
      const int rc = api.capture(s.handle, &f);
      if (rc != GRASP_PLUGIN_OK) return reply_error(rc, api.last_error(s.handle));
      FrameReply fr{};
      fr.struct_size = f.struct_size;
      fr.width = f.width;
      fr.height = f.height;
      fr.coords = f.coords;
      fr.xyz_null = f.xyz == nullptr;
      fr.xyz_misaligned = reinterpret_cast<uintptr_t>(f.xyz) % alignof(float) != 0;
      fr.has_rgb = f.rgb != nullptr;
      fr.xyz_stride = f.xyz_stride;
      fr.rgb_stride = f.rgb_stride;
      fr.timestamp = f.timestamp;
      fr.sequence = f.sequence;
      const size_t row = size_t(f.width) * 12, rgb_row = size_t(f.width) * 3;
      const size_t xyz_stride = f.xyz_stride == 0 ? row : f.xyz_stride;
      const size_t rgb_stride = f.rgb_stride == 0 ? rgb_row : f.rgb_stride;
      const bool usable = f.struct_size == sizeof f && f.width == s.width && f.height == s.height && !fr.xyz_null &&
                          !fr.xyz_misaligned && xyz_stride >= row && xyz_stride % 4 == 0 &&
                          (f.rgb == nullptr || rgb_stride >= rgb_row) && s.frames != nullptr &&
                          uint64_t(f.width) * f.height * 15 <= s.frame_bytes;
      if (usable) {
        const size_t pixels = size_t(f.width) * f.height;
        for (uint32_t v = 0; v < f.height; ++v)
          std::memcpy(s.frames + v * row, reinterpret_cast<const char*>(f.xyz) + v * xyz_stride, row);
        if (f.rgb != nullptr)
          for (uint32_t v = 0; v < f.height; ++v)
            std::memcpy(s.frames + pixels * 12 + v * rgb_row, f.rgb + v * rgb_stride, rgb_row);
        fr.copied = 1;
      }
      return reply(GRASP_PLUGIN_OK, &fr, sizeof fr);
    }
    default:
      return reply_error(GRASP_PLUGIN_E_FAILED, "not a camera request");
  }
}

bool serve_arm(Served& s, const Request& r) {
  const grasp_arm_plugin_api& api = s.library->arm();
  double out[16];
  for (double& v : out) v = std::nan("");
  int rc = GRASP_PLUGIN_OK;
  switch (r.op) {
    case Op::kDescribe:
      return describe<grasp_plugin_arm_info>(api, s.handle, r.struct_size, [&](const grasp_plugin_arm_info& info) {
        if (r.struct_size >= offsetof(grasp_plugin_arm_info, lower)) s.dof = info.dof;
      });
    case Op::kFk:
      rc = api.fk(s.handle, r.a, out);
      break;
    case Op::kIk:
      if (!s.library->has_entry(offsetof(grasp_arm_plugin_api, ik), 1)) return reply_error(GRASP_PLUGIN_E_FAILED, "no ik");
      rc = api.ik(s.handle, r.a, r.b, out);
      break;
    case Op::kReadJoints:
      rc = api.read_joints(s.handle, out);
      break;
    case Op::kMoveTo:
      rc = api.move_to(s.handle, r.a);
      break;
    case Op::kSetTeach:
      rc = api.set_teach(s.handle, r.flag);
      break;
    case Op::kTeachSetJoints:
      if (!s.library->has_entry(offsetof(grasp_arm_plugin_api, teach_set_joints), 1))
        return reply_error(GRASP_PLUGIN_E_FAILED, "no teach_set_joints");
      rc = api.teach_set_joints(s.handle, r.a);
      break;
    case Op::kJointName: {
      if (!s.library->has_entry(offsetof(grasp_arm_plugin_api, joint_name), 2))
        return reply_error(GRASP_PLUGIN_E_FAILED, "no joint_name");
      grasp::plugins::isolation::JointNameReply name{};
      const char* text = api.joint_name(s.handle, uint32_t(r.flag));
      name.is_null = text == nullptr;
      if (text) std::strncpy(name.text, text, GRASP_PLUGIN_MAX_JOINT_NAME);
      return reply(GRASP_PLUGIN_OK, &name, sizeof name);
    }
    default:
      return reply_error(GRASP_PLUGIN_E_FAILED, "not an arm request");
  }
  if (rc != GRASP_PLUGIN_OK) return reply_error(rc, api.last_error(s.handle));
  const bool with_joints = r.op == Op::kFk || r.op == Op::kIk || r.op == Op::kReadJoints;
  return with_joints ? reply(rc, out, sizeof out) : reply(rc);
}

int serve(Served& s) {
  for (;;) {
    Request r;
    int fd = -1;
    if (!read_all(&r, sizeof r, &fd)) return 0;  // the library closed the socket
    if (r.op == Op::kSetBuffer) {
      if (s.frames != nullptr) ::munmap(s.frames, s.frame_bytes);
      s.frames = nullptr;
      void* m = fd >= 0 ? ::mmap(nullptr, r.size, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0) : MAP_FAILED;
      if (fd >= 0) ::close(fd);
      if (m != MAP_FAILED) {
        s.frames = static_cast<unsigned char*>(m);
        s.frame_bytes = r.size;
      }
      if (!reply(s.frames ? GRASP_PLUGIN_OK : GRASP_PLUGIN_E_FAILED)) return 0;
      continue;
    }
    if (fd >= 0) ::close(fd);
    if (r.op == Op::kOpen) {
      std::string config(r.length, '\0');
      if (r.length > 0 && !read_all(&config[0], r.length)) return 0;
      const auto open = s.kind == Kind::kCamera ? s.library->camera().open : s.library->arm().open;
      const auto last_error = s.kind == Kind::kCamera ? s.library->camera().last_error : s.library->arm().last_error;
      void* handle = nullptr;
      const int rc = s.handle ? GRASP_PLUGIN_E_STATE : open(config.c_str(), &handle);
      if (rc == GRASP_PLUGIN_OK && handle == nullptr) {
        if (!reply_error(GRASP_PLUGIN_E_FAILED, "open reported success but returned a NULL handle")) return 0;
        continue;
      }
      if (rc == GRASP_PLUGIN_OK) s.handle = handle;
      if (!(rc == GRASP_PLUGIN_OK ? reply(rc) : reply_error(rc, last_error(nullptr)))) return 0;
      continue;
    }
    if (r.op == Op::kClose) {
      if (s.handle != nullptr) {
        if (s.kind == Kind::kCamera) s.library->camera().close(s.handle);
        else s.library->arm().close(s.handle);
      }
      s.handle = nullptr;
      reply(GRASP_PLUGIN_OK);
      return 0;
    }
    if (s.handle == nullptr) {
      if (!reply_error(GRASP_PLUGIN_E_STATE, "the driver has no open handle")) return 0;
      continue;
    }
    const bool ok = s.kind == Kind::kCamera ? serve_camera(s, r) : serve_arm(s, r);
    if (!ok) return 0;
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Die with the library's process; if it is already gone, stop here.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() == 1) return 0;
  ::signal(SIGPIPE, SIG_IGN);
  // The driver's fatal signals are left to the kernel (a sanitizer runtime installs handlers
  // for them), so that the library sees, and reports, the signal the driver died of.
  for (const int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) ::signal(sig, SIG_DFL);
  if (argc != 3 || (std::strcmp(argv[1], "camera") != 0 && std::strcmp(argv[1], "arm") != 0)) {
    std::fprintf(stderr, "usage: %s camera|arm DRIVER_FILE (started by libgrasp for an isolated driver)\n", argv[0]);
    return 2;
  }
  ::close_range(kSocket + 1, ~0u, 0);  // nothing of the library's process but the socket
  Served s;
  s.kind = std::strcmp(argv[1], "camera") == 0 ? Kind::kCamera : Kind::kArm;
  Hello hello;
  std::memset(&hello, 0, sizeof hello);
  std::string refusal;
  try {
    s.library = Library::load_file(argv[2], s.kind, GRASP_PLUGIN_ABI_VERSION, GRASP_PLUGIN_API_MINOR);
    const grasp_plugin_header& h = s.kind == Kind::kCamera ? s.library->camera().header : s.library->arm().header;
    hello.api_minor = h.api_minor;
    hello.struct_size = h.struct_size;
    if (s.kind == Kind::kArm) {
      hello.optional_entries = (s.library->has_entry(offsetof(grasp_arm_plugin_api, ik), 1) ? 1u : 0u) |
                               (s.library->has_entry(offsetof(grasp_arm_plugin_api, teach_set_joints), 1) ? 2u : 0u) |
                               (s.library->has_entry(offsetof(grasp_arm_plugin_api, joint_name), 2) ? 4u : 0u);
    }
    std::snprintf(hello.name, sizeof hello.name, "%s", s.library->name().c_str());
    std::snprintf(hello.version, sizeof hello.version, "%s", s.library->version().c_str());
  } catch (const grasp::Error& e) {
    hello.status = int(e.status());
    refusal = e.what();
  } catch (const std::exception& e) {
    hello.status = int(grasp::Status::kPlugin);
    refusal = e.what();
  }
  if (!write_all(&hello, sizeof hello)) return 0;
  if (hello.status != 0) {
    reply(GRASP_PLUGIN_E_FAILED, refusal.data(), refusal.size());
    return 0;
  }
  try {
    return serve(s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "grasp-driver-host: %s\n", e.what());
    return 1;
  }
}
