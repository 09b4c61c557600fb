// The context: train, orient, preprocess, cross-validate, model files — over the same core
// objects the C ABI's grasp_ctx wraps (src/capi/pipeline.cpp): an immutable Model behind a
// shared_ptr swapped atomically, a thread_local OrientWorkspace per orienting thread. Long calls
// release the GIL, so orienting from many Python threads runs in parallel.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <memory>

#include "bindings.h"
#include "core/centre_of_mass.h"
#include "core/captures.h"
#include "core/context.h"
#include "core/evaluation.h"
#include "core/model.h"

namespace grasp::py_bind {

namespace {

// Python's OrientResult: the core's record (read by the properties below), the class name
// copied out of the model, and whether an arm was given.
struct PyOrientResult {
  OrientResult r;
  std::string class_name;
  bool has_arm = false;
};

// Python's PreprocessResult: the core's record (its counts and flags; its points and pixels
// moved into the arrays), and its arrays in the frame's coordinates.
struct PyPreprocessResult {
  PreprocessResult r;
  py::array bbox, table_plane, object_mean, working_from_frame, pixels, points, mask;
};

struct PyCrossValidation {
  uint32_t folds = 0;
  double accuracy = 0;
  SvmParams params;
  std::vector<std::string> class_names;
  py::array true_class, predicted_class, confidence, true_alpha, estimated_alpha;
};

struct PyModelInfo {
  uint32_t classes = 0, views = 0, demonstrations = 0, grid_size = 0, support_vectors = 0;
  SvmParams svm;
  double cv_accuracy = -1;
  bool class_probabilities = false;
  TrainOptions options;
  std::vector<std::string> class_names;
};

// A shared_ptr<py::object> whose last release takes the GIL (it may be dropped without it).
std::shared_ptr<py::object> gil_safe(py::object o) {
  return std::shared_ptr<py::object>(new py::object(std::move(o)), [](py::object* p) {
    py::gil_scoped_acquire gil;
    delete p;
  });
}

template <int R, int C>
py::array matrix_copy(const Eigen::Matrix<double, R, C>& m) {
  Eigen::Matrix<double, R, C, (C > 1 ? Eigen::RowMajor : Eigen::ColMajor)> rm = m;
  std::vector<double> v(rm.data(), rm.data() + R * C);
  if (C == 1) return owned_array(std::move(v), {R});
  return owned_array(std::move(v), {R, C});
}

Eigen::Vector3d grasp_point_arg(const Eigen::Vector3d& p) {
  require(p.allFinite(), "grasp_point has a non-finite coordinate");
  return p;
}

constexpr const char* kOrientDoc = R"doc(
Orient: the hand orientation with which to approach the object at ``grasp_point``.

Runs the whole pipeline on one capture: table removal, isolation of the object nearest p_g and
the IQR outlier rule (with the preprocessing options the model was trained with); layer 1
classifies the object; layer 2 estimates its rotation α_g about the vertical; layer 3 takes the
nearest human demonstration of that class and view and rotates it back: R_g.

Args:
    frame: a Frame, or a float32 (H, W, 3) xyz array (then base coordinates). In base
        coordinates z is up; in sensor coordinates up is estimated from the dominant plane, α
        is measured in the frame it implies, and the result is expressed back in sensor
        coordinates. The pixels are read in place, not copied.
    grasp_point: p_g, 3 floats, metres, in the frame's coordinates: a point on the object.
    arm: optional grasp.Arm: joint angles for the pose are computed (``q``, ``reachable``);
        the frame must then be in base coordinates.
    ik_seed: optional joints (arm.dof values) the IK solution should be nearest (default:
        the arm's current joints).
    paper_position: False (default): the pose's position is where the demonstrated hand was,
        brought back like its rotation (the operator's placement relative to the object, so the
        fingers straddle it); True: p_g itself, the paper's T = [R_g | p_g].
    hand: optional grasp.HandFit: layer 3 takes, of the hand.candidates nearest
        demonstrations, the first around which that hand fits the observed object, its
        position shifted along the closing axis by ``fit_shift`` (the pose moves with it),
        or, when none fits as demonstrated, the 4 nearest turned about the vertical
        (``fit_yaw``), else the nearest (``fits`` False); also ``fit_tried``, ``fit_width``.
        None (default):
        the nearest demonstration, as in the paper.
    min_class_probability: in [0, 1); above 0, an object whose ``class_probability`` is
        below it raises UnknownObjectError instead of returning a grasp (0: off).

Returns:
    OrientResult: class, confidence, α_g, R_g (``rotation``), the pose T = [R_g | p]
    (``pose``, 4×4, frame coordinates; tool z = approach direction, y = closing direction;
    p the demonstrated position, or p_g with paper_position),
    the demonstration used, per-stage timings and, with an arm, the joints ``q``.

Raises:
    NotTrainedError: the context has no model (train() or load() first).
    NoObjectError: no table was found, nothing near p_g, or what is there is too small to be an
        object (PreprocessOptions.min_object_*; the message says which).
    UnknownObjectError: below min_class_probability (the message names class and probability).
    InvalidArgumentError: a non-finite grasp point, a bad frame size, an arm with a
        sensor-frame capture. PluginError: the arm's driver failed.
    TypeError: a frame array of the wrong dtype or layout.

Thread safety: releases the GIL; any number of threads may orient on one context at once,
also while another thread trains it (each call uses the model current when it starts).
)doc";

}  // namespace

namespace {

// Scoring helpers shared with grasp.eval.
void bind_evaluation(py::module_& m) {
  m.def("rotation_error", py::vectorize(&rotation_error), py::arg("estimate"), py::arg("truth"), py::arg("symmetry"),
        R"doc(
The error of rotation estimates about the vertical, radians in [0, π/symmetry] (element-wise
over arrays): turns by 2π/symmetry count as none; −1 for symmetry 0 (a solid of revolution).
grasp.eval.rotation_error wraps it.
)doc");
}

// What training and model selection report.
void bind_reports(py::module_& m) {
  py::class_<SvmReport>(m, "SvmReport", "What SVM model selection found.")
      .def_readonly("chosen", &SvmReport::chosen, "The kernel parameters used (SvmParams).")
      .def_readonly("cv_accuracy", &SvmReport::cv_accuracy,
                    "Mean held-out accuracy of the chosen parameters; −1 when they were given.")
      .def_readonly("candidates_tried", &SvmReport::candidates_tried)
      .def_readonly("support_vectors", &SvmReport::support_vectors);

  py::class_<TrainReport>(m, "TrainReport", "What training did (counts, SVM selection, stage times).")
      .def_readonly("svm", &TrainReport::svm)
      .def_readonly("classes", &TrainReport::classes)
      .def_readonly("views", &TrainReport::views)
      .def_readonly("demonstrations", &TrainReport::demonstrations)
      .def_property_readonly("skipped_views", [](const TrainReport& r) {
        py::list out;
        for (const SkippedView& s : r.skipped_views) out.append(py::make_tuple(s.view, s.reason));
        return out;
      }, "The views left out (TrainOptions.skip_unusable_views): (dataset view index, reason) each.")
      .def_readonly("skipped_demonstrations", &TrainReport::skipped_demonstrations,
                    "Demonstrations left out with their views.")
      .def_property_readonly("seconds", [](const TrainReport& r) {
        py::dict d;
        d["views"] = double(r.ns_views) * 1e-9;
        d["classifier"] = double(r.ns_classifier) * 1e-9;
        d["demonstrations"] = double(r.ns_demonstrations) * 1e-9;
        return d;
      }, "Wall time per stage, seconds.")
      .def("__repr__", [](const TrainReport& r) {
        return "TrainReport(" + std::to_string(r.classes) + " classes, " + std::to_string(r.views) + " views, " +
               std::to_string(r.demonstrations) + " demonstrations, cv_accuracy " +
               std::to_string(r.svm.cv_accuracy) + ")";
      });
}

// What a trained model holds.
void bind_model_info(py::module_& m) {
  py::class_<PyModelInfo>(m, "ModelInfo", "What a trained model holds.")
      .def_readonly("classes", &PyModelInfo::classes)
      .def_readonly("views", &PyModelInfo::views)
      .def_readonly("demonstrations", &PyModelInfo::demonstrations)
      .def_readonly("grid_size", &PyModelInfo::grid_size)
      .def_readonly("support_vectors", &PyModelInfo::support_vectors)
      .def_readonly("svm", &PyModelInfo::svm, "Kernel parameters (SvmParams).")
      .def_readonly("cv_accuracy", &PyModelInfo::cv_accuracy,
                    "Held-out accuracy of the selected SVM parameters, −1 when they were given.")
      .def_readonly("class_probabilities", &PyModelInfo::class_probabilities,
                    "True when orient reports class_probability (False: an older model file; retrain).")
      .def_readonly("options", &PyModelInfo::options, "The TrainOptions it was trained with (a copy).")
      .def_readonly("class_names", &PyModelInfo::class_names)
      .def("__repr__", [](const PyModelInfo& i) {
        return "ModelInfo(" + std::to_string(i.classes) + " classes, " + std::to_string(i.views) + " views, " +
               std::to_string(i.demonstrations) + " demonstrations, grid " + std::to_string(i.grid_size) +
               ", degree " + std::to_string(i.svm.degree) + ")";
      });
}

// The result of Context.orient.
void bind_orient_result(py::module_& m) {
  py::class_<PyOrientResult>(m, "OrientResult", R"doc(
The result of Context.orient. Angles in radians, lengths in metres, vectors and matrices as
numpy float64 arrays in the frame's coordinates, times in seconds.
)doc")
      .def_property_readonly("class_id", [](const PyOrientResult& o) { return o.r.class_id; },
                             "Layer 1: the class (index into Context.class_names).")
      .def_readonly("class_name", &PyOrientResult::class_name)
      .def_property_readonly("confidence", [](const PyOrientResult& o) { return o.r.confidence; },
                             "Share of the one-against-one votes the class won, (0, 1].")
      .def_property_readonly("votes", [](const PyOrientResult& o) { return o.r.votes; })
      .def_property_readonly("class_probability", [](const PyOrientResult& o) { return o.r.class_probability; },
                             "P(class | object) by pairwise coupling of Platt-scaled one-against-one outputs, "
                             "(0, 1]; −1 for a model without probabilities (an older model file: retrain). "
                             "Unlike confidence, low for objects unlike every trained class.")
      .def_property_readonly("most_probable_class", [](const PyOrientResult& o) { return o.r.most_probable_class; },
                             "Argmax of the class probabilities (nearly always class_id, the vote winner).")
      .def_property_readonly("alpha_g", [](const PyOrientResult& o) { return o.r.alpha_g; },
                             "Layer 2: estimated rotation of the object about up, [0, 2π).")
      .def_property_readonly("rotation_view", [](const PyOrientResult& o) { return o.r.rotation.view; },
                             "The training view (dataset index) whose α was chosen.")
      .def_property_readonly("candidate_views", [](const PyOrientResult& o) {
        std::vector<uint32_t> v;
        for (uint32_t c = 0; c < o.r.rotation.candidate_count; ++c) v.push_back(o.r.rotation.candidates[c].view);
        const auto n = py::ssize_t(v.size());
        return owned_array(std::move(v), {n});
      }, "Layer 2's candidates (dataset indices): for RotationMethod.MOMENTS the views compared, nearest "
         "plane normal first; for FEATURE the nearest views, least score first.")
      .def_property_readonly("candidate_normal_angles", [](const PyOrientResult& o) {
        std::vector<double> v;
        for (uint32_t c = 0; c < o.r.rotation.candidate_count; ++c) v.push_back(o.r.rotation.candidates[c].normal_angle);
        const auto n = py::ssize_t(v.size());
        return owned_array(std::move(v), {n});
      }, "Angle between the object's plane normal and each candidate's, radians.")
      .def_property_readonly("candidate_scores", [](const PyOrientResult& o) {
        std::vector<double> v;
        for (uint32_t c = 0; c < o.r.rotation.candidate_count; ++c) v.push_back(o.r.rotation.candidates[c].score);
        const auto n = py::ssize_t(v.size());
        return owned_array(std::move(v), {n});
      }, "What layer 2 compared for each candidate: feature distance or moment RMS difference "
         "(RotationOptions.method).")
      .def_property_readonly("demonstrated_position", [](const PyOrientResult& o) {
        return matrix_copy<3, 1>(o.r.demonstrated_position);
      }, "The chosen demonstration's hand position brought back (3,): the pose's position unless "
         "paper_position was set or the fit check shifted the hand (fit_shift).")
      .def_property_readonly("view_alpha", [](const PyOrientResult& o) { return o.r.view_alpha; },
                             "Layer 3: α_d of the demonstrated view used, [0, 2π).")
      .def_property_readonly("alpha_t", [](const PyOrientResult& o) { return o.r.alpha_t; },
                             "α_d − α_g wrapped into (−π, π].")
      .def_property_readonly("demonstration", [](const PyOrientResult& o) { return o.r.demonstration; },
                             "Dataset index of the demonstration used.")
      .def_property_readonly("demonstration_distance", [](const PyOrientResult& o) { return o.r.demonstration_distance; },
                             "Distance between p_p and the demonstrated position, metres.")
      .def_property_readonly("fit_tried", [](const PyOrientResult& o) { return o.r.fit_tried; },
                             "With a hand: demonstrations the fit check examined, nearest first; 0 without.")
      .def_property_readonly("fits", [](const PyOrientResult& o) { return o.r.fits; },
                             "With a hand: whether it fits around the observed object at the returned "
                             "demonstration (False: none tried did, the nearest is returned).")
      .def_property_readonly("fit_width", [](const PyOrientResult& o) { return o.r.fit_width; },
                             "With a hand: the observed extent along the closing axis between the plates, metres.")
      .def_property_readonly("fit_depth", [](const PyOrientResult& o) { return o.r.fit_depth; },
                             "With a hand: how far beyond where the palm meets them the observed points over the "
                             "palm reach along the approach, metres (the unseen far side not counted).")
      .def_property_readonly("fit_shift", [](const PyOrientResult& o) { return o.r.fit_shift; },
                             "With a hand: metres along the closing axis (rotation[:, 1]) by which the pose's "
                             "position was moved from demonstrated_position to fit the hand; 0 unshifted.")
      .def_property_readonly("fit_yaw", [](const PyOrientResult& o) { return o.r.fit_yaw; },
                             "With a hand: radians about the vertical through the object's mean by which the "
                             "returned demonstration was turned to fit (rotation, pose and demonstrated_position "
                             "include it); 0 when it fits as demonstrated, or none fits.")
      .def_property_readonly("projected_point", [](const PyOrientResult& o) { return matrix_copy<3, 1>(o.r.projected_point); },
                             "p_p (3,), the grasp point seen in the demonstrated view.")
      .def_property_readonly("object_mean", [](const PyOrientResult& o) { return matrix_copy<3, 1>(o.r.object_mean); },
                             "p_m (3,), mean of the object's points.")
      .def_property_readonly("rotation", [](const PyOrientResult& o) { return matrix_copy<3, 3>(Eigen::Matrix3d(o.r.pose.topLeftCorner<3, 3>())); },
                             "R_g (3, 3): columns are the tool axes x, y (closing), z (approach).")
      .def_property_readonly("pose", [](const PyOrientResult& o) { return matrix_copy<4, 4>(o.r.pose); },
                             "T = [R_g | p] (4, 4): p the demonstrated position, or p_g with paper_position.")
      .def_property_readonly("kept_points", [](const PyOrientResult& o) { return o.r.kept_points; },
                             "Object points after preprocessing.")
      .def_property_readonly("truncated", [](const PyOrientResult& o) { return o.r.truncated; },
                             "True when the object's pixel box touches the image border: the object may be "
                             "cut, and class and rotation then describe the part in view (re-capture with "
                             "the whole object in view; see grasp.h, grasp_orient_result.truncated).")
      .def_property_readonly("border_fraction", [](const PyOrientResult& o) { return o.r.border_fraction; },
                             "Share of the object box's outline on the image border, [0, 1].")
      .def_property_readonly("q", [](const PyOrientResult& o) -> py::object {
        if (!o.has_arm || o.r.ik_status != Status::kOk) return py::none();
        return owned_array(std::vector<double>(o.r.q, o.r.q + o.r.dof), {py::ssize_t(o.r.dof)});
      }, "Joint angles reaching ``pose`` (an arm was given and it is reachable), else None.")
      .def_property_readonly("reachable", [](const PyOrientResult& o) -> py::object {
        if (!o.has_arm) return py::none();
        return py::bool_(o.r.ik_status == Status::kOk);
      }, "With an arm: whether IK reached the pose within the joint limits; None without an arm.")
      .def_property_readonly("timings", [](const PyOrientResult& o) {
        py::dict d;
        d["preprocess"] = double(o.r.ns_preprocess) * 1e-9;
        d["classify"] = double(o.r.ns_classify) * 1e-9;
        d["rotation"] = double(o.r.ns_rotation) * 1e-9;
        d["approach"] = double(o.r.ns_approach) * 1e-9;
        d["ik"] = double(o.r.ns_ik) * 1e-9;
        d["total"] = double(o.r.ns_total) * 1e-9;
        return d;
      }, "Wall time per stage, seconds: preprocess, classify, rotation, approach, ik, total.")
      .def("__repr__", [](const PyOrientResult& o) {
        return "OrientResult(class '" + o.class_name + "', confidence " + std::to_string(o.r.confidence) +
               ", alpha_g " + std::to_string(o.r.alpha_g) + ", demonstration " +
               std::to_string(o.r.demonstration) + ")";
      });
}

// The result of Context.preprocess (step 1 alone).
void bind_preprocess_result(py::module_& m) {
  py::class_<PyPreprocessResult>(m, "PreprocessResult", R"doc(
Step 1 alone: what table removal, isolation and the outlier rule kept. Coordinates are the
frame's own (metres).
)doc")
      .def_property_readonly("measured", [](const PyPreprocessResult& o) { return o.r.measured; }, "Finite points in the frame.")
      .def_property_readonly("removed_table", [](const PyPreprocessResult& o) { return o.r.removed_table; }, "Points within ε_T of the table, or below it.")
      .def_property_readonly("removed_isolation", [](const PyPreprocessResult& o) { return o.r.removed_isolation; }, "Points above the table in other clusters.")
      .def_property_readonly("removed_outliers", [](const PyPreprocessResult& o) { return o.r.removed_outliers; }, "Points removed by the IQR rule.")
      .def_property_readonly("neighbourhoods_tried", [](const PyPreprocessResult& o) { return o.r.neighbourhoods_tried; })
      .def_property_readonly("truncated", [](const PyPreprocessResult& o) { return o.r.truncated; },
                    "True when the object's pixel box touches the image border (it may be cut).")
      .def_property_readonly("border_fraction", [](const PyPreprocessResult& o) { return o.r.border_fraction; },
                    "Share of the object box's outline on the image border, [0, 1].")
      .def_property_readonly("kept", [](const PyPreprocessResult& r) { return r.pixels.shape(0); }, "Object points.")
      .def_readonly("bbox", &PyPreprocessResult::bbox, "Object pixel box (u_min, v_min, u_max, v_max), inclusive.")
      .def_readonly("table_plane", &PyPreprocessResult::table_plane,
                    "(a, b, c, d): a x + b y + c z + d = 0, (a, b, c) the unit normal pointing up.")
      .def_readonly("object_mean", &PyPreprocessResult::object_mean, "Mean of the object points (3,).")
      .def_readonly("working_from_frame", &PyPreprocessResult::working_from_frame,
                    "4×4: identity for base coordinates; for a sensor-frame capture, the frame its table "
                    "implies (z up, x the viewing direction along the table).")
      .def_readonly("pixels", &PyPreprocessResult::pixels, "Object pixel indices v·width + u, ascending (uint32).")
      .def_readonly("points", &PyPreprocessResult::points, "Object points (kept, 3), float32, same order.")
      .def_readonly("mask", &PyPreprocessResult::mask, "Object mask (height, width), bool.")
      .def("__repr__", [](const PyPreprocessResult& r) {
        return "PreprocessResult(measured " + std::to_string(r.r.measured) + ", kept " +
               std::to_string(r.pixels.shape(0)) + ")";
      });
}

// The per-view results of Context.cross_validate.
void bind_cross_validation(py::module_& m) {
  py::class_<PyCrossValidation>(m, "CrossValidation", R"doc(
Per-view results of Context.cross_validate (numpy arrays, one entry per dataset view).
)doc")
      .def_readonly("folds", &PyCrossValidation::folds, "Folds run (the view count for leave-one-out).")
      .def_readonly("accuracy", &PyCrossValidation::accuracy, "Share of views whose class was predicted right.")
      .def_readonly("params", &PyCrossValidation::params, "Kernel parameters every fold used.")
      .def_readonly("class_names", &PyCrossValidation::class_names)
      .def_readonly("true_class", &PyCrossValidation::true_class, "uint32")
      .def_readonly("predicted_class", &PyCrossValidation::predicted_class, "uint32, by the SVM trained without the view's fold.")
      .def_readonly("confidence", &PyCrossValidation::confidence, "Vote share of each prediction.")
      .def_readonly("true_alpha", &PyCrossValidation::true_alpha, "Radians.")
      .def_readonly("estimated_alpha", &PyCrossValidation::estimated_alpha,
                    "Layer 2's α among the other views of the true class, radians.")
      .def("__repr__", [](const PyCrossValidation& c) {
        return "CrossValidation(" + std::to_string(c.folds) + " folds, accuracy " + std::to_string(c.accuracy) + ")";
      });
}

// Context: train, orient, preprocess, cross-validate, save and load.
// Context.train (its docstring below).
auto context_train(PyContext& c, const Dataset& ds, const std::optional<TrainOptions>& options, const py::object& progress) {
  const TrainOptions to = options.value_or(TrainOptions());
  ProgressBridge bridge(progress);
  TrainReport report;
  bridge.run([&] {
    auto mdl = train(ds, to, c.impl.options().seed,
                     [&](TrainStage s, double f) { return bridge.report(int(s), f); }, &report);
    c.replace(std::move(mdl));
    if (c.impl.logs(LogLevel::kInfo))
      c.impl.log(LogLevel::kInfo, "train: " + std::to_string(report.classes) + " classes, " +
                                      std::to_string(report.views) + " views, " +
                                      std::to_string(report.demonstrations) + " demonstrations");
  });
  return report;
}

// Context.orient (its docstring below).
auto context_orient(const PyContext& c, const FrameArg& frame, const Eigen::Vector3d& grasp_point, const Arm* arm,
                    const std::optional<std::vector<double>>& ik_seed, bool paper_position,
                    const std::optional<HandFit>& hand, double min_class_probability) {
  const PyFrame f = frame.get();
  const Eigen::Vector3d gp = grasp_point_arg(grasp_point);
  const auto mdl = c.trained();
  const OrientOptions oo = orient_options(arm, ik_seed ? ik_seed->data() : nullptr,
                                          ik_seed ? ik_seed->size() : 0, paper_position,
                                          hand ? *hand : HandFit{}, min_class_probability);
  PyOrientResult out;
  {
    py::gil_scoped_release nogil;
    thread_local OrientWorkspace ws;
    orient(*mdl, f.view(), gp, oo, ws, out.r);
  }
  out.class_name = mdl->class_names[out.r.class_id];
  out.has_arm = arm != nullptr;
  return out;
}

// Context.preprocess (its docstring below).
auto context_preprocess(const PyContext& c, const FrameArg& frame, const std::optional<Eigen::Vector3d>& grasp_point, const std::optional<PreprocessOptions>& options) {
  const PyFrame f = frame.get();
  const FrameRef& view = f.view();
  const PreprocessOptions po = options ? *options : c.preprocess_options();
  Eigen::Vector3d gp;
  if (grasp_point) gp = grasp_point_arg(*grasp_point);
  PreprocessResult r;
  {
    py::gil_scoped_release nogil;
    thread_local PreprocessWorkspace ws;
    preprocess(view, grasp_point ? &gp : nullptr, po, c.impl.options().seed, ws, r);
    // Points back into the frame's coordinates.
    const Eigen::Isometry3f in_from_w = r.working_from_input.inverse().cast<float>();
    if (!r.working_from_input.isApprox(Eigen::Isometry3d::Identity()))
      for (auto& p : r.points) p = in_from_w * p;
  }
  PyPreprocessResult o;
  o.bbox = owned_array(std::vector<uint32_t>(r.bbox, r.bbox + 4), {4});
  const Eigen::Vector4d plane = table_plane_in_input(r);
  o.table_plane = owned_array(std::vector<double>{plane[0], plane[1], plane[2], plane[3]}, {4});
  o.object_mean = matrix_copy<3, 1>(object_mean_in_input(r));
  o.working_from_frame = matrix_copy<4, 4>(r.working_from_input.matrix());
  auto* mask = new std::vector<uint8_t>(view.pixel_count(), 0);
  for (uint32_t px : r.pixels) (*mask)[px] = 1;
  py::capsule mask_owner(mask, [](void* p) { delete static_cast<std::vector<uint8_t>*>(p); });
  o.mask = py::array(py::dtype::of<bool>(), {py::ssize_t(view.height()), py::ssize_t(view.width())},
                     mask->data(), mask_owner);
  const auto kept = py::ssize_t(r.pixels.size());
  o.pixels = owned_array(std::move(r.pixels), {kept});
  std::vector<float> pts(size_t(kept) * 3);
  for (py::ssize_t i = 0; i < kept; ++i)
    for (int k = 0; k < 3; ++k) pts[size_t(i) * 3 + size_t(k)] = r.points[size_t(i)][k];
  o.points = owned_array(std::move(pts), {kept, 3});
  r.points.clear();
  o.r = std::move(r);
  return o;
}

// Context.cross_validate (its docstring below).
auto context_cross_validate(const PyContext& c, const Dataset& ds, const std::optional<TrainOptions>& options, uint32_t folds, const py::object& progress) {
  const TrainOptions to = options.value_or(TrainOptions());
  ProgressBridge bridge(progress);
  CrossValidation cv;
  const py::object stage = py::cast(TrainStage::kClassifier);
  bridge.run([&] {
    cv = cross_validate(ds, to, c.impl.options().seed, folds,
                        [&](double f) { return bridge.report(stage, f); });
  });
  PyCrossValidation o;
  o.folds = cv.folds;
  o.accuracy = cv.accuracy();
  o.params = cv.params;
  for (size_t i = 0; i < ds.class_count(); ++i) o.class_names.push_back(ds.class_name(i));
  const auto n = py::ssize_t(cv.true_class.size());
  o.true_class = owned_array(std::move(cv.true_class), {n});
  o.predicted_class = owned_array(std::move(cv.predicted_class), {n});
  o.confidence = owned_array(std::move(cv.confidence), {n});
  o.true_alpha = owned_array(std::move(cv.true_alpha), {n});
  o.estimated_alpha = owned_array(std::move(cv.estimated_alpha), {n});
  return o;
}

void bind_context_class(py::module_& m) {
  py::class_<PyContext>(m, "Context", R"doc(
A context holds one trained model and the options it was created with: the object every
operation of the library goes through (the C ABI's grasp_ctx).

Once trained or loaded, its model is immutable: any number of threads may orient at once.
Training and loading replace the model atomically; calls already running keep the model they
started with. Every long call releases the GIL.
)doc")
      .def(py::init([](uint64_t seed, LogLevel log_level, const py::object& log) {
             ContextOptions o;
             o.seed = seed;
             o.log_level = log_level;
             if (!log.is_none()) {
               auto fn = gil_safe(log);
               o.log_sink = [fn](LogLevel level, const std::string& line) {
                 py::gil_scoped_acquire gil;
                 try {
                   (*fn)(level, line);
                 } catch (py::error_already_set& e) {
                   e.discard_as_unraisable("grasp log callback");
                 }
               };
             }
             return std::make_unique<PyContext>(std::move(o));
           }), py::arg("seed") = 1, py::arg("log_level") = LogLevel::kWarning, py::arg("log") = py::none(),
           R"doc(
Create an untrained context.

Args:
    seed: seeds every randomised step (table search, cross-validation folds): the same seed and
        inputs give the same results.
    log_level: lines up to this level reach ``log``.
    log: optional callable(level: LogLevel, message: str); exceptions it raises are reported
        as unraisable, never change the outcome of a call.
)doc")
      .def_property_readonly("seed", [](const PyContext& c) { return c.impl.options().seed; })
      .def_property_readonly("trained", [](const PyContext& c) { return bool(c.current()); },
                             "Whether the context has a model.")
      .def_property_readonly("class_names", [](const PyContext& c) { return c.trained()->class_names; },
                             "The model's class names (NotTrainedError when untrained).")
      .def_property_readonly("training_camera", [](const PyContext& c) { return c.trained()->training_camera; },
                             "The camera the model was trained for (CameraGeometry; source NONE when the model "
                             "file records none). NotTrainedError when untrained.")
      .def("model_info", [](const PyContext& c) {
        const auto mdl = c.trained();
        PyModelInfo i;
        i.classes = mdl->class_count();
        i.views = uint32_t(mdl->view_shapes.size());
        i.demonstrations = uint32_t(mdl->approach.records().size());
        i.grid_size = mdl->options.grid_size;
        i.support_vectors = uint32_t(mdl->classifier.support_vector_count());
        i.svm = mdl->classifier.params();
        i.cv_accuracy = mdl->report.svm.cv_accuracy;
        i.class_probabilities = mdl->classifier.has_probability();
        i.options = mdl->options;
        i.class_names = mdl->class_names;
        return i;
      }, "Describe the model (ModelInfo). Raises NotTrainedError when untrained.")
      .def("train", &context_train, py::arg("dataset"), py::arg("options") = py::none(), py::arg("progress") = py::none(),
           R"doc(
Train the context on a dataset; the new model replaces the previous one.

Every view is preprocessed (the largest object above its table), its grid feature, plane
normal and moments computed; the SVM is trained (with model selection by default);
demonstrations are indexed per class and view. The dataset is read, not kept.

Args:
    dataset: at least one view; every class needs views and demonstrations; a
        DemoReference.VIEW demonstration needs a view of its class at its α.
    options: TrainOptions, or None for the defaults (the paper's).
    progress: optional callable(stage: TrainStage, fraction: float) called on this thread with
        the fraction of the whole training done; its return value is ignored. To cancel,
        raise (e.g. grasp.CancelledError): training stops and that very exception is re-raised
        here. Ctrl-C is honoured the same way (KeyboardInterrupt).

Returns:
    TrainReport.

Raises:
    InvalidArgumentError: bad options or an unusable dataset (named in the message).
    NoObjectError: a view whose object could not be found (named).
    KeyboardInterrupt (Ctrl-C), or whatever the progress callback raised.
    On any error the context keeps its previous model.

Releases the GIL while it runs.
)doc")
      .def("orient", &context_orient, py::arg("frame"), py::arg("grasp_point"), py::arg("arm") = nullptr, py::arg("ik_seed") = py::none(),
           py::arg("paper_position") = false, py::arg("hand") = py::none(), py::arg("min_class_probability") = 0.0,
           kOrientDoc)
      .def("fit_check", [](const PyContext& c, const FrameArg& frame, const Eigen::Matrix4d& pose, const HandFit& hand) {
             const PyFrame f = frame.get();
             PoseFit r;
             Eigen::Vector3d mean;
             size_t kept = 0;
             {
               py::gil_scoped_release nogil;
               thread_local OrientWorkspace ws;
               r = fit_check(f.view(), pose, hand, c.preprocess_options(), c.impl.options().seed, ws);
               mean = object_mean_in_input(ws.object);
               kept = ws.object.points.size();
             }
             py::dict d;
             d["fits"] = r.fits;
             d["touches"] = r.touches;
             d["facing"] = r.facing;
             d["advance"] = r.advance;
             d["y_min"] = r.y_min;
             d["y_max"] = r.y_max;
             d["width"] = r.y_max - r.y_min;
             d["points_between"] = r.between;
             d["object_points"] = kept;
             d["object_mean"] = matrix_copy<3, 1>(mean);
             return d;
           }, py::arg("frame"), py::arg("pose"), py::arg("hand"), R"doc(
Layer 3's fit check at one pose a person placed (the C ABI's grasp_fit_check; `grasp teach`
shows it live): the object nearest the point between the plates isolated as orient isolates
p_g's, the hand at `pose` moved along its approach until the palm meets it, and judged there —
the points between the plates within ±hand.max_aperture/2 and, with hand.friction, the contact
patches within the friction cone. Not shifted, not turned; no model needed.

Args:
    frame: a Frame or a float32 (H, W, 3) xyz array.
    pose: 4x4 tool pose (z approach, y closing), the frame's coordinates, metres.
    hand: grasp.HandFit with max_aperture > 0.

Returns:
    dict: fits, touches, facing (bools); advance (m from the pose to where the palm meets the
    object), y_min, y_max, width (m, tool y: the points between the plates; 0 when none),
    points_between, object_points, object_mean (frame coordinates).

Raises:
    InvalidArgumentError: the hand off or invalid, a pose that is not rigid.
    NoObjectError: no object near the hand.

Releases the GIL.
)doc")
      .def("preprocess", &context_preprocess, py::arg("frame"), py::arg("grasp_point") = py::none(), py::arg("options") = py::none(), R"doc(
Run step 1 of the pipeline alone: table removal, isolation of the object nearest grasp_point
(the largest object when None) and the IQR outlier rule.

Args:
    frame: a Frame or a float32 (H, W, 3) xyz array (read in place).
    grasp_point: optional p_g, metres, frame coordinates.
    options: PreprocessOptions; None: the trained model's, or the defaults when untrained.

Returns:
    PreprocessResult (counts, mask, points, table plane, object mean).

Raises:
    NoObjectError: no support plane, nothing near p_g, or an object too small (the message says which).
    InvalidArgumentError: bad options or grasp point. TypeError: a frame of the wrong layout.

Releases the GIL; may run concurrently with orient calls.
)doc")
      .def("cross_validate", &context_cross_validate, py::arg("dataset"), py::arg("options") = py::none(), py::arg("folds") = 0,
           py::arg("progress") = py::none(), R"doc(
The paper's leave-one-out protocol on a labelled dataset (classification, Table 2; rotation,
Fig. 9). Views are preprocessed once; SVM parameters are chosen once on the whole dataset and
fixed; each fold trains the SVM on the other views and estimates each held-out view's rotation
among the other views of its true class. The context's model is not changed.

Args:
    dataset: labelled views (demonstrations are not needed).
    options: TrainOptions or None.
    folds: 0 for leave-one-out; k ≥ 2 for stratified k-fold (seeded by the context).
    progress: as for train() (stage is TrainStage.CLASSIFIER).

Returns:
    CrossValidation with per-view true/predicted classes, confidences and α.

Raises:
    as train(); releases the GIL.
)doc")
      .def("save", [](const PyContext& c, const std::string& path) {
             const auto mdl = c.trained();
             py::gil_scoped_release nogil;
             save_model(*mdl, path);
           }, py::arg("path"), R"doc(
Write the trained model to ``path``, atomically (a crash leaves the old file or the new one).

Raises:
    NotTrainedError, GraspIOError. May run concurrently with orient calls.
)doc")
      .def("load", [](PyContext& c, const std::string& path) {
             std::shared_ptr<const Model> mdl;
             {
               py::gil_scoped_release nogil;
               mdl = load_model(path);
             }
             c.replace(std::move(mdl));
           }, py::arg("path"), R"doc(
Replace the model with the one in ``path``. Every field is checked: on error the context keeps
its previous model.

Raises:
    GraspIOError (cannot read), CorruptFileError (truncated, checksum, impossible value),
    VersionError (a newer format).
)doc")
      .def("__repr__", [](const PyContext& c) {
        const auto mdl = c.current();
        return std::string("Context(seed ") + std::to_string(c.impl.options().seed) +
               (mdl ? ", trained: " + std::to_string(mdl->class_count()) + " classes)" : ", untrained)");
      });
}

}  // namespace

// In dependency order: results before the Context that returns them.
void bind_context(py::module_& m) {
  bind_evaluation(m);
  bind_reports(m);
  bind_model_info(m);
  bind_orient_result(m);
  bind_preprocess_result(m);
  bind_cross_validation(m);
  bind_context_class(m);
  m.def(
      "labelled_captures",
      [](const std::string& dir) {
        std::vector<std::string> unlabelled;
        py::list captures;
        for (const LabelledCapture& c : labelled_captures(dir, &unlabelled)) {
          py::dict d;
          d["name"] = c.name;
          d["path"] = c.path;
          d["label"] = c.label;
          d["grasp_point"] = c.has_point ? py::object(py::cast(c.point)) : py::object(py::none());
          captures.append(d);
        }
        return py::make_tuple(captures, unlabelled);
      },
      py::arg("dir"), R"doc(
The labelled real captures of folder ``dir`` (docs/captures-format.md), in name order, as the
C ABI's grasp_eval_labelled_captures reads them: (captures, unlabelled) — a dict per capture
(name, path, label, grasp_point: (3,) or None) and a line per capture without a label.
InvalidArgumentError (a ValueError) naming a malformed label file or a folder with none.)doc");
  m.attr("CENTRE_DEPTH_SHARE") = kCentreDepthShare;
  m.def(
      "estimate_centre_of_mass",
      [](const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>& points, const std::optional<Eigen::Vector3d>& viewpoint,
         double depth_share) {
        if (points.rows() == 0) fail(Status::kInvalidArgument, "points is empty");
        if (!points.allFinite()) fail(Status::kInvalidArgument, "points must be finite");
        if (viewpoint && !viewpoint->allFinite()) fail(Status::kInvalidArgument, "viewpoint must be finite");
        if (!(std::isfinite(depth_share) && depth_share >= 0)) fail(Status::kInvalidArgument, "depth_share must be >= 0");
        std::vector<Eigen::Vector3f> p(size_t(points.rows()));
        for (size_t i = 0; i < p.size(); ++i) p[i] = points.row(Eigen::Index(i)).transpose();
        return estimate_centre_of_mass(p.data(), p.size(), viewpoint ? &*viewpoint : nullptr, depth_share);
      },
      py::arg("points"), py::arg("viewpoint") = py::none(), py::arg("depth_share") = kCentreDepthShare, R"doc(
The centre of mass of an observed object, estimated from its points ((n, 3), z up: a
PreprocessResult's for a base-frame frame) and the camera centre ``viewpoint`` (None: the
points' mean): the object taken as deep along the line of sight as it is wide across it, the
centre ``depth_share`` × half that width beyond the nearest point (src/core/centre_of_mass.h).
scripts/centre_of_mass_error.py measures it against the simulator's true centres.)doc");
  m.def(
      "capture_grasp_point",
      [](const PyContext& c, const FrameArg& frame) {
        const PyFrame f = frame.get();
        const PreprocessOptions po = c.preprocess_options();
        py::gil_scoped_release nogil;
        return capture_grasp_point(f.view(), po, c.impl.options().seed);
      },
      py::arg("context"), py::arg("frame"), R"doc(
The grasp point of a real capture whose label names none, as ``grasp eval --captures`` takes
it (the C ABI's grasp_eval_capture_point): the mean of the object nearest the image centre —
preprocessing (the context's model's options) finds the table; of the measured pixels 2 cm to
0.5 m above it, the one nearest the image centre picks the object; preprocessing at that point
isolates it. Frame coordinates. NoObjectError "no object stands on the table" when nothing
does. Releases the GIL.)doc");
}

}  // namespace grasp::py_bind
