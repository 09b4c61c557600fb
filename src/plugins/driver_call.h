// Calling into a driver: its status codes mapped to the library's, its last_error text, and
// opening a handle — shared by cameras and arms.
#pragma once

#include <string>

#include "core/error.h"
#include "plugins/library.h"

namespace grasp::plugins {

using LastErrorFn = const char* (*)(void*);
using OpenFn = int (*)(const char*, void**);

// Maps a GRASP_PLUGIN_E_* code to the library's status (unknown codes: kPlugin).
Status driver_status(int rc);

// Longest driver message kept, bytes: a message names a path and the cause after it, and a
// path alone may take 4096 bytes.
constexpr size_t kMaxDriverMessage = 16384;

// The driver's last_error text for `handle` as one line (control characters become spaces):
// "(the driver gave no message)" when it returns NULL or "", cut at kMaxDriverMessage bytes.
std::string driver_message(LastErrorFn last_error, void* handle);

// Calls open(config_json) and returns the handle. Throws the driver's failure ("<driver> open
// failed: <message>", its status mapped) or kPlugin for a NULL handle.
void* open_driver_handle(const Library& library, OpenFn open, LastErrorFn last_error,
                         const std::string& config_json);

// Throws "<driver> <entry>: <message>" with the mapped status unless rc is GRASP_PLUGIN_OK.
void check_driver_call(const Library& library, LastErrorFn last_error, void* handle, int rc,
                       const char* entry);

}  // namespace grasp::plugins
