// Options of each layer (with the paper's defaults) and the enums they use. Every options class
// takes its fields as keyword arguments: TrainOptions(grid_size=40, svm=SvmOptions(select=False)).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bindings.h"
#include "core/context.h"
#include "core/model.h"

namespace grasp::py_bind {

namespace {

// __init__(**fields) and __repr__ listing `fields`, for a plain options struct.
// "<doc> Default <value><note>." for a docstring, the value formatted as Python prints it.
std::string with_default(const char* doc, double v, const char* note = "") {
  char b[64];
  std::snprintf(b, sizeof b, "%.12g", v);
  return std::string(doc) + " Default " + b + note + ".";
}
std::string with_default(const char* doc, uint32_t v, const char* note = "") {
  return std::string(doc) + " Default " + std::to_string(v) + note + ".";
}
std::string with_default(const char* doc, bool v, const char* note = "") {
  return std::string(doc) + " Default " + (v ? "True" : "False") + note + ".";
}
// An angle's default in degrees.
struct Degrees {
  double radians;
};
Degrees degrees(double radians) { return {radians}; }
std::string with_default(const char* doc, Degrees v, const char* note = "") {
  char b[64];
  std::snprintf(b, sizeof b, "%.12g°", v.radians * 180 / M_PI);
  return std::string(doc) + " Default " + b + note + ".";
}

template <class T>
void def_fields(py::class_<T>& cls, const char* name, std::vector<const char*> fields) {
  cls.def(py::init([](const py::kwargs& kw) {
            auto value = std::make_unique<T>();
            py::object self = py::cast(value.get(), py::return_value_policy::reference);
            for (auto item : kw) {
              const std::string key = py::str(item.first);
              if (key.empty() || key[0] == '_' || !py::hasattr(py::type::of(self), key.c_str()))
                throw py::type_error(std::string(py::str(py::type::of(self).attr("__name__"))) +
                                     "() got an unexpected keyword argument '" + key + "'");
              py::setattr(self, item.first, item.second);
            }
            return value;
          }),
          "Defaults for every field not given as a keyword argument.");
  cls.def("__repr__", [name, fields](const py::object& self) {
    std::string s = std::string(name) + "(";
    for (size_t i = 0; i < fields.size(); ++i)
      s += (i ? ", " : "") + std::string(fields[i]) + "=" + std::string(py::repr(self.attr(fields[i])));
    return s + ")";
  });
  cls.def("__copy__", [](const T& t) { return T(t); });
  cls.def("__deepcopy__", [](const T& t, const py::dict&) { return T(t); }, py::arg("memo"));
  cls.def("copy", [](const T& t) { return T(t); }, "An independent copy.");
}

}  // namespace

void bind_options(py::module_& m) {
  py::enum_<LogLevel>(m, "LogLevel", "Severity of a log line.")
      .value("ERROR", LogLevel::kError)
      .value("WARNING", LogLevel::kWarning)
      .value("INFO", LogLevel::kInfo)
      .value("DEBUG", LogLevel::kDebug);
  py::enum_<TrainStage>(m, "TrainStage", "Stage of a long call, passed to progress callbacks.")
      .value("VIEWS", TrainStage::kViews, "Preprocessing views and computing features.")
      .value("CLASSIFIER", TrainStage::kClassifier, "SVM model selection and training.")
      .value("DEMONSTRATIONS", TrainStage::kDemonstrations, "Indexing demonstrations.");

  py::class_<PreprocessOptions> pre(m, "PreprocessOptions", R"doc(
Step 1 of the pipeline: table removal, object isolation, outlier rule (metres, radians).

The IQR step is the paper's; the others were measured (see src/core/preprocess.h).
)doc");
#define GRASP_FIELD_NAME(field, since) #field,
  def_fields(pre, "PreprocessOptions", {GRASP_PREPROCESS_OPTION_FIELDS(GRASP_FIELD_NAME)});
#undef GRASP_FIELD_NAME
  // Docstrings end with the C++ default (src/core/preprocess.h), never a copy of it.
  const PreprocessOptions d;
  pre
      .def_readwrite("table_tolerance", &PreprocessOptions::table_tolerance,
                     with_default("Largest angle between a table candidate's normal and up, radians, (0, π/2).", degrees(d.table_tolerance)).c_str())
      .def_readwrite("table_epsilon", &PreprocessOptions::table_epsilon,
                     with_default("ε_T: points nearer the table plane than this are table, metres.", d.table_epsilon).c_str())
      .def_readwrite("neighbourhood_size", &PreprocessOptions::neighbourhood_size,
                     with_default("Side of the pixel window a plane is fitted to (odd, 3..101).", d.neighbourhood_size).c_str())
      .def_readwrite("table_neighbourhoods", &PreprocessOptions::table_neighbourhoods,
                     with_default("Most neighbourhoods tried.", d.table_neighbourhoods).c_str())
      .def_readwrite("table_stop_fraction", &PreprocessOptions::table_stop_fraction,
                     with_default("Stop once a plane holds this share of the measured points, (0, 1].", d.table_stop_fraction).c_str())
      .def_readwrite("remove_below_table", &PreprocessOptions::remove_below_table,
                     with_default("Also drop points below the table plane.", d.remove_below_table).c_str())
      .def_readwrite("cluster_distance", &PreprocessOptions::cluster_distance,
                     with_default("Isolation: neighbouring pixels nearer than this are one object, metres.", d.cluster_distance).c_str())
      .def_readwrite("cluster_gap", &PreprocessOptions::cluster_gap,
                     with_default("Isolation: pixels up to this many apart along a row, column or diagonal are "
                     "neighbours, so small holes do not split an object (1..16).", d.cluster_gap).c_str())
      .def_readwrite("concavity_angle", &PreprocessOptions::concavity_angle,
                     with_default("Isolation in clutter: a pixel where the surface folds concavely by more than this "
                     "angle (radians; where objects touch or stand on each other) joins no object; 0: no cut. It also "
                     "cuts an object's parts that meet at concave edges (a handle). For clutter: "
                     "grasp.CLUTTER_CONCAVITY_ANGLE (40°, measured on real tabletop scenes).", d.concavity_angle).c_str())
      .def_readwrite("normal_radius", &PreprocessOptions::normal_radius,
                     with_default("Isolation in clutter: the fold at a pixel is measured between the normals this many "
                     "pixels either side of it (1..16).", d.normal_radius).c_str())
      .def_readwrite("max_grasp_point_distance", &PreprocessOptions::max_grasp_point_distance,
                     with_default("A p_g farther than this from every remaining point finds no object, metres.", d.max_grasp_point_distance).c_str())
      .def_readwrite("iqr_step", &PreprocessOptions::iqr_step,
                     with_default("Outlier rule k: drop p < Q1 − k·IQR or p > Q3 + k·IQR per axis.", d.iqr_step, " (the paper's)").c_str())
      .def_readwrite("min_object_points", &PreprocessOptions::min_object_points,
                     with_default("Fewer points left than this means no object (≥ 3).", d.min_object_points).c_str())
      .def_readwrite("min_object_height", &PreprocessOptions::min_object_height,
                     with_default("An object whose highest point is lower above the table is no object (a sliver "
                     "of noise on a bare floor), metres, [0, 1).", d.min_object_height).c_str())
      .def_readwrite("min_object_pixels", &PreprocessOptions::min_object_pixels,
                     with_default("An object whose pixel box is narrower than this either way is no object, "
                     "pixels.", d.min_object_pixels).c_str())
      .def("validate", &PreprocessOptions::validate,
           "Raise InvalidArgumentError naming the first field out of range.");
  m.attr("CLUTTER_CONCAVITY_ANGLE") = grasp::kClutterConcavityAngle;

  py::class_<SvmParams> params(m, "SvmParams",
                               "Polynomial kernel K(x, y) = (γ·xᵀy + coef0)^degree and box constraint C.");
  def_fields(params, "SvmParams", {"degree", "c", "coef0", "gamma"});
  params.def_readwrite("degree", &SvmParams::degree, "Polynomial degree, 1..10. Default 3.")
      .def_readwrite("c", &SvmParams::c, "Box constraint C > 0. Default 10.")
      .def_readwrite("coef0", &SvmParams::coef0, "Kernel offset, ≥ 0. Default 1.")
      .def_readwrite("gamma", &SvmParams::gamma,
                     "γ ≥ 0; 0 means 1 / (features · variance of the feature values). Default 0.");

  py::class_<SvmOptions> svm(m, "SvmOptions", R"doc(
Layer 1: the one-against-one polynomial SVM (paper §III-B).

With ``select`` (the default) degree, C and coef0 are chosen by stratified k-fold
cross-validation over the grids ``degrees`` × ``cs`` × ``coef0s``; otherwise ``params`` is used.
The grids are lists: assign a new list (``opts.degrees = [2, 3]``), in-place changes are lost.
)doc");
  def_fields(svm, "SvmOptions",
             {"select", "folds", "degrees", "cs", "coef0s", "params", "tolerance", "max_iterations"});
  svm.def_readwrite("select", &SvmOptions::select, "Choose the kernel parameters by cross-validation. Default True.")
      .def_readwrite("folds", &SvmOptions::folds, "Folds for selection, 2..100. Default 5.")
      .def_readwrite("degrees", &SvmOptions::degrees, "Degrees tried. Default [1, 2, 3, 4].")
      .def_readwrite("cs", &SvmOptions::cs, "C values tried. Default [0.1, 1, 10, 100, 1000].")
      .def_readwrite("coef0s", &SvmOptions::coef0s, "coef0 values tried. Default [0, 1].")
      .def_readwrite("params", &SvmOptions::params, "Kernel parameters used when select is False.")
      .def_readwrite("tolerance", &SvmOptions::tolerance, "SMO stopping tolerance. Default 1e-3.")
      .def_readwrite("max_iterations", &SvmOptions::max_iterations, "SMO iteration cap. Default 100000.")
      .def("validate", &SvmOptions::validate, "Raise InvalidArgumentError for an out-of-range field.");

  py::enum_<RotationMethod>(m, "RotationMethod", "How layer 2 picks the training view whose α it returns.")
      .value("MOMENTS", RotationMethod::kMoments,
             "The paper: among the views with the nearest plane normals, least RMS difference of the mask "
             "halves' moments.")
      .value("FEATURE", RotationMethod::kFeature,
             "Among every view of the class, least distance between the rotation features: the layer-1 grid "
             "feature smoothed over (2R+1)² cells and sampled every R cells, R = round(G/12) (an extension; "
             "the default).");
  py::class_<RotationOptions> rot(m, "RotationOptions", "Layer 2: rotation about the vertical (paper §III-C).");
  def_fields(rot, "RotationOptions", {"candidates", "normalize_moments", "method"});
  rot.def_readwrite("candidates", &RotationOptions::candidates,
                    "MOMENTS: views with the nearest plane normals compared by moments; FEATURE: how many of "
                    "the nearest views are reported. 1..16. Default 6 (paper).")
      .def_readwrite("normalize_moments", &RotationOptions::normalize_moments,
                     "Distance-invariant moments (a half's pixel share and μ11/√(μ20 μ02)); False: the "
                     "paper's raw μ00, μ11. Default True.")
      .def_readwrite("method", &RotationOptions::method,
                     "RotationMethod.FEATURE (default) or RotationMethod.MOMENTS (the paper's).")
      .def("validate", &RotationOptions::validate, "Raise InvalidArgumentError for an out-of-range field.");

  py::class_<HandFit> hand(m, "HandFit", R"doc(
Layer 3's fit check (not in the paper), for Context.orient(hand=...): the hand the approach is
for, as a parallel jaw in the tool frame (z the approach, y the closing direction), metres.

Of the ``candidates`` demonstrations of the chosen view nearest p_p (nearest first), the first
is taken around which the hand fits the observed object: the hand at the demonstrated pose,
brought back, is moved along its z until its palm face meets an observed point, and shifted
along y (centred on what it sees; as far as the line of sight runs along y, its camera-side
plate 1 cm from the object, the rest of the aperture left to the unseen side:
OrientResult.fit_shift); the points then between the finger plates must lie within
±max_aperture/2 along y, and, with friction > 0, the surface where each plate first touches
must face it within atan(friction) at its median normal (normals edge-on to y, or facing the
other plate, not counted).
When none fits as demonstrated, the 4 nearest are tried turned about the vertical through the
object's mean, 15° at a time out to ±90°, where the line of sight is at least 53° off the
turned closing axis (OrientResult.fit_yaw). When none of those fits either, the nearest is
returned and OrientResult.fits is False. One view: a fit is necessary, not sufficient.
)doc");
  def_fields(hand, "HandFit", {"max_aperture", "finger_length", "finger_width", "palm_width", "friction", "candidates"});
  hand.def_readwrite("max_aperture", &HandFit::max_aperture,
                     "Widest object the open fingers pass around; 0 (default): no check. Barrett: 0.15.")
      .def_readwrite("finger_length", &HandFit::finger_length, "Palm face to finger tips. Default 0.07.")
      .def_readwrite("finger_width", &HandFit::finger_width, "A finger plate's width along x. Default 0.025.")
      .def_readwrite("palm_width", &HandFit::palm_width, "The palm face's width along x. Default 0.06.")
      .def_readwrite("friction", &HandFit::friction,
                     "Coulomb μ of the finger pads; 0 (default): contact normals are not checked.")
      .def_readwrite("candidates", &HandFit::candidates, "Demonstrations tried, nearest first, 1..64. Default 32.")
      .def("validate", &HandFit::validate, "Raise InvalidArgumentError naming the first bad field.");

  py::class_<TrainOptions> train(m, "TrainOptions", R"doc(
Everything training needs: preprocessing (kept in the model and used again when orienting), the
grid feature size, the SVM and the rotation layer.

Nested options are edited in place: ``opts.svm.select = False``.
)doc");
  def_fields(train, "TrainOptions",
             {"preprocess", "grid_size", "svm", "rotation", "view_match_tolerance", "skip_unusable_views",
              "size_weight"});
  train.def_readwrite("preprocess", &TrainOptions::preprocess, "PreprocessOptions.")
      .def_readwrite("grid_size", &TrainOptions::grid_size,
                     "Feature grid side G, 2..256; features = 3·G². Default 50 (paper: 7500 features).")
      .def_readwrite("svm", &TrainOptions::svm, "SvmOptions.")
      .def_readwrite("rotation", &TrainOptions::rotation, "RotationOptions.")
      .def_readwrite("view_match_tolerance", &TrainOptions::view_match_tolerance,
                     "A demonstration referring to its view matches the view of its class within this "
                     "α, radians. Default 0.001.")
      .def_readwrite("skip_unusable_views", &TrainOptions::skip_unusable_views,
                     "False (default): a view whose object is not found fails training (NoObjectError, "
                     "the view named). True: it is left out with the demonstrations at its α, and "
                     "TrainReport.skipped_views lists it. Training only: cross-validation refuses it.")
      .def_readwrite("size_weight", &TrainOptions::size_weight,
                     "Layer 1's metric-size extension (not the paper's): > 0 appends the object's extents in "
                     "metres (height, width across the view, depth along it) times this weight to the grid "
                     "feature, so objects of one shape and different sizes are told apart. 0 (default): the "
                     "paper's feature.")
      .def("validate", &TrainOptions::validate, "Raise InvalidArgumentError naming the first field out of range.");
}

}  // namespace grasp::py_bind
