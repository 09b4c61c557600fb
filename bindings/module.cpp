// grasp._grasp: the C++ core for Python. One bind_<area> per file, called in dependency order
// (errors first, so every later binding can raise them).
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "core/paper.h"

namespace {

namespace py = pybind11;
namespace paper = grasp::paper;

// The paper's figures (core/paper.h), as grasp.eval.PAPER and PAPER_TIMING_MS read them.
void bind_paper(py::module_& m) {
  py::dict figures;
  figures["leave_one_out_accuracy"] = paper::kLeaveOneOutAccuracy;
  figures["random_placements_accuracy"] = paper::kPlacementAccuracy;
  figures["novel_objects_accuracy"] = paper::kNovelAssociation;
  py::dict rotation;
  rotation["asymmetric"] = paper::kRotationAsymmetric;
  rotation["partially symmetric"] = paper::kRotationPartiallySymmetric;
  figures["rotation_within_one_step"] = rotation;
  py::dict grasps;
  grasps["trained"] = paper::kGraspTrained;
  grasps["similar novel"] = paper::kGraspSimilarNovel;
  grasps["completely novel"] = paper::kGraspCompletelyNovel;
  figures["grasp_success"] = grasps;
  m.attr("PAPER") = figures;
  py::dict timing;
  for (const paper::StageMs& s : paper::kTimingMs) timing[s.stage] = s.ms;
  m.attr("PAPER_TIMING_MS") = timing;
}

}  // namespace

PYBIND11_MODULE(_grasp, m) {
  namespace gb = grasp::py_bind;
  m.doc() = "Bindings of the grasp C++ core (use the `grasp` package, which re-exports them).";
  m.attr("__version__") = GRASP_VERSION_STRING;
  bind_paper(m);
  gb::bind_errors(m);
  gb::bind_frame(m);
  gb::bind_options(m);
  gb::bind_camera(m);
  gb::bind_dataset(m);
  gb::bind_plugins(m);
  gb::bind_context(m);
#ifdef GRASP_PY_WITH_SIM
  gb::bind_sim(m);
#endif
}
