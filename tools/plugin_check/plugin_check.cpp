// grasp-plugin-check FILE.so — conformance run for a grasp driver plugin (plugin.h).
//
// Usage: grasp-plugin-check [--config JSON] [--samples N] [--no-motion] [--in-process]
//                           [--timeout SECONDS] FILE.so
//
// Loading, the camera checks and the arm checks each run in a child process, so a driver that
// crashes, aborts, exits or hangs (nothing printed for --timeout seconds, default 120) is a FAIL
// line naming the signal and the last check that reported, and the other phases still run;
// --in-process runs everything in the checker's own process (to debug the driver).
//
// For each kind the file exports (camera, arm) it checks, talking to the driver directly
// (dlopen) and through libgrasp's public API:
//   handshake   the entry symbol at several host versions: a valid header for this ABI major at
//               any API minor, NULL (or an honest table) for other majors, the same table each
//               time, mandatory entries non-NULL;
//   NULL        close(NULL) is harmless, last_error(NULL) is never NULL, a malformed
//               configuration is refused with a message;
//   buffers     describe/capture write only within the struct_size they are given and never
//               change it; frames match the description (size, strides, NaN not Inf);
//   arm         FK is rigid, deterministic and independent of the joint state; FK(IK(T)) = T to
//               1e-5 m / 1e-4 rad over N random reachable poses (T = FK of random in-limit
//               joints), IK stays within the limits; a pose 100 m away is GRASP_E_UNREACHABLE;
//               move_to / read_joints agree; teach mode refuses move_to (skip with --no-motion
//               on real hardware: the arm moves!);
//   errors      every failure comes with a non-empty driver message.
// Prints one line per check (PASS / FAIL / WARN / SKIP) and exits 0 when nothing failed,
// 1 when a check failed, 2 on a usage error.
#include <dlfcn.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "grasp/grasp.h"
#include "grasp/plugin.h"

namespace {

int g_failures = 0;

void report(const char* verdict, const std::string& check, const std::string& detail = "") {
  std::printf("%-4s  %s%s%s\n", verdict, check.c_str(), detail.empty() ? "" : ": ", detail.c_str());
}
bool expect(bool ok, const std::string& check, const std::string& detail = "") {
  if (!ok) ++g_failures;
  report(ok ? "PASS" : "FAIL", check, ok ? "" : detail);
  return ok;
}

std::string error_text() { return grasp_error_message(); }

// A driver's last_error text; a NULL one (a driver bug: it must never be NULL) is said so.
std::string driver_text(const char* text) { return text ? text : "(last_error returned NULL)"; }

// ---- handshake ------------------------------------------------------------------------------

constexpr size_t kFirstCameraTable = offsetof(grasp_camera_plugin_api, capture) + sizeof(void*);
constexpr size_t kFirstArmTable = offsetof(grasp_arm_plugin_api, teach_set_joints) + sizeof(void*);

// Each entry point is called through its own declared type (calling through another function
// type is undefined behaviour, and clang's -fsanitize=function reports it).

const grasp_plugin_header* header_of(const void* table) { return static_cast<const grasp_plugin_header*>(table); }

bool valid_string(const char* s) { return s != nullptr && s[0] != '\0' && ::strnlen(s, 256) < 256; }

template <class EntryFn>
const void* check_handshake(EntryFn entry, const char* kind, size_t first_size) {
  const std::string k = std::string(kind) + " handshake";
  const void* table = entry(GRASP_PLUGIN_ABI_VERSION, GRASP_PLUGIN_API_MINOR);
  if (!expect(table != nullptr, k + ": table for this host", "entry returned NULL for ABI 1, API minor " +
                                                              std::to_string(GRASP_PLUGIN_API_MINOR)))
    return nullptr;
  const grasp_plugin_header* h = header_of(table);
  expect(h->abi_major == GRASP_PLUGIN_ABI_VERSION, k + ": ABI major", "table says " + std::to_string(h->abi_major));
  expect(h->struct_size >= first_size, k + ": struct_size",
         std::to_string(h->struct_size) + " < first version's " + std::to_string(first_size));
  expect(h->api_minor >= 1, k + ": API minor", "table says " + std::to_string(h->api_minor));
  expect(valid_string(h->name) && valid_string(h->version), k + ": name and version",
         "empty, NULL or longer than 255 bytes");
  bool minors_ok = true;
  for (uint32_t minor : {0u, 1u, uint32_t(GRASP_PLUGIN_API_MINOR + 1), 1000u}) {
    const void* t = entry(GRASP_PLUGIN_ABI_VERSION, minor);
    if (t != nullptr && header_of(t)->abi_major != GRASP_PLUGIN_ABI_VERSION) minors_ok = false;
  }
  expect(minors_ok, k + ": other API minors of this ABI", "a table with another ABI major");
  bool majors_ok = true;
  std::string bad;
  for (uint32_t major : {0u, 2u, 999u}) {
    const void* t = entry(major, 0);
    if (t != nullptr && header_of(t)->abi_major != major) {
      majors_ok = false;
      bad = "host ABI " + std::to_string(major) + " got a table of ABI " + std::to_string(header_of(t)->abi_major);
    }
  }
  expect(majors_ok, k + ": other ABI majors refused", bad);
  expect(entry(GRASP_PLUGIN_ABI_VERSION, GRASP_PLUGIN_API_MINOR) == table, k + ": same table on every call",
         "a different pointer on the second call");
  return table;
}

// Bytes beyond `size` of a buffer prefilled with 0xA5 must stay untouched.
bool canary_intact(const unsigned char* buffer, size_t from, size_t total) {
  for (size_t i = from; i < total; ++i)
    if (buffer[i] != 0xA5) return false;
  return true;
}

template <class Api>
void check_null_handling(const Api& api, const char* kind) {
  const std::string k = std::string(kind) + " NULL handling";
  api.close(nullptr);
  report("PASS", k + ": close(NULL)");
  expect(api.last_error(nullptr) != nullptr, k + ": last_error(NULL) is not NULL", "returned NULL");
  void* handle = nullptr;
  const int rc = api.open("{ this is not json", &handle);
  if (rc == GRASP_PLUGIN_OK) {
    report("WARN", k + ": malformed configuration", "accepted (drivers should refuse it)");
    api.close(handle);
  } else {
    const char* text = api.last_error(nullptr);
    expect(text != nullptr && text[0] != '\0', k + ": malformed configuration refused with a message",
           "no message from last_error(NULL)");
  }
}

// Opens a driver handle directly and checks describe() against canaries: it writes within the
// full struct_size and within a small one (8 bytes), never changing struct_size. Returns the
// handle (nullptr when open failed) and the full description in *out.
template <class Api, class Info>
void* open_and_describe(const Api& api, const std::string& config, const char* kind, Info* out) {
  const std::string k = kind;
  void* handle = nullptr;
  // The open runs before its message is read (as one call's arguments, the two were
  // unsequenced, and the message could be the previous probe's).
  const int rc = api.open(config.c_str(), &handle);
  const std::string why = rc == GRASP_PLUGIN_OK ? "returned a NULL handle" : driver_text(api.last_error(nullptr));
  if (!expect(rc == GRASP_PLUGIN_OK && handle != nullptr, k + " open", why)) return nullptr;
  alignas(8) unsigned char buffer[2048];
  static_assert(sizeof(Info) < sizeof(buffer), "canary buffer too small");
  std::memset(buffer, 0xA5, sizeof buffer);
  auto* info = reinterpret_cast<Info*>(buffer);
  info->struct_size = sizeof(Info);
  const int described = api.describe(handle, info);
  expect(described == GRASP_PLUGIN_OK, k + " describe", driver_text(api.last_error(handle)));
  expect(info->struct_size == sizeof(Info) && canary_intact(buffer, sizeof(Info), sizeof buffer),
         k + " describe writes within struct_size", "wrote past the struct or changed struct_size");
  *out = *info;
  std::memset(buffer, 0xA5, sizeof buffer);
  info->struct_size = 8;
  api.describe(handle, info);
  expect(info->struct_size == 8 && canary_intact(buffer, 8, sizeof buffer),
         k + " describe honours a small struct_size (8)", "wrote past byte 8");
  return handle;
}

// ---- camera ---------------------------------------------------------------------------------

void check_camera(const char* file, const grasp_camera_plugin_api& api, const std::string& config) {
  check_null_handling(api, "camera");
  grasp_plugin_camera_info described{};
  void* handle = open_and_describe(api, config, "camera", &described);
  if (handle == nullptr) return;
  const uint32_t width = described.width, height = described.height;
  alignas(8) unsigned char buffer[1024];
  std::memset(buffer, 0xA5, sizeof buffer);
  auto* frame = reinterpret_cast<grasp_plugin_frame*>(buffer);
  frame->struct_size = 16;
  const int rc = api.capture(handle, frame);
  expect(rc == GRASP_PLUGIN_OK, "camera capture", rc == GRASP_PLUGIN_OK ? "" : driver_text(api.last_error(handle)));
  expect(frame->struct_size == 16 && canary_intact(buffer, 16, sizeof buffer),
         "camera capture honours a small struct_size (16)", "wrote past byte 16");
  api.close(handle);

  // Through libgrasp: the host's checks of every frame.
  grasp_camera* camera = nullptr;
  if (!expect(grasp_camera_open(file, config.c_str(), &camera) == GRASP_OK, "camera opens through libgrasp", error_text()))
    return;
  grasp_camera_info ci = GRASP_CAMERA_INFO_INIT;
  expect(grasp_camera_describe(camera, &ci) == GRASP_OK, "camera describe through libgrasp", error_text());
  expect(ci.width == width && ci.height == height, "camera description is stable", "size changed between handles");
  bool frames_ok = true;
  std::string why;
  for (int i = 0; i < 3 && frames_ok; ++i) {
    grasp_frame f = GRASP_FRAME_INIT;
    if (grasp_camera_capture(camera, &f) != GRASP_OK) {
      frames_ok = false;
      why = error_text();
      break;
    }
    size_t finite = 0, partial = 0;
    for (uint32_t v = 0; v < f.height; ++v) {
      const float* row = reinterpret_cast<const float*>(reinterpret_cast<const char*>(f.xyz) + v * f.xyz_stride);
      for (uint32_t u = 0; u < f.width; ++u) {
        const float* p = row + 3 * u;
        const int n = int(std::isfinite(p[0])) + int(std::isfinite(p[1])) + int(std::isfinite(p[2]));
        if (n == 3) ++finite;
        else if (n != 0) ++partial;
      }
      if (f.rgb != nullptr) {
        volatile uint8_t touch = f.rgb[v * f.rgb_stride + 3 * size_t(f.width) - 1];
        (void)touch;
      }
    }
    if (f.width != ci.width || f.height != ci.height || f.coords != ci.coords) {
      frames_ok = false;
      why = "frame " + std::to_string(i) + " differs from the description";
    } else if (partial != 0) {
      frames_ok = false;
      why = std::to_string(partial) + " pixels with some but not all coordinates NaN";
    } else if (finite == 0) {
      report("WARN", "camera frame " + std::to_string(i), "no measured pixel");
    }
  }
  expect(frames_ok, "camera delivers 3 frames matching its description", why);
  grasp_camera_close(camera);
}

// ---- arm ------------------------------------------------------------------------------------

// Angle of Raᵀ Rb, from atan2(|skew part|, (trace − 1) / 2): accurate near 0, unlike acos.
double rotation_angle(const double* a, const double* b) {
  double m[3][3];
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) {
      m[i][k] = 0;
      for (int r = 0; r < 3; ++r) m[i][k] += a[4 * r + i] * b[4 * r + k];
    }
  const double x = m[2][1] - m[1][2], y = m[0][2] - m[2][0], z = m[1][0] - m[0][1];
  return std::atan2(0.5 * std::sqrt(x * x + y * y + z * z), 0.5 * (m[0][0] + m[1][1] + m[2][2] - 1));
}
double position_distance(const double* a, const double* b) {
  return std::sqrt((a[3] - b[3]) * (a[3] - b[3]) + (a[7] - b[7]) * (a[7] - b[7]) + (a[11] - b[11]) * (a[11] - b[11]));
}

void check_arm(const char* file, const grasp_arm_plugin_api& api, const std::string& config, int samples, bool motion) {
  check_null_handling(api, "arm");
  grasp_plugin_arm_info described{};
  void* handle = open_and_describe(api, config, "arm", &described);
  if (handle == nullptr) return;
  const uint32_t n = described.dof;
  if (!expect(n >= 1 && n <= GRASP_PLUGIN_MAX_DOF, "arm dof", std::to_string(n))) {
    api.close(handle);
    return;
  }
  if (motion) {
    std::vector<double> outside(n);
    for (uint32_t j = 0; j < n; ++j) outside[j] = described.lower[j];
    outside[0] = described.lower[0] - 1.0;
    const int rc = api.move_to(handle, outside.data());
    const char* text = api.last_error(handle);
    expect(rc != GRASP_PLUGIN_OK && text && text[0], "arm move_to outside the limits refused with a message",
           rc == GRASP_PLUGIN_OK ? "accepted" : "no message");
  }
  api.close(handle);

  grasp_arm* arm = nullptr;
  if (!expect(grasp_arm_open(file, config.c_str(), &arm) == GRASP_OK, "arm opens through libgrasp", error_text())) return;
  grasp_arm_info ai = GRASP_ARM_INFO_INIT;
  expect(grasp_arm_describe(arm, &ai) == GRASP_OK, "arm describe through libgrasp", error_text());
  std::printf("      %s %s: %u joints, %s IK\n", ai.driver_name, ai.driver_version, ai.dof,
              ai.driver_ik ? "driver" : "host numeric");
  // Joint names: libgrasp refused the open above when a name broke plugin.h's rules.
  {
    const bool named = api.header.api_minor >= 2 && api.header.struct_size >= offsetof(grasp_arm_plugin_api, joint_name) + sizeof(void*) &&
                       api.joint_name != nullptr;
    std::string names;
    bool ok = true;
    for (uint32_t j = 0; j < n && ok; ++j) {
      const char* name = nullptr;
      ok = grasp_arm_joint_name(arm, j, &name) == GRASP_OK;
      if (ok) names += (j ? ", " : "") + std::string(name);
    }
    const char* past = nullptr;
    const bool past_end_refused = grasp_arm_joint_name(arm, n, &past) == GRASP_E_INVALID_ARGUMENT;
    if (named) {
      expect(ok && past_end_refused, "arm joint_name names every joint", ok ? "index dof was accepted" : error_text());
      if (ok) std::printf("      joints: %s\n", names.c_str());
    } else {
      report("SKIP", "arm joint_name", "not provided: libgrasp names the joints joint_1 .. joint_" + std::to_string(n));
    }
  }
  std::mt19937 rng(20261213);
  auto random_q = [&] {
    std::vector<double> q(n);
    for (uint32_t j = 0; j < n; ++j) q[j] = std::uniform_real_distribution<double>(ai.lower[j], ai.upper[j])(rng);
    return q;
  };

  // FK: rigid (checked by the host), deterministic, independent of the state.
  {
    const std::vector<double> q = random_q();
    double a[16], b[16];
    const bool ok = grasp_arm_fk(arm, q.data(), n, a) == GRASP_OK && grasp_arm_fk(arm, q.data(), n, b) == GRASP_OK;
    expect(ok && std::memcmp(a, b, sizeof a) == 0, "arm fk is rigid and deterministic", ok ? "two calls differ" : error_text());
    if (motion) {
      const std::vector<double> elsewhere = random_q();
      double c[16];
      const bool moved = grasp_arm_move_to(arm, elsewhere.data(), n) == GRASP_OK;
      expect(moved && grasp_arm_fk(arm, q.data(), n, c) == GRASP_OK && position_distance(a, c) < 1e-12 &&
                 rotation_angle(a, c) < 1e-9,
             "arm fk does not depend on the joint state", moved ? "fk changed after move_to" : error_text());
    }
  }

  // IK round trips.
  {
    int failures = 0;
    double worst_p = 0, worst_r = 0, total_ms = 0;
    std::string first;
    for (int s = 0; s < samples; ++s) {
      const std::vector<double> q = random_q();
      std::vector<double> out(n);
      double target[16], back[16];
      if (grasp_arm_fk(arm, q.data(), n, target) != GRASP_OK) {
        ++failures;
        continue;
      }
      const auto t0 = std::chrono::steady_clock::now();
      const int rc = grasp_arm_ik(arm, target, nullptr, out.data(), n);
      total_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (rc != GRASP_OK || grasp_arm_fk(arm, out.data(), n, back) != GRASP_OK) {
        if (first.empty()) first = "sample " + std::to_string(s) + ": " + error_text();
        ++failures;
        continue;
      }
      bool in_limits = true;
      for (uint32_t j = 0; j < n; ++j) in_limits = in_limits && out[j] >= ai.lower[j] && out[j] <= ai.upper[j];
      const double dp = position_distance(target, back), dr = rotation_angle(target, back);
      worst_p = std::max(worst_p, dp);
      worst_r = std::max(worst_r, dr);
      if (!in_limits || dp > 1e-5 || dr > 1e-4) {
        if (first.empty()) first = "sample " + std::to_string(s) + (in_limits ? ": pose error" : ": outside the limits");
        ++failures;
      }
    }
    char detail[256];
    std::snprintf(detail, sizeof detail, "%d/%d failed (%s)", failures, samples, first.c_str());
    expect(failures == 0, "arm FK(IK(T)) = T over " + std::to_string(samples) + " random reachable poses", detail);
    std::printf("      worst %.2e m, %.2e rad; %.3f ms per IK call on average\n", worst_p, worst_r,
                samples ? total_ms / samples : 0.0);
  }

  // Unreachable.
  {
    const std::vector<double> q = random_q();
    double target[16];
    std::vector<double> out(n);
    grasp_arm_fk(arm, q.data(), n, target);
    target[3] += 100.0;
    const int rc = grasp_arm_ik(arm, target, nullptr, out.data(), n);
    expect(rc == GRASP_E_UNREACHABLE && !error_text().empty(), "arm reports a pose 100 m away as unreachable",
           std::string(grasp_status_name(rc)) + ": " + error_text());
  }

  if (motion) {
    const std::vector<double> q = random_q();
    std::vector<double> read(n);
    bool ok = grasp_arm_move_to(arm, q.data(), n) == GRASP_OK && grasp_arm_read_joints(arm, read.data(), n) == GRASP_OK;
    double worst = 0;
    for (uint32_t j = 0; ok && j < n; ++j) worst = std::max(worst, std::abs(read[j] - q[j]));
    expect(ok && worst < 1e-3, "arm read_joints reports where move_to went", ok ? std::to_string(worst) : error_text());
    ok = grasp_arm_teach(arm, 1) == GRASP_OK;
    expect(ok, "arm teach mode on", error_text());
    if (ok) {
      const int rc = grasp_arm_move_to(arm, q.data(), n);
      expect(rc != GRASP_OK && !error_text().empty(), "arm refuses move_to in teach mode with a message",
             rc == GRASP_OK ? "moved" : "no message");
      if (ai.can_set_teach_joints) {
        const std::vector<double> taught = random_q();
        ok = grasp_arm_teach_set_joints(arm, taught.data(), n) == GRASP_OK &&
             grasp_arm_read_joints(arm, read.data(), n) == GRASP_OK;
        worst = 0;
        for (uint32_t j = 0; ok && j < n; ++j) worst = std::max(worst, std::abs(read[j] - taught[j]));
        expect(ok && worst < 1e-9, "arm teach_set_joints moves the reported joints", ok ? std::to_string(worst) : error_text());
      } else {
        report("SKIP", "arm teach_set_joints", "not provided (a hardware driver reads its encoders)");
      }
      expect(grasp_arm_teach(arm, 0) == GRASP_OK && grasp_arm_move_to(arm, q.data(), n) == GRASP_OK,
             "arm teach mode off, move_to works again", error_text());
    }
  } else {
    report("SKIP", "arm motion checks", "--no-motion");
  }
  grasp_arm_close(arm);
}

int usage() {
  std::fprintf(stderr,
               "usage: grasp-plugin-check [--config JSON] [--samples N] [--no-motion] [--in-process]\n"
               "                          [--timeout SECONDS] FILE.so\n");
  return 2;
}

enum class Phase { kLoad, kCamera, kArm };

// What the load phase found (its exit status when it ran in a child).
constexpr int kHasCamera = 1, kHasArm = 2, kLoadFailed = 100;

// One phase of the run, in this process. kLoad: load the file and find its entry symbols
// (returns kHasCamera | kHasArm, or kLoadFailed); kCamera / kArm: that kind's checks (returns
// the number of failures).
int run_phase(Phase phase, const std::string& path, const std::string& config, int samples, bool motion) {
  void* lib = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (lib == nullptr) {
    if (phase == Phase::kLoad) expect(false, "load", ::dlerror());
    return phase == Phase::kLoad ? kLoadFailed : 1;
  }
  auto camera_entry = reinterpret_cast<grasp_camera_plugin_entry_fn>(::dlsym(lib, GRASP_CAMERA_PLUGIN_ENTRY));
  auto arm_entry = reinterpret_cast<grasp_arm_plugin_entry_fn>(::dlsym(lib, GRASP_ARM_PLUGIN_ENTRY));
  if (phase == Phase::kLoad) {
    if (!expect(camera_entry != nullptr || arm_entry != nullptr, "entry symbol",
                "exports neither " GRASP_CAMERA_PLUGIN_ENTRY " nor " GRASP_ARM_PLUGIN_ENTRY))
      return kLoadFailed;
    return (camera_entry ? kHasCamera : 0) | (arm_entry ? kHasArm : 0);
  }
  if (phase == Phase::kCamera && camera_entry) {
    const void* t = check_handshake(camera_entry, "camera", kFirstCameraTable);
    if (t) {
      const auto& api = *static_cast<const grasp_camera_plugin_api*>(t);
      const bool entries = api.open && api.close && api.last_error && api.describe && api.capture;
      if (expect(entries, "camera handshake: mandatory entries", "an entry is NULL"))
        check_camera(path.c_str(), api, config);
    }
  }
  if (phase == Phase::kArm && arm_entry) {
    const void* t = check_handshake(arm_entry, "arm", kFirstArmTable);
    if (t) {
      const auto& api = *static_cast<const grasp_arm_plugin_api*>(t);
      const bool entries = api.open && api.close && api.last_error && api.describe && api.fk && api.read_joints &&
                           api.move_to && api.set_teach;
      if (expect(entries, "arm handshake: mandatory entries", "an entry is NULL"))
        check_arm(path.c_str(), api, config, samples, motion);
    }
  }
  return g_failures;
}

// The last line a phase's child prints when it finished by itself: this marker, then its
// result. A child that ends without it was ended by its driver.
constexpr const char* kDoneMarker = "\x1egrasp-plugin-check phase done ";

// Runs a phase in a child process, passing its report lines through as they come (and
// counting their FAILs). A child that ends without finishing (the driver crashed, aborted or
// called exit) or prints nothing for `timeout` seconds (it is then killed) is a FAIL line
// naming the phase, the signal or exit status, and the last check that reported. Returns the
// phase's result (see run_phase), or -1 when the child did not finish.
int run_isolated(Phase phase, const std::string& path, const std::string& config, int samples, bool motion,
                 int timeout) {
  static const char* const kNames[] = {"load", "camera checks", "arm checks"};
  const char* name = kNames[int(phase)];
  std::fflush(nullptr);
  int out[2];
  if (::pipe(out) != 0) {
    expect(false, name, std::string("cannot start a child process: ") + std::strerror(errno));
    return -1;
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    expect(false, name, std::string("cannot start a child process: ") + std::strerror(errno));
    return -1;
  }
  if (pid == 0) {
    // The driver's fatal signals end this child with that signal (a sanitizer runtime would
    // report and exit otherwise), for the parent to name.
    for (const int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) ::signal(sig, SIG_DFL);
    ::close(out[0]);
    ::dup2(out[1], 1);
    ::close(out[1]);
    std::setvbuf(stdout, nullptr, _IOLBF, 0);  // each line reaches the parent at once
    const int result = run_phase(phase, path, config, samples, motion);
    std::printf("%s%d\n", kDoneMarker, result);
    std::fflush(nullptr);
    ::_exit(0);
  }
  ::close(out[1]);
  std::string pending, last;
  bool hung = false;
  int result = -1;
  for (;;) {
    struct pollfd pfd = {out[0], POLLIN, 0};
    const int ready = ::poll(&pfd, 1, timeout * 1000);
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0) {
      hung = true;
      ::kill(pid, SIGKILL);
      break;
    }
    char buf[4096];
    const ssize_t k = ::read(out[0], buf, sizeof buf);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) break;
    pending.append(buf, size_t(k));
    for (size_t nl; (nl = pending.find('\n')) != std::string::npos; pending.erase(0, nl + 1)) {
      const std::string line = pending.substr(0, nl);
      if (line.rfind(kDoneMarker, 0) == 0) {
        result = std::atoi(line.c_str() + std::strlen(kDoneMarker));
        continue;
      }
      std::printf("%s\n", line.c_str());
      if (line.compare(0, 4, "FAIL") == 0) ++g_failures;
      if (line.size() > 6 && (line.compare(0, 4, "PASS") == 0 || line.compare(0, 4, "FAIL") == 0 ||
                              line.compare(0, 4, "WARN") == 0 || line.compare(0, 4, "SKIP") == 0))
        last = "'" + line.substr(6) + "'";
    }
  }
  ::close(out[0]);
  if (!pending.empty()) std::printf("%s\n", pending.c_str());
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (!hung && result >= 0) return result;
  std::string how;
  if (hung) {
    how = "printed nothing for " + std::to_string(timeout) + " s (the driver hangs?) and was killed";
  } else if (WIFSIGNALED(status)) {
    const char* abbrev = ::sigabbrev_np(WTERMSIG(status));
    how = "was killed by signal " + std::to_string(WTERMSIG(status)) + " (SIG" + (abbrev ? abbrev : "?") + ")";
  } else {
    how = "exited with status " + std::to_string(WEXITSTATUS(status)) + " (the driver called exit?)";
  }
  expect(false, std::string("driver process (") + name + ")",
         how + (last.empty() ? " before any check reported" : " after " + last) + "; the rest of the " + name +
             " did not run");
  return -1;
}

}  // namespace

// The conformance run; argv[0] is the program name, argv[1..] its arguments. Also reached as
// `grasp plugin check ...`. Each phase (loading, the camera checks, the arm checks) runs in a
// child process of its own, so a driver that crashes, exits or hangs is reported as a FAIL and
// the other phases still run; --in-process runs them here (for a debugger).
int grasp_plugin_check_main(int argc, char** argv) {
  std::string config = "{}";
  int samples = 50, timeout = 120;
  bool motion = true, in_process = false;
  const char* file = nullptr;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--config" && i + 1 < argc) config = argv[++i];
    else if (a == "--samples" && i + 1 < argc) samples = std::max(1, std::atoi(argv[++i]));
    else if (a == "--timeout" && i + 1 < argc) timeout = std::max(1, std::atoi(argv[++i]));
    else if (a == "--no-motion") motion = false;
    else if (a == "--in-process") in_process = true;
    else if (a == "-h" || a == "--help") return usage();
    else if (!a.empty() && a[0] == '-') return usage();
    else if (file == nullptr) file = argv[i];
    else return usage();
  }
  if (file == nullptr) return usage();
  const std::string path = std::strchr(file, '/') ? file : std::string("./") + file;

  std::printf("grasp-plugin-check %s (libgrasp %s, plugin ABI %d.%d, %s)\n", path.c_str(), grasp_version(),
              GRASP_PLUGIN_ABI_VERSION, GRASP_PLUGIN_API_MINOR,
              in_process ? "in this process" : "each phase in a child process");
  const auto run = [&](Phase phase) {
    return in_process ? run_phase(phase, path, config, samples, motion)
                      : run_isolated(phase, path, config, samples, motion, timeout);
  };
  const int kinds = run(Phase::kLoad);
  if (kinds == kLoadFailed || kinds < 0) {
    std::printf("FAILED: %d check(s) failed\n", g_failures);
    return 1;
  }
  if (kinds & kHasCamera) run(Phase::kCamera);
  if (kinds & kHasArm) run(Phase::kArm);
  std::printf("%s: %d check(s) failed\n", g_failures ? "FAILED" : "PASSED", g_failures);
  return g_failures ? 1 : 0;
}
