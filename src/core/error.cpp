#include "core/error.h"

namespace grasp {

const char* status_name(int status) noexcept {
  switch (static_cast<Status>(status)) {
    case Status::kOk: return "GRASP_OK";
    case Status::kInvalidArgument: return "GRASP_E_INVALID_ARGUMENT";
    case Status::kNotTrained: return "GRASP_E_NOT_TRAINED";
    case Status::kNoObject: return "GRASP_E_NO_OBJECT";
    case Status::kUnreachable: return "GRASP_E_UNREACHABLE";
    case Status::kIo: return "GRASP_E_IO";
    case Status::kCorrupt: return "GRASP_E_CORRUPT";
    case Status::kVersion: return "GRASP_E_VERSION";
    case Status::kPlugin: return "GRASP_E_PLUGIN";
    case Status::kCancelled: return "GRASP_E_CANCELLED";
    case Status::kNoMemory: return "GRASP_E_NO_MEMORY";
    case Status::kInternal: return "GRASP_E_INTERNAL";
    case Status::kUnknownObject: return "GRASP_E_UNKNOWN_OBJECT";
  }
  return "GRASP_E_UNKNOWN";
}

}  // namespace grasp
