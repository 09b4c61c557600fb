// Fuzz target: grasp_model_load on arbitrary bytes. A refused file leaves the context's model as
// it was (checked: the trained flag does not change on failure); an accepted one must describe
// itself consistently. (Saving is left out: its fsync would dominate every execution.)
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static grasp_ctx* ctx = [] {
    grasp_ctx* c = nullptr;
    if (grasp_ctx_create(&c, GRASP_API_VERSION, nullptr) != GRASP_OK) std::abort();
    return c;
  }();
  static const std::string path = grasp_fuzz::scratch_folder() + "/input.graspmodel";
  grasp_fuzz::write_file(path, data, size);
  grasp_model_info before = {};
  before.struct_size = sizeof before;
  if (grasp_ctx_model_info(ctx, &before) != GRASP_OK) std::abort();
  const int rc = grasp_model_load(ctx, path.c_str());
  grasp_fuzz::check_status(rc, "grasp_model_load");
  grasp_model_info after = {};
  after.struct_size = sizeof after;
  if (grasp_ctx_model_info(ctx, &after) != GRASP_OK) std::abort();
  if (rc != GRASP_OK && after.trained != before.trained) std::abort();
  if (rc == GRASP_OK) {
    if (!after.trained || after.classes == 0) std::abort();
    for (uint32_t c = 0; c < after.classes; ++c) {
      const char* name = nullptr;
      if (grasp_ctx_class_name(ctx, c, &name) != GRASP_OK || name == nullptr || name[0] == '\0') std::abort();
    }
  }
  return 0;
}
