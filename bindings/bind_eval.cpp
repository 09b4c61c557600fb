// grasp.sim.TrialRunner: the paper's experiments as libgrasp runs them (src/eval, the same code
// behind include/grasp/eval.h and `grasp demo`). The results come back as the documents
// results.json holds (dicts), and the end-to-end trials one dict each.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>

#include "bindings.h"
#include "core/arm.h"
#include "eval/experiments.h"
#include "eval/real_captures.h"
#include "eval_judge.h"

namespace grasp::py_bind {

namespace {

namespace ev = grasp::eval;
using ObjectPtr = std::shared_ptr<sim::ObjectModel>;

py::object to_python(const nlohmann::json& doc) { return py::module_::import("json").attr("loads")(doc.dump()); }

// The scene and the runner over it (the runner borrows the scene).
struct PyTrialRunner {
  sim::Scene scene;
  std::unique_ptr<ev::TrialRunner> impl;
};

std::vector<ev::NamedObject> named(const std::vector<ObjectPtr>& objects,
                                   const std::optional<std::vector<std::string>>& similar_to) {
  if (similar_to && similar_to->size() != objects.size())
    fail(Status::kInvalidArgument, "similar_to has " + std::to_string(similar_to->size()) + " names for " +
                                       std::to_string(objects.size()) + " objects");
  std::vector<ev::NamedObject> out;
  for (size_t i = 0; i < objects.size(); ++i) {
    if (!objects[i]) fail(Status::kInvalidArgument, "objects[" + std::to_string(i) + "] is None");
    out.push_back({objects[i], objects[i]->name, similar_to ? (*similar_to)[i] : objects[i]->similar_to});
  }
  return out;
}

// One end-to-end trial as Python sees it.
py::dict trial_dict(const ev::Trial& t, const std::string& object, bool judged) {
  py::dict d;
  d["object"] = object;
  d["x"] = t.x;
  d["y"] = t.y;
  d["theta"] = t.theta;
  d["render_seed"] = t.render_seed;
  d["oriented"] = t.oriented;
  d["class"] = t.oriented ? py::object(py::str(t.cls)) : py::object(py::none());
  d["confidence"] = t.confidence;
  d["class_probability"] = t.class_probability;
  d["alpha_g"] = t.alpha_g;
  d["ms_total"] = t.ms_total;
  d["grasp_point"] = std::vector<double>(t.p_g, t.p_g + 3);
  d["fit_tried"] = t.fit_tried;
  d["fits"] = t.fits != 0;
  d["fit_width"] = t.fit_width;
  d["fit_depth"] = t.fit_depth;
  d["reachable"] = t.ik == Status::kOk;
  d["ok"] = t.success();
  d["reason"] = t.failure;
  d["pose"] = Eigen::Matrix4d(Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(t.pose));
  if (judged) {
    d["physics_ok"] = t.physics.held == 0;
    d["physics_reason"] = t.physics.held < 0 ? std::string("not executed") : t.physics.held_name;
    d["physics_closed"] = t.physics.closed == 0;
    d["physics_closed_reason"] = t.physics.closed < 0 ? std::string("not executed") : t.physics.closed_name;
    d["physics_message"] = t.physics.message;
    d["physics_mass"] = t.physics.mass;
  }
  return d;
}

// grasp.eval's name of a group of objects.
ev::Group group_of(const std::string& group) {
  if (group == "trained") return ev::Group::kTrained;
  if (group == "similar novel") return ev::Group::kSimilarNovel;
  if (group == "completely novel") return ev::Group::kCompletelyNovel;
  fail(Status::kInvalidArgument,
       "group must be \"trained\", \"similar novel\" or \"completely novel\", not \"" + group + "\"");
}

}  // namespace

#ifndef GRASP_PY_WITH_PHYSICS
eval::PhysicsJudge physics_judge_of(const py::object&) {
  fail(Status::kInvalidArgument, "physics: grasp was built without the physics judge (MuJoCo not found)");
}
#endif

void bind_eval(py::module_& m) {
  py::class_<PyTrialRunner>(m, "TrialRunner", R"doc(
The paper's protocol as ``grasp demo`` runs it (libgrasp's src/eval; the C ABI's
grasp/eval.h): one runner per run, whose one generator draws every placement and noise seed
from ``seed``, so that experiments run on it in the demo's order (random_placements,
novel_objects, grasp_trials) give the demo's numbers for the same model and seed.

A trial places the object in a copy of ``scene`` (default Scene()), renders a frame with
``noise`` (default NoiseParams()), takes the grasp point where a user would click the object
(the measured object pixel nearest the centre of its pixels, the median of the measured points
in the 5 × 5 pixels around it), orients — with layer 3's fit check for ``hand`` unless
``fit_check`` is False — and for an end-to-end trial executes the pose: IK on ``arm`` (None:
no IK), the hand moved in until contact stopping ``standoff`` m before (default
EXECUTE_STANDOFF), the grasp check with ``hand`` (default Hand()); and with ``physics`` (a
PhysicsJudge) the same planned pose tried in MuJoCo. ``prefer_centred`` N > 0 (with the fit
check): of the first N demonstrations that fit, layer 3 takes the one whose closing axis passes
nearest the object's estimated centre of mass (``grasp demo --prefer-centred N``).

Not thread-safe: one thread at a time per runner. The experiments release the GIL.
)doc")
      .def(py::init([](const PyContext& context, const std::optional<sim::Scene>& scene, uint64_t seed,
                       const Arm* arm, const std::optional<sim::Hand>& hand,
                       const std::optional<sim::NoiseParams>& noise, bool fit_check, py::object physics,
                       double standoff, uint32_t prefer_centred) {
             if (prefer_centred > HandFit().candidates)
               fail(Status::kInvalidArgument, "prefer_centred must be 0.." + std::to_string(HandFit().candidates));
             if (prefer_centred && !fit_check) fail(Status::kInvalidArgument, "prefer_centred needs fit_check");
             auto r = std::make_unique<PyTrialRunner>();
             if (scene) r->scene = *scene;
             r->scene.clear_object();
             ev::RunnerOptions o;
             o.seed = seed;
             o.fit_check = fit_check;
             o.arm = arm;
             if (hand) o.hand = *hand;
             if (noise) o.noise = *noise;
             o.standoff = standoff;
             o.prefer_centred = prefer_centred;
             if (!physics.is_none()) o.physics = physics_judge_of(physics);
             r->impl = std::make_unique<ev::TrialRunner>(context.trained(), r->scene, std::move(o));
             return r;
           }),
           py::arg("context"), py::arg("scene") = py::none(), py::arg("seed") = 1, py::arg("arm") = nullptr,
           py::arg("hand") = py::none(), py::arg("noise") = py::none(), py::arg("fit_check") = true,
           py::arg("physics") = py::none(), py::arg("standoff") = sim::kExecuteStandoff, py::arg("prefer_centred") = 0,
           // The runner calls the arm and the judge on every trial: both live as long as it.
           py::keep_alive<1, 5>(), py::keep_alive<1, 9>())
      .def(
          "random_placements",
          [](PyTrialRunner& r, const std::vector<ObjectPtr>& objects, int placements, double view_step_deg) {
            if (placements < 1) fail(Status::kInvalidArgument, "placements must be at least 1");
            if (!(view_step_deg > 0 && view_step_deg <= 360))
              fail(Status::kInvalidArgument, "view_step_deg must be in (0, 360]");
            const auto objs = named(objects, std::nullopt);
            nlohmann::json doc;
            {
              py::gil_scoped_release nogil;
              doc = ev::random_placements(*r.impl, objs, placements, view_step_deg);
            }
            return to_python(doc);
          },
          py::arg("objects"), py::arg("placements") = 30, py::arg("view_step_deg") = 10.0, R"doc(
Experiment 2 (Table 3): each training object (its name its class) ``placements`` times at a
random placement the camera sees, classified and turned: the results document ``grasp demo``
writes as results.json's random_placements (accuracy, confusion, rotation shares within one
view step of ``view_step_deg``, paper, target).)doc")
      .def(
          "novel_objects",
          [](PyTrialRunner& r, const std::vector<ObjectPtr>& objects, int trials,
             const std::optional<std::vector<std::string>>& similar_to) {
            if (trials < 1) fail(Status::kInvalidArgument, "trials must be at least 1");
            const auto objs = named(objects, similar_to);
            nlohmann::json doc;
            {
              py::gil_scoped_release nogil;
              doc = ev::novel_objects(*r.impl, objs, trials);
            }
            return to_python(doc);
          },
          py::arg("objects"), py::arg("trials") = 30, py::arg("similar_to") = py::none(), R"doc(
Experiment 3 (Table 4): which class each novel object is taken for over ``trials`` random
placements; ``similar_to`` the training class each resembles ("" none; default each object's
own similar_to). The document of results.json's novel_objects.)doc")
      .def(
          "grasp_trials",
          [](PyTrialRunner& r, const std::vector<ObjectPtr>& objects, int rotations, const std::string& group) {
            if (rotations < 1 || rotations > 3600) fail(Status::kInvalidArgument, "rotations must be 1..3600");
            const ev::Group g = group_of(group);
            const auto objs = named(objects, std::nullopt);
            std::vector<std::pair<size_t, ev::Trial>> seen;
            nlohmann::json doc;
            {
              py::gil_scoped_release nogil;
              doc = ev::grasp_trials(*r.impl, g, objs, rotations,
                                     [&](size_t o, int, const ev::Trial& t) { seen.emplace_back(o, t); });
            }
            py::list trials;
            for (const auto& [o, t] : seen) trials.append(trial_dict(t, objs[o].name, r.impl->judges_physics()));
            return py::make_tuple(to_python(doc), trials);
          },
          py::arg("objects"), py::arg("rotations") = 10, py::arg("group") = "trained", R"doc(
Experiment 5 (§IV) for one ``group`` of objects ("trained", "similar novel" or "completely
novel": the paper's figure and target the document carries): each at (0.6, 0) m turned to ``rotations`` angles
2π(k + ½)/rotations, oriented, executed, checked and judged. Returns (document, trials): the
document of results.json's grasp_success group (success, failures, failed_trials, per object;
"physics" with a judge), and one dict per trial (object, x, y, theta, render_seed, oriented,
class, alpha_g, grasp_point, fit_tried, fits, fit_width and fit_depth (m, what the fit check saw
between the plates and over the palm), reachable, ok, reason, pose; with a judge
physics_ok, physics_reason, physics_closed, physics_closed_reason, physics_message,
physics_mass).)doc")
      .def(
          "placed",
          [](PyTrialRunner& r, const ObjectPtr& object) {
            if (!object) fail(Status::kInvalidArgument, "object is None");
            ev::Trial t;
            {
              py::gil_scoped_release nogil;
              t = r.impl->placed(object);
            }
            return trial_dict(t, object->name, false);
          },
          py::arg("object"), R"doc(
One random placement of ``object`` the camera sees (the protocol's draw: PLACEMENT_X,
PLACEMENT_Y, any θ, drawn again while under IN_VIEW_SHARE of its pixels are measured),
rendered, its grasp point taken and oriented, not executed: the trial as a dict (as
grasp_trials gives them, with confidence, class_probability and ms_total).
random_placements is these trials for a list of objects, counted.)doc")
      .def("timing", [](const PyTrialRunner& r) { return to_python(ev::timing(*r.impl)); }, R"doc(
Experiment 6 (Table 5): median stage times (ms) of every orient this runner ran, beside the
paper's.)doc")
      .def_property_readonly("redrawn", [](const PyTrialRunner& r) { return r.impl->redrawn(); },
                             "Random placements drawn again because the camera did not see them.")
      .def_property_readonly("judges_physics", [](const PyTrialRunner& r) { return r.impl->judges_physics(); });

  m.def("symmetry_order", &ev::symmetry_order, py::arg("name"),
        "Rotational symmetry of the named object about the vertical: 0 round, n a turn by 360°/n maps it "
        "onto itself, 1 none (and for names it does not know).");
  m.def(
      "within_step", &ev::within_one_step,
      py::arg("error_deg"), py::arg("step_deg"),
      "True when a rotation error counts as right within one view step (below 1.5 steps: the true view or a "
      "neighbour), the protocol's rule.");
  m.def("rotation_error_deg", &ev::rotation_error_deg, py::arg("name"), py::arg("estimate"), py::arg("truth"),
        "Rotation error (degrees) modulo the named object's symmetry; -1 when rotation is meaningless for it.");
  // The protocol's placements (grasp/eval.h's GRASP_EVAL_*): metres, base frame.
  m.attr("IN_VIEW_SHARE") = ev::kInView;
  m.attr("PLACEMENT_X") = py::make_tuple(ev::kPlaceX0, ev::kPlaceX0 + ev::kPlaceXSpan);
  m.attr("PLACEMENT_Y") = py::make_tuple(ev::kPlaceY0, ev::kPlaceY0 + ev::kPlaceYSpan);
  m.attr("GRASP_POSITION") = py::make_tuple(ev::kGraspX, ev::kGraspY);
  m.def(
      "grasp_point",
      [](const py::array_t<float, py::array::c_style | py::array::forcecast>& xyz,
         const py::array_t<uint8_t, py::array::c_style | py::array::forcecast>& label) -> py::object {
        if (xyz.ndim() != 3 || xyz.shape(2) != 3) fail(Status::kInvalidArgument, "xyz must be (H, W, 3)");
        if (label.ndim() != 2 || label.shape(0) != xyz.shape(0) || label.shape(1) != xyz.shape(1))
          fail(Status::kInvalidArgument, "label must be (H, W), the shape of xyz's first two axes");
        double p[3];
        uint32_t pixel = 0;
        if (!ev::grasp_point(xyz.data(), label.data(), uint32_t(xyz.shape(1)), uint32_t(xyz.shape(0)), p, &pixel))
          return py::none();
        return py::make_tuple(Eigen::Vector3d(p[0], p[1], p[2]), py::make_tuple(pixel % xyz.shape(1), pixel / xyz.shape(1)));
      },
      py::arg("xyz"), py::arg("label"), R"doc(
The grasp point of the protocol on a rendered frame (xyz (H, W, 3), label (H, W) as
grasp.sim.render gives them): where a user would click the object — the measured object pixel
nearest the centre of the object's pixels, the per-axis median of the measured object points
in the 5 × 5 pixels around it. Returns (point (3,), (u, v)), or None when no object pixel is
measured.)doc");
}

void bind_real_captures(py::module_& m) {
  m.def(
      "leave_one_out",
      [](const Dataset& dataset, const std::optional<TrainOptions>& options, uint64_t seed, double view_step_deg) {
        if (!(view_step_deg > 0 && view_step_deg <= 360)) fail(Status::kInvalidArgument, "view_step_deg must be in (0, 360]");
        nlohmann::json doc;
        {
          py::gil_scoped_release nogil;
          doc = eval::leave_one_out(dataset, options.value_or(TrainOptions()), seed, view_step_deg);
        }
        return to_python(doc);
      },
      py::arg("dataset"), py::arg("options") = py::none(), py::arg("seed") = 1, py::arg("view_step_deg") = 10.0,
      R"doc(
Experiments 1 and 4 as ``grasp demo`` runs them (the C ABI's grasp_eval_leave_one_out):
leave-one-out over the dataset's views, each view's rotation scored modulo its class's symmetry
(grasp.sim.symmetry_order) within one ``view_step_deg`` step. The document as a dict:
{"leave_one_out": {accuracy, confusion, classes, paper, target}, "rotation": {...}}. Releases
the GIL.)doc");
  m.def(
      "real_captures",
      [](const PyContext& context, const std::string& dir, double min_class_probability, const py::object& progress) {
        if (!(min_class_probability >= 0 && min_class_probability < 1))
          fail(Status::kInvalidArgument, "min_class_probability must be in [0, 1)");
        const auto model = context.trained();
        std::function<void(size_t, size_t)> report;
        if (!progress.is_none()) report = [&](size_t done, size_t total) { progress(done, total); };
        return to_python(eval::real_captures(*model, dir, min_class_probability, context.impl.options().seed, report));
      },
      py::arg("context"), py::arg("dir"), py::arg("min_class_probability") = 0.0, py::arg("progress") = py::none(),
      R"doc(
A trained context judged on the labelled real captures of ``dir``, as ``grasp eval --captures``
judges it (the C ABI's grasp_eval_real_captures): the document as a dict (classes, rows,
confusion, judged, correct, failed, accuracy, captures, unlabelled). ``progress(done, total)``
is called after each capture (with the GIL held). grasp.eval.real_captures wraps it.)doc");
}

}  // namespace grasp::py_bind
