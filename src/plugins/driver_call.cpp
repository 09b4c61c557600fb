#include "plugins/driver_call.h"

#include <cstring>

#include "grasp/plugin.h"

namespace grasp::plugins {

Status driver_status(int rc) {
  switch (rc) {
    case GRASP_PLUGIN_E_INVALID_ARGUMENT: return Status::kInvalidArgument;
    case GRASP_PLUGIN_E_UNREACHABLE: return Status::kUnreachable;
    case GRASP_PLUGIN_E_IO: return Status::kIo;
    default: return Status::kPlugin;
  }
}

std::string driver_message(LastErrorFn last_error, void* handle) {
  const char* text = last_error(handle);
  if (text == nullptr || text[0] == '\0') return "(the driver gave no message)";
  std::string line(text, ::strnlen(text, kMaxDriverMessage));
  for (char& c : line)  // one line: grasp_error_message() is one
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  if (line.size() == kMaxDriverMessage) line += " (cut at " + std::to_string(kMaxDriverMessage) + " bytes)";
  return line;
}

void* open_driver_handle(const Library& library, OpenFn open, LastErrorFn last_error,
                         const std::string& config_json) {
  void* handle = nullptr;
  const int rc = open(config_json.c_str(), &handle);
  if (rc != GRASP_PLUGIN_OK)
    fail(driver_status(rc), library.describe() + " open failed: " + driver_message(last_error, nullptr));
  if (handle == nullptr)
    fail(Status::kPlugin, library.describe() + " open reported success but returned a NULL handle");
  return handle;
}

void check_driver_call(const Library& library, LastErrorFn last_error, void* handle, int rc,
                       const char* entry) {
  if (rc == GRASP_PLUGIN_OK) return;
  fail(driver_status(rc), library.describe() + " " + entry + ": " + driver_message(last_error, handle));
}

}  // namespace grasp::plugins
