#include "capi/handles.h"
#include "capi/structs.h"

namespace {
constexpr grasp_ctx_options kDefaultOptions = GRASP_CTX_OPTIONS_INIT;
}

extern "C" {

GRASP_API int grasp_frame_init(grasp_frame* frame, uint32_t struct_size) {
  GRASP_CAPI_BEGIN
  const grasp_frame defaults = GRASP_FRAME_INIT;
  grasp::capi::init_versioned(frame, struct_size, defaults, "frame");
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_ctx_options_init(grasp_ctx_options* options, uint32_t struct_size) {
  GRASP_CAPI_BEGIN
  grasp::capi::init_versioned(options, struct_size, kDefaultOptions, "options");
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API int grasp_ctx_create(grasp_ctx** out, uint32_t api_version,
                               const grasp_ctx_options* options) {
  GRASP_CAPI_BEGIN
  using grasp::fail;
  using grasp::Status;
  grasp::capi::require_arg(out, "out");
  const uint32_t major = api_version / 1000, minor = api_version % 1000;
  if (major != GRASP_ABI_VERSION || minor > GRASP_API_MINOR)
    fail(Status::kVersion, "caller built for API " + std::to_string(major) + "." +
                               std::to_string(minor) + ", this library provides " +
                               std::to_string(GRASP_ABI_VERSION) + "." +
                               std::to_string(GRASP_API_MINOR) +
                               " (pass GRASP_API_VERSION; same major, minor up to the library's)");
  const grasp_ctx_options o =
      options ? grasp::capi::read_versioned(options, kDefaultOptions, "options") : kDefaultOptions;
  grasp::require(o.log_level <= GRASP_LOG_DEBUG,
                 "options->log_level " + std::to_string(o.log_level) +
                     " is not one of GRASP_LOG_ERROR..GRASP_LOG_DEBUG");
  grasp::ContextOptions co;
  co.log_level = static_cast<grasp::LogLevel>(o.log_level);
  co.seed = o.seed;
  if (o.log_fn) {
    const grasp_log_fn fn = o.log_fn;
    void* const user = o.log_user_data;
    co.log_sink = [fn, user](grasp::LogLevel level, const std::string& line) {
      fn(static_cast<int>(level), line.c_str(), user);
    };
  }
  *out = new grasp_ctx(std::move(co));
  return GRASP_OK;
  GRASP_CAPI_END
}

GRASP_API void grasp_ctx_destroy(grasp_ctx* ctx) { delete ctx; }

}  // extern "C"
