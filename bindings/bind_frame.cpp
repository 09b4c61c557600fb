// Frames over numpy arrays (no copy), and PCD files.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <sstream>

#include "bindings.h"
#include "core/dataset_io.h"

namespace grasp::py_bind {

namespace {

std::string describe(const py::array& a) {
  std::ostringstream s;
  s << "dtype " << std::string(py::str(a.dtype())) << ", shape (";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s << (i ? ", " : "") << a.shape(i);
  s << (a.ndim() == 1 ? ",)" : ")") << ", strides (";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s << (i ? ", " : "") << a.strides(i);
  s << (a.ndim() == 1 ? ",)" : ")");
  return s.str();
}

// Checks an (H, W, 3) array of `item`-byte elements whose pixels and channels are packed
// (any positive row stride); returns the row stride in bytes. Dimensions of size 1 may have any
// stride (numpy does not define it).
template <class T>
size_t check_image(const py::handle& obj, const char* name, const char* dtype_name,
                   const char* fix) {
  if (!py::isinstance<py::array>(obj))
    throw py::type_error(std::string(name) + " must be a numpy.ndarray of " + dtype_name +
                         " with shape (height, width, 3), got " +
                         std::string(py::str(py::type::handle_of(obj).attr("__name__"))) + "; " + fix);
  const auto a = py::reinterpret_borrow<py::array>(obj);
  const std::string got = " (got " + describe(a) + "); " + fix;
  if (!a.dtype().equal(py::dtype::of<T>()))
    throw py::type_error(std::string(name) + " must have dtype " + dtype_name + got);
  if (a.ndim() != 3 || a.shape(2) != 3)
    throw py::type_error(std::string(name) + " must have shape (height, width, 3)" + got);
  // An empty image is a size out of range (its strides mean nothing).
  if (a.shape(0) == 0 || a.shape(1) == 0)
    fail(Status::kInvalidArgument, "frame size " + std::to_string(a.shape(1)) + " × " + std::to_string(a.shape(0)) +
                                       " is outside 1.." + std::to_string(kMaxFrameSide));
  const py::ssize_t item = py::ssize_t(sizeof(T));
  if (a.strides(2) != item || (a.shape(1) > 1 && a.strides(1) != 3 * item))
    throw py::type_error(std::string(name) +
                         " must have packed pixels (strides (row, 3·itemsize, itemsize)): "
                         "it would need a copy" + got);
  if (a.shape(0) > 1 && (a.strides(0) < a.shape(1) * 3 * item || a.strides(0) % item != 0))
    throw py::type_error(std::string(name) +
                         " must have rows in increasing memory order, at least one row apart" + got);
  if (reinterpret_cast<uintptr_t>(a.data()) % alignof(T) != 0)
    throw py::type_error(std::string(name) + " is not aligned to its element size" + got);
  return a.shape(0) > 1 ? size_t(a.strides(0)) : 0;
}

constexpr const char* kXyzFix = "use numpy.ascontiguousarray(xyz, dtype=numpy.float32)";
constexpr const char* kRgbFix = "use numpy.ascontiguousarray(rgb, dtype=numpy.uint8)";

}  // namespace

PyFrame::PyFrame(py::object xyz, py::object rgb, Coords coords) {
  const size_t xyz_stride = check_image<float>(xyz, "xyz", "float32", kXyzFix);
  xyz_ = py::reinterpret_borrow<py::array>(xyz);
  const auto h = uint64_t(xyz_.shape(0)), w = uint64_t(xyz_.shape(1));
  if (h == 0 || w == 0 || h > kMaxFrameSide || w > kMaxFrameSide)
    fail(Status::kInvalidArgument, "frame size " + std::to_string(w) + " × " + std::to_string(h) +
                                       " is outside 1.." + std::to_string(kMaxFrameSide));
  size_t rgb_stride = 0;
  const uint8_t* rgb_data = nullptr;
  if (!rgb.is_none()) {
    rgb_stride = check_image<uint8_t>(rgb, "rgb", "uint8", kRgbFix);
    const auto c = py::reinterpret_borrow<py::array>(rgb);
    if (uint64_t(c.shape(0)) != h || uint64_t(c.shape(1)) != w)
      throw py::type_error("rgb has " + std::to_string(c.shape(0)) + " × " + std::to_string(c.shape(1)) +
                           " pixels but xyz has " + std::to_string(h) + " × " + std::to_string(w));
    rgb_ = rgb;
    rgb_data = static_cast<const uint8_t*>(c.data());
  }
  view_ = FrameRef(uint32_t(w), uint32_t(h), coords, static_cast<const float*>(xyz_.data()),
                    xyz_stride, rgb_data, rgb_stride);
}

PyFrame PyFrame::owning(Frame&& frame) {
  auto* owned = new Frame(std::move(frame));
  py::capsule owner(owned, [](void* p) { delete static_cast<Frame*>(p); });
  const auto h = py::ssize_t(owned->height()), w = py::ssize_t(owned->width());
  PyFrame f;
  f.xyz_ = py::array_t<float>({h, w, py::ssize_t(3)}, const_cast<float*>(owned->xyz().data()), owner);
  if (!owned->rgb().empty()) {
    py::array rgb = py::array_t<uint8_t>({h, w, py::ssize_t(3)}, const_cast<uint8_t*>(owned->rgb().data()), owner);
    f.rgb_ = rgb;
  }
  f.view_ = owned->view();
  return f;
}

PyFrame frame_arg(const py::handle& frame) {
  if (py::isinstance<PyFrame>(frame)) return frame.cast<PyFrame>();
  if (py::isinstance<py::array>(frame))
    return PyFrame(py::reinterpret_borrow<py::object>(frame), py::none(), Coords::kBase);
  throw py::type_error("frame must be a grasp.Frame or a float32 numpy.ndarray of shape "
                       "(height, width, 3), got " +
                       std::string(py::str(py::type::handle_of(frame).attr("__name__"))));
}

void bind_frame(py::module_& m) {
  py::enum_<Coords>(m, "Coords", "How a frame's coordinates are expressed.")
      .value("BASE", Coords::kBase, "Base frame: z up (normal to the table), x forward, y left.")
      .value("SENSOR", Coords::kSensor,
             "Sensor frame, up unknown: the dominant plane is taken as the support surface and up "
             "is estimated from it.");

  py::class_<PyFrame>(m, "Frame", R"doc(
An organized frame: one xyz point per pixel (metres, float32, NaN where nothing was measured)
and, optionally, an RGB image of the same size.

A Frame does not copy: it describes the numpy arrays it was made from and keeps them alive.
Pixels and channels must be packed (xyz strides (row, 12, 4), rgb strides (row, 3, 1)); any row
stride is accepted, so a crop ``xyz[v0:v1, u0:u1]`` of a larger capture works as is. Arrays of
another dtype or layout raise TypeError (convert them with ``numpy.ascontiguousarray``): the
library never copies a frame silently.

Pixel (u, v) is ``xyz[v, u]`` (row v, column u).
)doc")
      .def(py::init<py::object, py::object, Coords>(), py::arg("xyz"), py::arg("rgb") = py::none(),
           py::arg("coords") = Coords::kBase, R"doc(
Describe a frame.

Args:
    xyz: float32 array (height, width, 3), metres, NaN where unmeasured.
    rgb: optional uint8 array (height, width, 3), R G B.
    coords: Coords.BASE (z up; required for training views) or Coords.SENSOR.

Raises:
    TypeError: wrong dtype, shape or strides (the message says which and how to fix it).
    InvalidArgumentError: a side outside 1..8192 pixels.
)doc")
      .def_property_readonly("xyz", [](const PyFrame& f) { return f.xyz(); },
                             "The xyz array (the very array given, not a copy).")
      .def_property_readonly("rgb", [](const PyFrame& f) { return f.rgb(); },
                             "The rgb array, or None.")
      .def_property_readonly("coords", [](const PyFrame& f) { return f.view().coords(); })
      .def_property_readonly("width", [](const PyFrame& f) { return f.view().width(); }, "Pixels per row.")
      .def_property_readonly("height", [](const PyFrame& f) { return f.view().height(); }, "Rows.")
      .def_property_readonly("shape", [](const PyFrame& f) {
        return py::make_tuple(f.view().height(), f.view().width());
      }, "(height, width).")
      .def("__repr__", [](const PyFrame& f) {
        return "Frame(" + std::to_string(f.view().width()) + "×" + std::to_string(f.view().height()) +
               (f.view().coords() == Coords::kBase ? ", base" : ", sensor") +
               (f.view().has_rgb() ? ", rgb)" : ")");
      });

  m.def("read_pcd", [](const std::string& path, Coords coords) {
        Frame f;
        {
          py::gil_scoped_release nogil;
          f = read_pcd(path, coords);
        }
        return PyFrame::owning(std::move(f));
      }, py::arg("path"), py::arg("coords") = Coords::kBase, R"doc(
Read an organized PCD file (DATA ascii or binary; float x y z and optional rgb/rgba).

Args:
    path: the file.
    coords: what the file's coordinates are (Coords.SENSOR for a raw camera capture).

Returns:
    Frame whose arrays own the file's pixels.

Raises:
    GraspIOError: the file cannot be read. CorruptFileError: malformed content, or an
    unorganized cloud; binary_compressed files are refused with how to convert them.
)doc");
  m.def("write_pcd", [](const FrameArg& frame, const std::string& path) {
        const PyFrame f = frame.get();
        py::gil_scoped_release nogil;
        write_pcd(f.view(), path);
      }, py::arg("frame"), py::arg("path"),
      "Write a frame as an organized binary PCD (x y z, plus rgb when present), atomically.\n\n"
      "Raises GraspIOError naming the path.");
}

}  // namespace grasp::py_bind
