// Helpers shared by the extern "C" shims: the one catch-all that turns exceptions into status
// codes and the thread-local message, and copies of versioned structs across the boundary.
// Shims hold no logic of their own: they check arguments, call the core, map the outcome.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "core/error.h"
#include "grasp/grasp.h"

namespace grasp::capi {

// Records "<function>: <message>" as the calling thread's last error and returns `status`.
int set_error(const char* function, Status status, const std::string& message) noexcept;

// Maps the exception in flight (Error → its status, bad_alloc → NO_MEMORY, anything else →
// INTERNAL) to a status and records its message. Call only inside a catch block.
int handle_exception(const char* function) noexcept;

// Throws kInvalidArgument "<name> is NULL" when p is null.
inline void require_arg(const void* p, const char* name) {
  if (p == nullptr) fail(Status::kInvalidArgument, std::string(name) + " is NULL");
}

// Smallest struct_size accepted for each versioned struct: the size of its first version.
template <class T>
constexpr size_t first_version_size();

// Reads a caller's versioned struct: fields the caller's (older) struct_size does not cover
// keep the defaults in `defaults`. Refuses a size below the first version (kInvalidArgument)
// or above this library's (kVersion).
template <class T>
T read_versioned(const T* in, const T& defaults, const char* name) {
  require_arg(in, name);
  const uint32_t size = in->struct_size;
  if (size > sizeof(T))
    fail(Status::kVersion, std::string(name) + "->struct_size " + std::to_string(size) +
                               " is larger than this library's " + std::to_string(sizeof(T)) +
                               " (built against a newer grasp.h? use a newer libgrasp)");
  if (size < first_version_size<T>())
    fail(Status::kInvalidArgument, std::string(name) + "->struct_size " + std::to_string(size) +
                                       " is smaller than the first version's " +
                                       std::to_string(first_version_size<T>()) +
                                       " (not initialised?)");
  T out = defaults;
  std::memcpy(static_cast<void*>(&out), in, size);
  out.struct_size = static_cast<uint32_t>(sizeof(T));
  return out;
}

// Checks that `struct_size` of an output struct is one this library can fill (the same rules
// as read_versioned); throws otherwise.
template <class T>
void check_out_size(uint32_t size, const char* name) {
  if (size > sizeof(T))
    fail(Status::kVersion, std::string(name) + "->struct_size " + std::to_string(size) +
                               " is larger than this library's " + std::to_string(sizeof(T)));
  if (size < first_version_size<T>())
    fail(Status::kInvalidArgument, std::string(name) + "->struct_size " + std::to_string(size) +
                                       " is smaller than the first version's " +
                                       std::to_string(first_version_size<T>()));
}

// Writes the first `size` bytes of `value` into `out` (caller's struct_size), keeping it.
template <class T>
void write_versioned(const T& value, T* out, uint32_t size) {
  std::memcpy(static_cast<void*>(out), &value, size);
  out->struct_size = size;
}

// *_init(): writes `defaults` for the caller's struct_size.
template <class T>
void init_versioned(T* out, uint32_t size, const T& defaults, const char* name) {
  require_arg(out, name);
  check_out_size<T>(size, name);
  write_versioned(defaults, out, size);
}

}  // namespace grasp::capi

// Every export body: GRASP_CAPI_BEGIN ... return GRASP_OK; GRASP_CAPI_END
#define GRASP_CAPI_BEGIN try {
#define GRASP_CAPI_END                               \
  }                                                  \
  catch (...) {                                      \
    return ::grasp::capi::handle_exception(__func__); \
  }
