// Driver plugins (src/plugins): open cameras and arms by name or path, capture, forward and
// inverse kinematics, joints and teach mode — over the same PluginCamera / PluginArm objects
// the C ABI's grasp_camera / grasp_arm wrap. Calls release the GIL (drivers may block on I/O);
// the host serialises calls into one driver handle.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <optional>

#include "bindings.h"
#include "plugins/arm.h"
#include "plugins/camera.h"
#include "plugins/library.h"

namespace grasp::py_bind {

namespace {

using plugins::Kind;
using plugins::Library;
using plugins::PluginArm;
using plugins::PluginCamera;

// A configuration given as JSON text or as a dict (serialised with json.dumps).
std::string config_text(const py::object& config) {
  if (config.is_none()) return "{}";
  if (py::isinstance<py::str>(config)) return config.cast<std::string>();
  return py::module_::import("json").attr("dumps")(config).cast<std::string>();
}

std::vector<double> joints_arg(const std::vector<double>& q, uint32_t dof, const char* what) {
  if (q.size() != dof)
    fail(Status::kInvalidArgument, std::string(what) + " has " + std::to_string(q.size()) +
                                       " values, the arm has " + std::to_string(dof) + " joints");
  return q;
}

// The library for an open: in this process, or isolated in a child process (timeouts in
// seconds; None: the library's defaults, plugins/isolated.h).
std::shared_ptr<Library> load(const std::string& path_or_name, Kind kind, bool isolated,
                              const std::optional<double>& open_timeout, const std::optional<double>& call_timeout,
                              const std::optional<double>& motion_timeout) {
  if (!isolated) {
    if (open_timeout || call_timeout || motion_timeout)
      fail(Status::kInvalidArgument, "timeouts apply to isolated drivers only (isolated=True)");
    return Library::load(path_or_name, kind);
  }
  plugins::IsolationOptions o;
  auto ms = [](const std::optional<double>& seconds, uint32_t fallback, const char* name) {
    if (!seconds) return fallback;
    if (!(*seconds > 0 && *seconds <= 86400))
      fail(Status::kInvalidArgument, std::string(name) + " must be in (0, 86400] seconds");
    return uint32_t(std::ceil(*seconds * 1000));
  };
  o.open_timeout_ms = ms(open_timeout, o.open_timeout_ms, "open_timeout");
  o.call_timeout_ms = ms(call_timeout, o.call_timeout_ms, "call_timeout");
  o.motion_timeout_ms = ms(motion_timeout, o.motion_timeout_ms, "motion_timeout");
  return Library::load_isolated(path_or_name, kind, o);
}

constexpr const char* kIsolationDoc = R"doc(
    isolated: run the driver in a child process (grasp.h, "Drivers"): a driver that crashes,
        exits or hangs then raises PluginError naming it and the signal, and this process goes
        on (open it again for a new one). Default False: in this process, faster.
    open_timeout, call_timeout, motion_timeout: isolated only, seconds the library waits for
        loading and open, for each call, and for move_to before it treats the driver as hung
        (its process is killed). None: 30, 10 and 300.
)doc";

py::array joints_out(std::vector<double>&& q) {
  const auto n = py::ssize_t(q.size());
  return owned_array(std::move(q), {n});
}

Eigen::Matrix4d row_major_16(const double* m) {
  return Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(m);
}

}  // namespace

void bind_plugins(py::module_& m) {
  py::class_<PluginCamera>(m, "Camera", R"doc(
A camera driven by a plugin (e.g. "camera_files", which replays real captures). Open one with
Camera.open; the driver is searched in GRASP_PLUGIN_PATH, next to the library, in the installed
plugin folder and in the build tree (see grasp.h, "Finding a driver").
)doc")
      .def_static("open", [](const std::string& path_or_name, const py::object& config, bool isolated,
                             const std::optional<double>& open_timeout, const std::optional<double>& call_timeout,
                             const std::optional<double>& motion_timeout) {
             const std::string text = config_text(config);
             py::gil_scoped_release nogil;
             return std::make_unique<PluginCamera>(
                 load(path_or_name, Kind::kCamera, isolated, open_timeout, call_timeout, motion_timeout), text);
           }, py::arg("path_or_name"), py::arg("config") = py::none(), py::kw_only(), py::arg("isolated") = false,
           py::arg("open_timeout") = py::none(), py::arg("call_timeout") = py::none(),
           py::arg("motion_timeout") = py::none(), (std::string(R"doc(
Open a camera.

Args:
    path_or_name: a driver name ("camera_files") or a path to its .so.
    config: the driver's configuration, JSON text or a dict, e.g.
        {"path": "data/captures/realsense_tabletop/blue_mug"}.)doc") + kIsolationDoc + R"doc(
Raises:
    PluginError (no such driver, failed handshake — the message says which check),
    VersionError, InvalidArgumentError (bad configuration), GraspIOError.
)doc").c_str())
      .def_property_readonly("info", [](const PluginCamera& c) {
        const grasp_plugin_camera_info& i = c.info();
        py::dict d;
        d["width"] = i.width;
        d["height"] = i.height;
        d["coords"] = static_cast<Coords>(i.coords);
        if (i.has_intrinsics) {
          d["fx"] = i.fx;
          d["fy"] = i.fy;
          d["cx"] = i.cx;
          d["cy"] = i.cy;
        }
        if (i.has_extrinsics) d["extrinsics"] = row_major_16(i.extrinsics);
        d["driver"] = c.library().name();
        d["driver_version"] = c.library().version();
        d["driver_path"] = c.library().path();
        d["isolated"] = c.library().isolated();
        d["driver_pid"] = int(c.library().process_id());
        return d;
      }, "Size, coords, intrinsics (pixels) and extrinsics (camera-to-base 4×4) when known, driver.")
      .def("capture", [](PluginCamera& c) {
        grasp_frame f;
        {
          py::gil_scoped_release nogil;
          f = c.capture();
        }
        // The driver's buffers live only until the next capture: the frame is copied (once,
        // packed) into arrays the Frame owns.
        const FrameRef view(f.width, f.height, static_cast<Coords>(f.coords), f.xyz, f.xyz_stride, f.rgb, f.rgb_stride);
        return PyFrame::owning(Frame(view));
      }, R"doc(
Capture the next frame. Returns a Frame owning a copy of the driver's pixels (the driver's
buffers are only valid until its next capture). Its coords are the camera's: BASE when the
extrinsics are known, else SENSOR.

Raises:
    PluginError (driver failure, or a frame that does not match the description).
)doc")
      .def("close", [](PluginCamera& c) {
             py::gil_scoped_release nogil;
             c.close();
           }, R"doc(
Close the camera now, releasing the driver's handle and buffers (otherwise done when the object
is garbage-collected). A second close does nothing; capture() afterwards raises
InvalidArgumentError. ``with Camera.open(...) as cam:`` closes it at the end of the block.
)doc")
      .def("__enter__", [](PluginCamera& c) -> PluginCamera& { return c; }, py::return_value_policy::reference)
      .def("__exit__", [](PluginCamera& c, const py::object&, const py::object&, const py::object&) {
             py::gil_scoped_release nogil;
             c.close();
           })
      .def("__repr__", [](const PluginCamera& c) {
        return "Camera(" + c.library().describe() + ", " + std::to_string(c.info().width) + "×" +
               std::to_string(c.info().height) + ")";
      });

  // The core's arm interface, so that Context.orient takes any arm (registered before it).
  py::class_<Arm>(m, "ArmInterface", "The kinematics the pipeline needs from an arm (grasp.Arm implements it).")
      .def_property_readonly("dof", &Arm::dof);

  py::class_<PluginArm, Arm>(m, "Arm", R"doc(
A serial arm driven by a plugin (e.g. "arm_dh" with presets wam7, panda, ur5). Joint vectors are
numpy float64 arrays of ``dof`` values (radians; metres for prismatic joints); poses are 4×4
tool poses in the base frame (tool z = approach, y = closing). Pass it to Context.orient to get
joint angles with the approach.
)doc")
      .def_static("open", [](const std::string& path_or_name, const py::object& config, bool isolated,
                             const std::optional<double>& open_timeout, const std::optional<double>& call_timeout,
                             const std::optional<double>& motion_timeout) {
             const std::string text = config_text(config);
             py::gil_scoped_release nogil;
             return std::make_unique<PluginArm>(
                 load(path_or_name, Kind::kArm, isolated, open_timeout, call_timeout, motion_timeout), text);
           }, py::arg("path_or_name"), py::arg("config") = py::none(), py::kw_only(), py::arg("isolated") = false,
           py::arg("open_timeout") = py::none(), py::arg("call_timeout") = py::none(),
           py::arg("motion_timeout") = py::none(), (std::string(R"doc(
Open an arm, e.g. Arm.open("arm_dh", {"preset": "wam7"}).

Args:
    path_or_name: a driver name ("arm_dh") or a path to its .so.
    config: the driver's configuration, JSON text or a dict.)doc") + kIsolationDoc + R"doc(
Raises:
    PluginError, VersionError, InvalidArgumentError (bad configuration).
)doc").c_str())
      .def_property_readonly("dof", &PluginArm::dof, "Number of joints.")
      .def_property_readonly("joint_names", &PluginArm::joint_names,
                             "The joints' names (list of dof str): the driver's (arm_urdf: the URDF's; arm_dh: its "
                             "'joint_names'), or joint_1 .. joint_<dof> when the driver does not name them.")
      .def_property_readonly("lower", [](const PluginArm& a) {
        return joints_out(std::vector<double>(a.info().lower, a.info().lower + a.dof()));
      }, "Lower joint limits.")
      .def_property_readonly("upper", [](const PluginArm& a) {
        return joints_out(std::vector<double>(a.info().upper, a.info().upper + a.dof()));
      }, "Upper joint limits.")
      .def_property_readonly("base", [](const PluginArm& a) { return row_major_16(a.info().base); },
                             "The arm's kinematic frame 0 in the base frame (4×4).")
      .def_property_readonly("tool", [](const PluginArm& a) { return row_major_16(a.info().tool); },
                             "The tool frame relative to the flange (4×4).")
      .def_property_readonly("driver", [](const PluginArm& a) {
        py::dict d;
        d["name"] = a.library().name();
        d["version"] = a.library().version();
        d["path"] = a.library().path();
        d["isolated"] = a.library().isolated();
        d["pid"] = int(a.library().process_id());
        return d;
      }, "The driver: name, version, the file that was loaded, whether it runs isolated and its process id.")
      .def_property_readonly("driver_ik", &PluginArm::driver_ik,
                             "Whether the driver solves IK itself (else the library's numeric solver over its FK).")
      .def("fk", [](const PluginArm& a, const std::vector<double>& q) {
             const auto j = joints_arg(q, a.dof(), "q");
             py::gil_scoped_release nogil;
             return a.forward_kinematics(j.data());
           }, py::arg("q"), "Tool pose (4×4, base frame) for joints q.")
      .def("ik", [](const PluginArm& a, const Eigen::Matrix4d& pose, const std::optional<std::vector<double>>& seed) {
             std::vector<double> s;
             if (seed) s = joints_arg(*seed, a.dof(), "seed");
             std::vector<double> q(a.dof());
             {
               py::gil_scoped_release nogil;
               a.inverse_kinematics(pose, seed ? s.data() : nullptr, q.data());
             }
             return joints_out(std::move(q));
           }, py::arg("pose"), py::arg("seed") = py::none(), R"doc(
Joints within the limits whose forward kinematics is ``pose`` (4×4 tool pose, base frame), the
solution nearest ``seed`` (default: the current joints).

Raises:
    UnreachableError: no in-limit solution reaches the pose. PluginError: the driver failed.
)doc")
      .def("read_joints", [](const PluginArm& a) {
        std::vector<double> q(a.dof());
        {
          py::gil_scoped_release nogil;
          a.read_joints(q.data());
        }
        return joints_out(std::move(q));
      }, "The current joints.")
      .def("move_to", [](PluginArm& a, const std::vector<double>& q) {
             const auto j = joints_arg(q, a.dof(), "q");
             py::gil_scoped_release nogil;
             a.move_to(j.data());
           }, py::arg("q"), "Move to joints q (within the limits; refused in teach mode).")
      .def("teach", [](PluginArm& a, bool on) {
             py::gil_scoped_release nogil;
             a.set_teach(on);
           }, py::arg("on"), "Teach mode on/off (the paper's gravity compensation, for recording demonstrations).")
      .def("teach_set_joints", [](PluginArm& a, const std::vector<double>& q) {
             const auto j = joints_arg(q, a.dof(), "q");
             py::gil_scoped_release nogil;
             a.teach_set_joints(j.data());
           }, py::arg("q"), "In teach mode, play the operator moving the arm to q (when the driver supports it).")
      .def("close", [](PluginArm& a) {
             py::gil_scoped_release nogil;
             a.close();
           }, R"doc(
Close the arm now (it is left where it is), releasing the driver's handle. A second close does
nothing; other calls afterwards raise InvalidArgumentError. ``with Arm.open(...) as arm:``
closes it at the end of the block.
)doc")
      .def("__enter__", [](PluginArm& a) -> PluginArm& { return a; }, py::return_value_policy::reference)
      .def("__exit__", [](PluginArm& a, const py::object&, const py::object&, const py::object&) {
             py::gil_scoped_release nogil;
             a.close();
           })
      .def("__repr__", [](const PluginArm& a) {
        return "Arm(" + a.library().describe() + ", " + std::to_string(a.dof()) + " joints)";
      });
}

}  // namespace grasp::py_bind
