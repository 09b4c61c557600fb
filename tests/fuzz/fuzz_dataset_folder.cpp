// Fuzz target: grasp_dataset_load on a dataset folder made from one input. The input packs the
// folder's files, separated by kSeparator lines (fuzz_support.h): part 0 is dataset.json, part k
// (k >= 1) is views/k.pcd (seed: tests/fuzz/corpus/dataset_folder). A loaded dataset must be
// consistent with itself: every view readable, class in range, α wrapped into [0, 2π).
#include <sys/stat.h>

#include <cmath>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string folder = grasp_fuzz::scratch_folder() + "/dataset";
  static const bool made = ::mkdir(folder.c_str(), 0755) == 0 && ::mkdir((folder + "/views").c_str(), 0755) == 0;
  if (!made) std::abort();
  const std::vector<std::string> parts = grasp_fuzz::split_parts(data, size);
  if (parts.size() > 16) return -1;  // not a useful input: reject it from the corpus
  grasp_fuzz::write_file(folder + "/dataset.json", parts[0].data(), parts[0].size());
  for (size_t k = 1; k < 16; ++k) {
    const std::string view = folder + "/views/" + std::to_string(k) + ".pcd";
    if (k < parts.size()) grasp_fuzz::write_file(view, parts[k].data(), parts[k].size());
    else ::unlink(view.c_str());
  }
  grasp_dataset* ds = nullptr;
  const int rc = grasp_dataset_load(folder.c_str(), &ds);
  grasp_fuzz::check_status(rc, "grasp_dataset_load");
  if (rc != GRASP_OK) {
    if (ds != nullptr) std::abort();  // out-parameters stay untouched on error
    return 0;
  }
  uint32_t classes = 0, views = 0, demos = 0;
  if (grasp_dataset_class_count(ds, &classes) != GRASP_OK || grasp_dataset_view_count(ds, &views) != GRASP_OK ||
      grasp_dataset_demonstration_count(ds, &demos) != GRASP_OK)
    std::abort();
  if ((views > 0 || demos > 0) && classes == 0) std::abort();
  for (uint32_t i = 0; i < views; ++i) {
    uint32_t cls = 0;
    double alpha = 0;
    grasp_frame f = GRASP_FRAME_INIT;
    if (grasp_dataset_get_view(ds, i, &cls, &alpha, &f) != GRASP_OK || cls >= classes || !(alpha >= 0 && alpha < 2 * M_PI))
      std::abort();
  }
  grasp_dataset_destroy(ds);
  return 0;
}
