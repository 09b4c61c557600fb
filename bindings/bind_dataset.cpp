// The training dataset: views and demonstrations, dataset folders.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "core/dataset.h"
#include "core/dataset_io.h"

namespace grasp::py_bind {

namespace {

// A teaching session (core/dataset_io.h's TeachFolder) and its dataset.
struct PyTeach {
  Dataset dataset;
  std::unique_ptr<TeachFolder> folder;
  TeachFolder& open() {
    if (!folder) fail(Status::kInvalidArgument, "the teaching session is closed");
    return *folder;
  }
};

// One view read back: class, α and the dataset's own pixels (read-only arrays, no copy).
struct PyView {
  uint32_t index = 0, class_id = 0;
  std::string class_name;
  double alpha = 0;
  py::object frame;
};

struct PyDemonstration {
  uint32_t index = 0, class_id = 0;
  std::string class_name;
  double alpha = 0;
  Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();
  DemoReference reference = DemoReference::kView;
  Eigen::Vector3d object_mean = Eigen::Vector3d::Zero();
};

// A read-only array over `data` kept alive by `owner` (the Dataset's Python object).
template <class T>
py::array borrowed(const T* data, std::vector<py::ssize_t> shape, const py::handle& owner) {
  py::array a = py::array_t<T>(std::move(shape), data, owner);
  set_readonly(a);
  return a;
}

PyView view_of(const py::object& self, size_t i) {
  const Dataset& ds = self.cast<const Dataset&>();
  if (i >= ds.view_count())
    throw py::index_error("view index " + std::to_string(i) + " is out of range (the dataset has " +
                          std::to_string(ds.view_count()) + ")");
  const ViewRecord& v = ds.view(i);
  const auto h = py::ssize_t(v.frame.height()), w = py::ssize_t(v.frame.width());
  // Storage is stable (Dataset's promise): the arrays stay valid while the dataset lives.
  py::array xyz = borrowed(v.frame.xyz().data(), {h, w, 3}, self);
  py::object rgb = py::none();
  if (!v.frame.rgb().empty()) rgb = borrowed(v.frame.rgb().data(), {h, w, 3}, self);
  PyView out;
  out.index = uint32_t(i);
  out.class_id = v.class_id;
  out.class_name = ds.class_name(v.class_id);
  out.alpha = v.alpha;
  out.frame = py::cast(PyFrame(xyz, rgb, v.frame.coords()));
  return out;
}

PyDemonstration demonstration_of(const Dataset& ds, size_t i) {
  if (i >= ds.demonstration_count())
    throw py::index_error("demonstration index " + std::to_string(i) +
                          " is out of range (the dataset has " + std::to_string(ds.demonstration_count()) + ")");
  const Demonstration& d = ds.demonstration(i);
  return PyDemonstration{uint32_t(i), d.class_id, ds.class_name(d.class_id), d.alpha, d.pose, d.reference, d.object_mean};
}

}  // namespace

void bind_dataset(py::module_& m) {
  py::enum_<DemoReference>(m, "DemoReference", "What a demonstration's grasp position is relative to.")
      .value("VIEW", DemoReference::kView,
             "The object of the dataset's view with the same class and α (its cloud mean is computed "
             "at training time).")
      .value("MEAN", DemoReference::kMean, "An explicit object mean (base frame, metres).");

  py::class_<PyView>(m, "View", "A training view read back from a Dataset.")
      .def_readonly("index", &PyView::index)
      .def_readonly("class_id", &PyView::class_id)
      .def_readonly("class_name", &PyView::class_name)
      .def_readonly("alpha", &PyView::alpha, "Rotation of the object about the base z axis, radians in [0, 2π).")
      .def_readonly("frame", &PyView::frame,
                    "Frame over the dataset's own pixels (read-only arrays, no copy; they keep the "
                    "dataset alive).")
      .def("__repr__", [](const PyView& v) {
        return "View(" + std::to_string(v.index) + ", class '" + v.class_name + "', alpha " +
               std::to_string(v.alpha) + ")";
      });

  py::class_<PyDemonstration>(m, "Demonstration", "A demonstration read back from a Dataset.")
      .def_readonly("index", &PyDemonstration::index)
      .def_readonly("class_id", &PyDemonstration::class_id)
      .def_readonly("class_name", &PyDemonstration::class_name)
      .def_readonly("alpha", &PyDemonstration::alpha, "α of the view it was shown on, radians in [0, 2π).")
      .def_readonly("pose", &PyDemonstration::pose, "T_E: 4×4 tool pose in the base frame (a copy).")
      .def_readonly("reference", &PyDemonstration::reference)
      .def_readonly("object_mean", &PyDemonstration::object_mean, "Used with DemoReference.MEAN, metres.")
      .def("__repr__", [](const PyDemonstration& d) {
        return "Demonstration(" + std::to_string(d.index) + ", class '" + d.class_name + "', alpha " +
               std::to_string(d.alpha) + ")";
      });

  py::class_<Dataset>(m, "Dataset", R"doc(
A training dataset, as in the paper: views (class, α, frame) train classification and rotation
estimation; demonstrations (class, α of the view, tool pose T_E in the base frame) train the
approach layer.

The dataset copies every frame it is given. Frames read back (``view(i).frame``) are read-only
views of the dataset's storage, valid as long as any of them or the dataset is alive.
Not locked: do not add records from one thread while another reads.
)doc")
      .def(py::init<>(), "An empty dataset.")
      .def("add_view", [](Dataset& ds, const std::string& class_name, double alpha, const FrameArg& frame) {
             const PyFrame f = frame.get();
             py::gil_scoped_release nogil;
             return ds.add_view(class_name, alpha, f.view());
           }, py::arg("class_name"), py::arg("alpha"), py::arg("frame"), R"doc(
Append a view (its pixels are copied).

Args:
    class_name: non-empty, at most 255 bytes; a new name creates a class.
    alpha: rotation of the object about the base z axis, radians (stored wrapped into [0, 2π)).
    frame: a Frame (or a float32 (H, W, 3) xyz array) in base coordinates (z up).

Returns:
    The new view's index.

Raises:
    InvalidArgumentError: bad name, non-finite alpha, a sensor-frame frame, too many records
    (the dataset is then unchanged). TypeError: a frame array of the wrong dtype or layout.
)doc")
      .def("add_demonstration", [](Dataset& ds, const std::string& class_name, double alpha,
                                   const Eigen::Matrix4d& pose, DemoReference reference,
                                   const Eigen::Vector3d& object_mean) {
             return ds.add_demonstration(class_name, alpha, pose, reference, object_mean);
           }, py::arg("class_name"), py::arg("alpha"), py::arg("pose"),
           py::arg("reference") = DemoReference::kView, py::arg("object_mean") = Eigen::Vector3d::Zero().eval(),
           R"doc(
Append a demonstration.

Args:
    class_name: as for views.
    alpha: α of the view the grasp was shown on, radians.
    pose: T_E, 4×4 tool pose in the base frame (tool z = approach direction, y = closing
        direction); its rotation must be orthonormal with det +1, last row 0 0 0 1.
    reference: DemoReference.VIEW (relative to the view of this class at this α) or MEAN.
    object_mean: the object's cloud mean (base frame, metres) for DemoReference.MEAN.

Returns:
    The new demonstration's index.

Raises:
    InvalidArgumentError: not a rigid pose, non-finite numbers, bad name (dataset unchanged).
)doc")
      .def("add_demonstrations", [](Dataset& ds, const std::string& class_name, double alpha,
                                    const py::array_t<double, py::array::c_style | py::array::forcecast>& poses,
                                    DemoReference reference, const Eigen::Vector3d& object_mean) {
             if (poses.ndim() != 3 || poses.shape(1) != 4 || poses.shape(2) != 4)
               throw py::type_error("poses must have shape (n, 4, 4)");
             const auto n = size_t(poses.shape(0));
             std::vector<Eigen::Matrix4d> all(n);
             for (size_t k = 0; k < n; ++k) {
               all[k] = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(poses.data(py::ssize_t(k)));
               validate_rigid_pose(all[k], "poses[" + std::to_string(k) + "]");
             }
             std::vector<uint32_t> indices(n);
             for (size_t k = 0; k < n; ++k)
               indices[k] = ds.add_demonstration(class_name, alpha, all[k], reference, object_mean);
             return owned_array(std::move(indices), {py::ssize_t(n)});
           }, py::arg("class_name"), py::arg("alpha"), py::arg("poses"),
           py::arg("reference") = DemoReference::kView, py::arg("object_mean") = Eigen::Vector3d::Zero().eval(),
           "Append many demonstrations of one class and view at once: poses is (n, 4, 4).\n"
           "Every pose is validated first, so an invalid one leaves the dataset unchanged.\n"
           "Returns their indices (uint32 array).")
      .def_property("camera", &Dataset::camera, &Dataset::set_camera,
                    "The camera the views were taken with (CameraGeometry, source NONE when unknown); "
                    "the simulator records its own. Setting validates it and keeps its recorded fields.")
      .def_property_readonly("class_count", &Dataset::class_count)
      .def_property_readonly("view_count", &Dataset::view_count)
      .def_property_readonly("demonstration_count", &Dataset::demonstration_count)
      .def_property_readonly("class_names", [](const Dataset& ds) {
        std::vector<std::string> names;
        for (size_t i = 0; i < ds.class_count(); ++i) names.push_back(ds.class_name(i));
        return names;
      }, "Class names, in order of first appearance (the class ids).")
      .def("class_id", [](const Dataset& ds, const std::string& name) {
        const int id = ds.find_class(name);
        if (id < 0) throw py::key_error("no class named '" + name + "'");
        return id;
      }, py::arg("name"), "Index of a class name; KeyError if absent.")
      .def("view", &view_of, py::arg("index"), "View `index` (IndexError when out of range).")
      .def("demonstration", &demonstration_of, py::arg("index"),
           "Demonstration `index` (IndexError when out of range).")
      .def("view_labels", [](const Dataset& ds) {
        std::vector<uint32_t> ids(ds.view_count());
        std::vector<double> alphas(ds.view_count());
        for (size_t i = 0; i < ds.view_count(); ++i) {
          ids[i] = ds.view(i).class_id;
          alphas[i] = ds.view(i).alpha;
        }
        const auto n = py::ssize_t(ids.size());
        return py::make_tuple(owned_array(std::move(ids), {n}), owned_array(std::move(alphas), {n}));
      }, "(class_ids uint32[n], alphas float64[n]) of every view.")
      .def("demonstration_poses", [](const Dataset& ds) {
        std::vector<double> p(ds.demonstration_count() * 16);
        for (size_t k = 0; k < ds.demonstration_count(); ++k)
          Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(p.data() + 16 * k) = ds.demonstration(k).pose;
        return owned_array(std::move(p), {py::ssize_t(ds.demonstration_count()), 4, 4});
      }, "Every demonstration's tool pose, (n, 4, 4).")
      .def("save", [](const Dataset& ds, const std::string& folder) {
        py::gil_scoped_release nogil;
        save_dataset(ds, folder);
      }, py::arg("folder"), R"doc(
Write the dataset folder: dataset.json, views/*.pcd (organized binary PCD, base frame, metres),
a demonstrations CSV. Crash-safe: the index is replaced last.

Raises:
    GraspIOError: naming the path that failed.
)doc")
      .def_static("load", [](const std::string& folder) {
        py::gil_scoped_release nogil;
        return load_dataset(folder);
      }, py::arg("folder"), R"doc(
Read a dataset folder written by save() (or by hand in that format).

Raises:
    GraspIOError (a missing or unreadable file, named), CorruptFileError (malformed content),
    VersionError (a newer format).
)doc")
      .def("__repr__", [](const Dataset& ds) {
        return "Dataset(" + std::to_string(ds.class_count()) + " classes, " + std::to_string(ds.view_count()) +
               " views, " + std::to_string(ds.demonstration_count()) + " demonstrations)";
      });

  py::class_<PyTeach>(m, "TeachSession", R"doc(
A person teaching: views and demonstrations recorded into a dataset folder one at a time, each
on disk when its call returns (the C ABI's grasp_teach_*; what `grasp teach`, grasp_ros_teach
and `grasp record` use). A view's PCD is written once, when captured; each step replaces
dataset.json atomically, so a process killed at any moment keeps every step that returned. The
session holds the folder's teaching lock until close() (or the end of a `with` block): a second
session, from any process, and Dataset.save into the folder raise GraspIOError naming the
holder. A folder holding a dataset is continued. Not thread-safe.
)doc")
      .def(py::init([](const std::string& folder) {
             auto t = std::make_unique<PyTeach>();
             py::gil_scoped_release nogil;
             t->folder = std::make_unique<TeachFolder>(folder, t->dataset);
             return t;
           }), py::arg("folder"), "Open `folder` (created if missing) for teaching. Raises GraspIOError "
                                  "(cannot create or lock it), CorruptFileError / VersionError (the dataset there).")
      .def("add_view", [](PyTeach& t, const std::string& class_name, double alpha, const FrameArg& frame) {
             const PyFrame f = frame.get();
             TeachFolder& folder = t.open();
             py::gil_scoped_release nogil;
             return folder.add_view(class_name, alpha, f.view());
           }, py::arg("class_name"), py::arg("alpha"), py::arg("frame"),
           "Capture a view (Dataset.add_view's arguments and checks: a frame in base coordinates); it "
           "becomes the current view. Returns its index.")
      .def("add_demonstration", [](PyTeach& t, const Eigen::Matrix4d& pose) {
             TeachFolder& folder = t.open();
             py::gil_scoped_release nogil;
             return folder.add_demonstration(pose);
           }, py::arg("pose"),
           "Record a demonstration of the current view: the 4x4 tool pose (base frame, metres; z the "
           "approach, y the closing axis). Returns its index. InvalidArgumentError without a view or for a "
           "pose that is not rigid.")
      .def("undo", [](PyTeach& t) {
             const TeachFolder::Undone u = t.open().undo();
             return std::string(u == TeachFolder::Undone::kDemonstration ? "demonstration"
                                : u == TeachFolder::Undone::kView        ? "view"
                                                                         : "nothing");
           }, "Undo the current view's last demonstration, or the view itself when it has none: returns "
              "'demonstration', 'view' or 'nothing'.")
      .def_property_readonly("dataset", [](const PyTeach& t) { return t.dataset; },
                             "A copy of the session's dataset (its last view is the current one).")
      .def_property_readonly("demonstrations_per_view", [](PyTeach& t) { return t.open().demonstrations_per_view(); },
                             "Per view, the demonstrations recorded for it.")
      .def("close", [](PyTeach& t) { t.folder.reset(); }, "End the session and release the folder (idempotent).")
      .def("__enter__", [](PyTeach& t) -> PyTeach& { return t; }, py::return_value_policy::reference)
      .def("__exit__", [](PyTeach& t, const py::object&, const py::object&, const py::object&) { t.folder.reset(); });
}

}  // namespace grasp::py_bind
