// Fuzz target: label.json of a labelled capture folder (docs/captures-format.md), through
// grasp_eval_labelled_captures: the input is the label of capture "a" (a folder beside a
// well-labelled "b"). Strict JSON, known keys once each, a class name and a finite grasp point:
// anything else is refused with the file and its cause, never a crash.
#include <grasp/eval.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string folder = [] {
    const std::string f = grasp_fuzz::scratch_folder() + "/captures";
    ::mkdir(f.c_str(), 0700);
    ::mkdir((f + "/a").c_str(), 0700);
    ::mkdir((f + "/b").c_str(), 0700);
    const std::string good = "{\"class\": \"mug\", \"grasp_point\": [0.1, 0.0, 0.5]}";
    grasp_fuzz::write_file(f + "/b/label.json", good.data(), good.size());
    return f;
  }();
  grasp_fuzz::write_file(folder + "/a/label.json", data, size);
  grasp_eval_document* doc = nullptr;
  const int rc = grasp_eval_labelled_captures(folder.c_str(), &doc);
  grasp_fuzz::check_status(rc, "grasp_eval_labelled_captures");
  if (rc == GRASP_OK && grasp_eval_document_json(doc) == nullptr) std::abort();
  grasp_eval_document_destroy(doc);
  return 0;
}
