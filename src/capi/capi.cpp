#include "capi/capi.h"

#include <new>

#include "core/dataset.h"
#include "core/frame.h"
#include "core/model.h"
#include "grasp/plugin.h"
#include <type_traits>

namespace {
thread_local std::string t_last_error;
}

// The C status codes and the C++ enum are one list.
static_assert(GRASP_OK == static_cast<int>(grasp::Status::kOk));
static_assert(GRASP_E_INVALID_ARGUMENT == static_cast<int>(grasp::Status::kInvalidArgument));
static_assert(GRASP_E_NOT_TRAINED == static_cast<int>(grasp::Status::kNotTrained));
static_assert(GRASP_E_NO_OBJECT == static_cast<int>(grasp::Status::kNoObject));
static_assert(GRASP_E_UNREACHABLE == static_cast<int>(grasp::Status::kUnreachable));
static_assert(GRASP_E_IO == static_cast<int>(grasp::Status::kIo));
static_assert(GRASP_E_CORRUPT == static_cast<int>(grasp::Status::kCorrupt));
static_assert(GRASP_E_VERSION == static_cast<int>(grasp::Status::kVersion));
static_assert(GRASP_E_PLUGIN == static_cast<int>(grasp::Status::kPlugin));
static_assert(GRASP_E_CANCELLED == static_cast<int>(grasp::Status::kCancelled));
static_assert(GRASP_E_NO_MEMORY == static_cast<int>(grasp::Status::kNoMemory));
static_assert(GRASP_E_INTERNAL == static_cast<int>(grasp::Status::kInternal));
static_assert(GRASP_E_UNKNOWN_OBJECT == static_cast<int>(grasp::Status::kUnknownObject));

// The limits of grasp.h are the core's.
static_assert(GRASP_MAX_FRAME_SIDE == grasp::kMaxFrameSide);
static_assert(GRASP_PLUGIN_MAX_FRAME_SIDE == grasp::kMaxFrameSide);
static_assert(GRASP_MAX_CLASSES == grasp::kMaxClasses);
static_assert(GRASP_MAX_VIEWS == grasp::kMaxViews);
static_assert(GRASP_MAX_DEMONSTRATIONS == grasp::kMaxDemonstrations);
static_assert(GRASP_MAX_NAME_LENGTH == grasp::kMaxNameLength);
static_assert(GRASP_MAX_MODEL_BYTES == grasp::kMaxModelBytes);

namespace grasp::capi {

int set_error(const char* function, Status status, const std::string& message) noexcept {
  try {
    t_last_error.assign(function);
    t_last_error += ": ";
    t_last_error += message;
  } catch (...) {
    // Out of memory while formatting: keep a static text rather than fail.
    try {
      t_last_error = "out of memory";
    } catch (...) {
    }
  }
  return static_cast<int>(status);
}

int handle_exception(const char* function) noexcept {
  try {
    throw;
  } catch (const Error& e) {
    return set_error(function, e.status(), e.what());
  } catch (const std::bad_alloc&) {
    return set_error(function, Status::kNoMemory, "out of memory");
  } catch (const std::exception& e) {
    return set_error(function, Status::kInternal, std::string("internal error: ") + e.what());
  } catch (...) {
    return set_error(function, Status::kInternal, "internal error: unknown exception");
  }
}

}  // namespace grasp::capi

extern "C" {

GRASP_API const char* grasp_error_message(void) { return t_last_error.c_str(); }

GRASP_API const char* grasp_status_name(int status) { return grasp::status_name(status); }

}  // extern "C"
