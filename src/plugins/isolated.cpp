#include "plugins/isolated.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <thread>
#include <vector>

#include "core/error.h"
#include "plugins/library.h"

extern char** environ;

namespace grasp::plugins {
namespace {

using isolation::FrameReply;
using isolation::Hello;
using isolation::Op;
using isolation::ReplyHeader;
using isolation::Request;

// Longest reply payload accepted (a driver's message, a description): a longer one means the
// child is not speaking the protocol, and it is ended.
constexpr uint32_t kMaxReply = 1u << 20;
// How long an ending child is given to exit before it is killed, milliseconds.
constexpr int kExitGraceMs = 1000;

int64_t now_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// "signal 11 (SIGSEGV, Segmentation fault)".
std::string signal_text(int sig) {
  const char* abbrev = ::sigabbrev_np(sig);
  const char* what = ::strsignal(sig);
  return "signal " + std::to_string(sig) + " (" + (abbrev ? std::string("SIG") + abbrev : std::string("?")) +
         (what ? std::string(", ") + what : std::string()) + ")";
}

bool executable(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(path.c_str(), X_OK) == 0;
}

// grasp-driver-host: GRASP_DRIVER_HOST, else the first plugin folder holding it.
std::string find_host_program(std::string* searched) {
  if (const char* explicit_path = std::getenv("GRASP_DRIVER_HOST"); explicit_path && *explicit_path) {
    *searched = std::string("GRASP_DRIVER_HOST=") + explicit_path;
    return executable(explicit_path) ? std::string(explicit_path) : std::string();
  }
  for (const std::string& folder : search_folders()) {
    *searched += (searched->empty() ? "" : ", ") + folder;
    const std::string candidate = folder + "/" + isolation::kHostProgram;
    if (executable(candidate)) return candidate;
  }
  return {};
}

DriverProcess* process_of(void* handle) { return static_cast<DriverProcess*>(handle); }

Request request(Op op) {
  Request r;
  std::memset(&r, 0, sizeof r);
  r.op = op;
  return r;
}

// ---- the proxy entries --------------------------------------------------------------------

thread_local std::string t_open_error;

int proxy_open(const char*, void**) {
  // Opening goes through Library::open_handle: the child needs its driver file first.
  t_open_error = "an isolated driver is opened by the library, not through its table";
  return GRASP_PLUGIN_E_STATE;
}

// Closing the handle ends its process.
void proxy_close(void* handle) {
  if (handle) process_of(handle)->shutdown();
}

const char* proxy_last_error(void* handle) {
  return handle ? process_of(handle)->last_error() : t_open_error.c_str();
}

int proxy_camera_describe(void* handle, grasp_plugin_camera_info* info) {
  auto* p = process_of(handle);
  Request r = request(Op::kDescribe);
  r.struct_size = info->struct_size;
  const int rc = p->call(r, nullptr, info, info->struct_size, p->options().call_timeout_ms, "describe");
  if (rc != GRASP_PLUGIN_OK || info->struct_size < offsetof(grasp_plugin_camera_info, coords)) return rc;
  constexpr uint32_t kSide = GRASP_PLUGIN_MAX_FRAME_SIDE;
  if (info->width < 1 || info->width > kSide || info->height < 1 || info->height > kSide) return rc;  // refused
  return p->share_frames(info->width, info->height);
}

// Stride rules of the library's frame check (plugins/camera.cpp): a frame breaking one is
// refused before any pixel is read.
bool usable_xyz_stride(uint64_t stride, uint32_t width) {
  return stride == 0 || (stride >= uint64_t(width) * 12 && stride % 4 == 0);
}

bool usable_rgb_stride(uint64_t stride, uint32_t width) { return stride == 0 || stride >= uint64_t(width) * 3; }

int proxy_capture(void* handle, grasp_plugin_frame* frame) {
  auto* p = process_of(handle);
  FrameReply fr{};
  const int rc = p->call(request(Op::kCapture), nullptr, &fr, sizeof fr, p->options().call_timeout_ms, "capture");
  if (rc != GRASP_PLUGIN_OK) return rc;
  grasp_plugin_frame f;
  std::memset(&f, 0, sizeof f);
  f.struct_size = fr.struct_size;
  f.width = fr.width;
  f.height = fr.height;
  f.coords = fr.coords;
  f.timestamp = fr.timestamp;
  f.sequence = fr.sequence;
  const unsigned char* memory = p->frames();
  const bool copied = fr.copied && memory != nullptr && fr.width == p->frame_width() && fr.height == p->frame_height();
  if (copied) {
    f.xyz = reinterpret_cast<const float*>(memory);
    f.rgb = fr.has_rgb ? memory + uint64_t(fr.width) * fr.height * 12 : nullptr;
  } else {
    // Not copied: pass on what makes the library refuse the frame, pointing at no pixel it
    // could read. A frame with no such defect that still was not copied is refused as NULL.
    static const float kNoPixels[2] = {};
    const bool refused_anyway = fr.width != p->frame_width() || fr.height != p->frame_height() ||
                                fr.xyz_null || fr.xyz_misaligned || !usable_xyz_stride(fr.xyz_stride, fr.width) ||
                                (fr.has_rgb && !usable_rgb_stride(fr.rgb_stride, fr.width)) ||
                                fr.struct_size != sizeof(grasp_plugin_frame);
    if (refused_anyway && !fr.xyz_null)
      f.xyz = fr.xyz_misaligned ? reinterpret_cast<const float*>(reinterpret_cast<const char*>(kNoPixels) + 2)
                                : kNoPixels;
    f.xyz_stride = size_t(fr.xyz_stride);
    f.rgb = fr.has_rgb ? reinterpret_cast<const uint8_t*>(kNoPixels) : nullptr;
    f.rgb_stride = size_t(fr.rgb_stride);
  }
  // Within the struct_size the library gave; its struct_size field too (a driver that changed
  // it is reported).
  std::memcpy(frame, &f, frame->struct_size < sizeof f ? frame->struct_size : sizeof f);
  return GRASP_PLUGIN_OK;
}

int proxy_arm_describe(void* handle, grasp_plugin_arm_info* info) {
  auto* p = process_of(handle);
  Request r = request(Op::kDescribe);
  r.struct_size = info->struct_size;
  const int rc = p->call(r, nullptr, info, info->struct_size, p->options().call_timeout_ms, "describe");
  if (rc == GRASP_PLUGIN_OK && info->struct_size >= offsetof(grasp_plugin_arm_info, lower))
    p->dof = info->dof <= GRASP_PLUGIN_MAX_DOF ? info->dof : 0;
  return rc;
}

// Joint vectors and poses cross as 16 doubles; dof of them are the caller's.
int arm_call(void* handle, Op op, const double* joints_in, const double* pose_in, double* out, uint32_t out_count,
             const char* entry, bool motion = false) {
  auto* p = process_of(handle);
  Request r = request(op);
  if (joints_in) std::memcpy(op == Op::kIk ? r.b : r.a, joints_in, sizeof(double) * p->dof);
  if (pose_in) std::memcpy(r.a, pose_in, sizeof(double) * 16);
  double reply[16];
  for (double& v : reply) v = std::nan("");
  const int rc = p->call(r, nullptr, out ? reply : nullptr, out ? sizeof reply : 0,
                         motion ? p->options().motion_timeout_ms : p->options().call_timeout_ms, entry);
  if (rc == GRASP_PLUGIN_OK && out) std::memcpy(out, reply, sizeof(double) * out_count);
  return rc;
}

int proxy_fk(void* handle, const double* q, double* out_pose) {
  return arm_call(handle, Op::kFk, q, nullptr, out_pose, 16, "fk");
}
int proxy_read_joints(void* handle, double* out_q) {
  return arm_call(handle, Op::kReadJoints, nullptr, nullptr, out_q, process_of(handle)->dof, "read_joints");
}
int proxy_move_to(void* handle, const double* q) {
  return arm_call(handle, Op::kMoveTo, q, nullptr, nullptr, 0, "move_to", true);
}
int proxy_set_teach(void* handle, int on) {
  auto* p = process_of(handle);
  Request r = request(Op::kSetTeach);
  r.flag = on;
  return p->call(r, nullptr, nullptr, 0, p->options().call_timeout_ms, "set_teach");
}
int proxy_ik(void* handle, const double* pose, const double* seed, double* out_q) {
  return arm_call(handle, Op::kIk, seed, pose, out_q, process_of(handle)->dof, "ik");
}
int proxy_teach_set_joints(void* handle, const double* q) {
  return arm_call(handle, Op::kTeachSetJoints, q, nullptr, nullptr, 0, "teach_set_joints");
}
// The text lives in the DriverProcess until the next joint_name call; the library copies it.
// A dead child, like a NULL answer, gives NULL (the library then refuses the driver).
const char* proxy_joint_name(void* handle, uint32_t index) {
  auto* p = process_of(handle);
  Request r = request(Op::kJointName);
  r.flag = int32_t(index);
  isolation::JointNameReply reply{};
  reply.is_null = 1;
  if (p->call(r, nullptr, &reply, sizeof reply, p->options().call_timeout_ms, "joint_name") != GRASP_PLUGIN_OK ||
      reply.is_null)
    return nullptr;
  reply.text[GRASP_PLUGIN_MAX_JOINT_NAME] = '\0';
  p->joint_name = reply.text;
  return p->joint_name.c_str();
}

const grasp_camera_plugin_api kCameraTable = {
    {sizeof(grasp_camera_plugin_api), GRASP_PLUGIN_ABI_VERSION, GRASP_PLUGIN_API_MINOR, 0, "isolated", "1"},
    proxy_open,
    proxy_close,
    proxy_last_error,
    proxy_camera_describe,
    proxy_capture,
};

const grasp_arm_plugin_api kArmTable = {
    {sizeof(grasp_arm_plugin_api), GRASP_PLUGIN_ABI_VERSION, GRASP_PLUGIN_API_MINOR, 0, "isolated", "1"},
    proxy_open,
    proxy_close,
    proxy_last_error,
    proxy_arm_describe,
    proxy_fk,
    proxy_read_joints,
    proxy_move_to,
    proxy_set_teach,
    proxy_ik,
    proxy_teach_set_joints,
    proxy_joint_name,
};

}  // namespace

const grasp_camera_plugin_api& isolated_camera_table() { return kCameraTable; }
const grasp_arm_plugin_api& isolated_arm_table() { return kArmTable; }

// ---- the process ----------------------------------------------------------------------------

std::unique_ptr<DriverProcess> DriverProcess::start(const std::string& file, Kind kind, const IsolationOptions& o) {
  std::string searched;
  const std::string program = find_host_program(&searched);
  if (program.empty())
    fail(Status::kPlugin, "cannot run driver '" + file + "' isolated: " + isolation::kHostProgram +
                              " was not found (searched " + searched + "; set GRASP_DRIVER_HOST to its path)");
  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0)
    fail(Status::kPlugin, std::string("cannot run a driver isolated: socketpair: ") + std::strerror(errno));
  // The child's end becomes its fd 3 (dup2 onto it clears close-on-exec); its stdout is the
  // host's stderr, so a chatty driver cannot corrupt what the host writes on stdout.
  const int child_end = ::fcntl(sv[1], F_DUPFD_CLOEXEC, 10);
  ::close(sv[1]);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, child_end, isolation::kSocketFd);
  posix_spawn_file_actions_adddup2(&actions, 2, 1);
  const std::string kind_arg = kind_name(kind);
  std::vector<char*> argv = {const_cast<char*>(program.c_str()), const_cast<char*>(kind_arg.c_str()),
                             const_cast<char*>(file.c_str()), nullptr};
  pid_t pid = -1;
  const int spawned = child_end < 0 ? errno : ::posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (child_end >= 0) ::close(child_end);
  if (spawned != 0) {
    ::close(sv[0]);
    fail(Status::kPlugin, "cannot start " + program + " for driver '" + file + "': " + std::strerror(spawned));
  }
  std::unique_ptr<DriverProcess> p(new DriverProcess());
  p->pid_ = pid;
  p->socket_ = sv[0];
  p->file_ = file;
  p->options_ = o;
  // The handshake, as load_file does it, in the child.
  const int64_t deadline = now_ms() + o.open_timeout_ms;
  if (!p->read_all(&p->hello_, sizeof p->hello_, deadline)) {
    p->reap("loading", now_ms() >= deadline, o.open_timeout_ms);
    fail(Status::kPlugin, "driver '" + file + "' could not be loaded isolated: " + p->death_);
  }
  p->hello_.name[sizeof p->hello_.name - 1] = p->hello_.version[sizeof p->hello_.version - 1] = '\0';
  if (p->hello_.status != 0) {
    ReplyHeader h{};
    std::string text;
    if (p->read_all(&h, sizeof h, deadline) && h.length <= kMaxReply) {
      text.resize(h.length);
      if (!p->read_all(&text[0], h.length, deadline)) text = "(no message)";
    }
    fail(static_cast<Status>(p->hello_.status), text);
  }
  return p;
}

DriverProcess::~DriverProcess() {
  shutdown();
  if (frame_ != nullptr) ::munmap(frame_, frame_bytes_);
}

void DriverProcess::shutdown() {
  if (!dead_) call(request(Op::kClose), nullptr, nullptr, 0, options_.call_timeout_ms, "close");
  end_child();
  if (!dead_) error_ = "the driver's process has ended: the handle was closed";
  dead_ = true;
}

void DriverProcess::end_child() {
  if (socket_ >= 0) ::close(socket_);  // the child exits when its socket closes
  socket_ = -1;
  if (pid_ <= 0) return;
  int status = 0;
  for (int waited = 0; ::waitpid(pid_, &status, WNOHANG) == 0; waited += 10) {
    if (waited >= kExitGraceMs) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  pid_ = -1;
}

void DriverProcess::reap(const char* entry, bool timed_out, uint32_t timeout_ms) {
  const std::string who = "its process (pid " + std::to_string(pid_) + ")";
  std::string how;
  if (timed_out) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    how = "did not answer " + std::string(entry) + " within " + std::to_string(timeout_ms) + " ms; " + who +
          " was killed";
  } else {
    int status = 0;
    pid_t got = 0;
    for (int waited = 0; (got = ::waitpid(pid_, &status, WNOHANG)) == 0 && waited < kExitGraceMs; waited += 5)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (got == 0) {  // its socket closed but it lives on: end it
      ::kill(pid_, SIGKILL);
      got = ::waitpid(pid_, &status, 0);
    }
    if (got == pid_ && WIFSIGNALED(status))
      how = who + " was killed by " + signal_text(WTERMSIG(status)) + " during " + entry;
    else if (got == pid_ && WIFEXITED(status))
      how = who + " exited with status " + std::to_string(WEXITSTATUS(status)) + " during " + entry;
    else
      how = who + " ended during " + entry;
  }
  pid_ = -1;
  if (socket_ >= 0) ::close(socket_);
  socket_ = -1;
  dead_ = true;
  death_ = how;
  error_ = how + "; the driver is gone: close this handle and open it again";
}

bool DriverProcess::write_all(const void* data, size_t n, int fd_to_pass) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    struct iovec iov = {const_cast<char*>(p), n};
    struct msghdr msg;
    std::memset(&msg, 0, sizeof msg);
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    alignas(struct cmsghdr) char control[CMSG_SPACE(sizeof(int))];
    if (fd_to_pass >= 0) {
      std::memset(control, 0, sizeof control);
      msg.msg_control = control;
      msg.msg_controllen = sizeof control;
      struct cmsghdr* c = CMSG_FIRSTHDR(&msg);
      c->cmsg_level = SOL_SOCKET;
      c->cmsg_type = SCM_RIGHTS;
      c->cmsg_len = CMSG_LEN(sizeof(int));
      std::memcpy(CMSG_DATA(c), &fd_to_pass, sizeof(int));
    }
    const ssize_t k = ::sendmsg(socket_, &msg, MSG_NOSIGNAL);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    fd_to_pass = -1;  // passed with the first bytes
    p += k;
    n -= size_t(k);
  }
  return true;
}

bool DriverProcess::read_all(void* data, size_t n, int64_t deadline_ms) {
  char* p = static_cast<char*>(data);
  while (n > 0) {
    const int64_t left = deadline_ms - now_ms();
    if (left <= 0) return false;
    struct pollfd pfd = {socket_, POLLIN, 0};
    const int ready = ::poll(&pfd, 1, int(left > 1000000 ? 1000000 : left));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) {
      if (ready == 0) continue;  // the deadline is checked above
      return false;
    }
    const ssize_t k = ::recv(socket_, p, n, 0);
    if (k < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (k <= 0) return false;
    p += k;
    n -= size_t(k);
  }
  return true;
}

void DriverProcess::open(const std::string& config_json, const std::string& who) {
  Request r = request(Op::kOpen);
  r.length = uint32_t(config_json.size());
  const int rc = call(r, config_json.data(), nullptr, 0, options_.open_timeout_ms, "open");
  if (rc != GRASP_PLUGIN_OK) {
    const std::string text = error_.empty() ? "(the driver gave no message)" : error_;
    fail(rc == GRASP_PLUGIN_E_INVALID_ARGUMENT ? Status::kInvalidArgument
                                               : rc == GRASP_PLUGIN_E_IO ? Status::kIo : Status::kPlugin,
         who + " open failed: " + text);
  }
}

int DriverProcess::call(const Request& request, const void* payload, void* out, size_t out_size, uint32_t timeout_ms,
                        const char* entry) {
  if (dead_) return GRASP_PLUGIN_E_FAILED;  // error_ says how it died
  const int64_t deadline = now_ms() + timeout_ms;
  if (!write_all(&request, sizeof request, -1) || (request.length > 0 && !write_all(payload, request.length, -1))) {
    reap(entry, false, timeout_ms);
    return GRASP_PLUGIN_E_FAILED;
  }
  ReplyHeader h{};
  if (!read_all(&h, sizeof h, deadline)) {
    reap(entry, now_ms() >= deadline, timeout_ms);
    return GRASP_PLUGIN_E_FAILED;
  }
  if (h.length > kMaxReply) {
    reap(entry, true, 0);
    error_ = "its process answered " + std::string(entry) + " with " + std::to_string(h.length) +
             " bytes (not the protocol) and was killed";
    return GRASP_PLUGIN_E_FAILED;
  }
  std::string body(h.length, '\0');
  if (h.length > 0 && !read_all(&body[0], h.length, deadline)) {
    reap(entry, now_ms() >= deadline, timeout_ms);
    return GRASP_PLUGIN_E_FAILED;
  }
  if (h.rc == GRASP_PLUGIN_OK) {
    if (out != nullptr) std::memcpy(out, body.data(), body.size() < out_size ? body.size() : out_size);
  } else {
    error_ = body;
  }
  return h.rc;
}

int DriverProcess::share_frames(uint32_t width, uint32_t height) {
  if (frame_ != nullptr && width == frame_width_ && height == frame_height_) return GRASP_PLUGIN_OK;
  const uint64_t bytes = uint64_t(width) * height * 15;
  const int fd = ::memfd_create("grasp-frame", MFD_CLOEXEC);
  if (fd < 0 || ::ftruncate(fd, off_t(bytes)) != 0) {
    error_ = std::string("cannot make shared frame memory for the driver's process: ") + std::strerror(errno);
    if (fd >= 0) ::close(fd);
    return GRASP_PLUGIN_E_FAILED;
  }
  void* mapped = ::mmap(nullptr, bytes, PROT_READ, MAP_SHARED, fd, 0);
  if (mapped == MAP_FAILED) {
    error_ = std::string("cannot map shared frame memory: ") + std::strerror(errno);
    ::close(fd);
    return GRASP_PLUGIN_E_FAILED;
  }
  Request r = request(Op::kSetBuffer);
  r.size = bytes;
  const int64_t deadline = now_ms() + options_.call_timeout_ms;
  ReplyHeader h{};
  const bool sent = write_all(&r, sizeof r, fd);
  ::close(fd);
  if (!sent || !read_all(&h, sizeof h, deadline) || h.length != 0) {
    ::munmap(mapped, bytes);
    reap("describe", now_ms() >= deadline, options_.call_timeout_ms);
    return GRASP_PLUGIN_E_FAILED;
  }
  if (h.rc != GRASP_PLUGIN_OK) {
    ::munmap(mapped, bytes);
    error_ = "the driver's process could not map the shared frame memory";
    return GRASP_PLUGIN_E_FAILED;
  }
  if (frame_ != nullptr) ::munmap(frame_, frame_bytes_);
  frame_ = static_cast<unsigned char*>(mapped);
  frame_bytes_ = bytes;
  frame_width_ = width;
  frame_height_ = height;
  return GRASP_PLUGIN_OK;
}

}  // namespace grasp::plugins
