// grasp.CameraGeometry and grasp.measure_camera: the camera a frame was taken with (C ABI:
// grasp_camera_geometry, grasp_measure_camera). Context.training_camera and Dataset.camera
// return the recorded ones (bind_context.cpp, bind_dataset.cpp).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <optional>

#include "bindings.h"
#include "core/camera_geometry.h"

namespace grasp::py_bind {

void bind_camera(py::module_& m) {
  py::enum_<CameraSource>(m, "CameraSource", "Where a CameraGeometry comes from.")
      .value("NONE", CameraSource::kNone, "Unknown (a model file that records none).")
      .value("MEASURED", CameraSource::kMeasured, "Measured from a frame (measure_camera).")
      .value("GIVEN", CameraSource::kGiven, "Given exactly: the simulator's camera.");

  py::class_<CameraGeometry>(m, "CameraGeometry", R"doc(
The camera a frame was taken with: image size and pinhole intrinsics (pixels), the camera's
height above the table (metres), pitch below it and roll about the optical axis (radians), the
object's distance (metres), and the optical frame (x right, y down, z forward) in the object's
table frame (origin the object mean's foot on the table, z up, x along the table away from the
camera). From measure_camera (source MEASURED, with camera_pose, table_plane and object_mean in
the frame's coordinates), or as a dataset or model records it (frame-specific fields at their
identity / zero values).
)doc")
      .def(py::init<>())
      .def_readwrite("source", &CameraGeometry::source)
      .def_readwrite("width", &CameraGeometry::width)
      .def_readwrite("height", &CameraGeometry::height)
      .def_readwrite("fx", &CameraGeometry::fx)
      .def_readwrite("fy", &CameraGeometry::fy)
      .def_readwrite("cx", &CameraGeometry::cx)
      .def_readwrite("cy", &CameraGeometry::cy)
      .def_readwrite("skew", &CameraGeometry::skew)
      .def_readwrite("reprojection_rms", &CameraGeometry::reprojection_rms, "Pixels, over the points fitted.")
      .def_readwrite("points", &CameraGeometry::points, "Measured points fitted.")
      .def_readwrite("height_above_table", &CameraGeometry::height_above_table, "Metres.")
      .def_readwrite("pitch", &CameraGeometry::pitch, "Radians below the table plane (π/2: straight down).")
      .def_readwrite("roll", &CameraGeometry::roll, "Radians about the optical axis.")
      .def_readwrite("object_distance", &CameraGeometry::object_distance, "Camera centre to the object's mean, metres.")
      .def_readwrite("min_depth", &CameraGeometry::min_depth)
      .def_readwrite("max_depth", &CameraGeometry::max_depth)
      .def_property(
          "camera_in_object", [](const CameraGeometry& g) { return Eigen::Matrix4d(g.camera_in_object.matrix()); },
          [](CameraGeometry& g, const Eigen::Matrix4d& t) { g.camera_in_object.matrix() = t; },
          "4×4: the optical frame in the object's table frame.")
      .def_property_readonly("camera_pose", [](const CameraGeometry& g) { return Eigen::Matrix4d(g.camera_pose.matrix()); },
                             "4×4: the optical frame in the measured frame's coordinates.")
      .def_property_readonly("table_plane", [](const CameraGeometry& g) { return Eigen::Vector4d(g.table_plane); })
      .def_property_readonly("object_mean", [](const CameraGeometry& g) { return Eigen::Vector3d(g.object_mean); })
      .def("validate", &validate_recorded, "Raise InvalidArgumentError naming a recorded field out of range.")
      .def("__repr__", [](const CameraGeometry& g) {
        if (g.source == CameraSource::kNone) return std::string("CameraGeometry(unknown)");
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      "CameraGeometry(%ux%u, fx=%.1f, fy=%.1f, height_above_table=%.3f, pitch=%.1f°, roll=%.1f°, "
                      "object_distance=%.3f)",
                      g.width, g.height, g.fx, g.fy, g.height_above_table, g.pitch * 180 / M_PI, g.roll * 180 / M_PI,
                      g.object_distance);
        return std::string(buf);
      });

  m.def(
      "measure_camera",
      [](const FrameArg& frame, const std::optional<Eigen::Vector3d>& grasp_point,
         const std::optional<PreprocessOptions>& options, uint64_t seed) {
        const PyFrame f = frame.get();
        const Eigen::Vector3d gp = grasp_point ? *grasp_point : Eigen::Vector3d::Zero();
        py::gil_scoped_release nogil;
        return measure_camera(f.view(), grasp_point ? &gp : nullptr, options ? *options : PreprocessOptions(), seed);
      },
      py::arg("frame"), py::arg("grasp_point") = py::none(), py::arg("options") = py::none(), py::arg("seed") = 1,
      R"doc(
Measure the camera ``frame`` was taken with: the pinhole projection fitted to its organized
points (every measured point lies on its pixel's ray), and the camera's pose over the table
that preprocessing finds (with ``options``; the object is the one nearest ``grasp_point``, frame
coordinates, or the largest). Works for sensor-frame and base-frame frames.

Raises:
    InvalidArgumentError: fewer than 100 measured points, or points that fit no single pinhole
        camera (reprojection error over 2 px: a merged, resampled or undistorted cloud).
    NoObjectError: as Context.preprocess.
)doc");
}

}  // namespace grasp::py_bind
