// Errors of the C++ core.
//
// The core reports every failure by throwing grasp::Error, which carries one of the status
// codes of the C ABI (include/grasp/grasp.h) and a one-line message saying what to fix. The C
// ABI shims turn it into a status and the thread-local message; the Python bindings turn it
// into a grasp.GraspError subclass. Numerical outcomes that are not misuse (an unreachable
// pose, no object found) are also Errors, with their own status, so a caller can tell them
// apart.
#pragma once

#include <stdexcept>
#include <string>

namespace grasp {

// Mirrors the GRASP_OK / GRASP_E_* codes of grasp.h (checked by static_assert in src/capi).
enum class Status : int {
  kOk = 0,
  kInvalidArgument = -1,
  kNotTrained = -2,
  kNoObject = -3,
  kUnreachable = -4,
  kIo = -5,
  kCorrupt = -6,
  kVersion = -7,
  kPlugin = -8,
  kCancelled = -9,
  kNoMemory = -10,
  kInternal = -11,
  kUnknownObject = -12,
};

// Symbolic name, "GRASP_E_IO" style; "GRASP_E_UNKNOWN" for values outside the enum.
const char* status_name(int status) noexcept;

class Error : public std::runtime_error {
 public:
  Error(Status status, const std::string& message) : std::runtime_error(message), status_(status) {}
  Status status() const noexcept { return status_; }

 private:
  Status status_;
};

// Throw an Error; for brevity at the many argument checks.
[[noreturn]] inline void fail(Status status, const std::string& message) { throw Error(status, message); }

// Throw kInvalidArgument with `message` unless `condition` holds.
// Build the message only on failure (a concatenated message is built by the caller on every
// call: write `if (!cond) fail(...)` on paths that must not allocate, such as orienting).
inline void require(bool condition, const std::string& message) {
  if (!condition) fail(Status::kInvalidArgument, message);
}
// A literal message: no std::string (and no heap allocation) unless the condition fails.
inline void require(bool condition, const char* message) {
  if (!condition) fail(Status::kInvalidArgument, message);
}

}  // namespace grasp
