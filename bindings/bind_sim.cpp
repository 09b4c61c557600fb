// grasp.sim: the simulated world (src/sim) — built-in and mesh objects, scenes, rendering to
// numpy (in place when arrays are given), the teacher, the grasp check and training-set
// generation. Compiled when the build has the grasp_sim target.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

#include "bindings.h"
#include "core/camera_geometry.h"
#include "core/error.h"
#include "core/model.h"
#include "sim/grasp_check.h"
#include "sim/mesh_folder.h"
#include "sim/mesh_io.h"
#include "sim/render.h"
#include "sim/teacher.h"
#include "sim/training_set.h"

namespace grasp::py_bind {

Eigen::Isometry3d isometry_of(const Eigen::Matrix4d& m, const char* what) {
  validate_rigid_pose(m, what);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.matrix() = m;
  return t;
}

namespace {

using sim::ObjectModel;
using ObjectPtr = std::shared_ptr<ObjectModel>;

Eigen::Matrix4d matrix_of(const Eigen::Isometry3d& t) { return t.matrix(); }

// A writable output image of `channels` elements of T per pixel, (h, w[, channels]), packed
// pixels, any row stride; returns its row stride in bytes. TypeError otherwise (no copies).
template <class T>
size_t check_output(const py::handle& obj, const char* name, const char* dtype, uint32_t w, uint32_t h,
                    int channels, T** data) {
  if (!py::isinstance<py::array>(obj)) throw py::type_error(std::string(name) + " must be a numpy.ndarray");
  auto a = py::reinterpret_borrow<py::array>(obj);
  const py::ssize_t item = sizeof(T);
  const std::string want = std::string(" (") + dtype + ", shape (" + std::to_string(h) + ", " + std::to_string(w) +
                           (channels > 1 ? ", " + std::to_string(channels) : std::string()) +
                           "), packed pixels, writeable)";
  const bool shape_ok = a.ndim() == (channels > 1 ? 3 : 2) && a.shape(0) == py::ssize_t(h) &&
                        a.shape(1) == py::ssize_t(w) && (channels == 1 || a.shape(2) == channels);
  if (!a.dtype().equal(py::dtype::of<T>()) || !shape_ok)
    throw py::type_error(std::string(name) + " must be" + want);
  if ((channels > 1 && a.strides(2) != item) || (w > 1 && a.strides(1) != channels * item) ||
      (h > 1 && (a.strides(0) < py::ssize_t(w) * channels * item || a.strides(0) % item != 0)))
    throw py::type_error(std::string(name) + " must have packed pixels and increasing rows" + want);
  if (!a.writeable()) throw py::type_error(std::string(name) + " is read-only");
  *data = static_cast<T*>(a.mutable_data());
  return h > 1 ? size_t(a.strides(0)) : 0;
}

struct PyRendered {
  py::array xyz, rgb, label, depth;
};

struct PyGraspCheck {
  sim::GraspCheckResult r;
};

}  // namespace

namespace {
// A Python callable(scene, pose) -> bool as the teacher's keep judge (None: none). Called with
// the GIL taken, from whichever thread teaches (generate_training_set's workers too).
std::function<bool(const sim::Scene&, const Eigen::Isometry3d&)> keep_of(const py::object& fn) {
  if (fn.is_none()) return {};
  auto held = std::make_shared<py::object>(fn);
  return [held](const sim::Scene& scene, const Eigen::Isometry3d& pose) {
    py::gil_scoped_acquire gil;
    return (*held)(scene, Eigen::Matrix4d(pose.matrix())).cast<bool>();
  };
}
}  // namespace

void bind_sim(py::module_& parent) {
  py::module_ m = parent.def_submodule("sim", R"doc(
The simulator: built-in objects (analogues of the paper's six training and eight novel
objects) and meshes, a table scene seen by a simulated stereo camera with a noise model, the
teacher that demonstrates grasps like the paper's operator, and the grasp check used as the
success criterion of end-to-end evaluation. Base frame: z up, metres.
)doc");

  py::enum_<sim::ObjectSet>(m, "ObjectSet")
      .value("TRAINING", sim::ObjectSet::kTraining)
      .value("NOVEL", sim::ObjectSet::kNovel)
      .value("MESH", sim::ObjectSet::kMesh);
#ifdef GRASP_PY_WITH_PHYSICS
  bind_physics(m);  // sets HAVE_PHYSICS
#else
  m.attr("HAVE_PHYSICS") = false;  // built without MuJoCo: no PhysicsJudge
#endif
  m.attr("LABEL_BACKGROUND") = int(sim::kLabelBackground);
  m.attr("LABEL_TABLE") = int(sim::kLabelTable);
  m.attr("LABEL_OBJECT") = int(sim::kLabelObject);
  // metres: the standoff grasp demo and grasp.eval execute a grasp with (sim.approach)
  m.attr("EXECUTE_STANDOFF") = sim::kExecuteStandoff;
  m.attr("GRIP_FORCE") = GRASP_SIM_GRIP_FORCE;
  m.attr("DEMO_FILTER_CERTAIN_LOAD") = sim::kCertainLoad;

  py::class_<ObjectModel, ObjectPtr>(m, "Object", R"doc(
A simulated object: a triangle mesh in its object frame (z up, resting on z = 0, origin at the
centre of its footprint) and the grasp hints the teacher samples. Immutable (with_mass gives a copy).
)doc")
      .def_readonly("name", &ObjectModel::name)
      .def_readonly("set", &ObjectModel::set)
      .def_readonly("similar_to", &ObjectModel::similar_to,
                    "For a novel object: the training class it resembles (\"\" when completely novel).")
      .def_readonly("demos_per_view", &ObjectModel::demos_per_view)
      .def_readonly("symmetry", &ObjectModel::symmetry,
                    "Rotational symmetry about the vertical: 0 a solid of revolution, n ≥ 1 a turn by "
                    "360°/n maps it onto itself (1 asymmetric; 2 also for the paper's partially symmetric "
                    "objects, whose body a half turn maps onto itself). Built-ins from their geometry; 1 "
                    "for meshes.")
      .def_readonly("mass", &ObjectModel::mass,
                    "The real object's mass, kg (what the physics judge gives it); 0 when not known "
                    "(the judge then assumes a density).")
      .def("with_mass", &sim::with_mass, py::arg("kg"), "A copy of this object with mass `kg` (0: not known); as grasp_sim_object_set_mass.")
      .def_property_readonly("triangle_count", [](const ObjectModel& o) { return o.mesh.triangle_count(); })
      .def_property_readonly("bounds", [](const ObjectModel& o) {
        const Eigen::AlignedBox3d b = o.mesh.bounds();
        return py::make_tuple(Eigen::Vector3d(b.min()), Eigen::Vector3d(b.max()));
      }, "(min, max) corners of the mesh, object frame, metres.")
      .def_property_readonly("vertices", [](const ObjectModel& o) {
        std::vector<double> v;
        v.reserve(o.mesh.vertices.size() * 3);
        for (const auto& p : o.mesh.vertices) v.insert(v.end(), {p.x(), p.y(), p.z()});
        return owned_array(std::move(v), {py::ssize_t(o.mesh.vertices.size()), 3});
      }, "(n, 3) vertices, object frame (a copy).")
      .def_property_readonly("triangles", [](const ObjectModel& o) {
        std::vector<uint32_t> t;
        t.reserve(o.mesh.triangles.size() * 3);
        for (const auto& f : o.mesh.triangles) t.insert(t.end(), f.begin(), f.end());
        return owned_array(std::move(t), {py::ssize_t(o.mesh.triangles.size()), 3});
      }, "(m, 3) vertex indices (a copy).")
      .def("__repr__", [](const ObjectModel& o) {
        return "Object('" + o.name + "', " + std::to_string(o.mesh.triangle_count()) + " triangles)";
      });

  m.def("builtin_names", &sim::builtin_names,
        "Names of the built-in objects: the six training objects (paper order), then the eight novel ones.");
  m.def("builtin", [](const std::string& name) { return std::make_shared<ObjectModel>(sim::make_builtin(name)); },
        py::arg("name"), "The built-in object `name` (InvalidArgumentError listing the valid names otherwise).");
  m.def("load_mesh", [](const std::string& path, const std::string& name, const std::optional<Eigen::Matrix4d>& correction,
                        bool recenter, double mass) {
        sim::MeshLoadOptions o;
        if (correction) o.correction.matrix() = *correction;
        o.recenter = recenter;
        sim::TriangleMesh mesh;
        {
          py::gil_scoped_release nogil;
          mesh = sim::load_mesh(path, o);
        }
        return sim::with_mass(sim::make_mesh_object(name.empty() ? path : name, std::move(mesh)), mass);
      }, py::arg("path"), py::arg("name") = "", py::arg("correction") = py::none(), py::arg("recenter") = true,
      py::arg("mass") = 0.0, R"doc(
An object from a mesh file (OBJ, PLY, STL, ...), with generic grasp hints.

Args:
    path: the file (e.g. data/meshes/ycb/025_mug/textured.obj).
    name: the object's name (default: the path).
    correction: optional 4×4 affine applied to the vertices first (e.g. to stand up a scan
        lying on its side, or to scale).
    recenter: rest the mesh on z = 0 with its footprint centre at the origin.
    mass: the real object's mass, kg (0: not known; see Object.mass).

Raises:
    GraspIOError: the file cannot be read or holds no triangles.
    InvalidArgumentError: a mass outside [0, 1000] kg.
)doc");

  m.def("mesh_folder_names", [](const std::string& dir) {
        std::vector<std::string> names;
        for (const auto& e : sim::read_mesh_folder(dir)) names.push_back(e.name);
        return names;
      }, py::arg("dir"), R"doc(
The names of the meshes in folder ``dir``, in name order (the rules are mesh_folder's).

Raises:
    GraspIOError: the folder cannot be read, holds no mesh or two of one name, or has a
        masses.csv line that is not "name,mass_kg".
)doc");
  m.def("mesh_folder", [](const std::string& dir, const std::optional<std::vector<std::string>>& names) {
        std::vector<ObjectPtr> out;
        {
          py::gil_scoped_release nogil;
          const std::vector<sim::MeshFolderEntry> folder = sim::read_mesh_folder(dir);
          std::vector<const sim::MeshFolderEntry*> chosen;
          if (!names) {
            for (const auto& e : folder) chosen.push_back(&e);
          } else {
            grasp::require(!names->empty(), "the list of meshes to take from " + dir + " is empty");
            for (const auto& n : *names) {
              const sim::MeshFolderEntry* e = &sim::find_mesh(folder, n, dir);
              grasp::require(std::find(chosen.begin(), chosen.end(), e) == chosen.end(), "\"" + n + "\" is named twice");
              chosen.push_back(e);
            }
          }
          for (const auto* e : chosen) out.push_back(sim::load_mesh_entry(*e));
        }
        return out;
      }, py::arg("dir"), py::arg("names") = py::none(), R"doc(
The objects of a folder of meshes, as ``grasp simulate --mesh-dir DIR [--objects NAMES]`` reads
it (C: grasp_sim_mesh_folder_*): every DIR/NAME/textured.obj (or
DIR/NAME/google_16k/textured.obj, a YCB scan as downloaded) and DIR/NAME.obj|.ply|.stl, named
NAME (its class name); meshes named *power_drill* stood up; every one rested on z = 0 with its
footprint centred; masses from DIR/masses.csv ("name,mass_kg" lines).

Args:
    dir: the folder (e.g. data/meshes/ycb).
    names: the meshes to load, in this order (None: all, in name order).

Raises:
    GraspIOError: the folder cannot be read, holds no mesh or two of one name, a masses.csv
        line is not "name,mass_kg", or a mesh cannot be read.
    InvalidArgumentError: a name the folder does not hold (the message lists those it does),
        or one named twice, or an empty list.
)doc");

  py::class_<sim::Camera>(m, "Camera", "A pinhole stereo camera (left image intrinsics, baseline, optical-frame pose).")
      .def(py::init<>())
      .def_readwrite("width", &sim::Camera::width)
      .def_readwrite("height", &sim::Camera::height)
      .def_readwrite("fx", &sim::Camera::fx)
      .def_readwrite("fy", &sim::Camera::fy)
      .def_readwrite("cx", &sim::Camera::cx)
      .def_readwrite("cy", &sim::Camera::cy)
      .def_readwrite("baseline", &sim::Camera::baseline, "Metres, left to right camera.")
      .def_property("pose", [](const sim::Camera& c) { return matrix_of(c.pose); },
                    [](sim::Camera& c, const Eigen::Matrix4d& m4) { c.pose = isometry_of(m4, "camera pose"); },
                    "Optical frame (x right, y down, z forward) in the base frame, 4×4.")
      .def_readwrite("min_depth", &sim::Camera::min_depth)
      .def_readwrite("max_depth", &sim::Camera::max_depth)
      .def("validate", &sim::Camera::validate);
  m.def(
      "camera_like",
      [](const py::object& like, const Eigen::Vector2d& position, double table_height, const std::optional<sim::Camera>& base,
         const std::optional<Eigen::Vector3d>& grasp_point) {
        CameraGeometry g;
        if (py::isinstance<CameraGeometry>(like)) {
          g = like.cast<CameraGeometry>();
        } else {
          const PyFrame f = frame_arg(like);
          const Eigen::Vector3d gp = grasp_point ? *grasp_point : Eigen::Vector3d::Zero();
          g = measure_camera(f.view(), grasp_point ? &gp : nullptr, PreprocessOptions(), 1);
        }
        return sim::camera_like(g, position, table_height, base ? *base : sim::Camera());
      },
      py::arg("like"), py::arg("position") = Eigen::Vector2d(0.6, 0.0), py::arg("table_height") = 0.0,
      py::arg("base") = py::none(), py::arg("grasp_point") = py::none(),
      R"doc(
A simulated camera like a real one, to train for that rig: ``like`` is a capture (Frame; its
camera is measured with grasp.measure_camera, on the object nearest ``grasp_point`` or the
largest) or a CameraGeometry. Image size and intrinsics; the pose relative to the object as
measured, with the object standing at ``position`` on a table top at ``table_height`` (the
camera looks along +x); a matching range around the measured depths. The baseline and what
else a geometry does not describe come from ``base`` (default Camera()).
)doc");
  m.def("camera_preset", &sim::camera_preset, py::arg("name") = "bumblebee2_head",
        "\"bumblebee2_head\" (default: the paper's head-mounted BumbleBee2, 6 mm lens), \"bumblebee2_wide_head\" "
        "or \"realsense_d435\" (0.30 m over the table, 28.5° down; pair with noise_preset(\"active_stereo\")).");
  m.def("look_at", [](const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
        return matrix_of(sim::look_at(eye, target));
      }, py::arg("eye"), py::arg("target"), "Optical-frame pose (4×4) of a camera at eye looking at target, image up towards +z.");

  py::enum_<sim::NoiseModel>(m, "NoiseModel")
      .value("PASSIVE_STEREO", sim::NoiseModel::kPassiveStereo, "Two cameras matching the scene's texture (BumbleBee2).")
      .value("ACTIVE_STEREO", sim::NoiseModel::kActiveStereo,
             "An infrared pattern matched between two imagers (RealSense D4xx): no fixed left band, dark "
             "dropout, edge pixels dropped rather than mixed.");
  py::class_<sim::NoiseParams>(m, "NoiseParams", "The stereo noise model (see src/sim/noise.h for each step).")
      .def(py::init<>())
      .def_readwrite("enabled", &sim::NoiseParams::enabled)
      .def_readwrite("sigma_disparity", &sim::NoiseParams::sigma_disparity, "Pixels.")
      .def_readwrite("grazing_start", &sim::NoiseParams::grazing_start, "Radians.")
      .def_readwrite("grazing_end", &sim::NoiseParams::grazing_end, "Radians.")
      .def_readwrite("dropout", &sim::NoiseParams::dropout)
      .def_readwrite("edge_threshold", &sim::NoiseParams::edge_threshold, "Metres.")
      .def_readwrite("mixed_pixel", &sim::NoiseParams::mixed_pixel)
      .def_readwrite("speckle", &sim::NoiseParams::speckle)
      .def_readwrite("speckle_min", &sim::NoiseParams::speckle_min)
      .def_readwrite("speckle_max", &sim::NoiseParams::speckle_max)
      .def_readwrite("max_disparity", &sim::NoiseParams::max_disparity)
      .def_readwrite("window_border", &sim::NoiseParams::window_border)
      .def_readwrite("occlusion", &sim::NoiseParams::occlusion)
      .def_readwrite("model", &sim::NoiseParams::model, "NoiseModel.")
      .def_readwrite("disparity_step", &sim::NoiseParams::disparity_step, "Pixels (0: continuous).")
      .def_readwrite("depth_unit", &sim::NoiseParams::depth_unit, "Metres (0: continuous).")
      .def_readwrite("dark_dropout", &sim::NoiseParams::dark_dropout, "Active model: loss probability of a black pixel.")
      .def_readwrite("dark_threshold", &sim::NoiseParams::dark_threshold,
                     "Active model: luminance (0..1) below which dark dropout applies.")
      .def("validate", &sim::NoiseParams::validate);
  m.def("noise_preset", &sim::noise_preset, py::arg("name") = "passive_stereo",
        "\"passive_stereo\" (the default NoiseParams(), BumbleBee2-like) or \"active_stereo\" (RealSense "
        "D4xx-like, fitted to real captures: docs/SIMULATOR.md).");

  py::class_<sim::Hand>(m, "Hand", "A parallel-jaw gripper model (tool frame: z approach, y closing). Metres.")
      .def(py::init<>())
      .def_readwrite("max_aperture", &sim::Hand::max_aperture)
      .def_readwrite("min_width", &sim::Hand::min_width)
      .def_readwrite("finger_length", &sim::Hand::finger_length)
      .def_readwrite("finger_width", &sim::Hand::finger_width)
      .def_readwrite("finger_thickness", &sim::Hand::finger_thickness)
      .def_readwrite("palm_width", &sim::Hand::palm_width)
      .def_readwrite("palm_depth", &sim::Hand::palm_depth)
      .def_readwrite("approach_distance", &sim::Hand::approach_distance)
      .def_readwrite("friction", &sim::Hand::friction, "Coulomb μ.")
      .def_readwrite("table_clearance", &sim::Hand::table_clearance)
      .def_readwrite("contact_tolerance", &sim::Hand::contact_tolerance)
      .def_readwrite("grip_force", &sim::Hand::grip_force,
                     "N each finger presses with (the check's weight rule; 0: the weight is not checked).")
      .def_readwrite("pad_friction", &sim::Hand::pad_friction, "μ of the finger pads against the object (the weight rule's).")
      .def_readwrite("lift_accel", &sim::Hand::lift_accel, "m/s² of the lift the grip carries with gravity.")
      .def("validate", &sim::Hand::validate);
  m.def("hand_preset", &sim::hand_preset, py::arg("name") = "barrett", "\"barrett\" (default, BH8-280) or \"panda\".");

  py::class_<sim::Table>(m, "Table", "The table top (base frame, metres).")
      .def(py::init<>())
      .def_readwrite("height", &sim::Table::height)
      .def_readwrite("center", &sim::Table::center)
      .def_readwrite("size", &sim::Table::size);
  py::class_<sim::ArmPlacement>(m, "ArmPlacement", "Where an arm's base sits in the base frame.")
      .def(py::init<>())
      .def_readwrite("preset", &sim::ArmPlacement::preset)
      .def_property("base_pose", [](const sim::ArmPlacement& a) { return matrix_of(a.base_pose); },
                    [](sim::ArmPlacement& a, const Eigen::Matrix4d& m4) { a.base_pose = isometry_of(m4, "base_pose"); })
      .def_readwrite("reach", &sim::ArmPlacement::reach);
  m.def("arm_preset", &sim::arm_preset, py::arg("name") = "wam", "\"wam\" (default), \"panda\" or \"ur5\".");

  py::class_<sim::Scene>(m, "Scene", R"doc(
A table, one object standing on it at (x, y, θ_z), a camera and the arm's base placement.
A value: copying is cheap (the object is shared).
)doc")
      .def(py::init<>())
      .def_readwrite("table", &sim::Scene::table)
      .def_readwrite("camera", &sim::Scene::camera)
      .def_readwrite("arm", &sim::Scene::arm)
      .def("set_object", [](sim::Scene& s, const ObjectPtr& o, double x, double y, double theta) {
             s.set_object(o, x, y, theta);
           }, py::arg("object"), py::arg("x") = 0.6, py::arg("y") = 0.0, py::arg("theta") = 0.0,
           "Stand `object` at (x, y) (metres, base frame) rotated by theta (radians) about z.")
      .def("set_object_pose", [](sim::Scene& s, const ObjectPtr& o, const Eigen::Matrix4d& pose) {
             s.set_object_pose(o, isometry_of(pose, "pose"));
           }, py::arg("object"), py::arg("pose"),
           "Put `object` at a rigid 4×4 pose (object frame in the base frame), e.g. a physics state; "
           "nothing checks that it rests on the table.")
      .def("clear_object", &sim::Scene::clear_object)
      .def_property_readonly("has_object", &sim::Scene::has_object)
      .def_property_readonly("object", [](const sim::Scene& s) -> py::object {
        if (!s.has_object()) return py::none();
        return py::cast(std::const_pointer_cast<ObjectModel>(s.object_ptr()));
      })
      .def_property_readonly("object_pose", [](const sim::Scene& s) { return matrix_of(s.object_pose()); })
      .def_property_readonly("object_x", &sim::Scene::object_x)
      .def_property_readonly("object_y", &sim::Scene::object_y)
      .def_property_readonly("object_theta", &sim::Scene::object_theta)
      .def_property_readonly("centre_of_mass", &sim::Scene::centre_of_mass,
                             "The object's centre of mass, base frame (m): its mesh's solid of uniform density.")
      .def_property_readonly("enclosed_volume", &sim::Scene::enclosed_volume, "m³ the object's mesh encloses.")
      .def("object_mass", &sim::Scene::object_mass, py::arg("density") = GRASP_SIM_ASSUMED_DENSITY,
           "kg: the object's own mass, else ``density`` × its enclosed volume.")
      .def("__copy__", [](const sim::Scene& s) { return sim::Scene(s); })
      .def("copy", [](const sim::Scene& s) { return sim::Scene(s); });

  py::class_<PyRendered>(m, "Rendered", "A rendered frame: numpy arrays owning the pixels.")
      .def_readonly("xyz", &PyRendered::xyz, "(H, W, 3) float32, base frame, NaN where nothing was measured.")
      .def_readonly("rgb", &PyRendered::rgb, "(H, W, 3) uint8, the left image.")
      .def_readonly("label", &PyRendered::label, "(H, W) uint8: LABEL_BACKGROUND, LABEL_TABLE or LABEL_OBJECT.")
      .def_readonly("depth", &PyRendered::depth, "(H, W) float32, measured optical-frame z.")
      .def_property_readonly("frame", [](const PyRendered& r) { return PyFrame(r.xyz, r.rgb, Coords::kBase); },
                             "A grasp.Frame over xyz and rgb (no copy).");

  m.def("render", [](const sim::Scene& scene, const std::optional<sim::NoiseParams>& noise, uint64_t seed) {
        sim::RenderedFrame f;
        {
          py::gil_scoped_release nogil;
          f = sim::render(scene, noise ? &*noise : nullptr, seed);
        }
        const auto h = py::ssize_t(f.height), w = py::ssize_t(f.width);
        PyRendered r;
        r.xyz = owned_array(std::move(f.xyz), {h, w, 3});
        r.rgb = owned_array(std::move(f.rgb), {h, w, 3});
        r.label = owned_array(std::move(f.label), {h, w});
        r.depth = owned_array(std::move(f.depth), {h, w});
        return r;
      }, py::arg("scene"), py::arg("noise") = sim::NoiseParams(), py::arg("seed") = 1, R"doc(
Render the scene through its camera with the stereo noise model (None: the ideal frame).
Deterministic for a seed; releases the GIL.

Returns:
    Rendered (xyz, rgb, label, depth arrays; ``.frame`` for orienting).
)doc");
  m.def("render_into", [](const sim::Scene& scene, const py::object& xyz, const py::object& rgb, const py::object& label,
                          const py::object& depth, const std::optional<sim::NoiseParams>& noise, uint64_t seed) {
        const uint32_t w = scene.camera.width, h = scene.camera.height;
        sim::RenderTargets t;
        t.xyz_stride = check_output<float>(xyz, "xyz", "float32", w, h, 3, &t.xyz);
        if (!rgb.is_none()) t.rgb_stride = check_output<uint8_t>(rgb, "rgb", "uint8", w, h, 3, &t.rgb);
        if (!label.is_none()) t.label_stride = check_output<uint8_t>(label, "label", "uint8", w, h, 1, &t.label);
        if (!depth.is_none()) t.depth_stride = check_output<float>(depth, "depth", "float32", w, h, 1, &t.depth);
        py::gil_scoped_release nogil;
        sim::render_into(scene, noise ? &*noise : nullptr, seed, t);
      }, py::arg("scene"), py::arg("xyz"), py::arg("rgb") = py::none(), py::arg("label") = py::none(),
      py::arg("depth") = py::none(), py::arg("noise") = sim::NoiseParams(), py::arg("seed") = 1, R"doc(
Render into caller arrays, in place (no allocation once they exist): xyz float32 (H, W, 3),
rgb uint8 (H, W, 3), label uint8 (H, W), depth float32 (H, W), H × W the camera's size; any row
stride, packed pixels, writeable — anything else is a TypeError. Releases the GIL.
)doc");

  m.def("teach", [](const sim::Scene& scene, uint32_t count, uint64_t seed, uint32_t max_attempts,
                    double max_heading, const std::optional<sim::Hand>& hand, double cone_share,
                    const std::optional<double>& yaw_margin, const py::object& demo_filter, double certain_load,
                    uint32_t demo_filter_calls) {
        sim::TeacherOptions o;
        o.keep = keep_of(demo_filter);
        o.certain_load = certain_load;
        o.keep_calls = demo_filter_calls;
        o.count = count;
        o.seed = seed;
        o.max_attempts = max_attempts;
        o.max_heading = max_heading;
        o.cone_share = cone_share;
        if (yaw_margin) o.yaw_margin = *yaw_margin;
        if (hand) o.hand = *hand;
        std::vector<Eigen::Isometry3d> poses;
        {
          py::gil_scoped_release nogil;
          poses = sim::teach(scene, o);
        }
        std::vector<double> v(poses.size() * 16);
        for (size_t k = 0; k < poses.size(); ++k)
          Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(v.data() + 16 * k) = poses[k].matrix();
        return owned_array(std::move(v), {py::ssize_t(poses.size()), 4, 4});
      }, py::arg("scene"), py::arg("count") = 0, py::arg("seed") = 1, py::arg("max_attempts") = 0,
      py::arg("max_heading") = 100.0 * M_PI / 180.0, py::arg("hand") = py::none(), py::arg("cone_share") = 0.7,
      py::arg("yaw_margin") = py::none(), py::arg("demo_filter") = py::none(),
      py::arg("certain_load") = sim::kCertainLoad, py::arg("demo_filter_calls") = 0,
      R"doc(
Demonstrations like the paper's operator: tool poses (n, 4, 4) in the base frame around the
scene's object, each passing the grasp check with both contact normals within cone_share of
the friction cone (a demonstrator shows firm grasps; 1: any pose the check accepts) and still
holding with the object turned ±yaw_margin radians (None: the default, 5°; 0: not checked).
count 0: the object's demos_per_view; fewer when the attempts run out. Deterministic for a
seed; releases the GIL. ``demo_filter``: optional callable(scene, pose) -> bool, the last judge
of each pose that passed every check (e.g. ``PhysicsFilter()``: keep only grasps that hold in
MuJoCo). Cheap checks first: a pose whose weight rule (check_grasp with the hand's grip facts,
``GRIP_FORCE`` when its grip_force is 0) gives a load share at most ``certain_load`` is kept
without asking ``demo_filter`` (0: every pose is asked; default ``DEMO_FILTER_CERTAIN_LOAD``).
``demo_filter`` is called at most ``demo_filter_calls`` times (0: 3 × count); once they are
spent, undecided poses are dropped and teaching stops when as many more were dropped, so an
object whose grasps the filter must judge gets fewer demonstrations.
)doc");

  py::enum_<sim::GraspFailure>(m, "GraspFailure", "Why a grasp check failed (the first rule broken).")
      .value("NONE", sim::GraspFailure::kNone)
      .value("TABLE_COLLISION", sim::GraspFailure::kTableCollision)
      .value("OBJECT_COLLISION", sim::GraspFailure::kObjectCollision)
      .value("TOO_WIDE", sim::GraspFailure::kTooWide)
      .value("NO_CONTACT", sim::GraspFailure::kNoContact)
      .value("TOO_THIN", sim::GraspFailure::kTooThin)
      .value("FRICTION_CONE", sim::GraspFailure::kFrictionCone)
      .value("TOO_HEAVY", sim::GraspFailure::kTooHeavy)
      .value("TURNS", sim::GraspFailure::kTurns);
  py::class_<PyGraspCheck>(m, "GraspCheck", "The outcome of check_grasp.")
      .def_property_readonly("ok", [](const PyGraspCheck& g) { return g.r.ok(); })
      .def("__bool__", [](const PyGraspCheck& g) { return g.r.ok(); })
      .def_property_readonly("reason", [](const PyGraspCheck& g) { return g.r.reason; })
      .def_property_readonly("message", [](const PyGraspCheck& g) { return g.r.message; })
      .def_property_readonly("width", [](const PyGraspCheck& g) { return g.r.width; }, "Object width between the contacts, metres.")
      .def_property_readonly("contacts", [](const PyGraspCheck& g) {
        Eigen::Matrix<double, 2, 3, Eigen::RowMajor> c;
        c.row(0) = g.r.contact[0];
        c.row(1) = g.r.contact[1];
        return Eigen::Matrix<double, 2, 3>(c);
      }, "(2, 3): the +y and −y plates' contacts, base frame.")
      .def_property_readonly("normals", [](const PyGraspCheck& g) {
        Eigen::Matrix<double, 2, 3> c;
        c.row(0) = g.r.normal[0];
        c.row(1) = g.r.normal[1];
        return c;
      })
      .def_property_readonly("angles", [](const PyGraspCheck& g) { return Eigen::Vector2d(g.r.angle[0], g.r.angle[1]); })
      .def_property_readonly("mass", [](const PyGraspCheck& g) { return g.r.mass; },
                             "kg of the object whose weight the grip carries (the weight rule; 0 when not reached).")
      .def_property_readonly("centre_of_mass", [](const PyGraspCheck& g) { return Eigen::Vector3d(g.r.centre_of_mass); },
                             "The object's centre of mass, base frame (m).")
      .def_property_readonly("load_share", [](const PyGraspCheck& g) { return g.r.load_share; },
                             "(W_t / 2μF)² + (τ / μF(r₊ + r₋))²: the grip's load against its capacity (fails above 1).")
      .def_property_readonly("torque", [](const PyGraspCheck& g) { return g.r.torque; },
                             "N·m of gravity's and the lift's torque about the closing axis.")
      .def_property_readonly("torque_capacity", [](const PyGraspCheck& g) { return g.r.torque_capacity; },
                             "N·m the two contact patches resist by torsional friction alone.")
      .def_property_readonly("lever", [](const PyGraspCheck& g) { return g.r.lever; },
                             "m from the closing axis to the centre of mass.")
      .def("__repr__", [](const PyGraspCheck& g) {
        return g.r.ok() ? std::string("GraspCheck(ok, width ") + std::to_string(g.r.width) + ")"
                        : "GraspCheck(" + std::string(sim::failure_name(g.r.reason)) + ": " + g.r.message + ")";
      });
  m.def("check_grasp", [](const sim::Scene& scene, const Eigen::Matrix4d& pose, const std::optional<sim::Hand>& hand) {
        const Eigen::Isometry3d t = isometry_of(pose, "pose");
        PyGraspCheck out;
        const sim::Hand h = hand.value_or(sim::Hand());
        py::gil_scoped_release nogil;
        out.r = sim::check_grasp(scene, h, t);
        return out;
      }, py::arg("scene"), py::arg("pose"), py::arg("hand") = py::none(), R"doc(
Would the hand at ``pose`` (4×4 tool pose, base frame; z approach, y closing) grasp the scene's
object? Checks the swept open hand against table and object, both plates touching, width
within the aperture, contact normals within the friction cone and (``hand.grip_force`` > 0)
the object's weight carried: its part across the closing axis by the pads' friction and its
torque about the closing axis by their torsional friction (grasp/sim.h, rule 7); the first
rule broken is reported.

Returns:
    GraspCheck (truthy when the grasp holds).
)doc");

  m.def("approach", [](const sim::Scene& scene, const Eigen::Matrix4d& pose, double standoff,
                       const std::optional<sim::Hand>& hand, double back) -> std::optional<Eigen::Matrix4d> {
        const Eigen::Isometry3d t = isometry_of(pose, "pose");
        const sim::Hand h = hand.value_or(sim::Hand());
        std::optional<Eigen::Isometry3d> out;
        {
          py::gil_scoped_release nogil;
          out = sim::approach_until_contact(scene, h, t, standoff, back);
        }
        if (!out) return std::nullopt;
        return out->matrix();
      }, py::arg("scene"), py::arg("pose"), py::arg("standoff") = sim::kExecuteStandoff, py::arg("hand") = py::none(),
      py::arg("back") = 0.5, R"doc(
A guarded approach, as an arm moving in until contact executes a grasp: ``pose`` (4×4 tool
pose, base frame) slid along its own approach axis z so that the hand stops ``standoff``
metres before its first contact — the palm face or a finger plate's tip on the object, or,
coming down, a corner of the hand within the hand's table_clearance of the table — coming in
from ``back`` metres behind ``pose`` (grasp_sim_approach). Use it to execute a Context.orient
pose (palm at p_g, on the surface) before check_grasp.

Returns:
    The executed 4×4 pose, or None when neither the palm's nor the fingers' path meets the
    object.
)doc");

  py::class_<sim::TrainingSetSummary>(m, "TrainingSetSummary")
      .def_readonly("views", &sim::TrainingSetSummary::views)
      .def_readonly("demonstrations", &sim::TrainingSetSummary::demonstrations);
  m.def("generate_training_set", [](Dataset& ds, const std::optional<std::vector<ObjectPtr>>& objects,
                                    uint32_t views, uint32_t demo_stride, double demo_scale, bool noisy, uint64_t seed,
                                    const std::optional<sim::Camera>& camera, const Eigen::Vector2d& position,
                                    const py::object& progress, uint32_t threads, const py::object& demo_filter,
                                    const std::optional<sim::NoiseParams>& noise, double certain_load,
                                    uint32_t demo_filter_calls) {
        std::vector<sim::TrainingObject> objs;
        if (objects) {
          for (const auto& o : *objects) objs.push_back({o, o->name});
        } else {
          objs = sim::builtin_training_objects();
        }
        sim::TrainingSetOptions o;
        o.views = views;
        o.demo_stride = demo_stride;
        o.demo_scale = demo_scale;
        o.noisy = noisy;
        o.seed = seed;
        o.position = position;
        o.threads = threads;
        o.keep = keep_of(demo_filter);
        o.certain_load = certain_load;
        o.keep_calls = demo_filter_calls;
        if (camera) o.camera = *camera;
        if (noise) o.noise = *noise;
        ProgressBridge bridge(progress);
        const py::object stage = py::cast(TrainStage::kViews);
        o.progress = [&](uint32_t done, uint32_t total) { return bridge.report(stage, double(done) / double(total)); };
        sim::TrainingSetSummary summary;
        bridge.run([&] { summary = sim::generate_training_set(ds, objs, o); });
        return summary;
      }, py::arg("dataset"), py::arg("objects") = py::none(), py::arg("views") = 36, py::arg("demo_stride") = 3,
      py::arg("demo_scale") = 1.0, py::arg("noisy") = true, py::arg("seed") = 1, py::arg("camera") = py::none(),
      py::arg("position") = Eigen::Vector2d(0.6, 0.0), py::arg("progress") = py::none(),
      py::arg("threads") = 0, py::arg("demo_filter") = py::none(), py::arg("noise") = py::none(),
      py::arg("certain_load") = sim::kCertainLoad, py::arg("demo_filter_calls") = 0, R"doc(
Append the paper's training set to ``dataset``: each object at ``views`` rotations (36 at 10°)
rendered by the stereo camera, and teacher demonstrations at every ``demo_stride``-th view (12
at 30°), DemoReference.VIEW. ``objects`` defaults to the six built-in training objects.
``demo_scale`` scales the demonstrations per view (the objects' demos_per_view). ``threads``
render and teach the views (0: one per core; 1: on the calling thread); the dataset is the
same for any count. ``demo_filter``: the teacher's last judge, as for ``teach`` (called from
the generating threads, so it must be thread-safe: ``PhysicsFilter`` is), with ``certain_load``
and ``demo_filter_calls`` per demonstrated view as for ``teach``. ``noise``: the
stereo noise model of the frames when ``noisy`` (None: NoiseParams(), the passive-stereo
default; ``noise_preset("active_stereo")`` for a RealSense-like camera).

progress(stage, fraction) as for Context.train; raising cancels (the dataset is then
unchanged) and is re-raised. Releases the GIL.
)doc");
  bind_eval(m);  // the trial runner, over the types above
  bind_real_captures(parent);
}

}  // namespace grasp::py_bind
