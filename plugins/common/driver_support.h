// Helpers for the C++ drivers shipped with grasp (arm_dh, camera_files): no exception may
// leave a driver, so every entry runs its body through guarded(), which turns exceptions into
// a GRASP_PLUGIN_E_* code and the handle's last_error text. Header-only; drivers include
// plugin.h and this, never libgrasp.
#pragma once

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <exception>
#include <new>
#include <stdexcept>
#include <string>

#include "grasp/plugin.h"

namespace grasp::driver {

// A failure with the code the entry should return.
struct Failure : std::runtime_error {
  Failure(int status, const std::string& message) : std::runtime_error(message), code(status) {}
  int code;
};

// Stores `message` in `error` (keeping the old text if even that fails) and returns `code`.
inline int record(std::string& error, int code, const std::string& message) noexcept {
  try {
    error = message;
  } catch (...) {
  }
  return code;
}

// Runs body() (returning a status); maps Failure to its code, std::invalid_argument (a bad
// configuration or argument) to GRASP_PLUGIN_E_INVALID_ARGUMENT and anything else to
// GRASP_PLUGIN_E_FAILED, with the message stored in `error`.
template <class F>
int guarded(std::string& error, F&& body) noexcept {
  try {
    return body();
  } catch (const Failure& e) {
    return record(error, e.code, e.what());
  } catch (const std::invalid_argument& e) {
    return record(error, GRASP_PLUGIN_E_INVALID_ARGUMENT, e.what());
  } catch (const std::bad_alloc&) {
    return record(error, GRASP_PLUGIN_E_FAILED, "out of memory");
  } catch (const std::exception& e) {
    return record(error, GRASP_PLUGIN_E_FAILED, e.what());
  } catch (...) {
    return record(error, GRASP_PLUGIN_E_FAILED, "unknown exception");
  }
}

// Copies the fields of `full` that lie within the host's struct_size into *out, leaving
// out->struct_size alone (plugin.h, "Structs").
template <class T>
void write_within_size(const T& full, T* out) {
  const size_t size = out->struct_size < sizeof(T) ? out->struct_size : sizeof(T);
  if (size > sizeof(uint32_t))
    std::memcpy(reinterpret_cast<char*>(out) + sizeof(uint32_t), reinterpret_cast<const char*>(&full) + sizeof(uint32_t),
                size - sizeof(uint32_t));
}

// Runs an entry's body on a driver's handle, a T with a std::string `error` member: a NULL
// handle is refused (its message into `open_error`, what last_error(NULL) returns), exceptions
// become a status and the handle's message (guarded above).
template <class T, class F>
int guarded_on(void* handle, std::string& open_error, F&& body) noexcept {
  if (handle == nullptr) return record(open_error, GRASP_PLUGIN_E_INVALID_ARGUMENT, "handle is NULL");
  T* t = static_cast<T*>(handle);
  return guarded(t->error, [&] { return body(*t); });
}

// Writes a packed frame (xyz: width × 3 floats per row; rgb: NULL or width × 3 bytes per row)
// into the host's struct (within its struct_size).
inline void write_frame(uint32_t width, uint32_t height, uint32_t coords, const float* xyz, const uint8_t* rgb,
                        double timestamp, uint64_t sequence, grasp_plugin_frame* out) {
  grasp_plugin_frame f;
  std::memset(&f, 0, sizeof(f));
  f.width = width;
  f.height = height;
  f.coords = coords;
  f.xyz = xyz;
  f.xyz_stride = size_t(width) * 3 * sizeof(float);
  f.rgb = rgb;
  f.rgb_stride = rgb ? size_t(width) * 3 : 0;
  f.timestamp = timestamp;
  f.sequence = sequence;
  write_within_size(f, out);
}

// A measured point (x, y, z) moved by the rigid transform m (4x4 row-major) into out: products
// in double, rounded to float once. The one arithmetic by which camera_files, camera_rosbag and
// grasp_ros move captures into the base frame, so that they agree to the bit.
inline void transform_point(const double* m, double x, double y, double z, float* out) {
  out[0] = float(m[0] * x + m[1] * y + m[2] * z + m[3]);
  out[1] = float(m[4] * x + m[5] * y + m[6] * z + m[7]);
  out[2] = float(m[8] * x + m[9] * y + m[10] * z + m[11]);
}

// What breaks plugin.h's joint_name rule in one name (its repeats are for the caller): nothing,
// no character, GRASP_PLUGIN_MAX_JOINT_NAME bytes or more, or a byte outside 0x21..0x7e
// (printable ASCII other than space), given in `byte`. The host checks every driver's names
// with it; arm_dh and arm_urdf check their configurations' with it.
struct JointNameFault {
  enum Kind { kNone, kEmpty, kTooLong, kByte } kind = kNone;
  unsigned char byte = 0;
};

inline JointNameFault joint_name_fault(const char* name, size_t length) {
  JointNameFault f;
  if (length == 0) f.kind = JointNameFault::kEmpty;
  else if (length >= GRASP_PLUGIN_MAX_JOINT_NAME) f.kind = JointNameFault::kTooLong;
  for (size_t i = 0; f.kind == JointNameFault::kNone && i < length; ++i) {
    const auto c = static_cast<unsigned char>(name[i]);
    if (c < 0x21 || c > 0x7e) {
      f.kind = JointNameFault::kByte;
      f.byte = c;
    }
  }
  return f;
}

// Moves `points` packed xyz points in place by the rigid transform m (4x4 row-major) with
// transform_point; points without a measurement (NaN) stay as they are.
inline void transform_points(const double* m, float* xyz, size_t points) {
  for (size_t i = 0; i < points; ++i) {
    float* p = xyz + 3 * i;
    if (!std::isnan(p[0])) transform_point(m, p[0], p[1], p[2], p);
  }
}

// The point of pixel (u, v) measured at depth z metres (> 0) of a pinhole camera (fx, fy, cx,
// cy in pixels), camera optical frame, in out[0..3): double arithmetic, rounded to float once.
// The one deprojection of camera_files' RGB-D captures and camera_rosbag's depth images, so a
// capture read either way is the same frame to the bit.
inline void deproject(uint32_t u, uint32_t v, double z, double fx, double fy, double cx, double cy, float* out) {
  out[0] = float((u - cx) * z / fx);
  out[1] = float((v - cy) * z / fy);
  out[2] = float(z);
}

// Why `path` is not a readable regular file or folder, for a message that follows its name:
// "does not exist", "is a device, FIFO or socket, not a file or folder", "has a name longer
// than the file system allows", or the system's reason. "" when it is a file or a folder.
inline std::string path_problem(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return "does not exist";
    if (errno == ENAMETOOLONG) return "has a name longer than the file system allows (255 bytes per name)";
    if (errno == ENOTDIR) return "does not exist (a part of its path is not a folder)";
    return std::string("cannot be reached: ") + std::strerror(errno);
  }
  if (S_ISREG(st.st_mode) || S_ISDIR(st.st_mode)) return "";
  return "is a device, FIFO or socket, not a file or folder";
}

}  // namespace grasp::driver
