// grasp.sim.PhysicsJudge / grasp.sim.physics_trial: the MuJoCo grasp trial (src/physics,
// include/grasp/physics.h) on a simulator scene, when the build has the physics judge.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>

#include "bindings.h"
#include "capi/sim_hand.h"
#include "core/error.h"
#include "eval_judge.h"
#include "physics/physics.h"
#include "sim/hand.h"
#include "sim/scene.h"

namespace grasp::py_bind {
namespace {

namespace ph = grasp::physics;

// The C ABI's defaults (GRASP_PHYSICS_OPTIONS_INIT), the Python arguments' defaults too.
const grasp_physics_options kDefaults = GRASP_PHYSICS_OPTIONS_INIT;

// The scene's object mesh and table, as the C ABI's read_scene gives them.
ph::SceneGeometry geometry_of(const sim::Scene& scene) {
  if (!scene.has_object()) fail(Status::kNoObject, "the scene has no object");
  ph::SceneGeometry g;
  g.vertices = scene.object().mesh.vertices;
  g.triangles = scene.object().mesh.triangles;
  g.mass = scene.object().mass;
  g.table_height = scene.table.height;
  g.table_center = scene.table.center;
  g.table_size = scene.table.size;
  return g;
}

// Runs `f`, turning the physics core's failures into grasp's errors of the same status.
template <typename F>
auto guarded(F&& f) {
  try {
    return f();
  } catch (const ph::Failure& e) {
    fail(Status(e.status), e.message);
  }
}

ph::Options options_of(const std::optional<sim::Hand>& hand, double grip_force, double density, double timestep,
                       double lift, double hold, double max_slip, const std::string& hand_model = "parallel_jaw",
                       double spread = 0, const std::string& collision = "hull", uint32_t collision_parts = 0,
                       double pad_friction = kDefaults.pad_friction, double contact_force = kDefaults.contact_force,
                       double approach_speed = kDefaults.approach_speed, double lift_accel = kDefaults.lift_accel) {
  grasp_physics_options o = kDefaults;
  o.pad_friction = pad_friction;
  o.contact_force = contact_force;
  o.approach_speed = approach_speed;
  o.lift_accel = lift_accel;
  if (collision == "decomposed") o.collision = GRASP_PHYSICS_COLLISION_DECOMPOSED;
  else if (collision != "hull")
    fail(Status::kInvalidArgument, "collision is \"hull\" or \"decomposed\", not \"" + collision + "\"");
  o.collision_parts = collision_parts;
  if (hand_model == "barrett") o.hand_model = GRASP_PHYSICS_HAND_BARRETT;
  else if (hand_model != "parallel_jaw")
    fail(Status::kInvalidArgument, "hand_model is \"parallel_jaw\" or \"barrett\", not \"" + hand_model + "\"");
  o.spread = spread;
  if (hand) hand->validate();
  const grasp_sim_hand h = hand ? capi::from_hand(*hand) : grasp_sim_hand GRASP_SIM_HAND_INIT;
  o.hand = &h;
  o.grip_force = grip_force;
  o.density = density;
  o.timestep = timestep;
  o.lift = lift;
  o.hold = hold;
  o.max_slip = max_slip;
  return guarded([&] { return ph::checked_options(&o); });
}

py::dict result_dict(const grasp_physics_result& r) {
  py::dict d;
  d["closed"] = r.closed_reason == GRASP_PHYSICS_CLOSED;
  d["closed_reason"] = ph::closed_reason_name(r.closed_reason);
  d["held"] = r.reason == GRASP_PHYSICS_OK;
  d["reason"] = ph::reason_name(r.reason);
  d["message"] = std::string(r.message);
  d["rise"] = r.rise;
  d["slip"] = r.slip;
  d["approach_travel"] = r.approach_travel;
  d["opening"] = r.opening;
  d["mass"] = r.mass;
  d["steps"] = r.steps;
  d["touched"] = r.touched == GRASP_PHYSICS_TOUCHED_OBJECT ? "object" : r.touched == GRASP_PHYSICS_TOUCHED_TABLE ? "table" : "";
  d["tilt"] = r.tilt;
  d["tipping_angle"] = r.tipping_angle;
  d["turn"] = r.turn;
  d["approach_push"] = r.approach_push;
  d["approach_peak"] = r.approach_peak;
  d["approach_load"] = r.approach_load;
  return d;
}

// The scene and pose read (with the GIL held), then `trial(geometry, object pose, tool pose)`
// run with it released, the core's failures raised as grasp's errors.
template <class Trial>
grasp_physics_result without_gil(const sim::Scene& scene, const Eigen::Matrix4d& pose, Trial&& trial) {
  const Eigen::Isometry3d tool = isometry_of(pose, "pose");
  const ph::SceneGeometry g = geometry_of(scene);
  const Eigen::Isometry3d object = scene.object_pose();
  py::gil_scoped_release nogil;
  return guarded([&] { return trial(g, object, tool); });
}

py::dict run_trial(ph::Judge& judge, const sim::Scene& scene, const Eigen::Matrix4d& pose, double width,
                   double depth) {
  const ph::TrialPlan plan = guarded([&] { return ph::checked_plan(width, depth); });
  return result_dict(without_gil(scene, pose, [&](const auto& g, const auto& object, const auto& tool) {
    return judge.trial(g, object, tool, plan);
  }));
}

// The trial recorded: its result dict with "states", a list of dicts (t, phase name,
// object_pose and hand_pose 4×4, joints (4,), finger_points (fingers, 3, 3)).
py::dict run_recorded(ph::Judge& judge, const sim::Scene& scene, const Eigen::Matrix4d& pose, double interval) {
  std::vector<grasp_physics_state> states;
  const grasp_physics_result r = without_gil(scene, pose, [&](const auto& g, const auto& object, const auto& tool) {
    return judge.trial(g, object, tool, {}, &states, interval);
  });
  py::dict d = result_dict(r);
  static const char* kPhases[] = {"approach", "close", "lift", "hold"};
  py::list out;
  for (const auto& st : states) {
    py::dict e;
    e["t"] = st.time;
    e["phase"] = kPhases[st.phase & 3];
    e["object_pose"] = Eigen::Matrix4d(Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(st.object_pose));
    e["hand_pose"] = Eigen::Matrix4d(Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(st.hand_pose));
    e["joints"] = Eigen::Vector4d(st.joints[0], st.joints[1], st.joints[2], st.joints[3]);
    std::vector<double> pts;
    for (uint32_t k = 0; k < st.finger_count; ++k)
      for (int p = 0; p < 3; ++p) pts.insert(pts.end(), st.finger_points[k][p], st.finger_points[k][p] + 3);
    e["finger_points"] = owned_array(std::move(pts), {py::ssize_t(st.finger_count), 3, 3});
    out.append(e);
  }
  d["states"] = out;
  return d;
}

// The constructor of a class made from a judge's options (PhysicsJudge, PhysicsFilter): the
// keyword arguments and their defaults, GRASP_PHYSICS_OPTIONS_INIT's.
template <class T>
void def_options_init(py::class_<T, std::unique_ptr<T>>& c) {
  c.def(py::init([](const std::optional<sim::Hand>& hand, double grip_force, double density, double timestep, double lift,
                    double hold, double max_slip, const std::string& hand_model, double spread,
                    const std::string& collision, uint32_t collision_parts, double pad_friction, double contact_force,
                    double approach_speed, double lift_accel) {
          return std::make_unique<T>(options_of(hand, grip_force, density, timestep, lift, hold, max_slip, hand_model,
                                                spread, collision, collision_parts, pad_friction, contact_force,
                                                approach_speed, lift_accel));
        }),
        py::arg("hand") = py::none(), py::arg("grip_force") = kDefaults.grip_force,
        py::arg("density") = kDefaults.density, py::arg("timestep") = kDefaults.timestep,
        py::arg("lift") = kDefaults.lift, py::arg("hold") = kDefaults.hold, py::arg("max_slip") = kDefaults.max_slip,
        py::arg("hand_model") = "parallel_jaw", py::arg("spread") = kDefaults.spread, py::arg("collision") = "hull",
        py::arg("collision_parts") = 0, py::arg("pad_friction") = kDefaults.pad_friction,
        py::arg("contact_force") = kDefaults.contact_force, py::arg("approach_speed") = kDefaults.approach_speed,
        py::arg("lift_accel") = kDefaults.lift_accel);
}

}  // namespace

eval::PhysicsJudge physics_judge_of(const py::object& judge) {
  if (!py::isinstance<ph::Judge>(judge)) fail(Status::kInvalidArgument, "physics must be a grasp.sim.PhysicsJudge");
  ph::Judge* j = judge.cast<ph::Judge*>();
  // Called with the GIL released (the experiments release it): reads the scene, runs the
  // plan's trial.
  return [j](const sim::Scene& scene, const eval::Plan& plan) {
    const ph::SceneGeometry g = geometry_of(scene);
    const ph::TrialPlan tp{plan.width, plan.depth};
    const grasp_physics_result r =
        guarded([&] { return j->trial(g, scene.object_pose(), isometry_of(plan.pose, "pose"), tp); });
    eval::PhysicsVerdict v;
    v.held = r.reason;
    v.closed = r.closed_reason;
    v.held_name = ph::reason_name(r.reason);
    v.closed_name = ph::closed_reason_name(r.closed_reason);
    v.message = r.message;
    v.mass = r.mass;
    return v;
  };
}

void bind_physics(py::module_& m) {
  m.attr("HAVE_PHYSICS") = true;
  py::class_<ph::Judge, std::unique_ptr<ph::Judge>> judge_class(m, "PhysicsJudge", R"doc(
Grasp trials in MuJoCo, executed as a robot executes them (include/grasp/physics.h documents
the model and where each default comes from): the open hand starts 10 cm back along its
approach and moves in, the last millimetres in a guarded move at ``approach_speed`` m/s that
stops at ``contact_force`` newtons; it closes with ``grip_force`` newtons per finger on rubber
pads of μ ``pad_friction``, lifts ``lift`` metres at up to ``lift_accel`` m/s² and holds
``hold`` seconds. Two verdicts: closed (the paper's: the fingers closed on the object from
both sides, the object not pushed over) and held (off the table, the gripped point moved less
than ``max_slip`` in the hand). ``hand_model``: "parallel_jaw"
(the ``hand`` geometry, default) or "barrett" (the BH8-280's three fingers, ``spread``
radians between fingers 1 and 2; of ``hand`` only its friction). ``collision``: "hull" (the
object's convex hull, default) or "decomposed" (``collision_parts`` convex pieces, 0: 24;
keeps handles and bowls open). The MuJoCo model of a scene's object
is built on the first trial and kept until the object changes. Not thread-safe: one judge per
thread.
)doc");
  def_options_init(judge_class);
  judge_class
      .def("trial", &run_trial, py::arg("scene"), py::arg("pose"), py::arg("width") = 0.0, py::arg("depth") = 0.0, R"doc(
One trial of the planned ``pose`` (4×4 tool pose, base frame; z approach, y closing, the
origin at the palm face) on the scene's object; ``width`` and ``depth`` (m) what the plan saw
of the object between the fingers and beyond where the palm meets it, 0 not known
(grasp_physics_trial_plan: the Barrett is spread for an object narrower than 8.0 cm and
seen less than 6.5 cm deep, ``barrett_spread``). Returns a dict: closed and closed_reason
("closed", "no_contact", "one_side", "pushed_over", "unstable"); held and reason ("ok",
"no_contact", "dropped", "slipped", "unstable"), message; rise (m the centre of mass rose),
slip (m the gripped point moved in the hand), turn (rad the object turned in it), tilt and
tipping_angle (rad), approach_travel, approach_push (m), approach_peak and approach_load (N),
opening (m between the plates), mass (kg), steps, touched (what the approach stopped at:
"object", "table" or "" for nothing). Raises InvalidArgumentError for
a pose that is not rigid or a mesh with inverted triangles, NoObjectError without an object.
Releases the GIL.
)doc")
      .def("record", &run_recorded, py::arg("scene"), py::arg("pose"), py::arg("interval") = 0.02, R"doc(
The same trial (the same result, bit for bit), with its states: the dict of ``trial`` and
"states", a list of {t (s), phase ("approach", "close", "lift", "hold"), object_pose and
hand_pose (4×4, base frame), joints (4,: each finger's closing joint — the jaw's m moved in,
the Barrett's proximal angles — and the Barrett's spread), finger_points (fingers × 3 × 3:
each finger's base, knuckle and tip, base frame)} at the start,
every ``interval`` seconds and at each phase's end (grasp_physics_trial_recorded). To draw a
state, ``scene.set_object_pose(scene.object, s["object_pose"])`` and render.
)doc")
      .def("mjcf", [](ph::Judge& judge, const sim::Scene& scene) {
        const ph::SceneGeometry g = geometry_of(scene);
        return guarded([&] { return judge.mjcf(g); });
      }, py::arg("scene"), "The MJCF (MuJoCo XML) of the model for the scene's object, object and hand at the origin.");
  py::class_<ph::JudgePool, std::unique_ptr<ph::JudgePool>> filter_class(m, "PhysicsFilter", R"doc(
The teacher's physics filter: ``filter(scene, pose)`` is True when the pose is held in a MuJoCo
trial (PhysicsJudge's, with the same options). Thread-safe (a pool of judges; the GIL is
released during a trial), so that ``generate_training_set(..., demo_filter=PhysicsFilter())``
teaches on every core only grasps that hold. ``trials`` and ``held`` count its calls.
)doc");
  def_options_init(filter_class);
  filter_class
      .def("__call__", [](ph::JudgePool& pool, const sim::Scene& scene, const Eigen::Matrix4d& pose) {
        return without_gil(scene, pose, [&](const auto& g, const auto& object, const auto& tool) {
                 return pool.trial(g, object, tool);
               }).reason == GRASP_PHYSICS_OK;
      }, py::arg("scene"), py::arg("pose"))
      .def_property_readonly("trials", &ph::JudgePool::trials)
      .def_property_readonly("held", &ph::JudgePool::held);
  m.def("physics_trial", [](const sim::Scene& scene, const Eigen::Matrix4d& pose, const std::optional<sim::Hand>& hand,
                            double grip_force) {
        ph::Judge judge(options_of(hand, grip_force, kDefaults.density, kDefaults.timestep, kDefaults.lift,
                                   kDefaults.hold, kDefaults.max_slip));
        return run_trial(judge, scene, pose, 0.0, 0.0);
      }, py::arg("scene"), py::arg("pose"), py::arg("hand") = py::none(), py::arg("grip_force") = kDefaults.grip_force, R"doc(
One MuJoCo trial with a judge of its own (PhysicsJudge(...).trial(scene, pose)): the model is
built for this call, so use a PhysicsJudge for many trials on one object.
)doc");
  m.def("barrett_spread", [](double width, double depth, double spread) {
        grasp_physics_options o = kDefaults;
        o.hand_model = GRASP_PHYSICS_HAND_BARRETT;
        o.spread = spread;
        return guarded([&] { return ph::barrett_spread(ph::checked_options(&o), ph::checked_plan(width, depth)); });
      }, py::arg("width"), py::arg("depth"), py::arg("spread") = 0.0, R"doc(
The spread (rad) the Barrett is pre-shaped to for an object ``width`` m wide between its
fingers and ``depth`` m deep beyond where its palm meets it (grasp_physics_barrett_spread):
0.8 for an object narrower than the 8.0 cm its proximal links leave when its fingertips meet
at spread 0 and seen less than 6.5 cm deep, else ``spread`` (the judge's).
)doc");
}

}  // namespace grasp::py_bind
