#include "capi/capi.h"

#define GRASP_STR2(x) #x
#define GRASP_STR(x) GRASP_STR2(x)

extern "C" {

GRASP_API const char* grasp_version(void) {
  return GRASP_STR(GRASP_VERSION_MAJOR) "." GRASP_STR(GRASP_VERSION_MINOR) "." GRASP_STR(
      GRASP_VERSION_PATCH);
}

GRASP_API uint32_t grasp_abi_version(void) { return GRASP_ABI_VERSION; }

GRASP_API uint32_t grasp_api_version(void) { return GRASP_API_VERSION; }

}  // extern "C"
