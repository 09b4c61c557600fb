// Shared pieces of the pybind11 module grasp._grasp: the per-area bind functions (called in
// dependency order by module.cpp), frames over numpy arrays, numpy arrays over C++ storage, and
// the bridge that lets a Python progress callback run (and fail, or be interrupted) while the
// GIL is released around a long C++ call.
#pragma once

#include <Eigen/Geometry>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <exception>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/context.h"
#include "core/error.h"
#include "core/frame.h"
#include "core/model.h"

namespace grasp::py_bind {

namespace py = pybind11;

void bind_errors(py::module_& m);
void bind_frame(py::module_& m);
void bind_options(py::module_& m);
void bind_camera(py::module_& m);
void bind_dataset(py::module_& m);
void bind_plugins(py::module_& m);
void bind_context(py::module_& m);
void bind_sim(py::module_& m);  // when built with the simulator (GRASP_PY_WITH_SIM)
void bind_physics(py::module_& sim);  // into grasp.sim, when built with MuJoCo (GRASP_PY_WITH_PHYSICS)
void bind_eval(py::module_& sim);     // into grasp.sim, after the simulator's types
void bind_real_captures(py::module_& m);  // grasp._grasp.real_captures (the eval library's)

// grasp.Context: the context and its trained model, replaced whole by train/load (atomic),
// read by orient and the trial runner.
struct PyContext {
  explicit PyContext(ContextOptions o) : impl(std::move(o)) {}
  Context impl;
  std::shared_ptr<const Model> model;

  std::shared_ptr<const Model> current() const { return std::atomic_load(&model); }
  void replace(std::shared_ptr<const Model> m) { std::atomic_store(&model, std::move(m)); }
  std::shared_ptr<const Model> trained() const {
    auto m = current();
    if (!m) fail(Status::kNotTrained, "the context has no model: call train() or load() first");
    return m;
  }
  // Preprocessing as the model does it; the defaults while untrained.
  PreprocessOptions preprocess_options() const {
    const auto m = current();
    return m ? m->options.preprocess : PreprocessOptions();
  }
};

// A 4x4 pose as a rigid transform; grasp's InvalidArgumentError naming `what` otherwise
// (validate_rigid_pose). Defined with the simulator's bindings.
Eigen::Isometry3d isometry_of(const Eigen::Matrix4d& m, const char* what);

// Raise the grasp.errors exception for `status` (the translator of grasp::Error uses it).
void set_python_error(Status status, const char* message);

// An organized frame over numpy arrays: xyz float32 (H, W, 3), optional rgb uint8 (H, W, 3).
// The FrameRef points into the arrays' memory (no copy); the PyFrame holds references to the
// arrays, so the memory lives as long as the frame. Any row stride is accepted (e.g. a crop of a
// larger image); pixels and channels must be packed. Anything else is a TypeError naming the
// problem: converting silently would hide a copy of every frame.
class PyFrame {
 public:
  PyFrame(py::object xyz, py::object rgb, Coords coords);
  // A frame whose arrays own `frame`'s storage (e.g. read from a file): moved, not copied.
  static PyFrame owning(Frame&& frame);

  const FrameRef& view() const { return view_; }
  const py::array& xyz() const { return xyz_; }
  const py::object& rgb() const { return rgb_; }

 private:
  PyFrame() = default;
  py::array xyz_;
  py::object rgb_ = py::none();
  FrameRef view_;
};

// A Frame, or an xyz array (coords: base) taken as one.
PyFrame frame_arg(const py::handle& frame);

// A frame argument as given (checked by frame_arg); its own type so that signatures read
// "frame: grasp.Frame | numpy.ndarray[float32[H, W, 3]]" rather than "object".
struct FrameArg {
  py::object obj;
  PyFrame get() const { return frame_arg(obj); }
};

// A numpy array taking ownership of `values` (moved; the array frees them).
template <class T>
py::array owned_array(std::vector<T>&& values, std::vector<py::ssize_t> shape) {
  auto* holder = new std::vector<T>(std::move(values));
  py::capsule owner(holder, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(std::move(shape), holder->data(), owner);
}

// Mark an array read-only (views of storage the caller must not change).
void set_readonly(py::array& a);

// Runs a long C++ call without the GIL while a Python progress callback (or None) may be called
// from it. The callback is called as fn(stage, fraction) with the GIL held; before each call the
// bridge checks for signals (Ctrl-C), so an interrupt or an exception raised by the callback
// cancels the C++ call, and the very same Python exception is raised once it has returned.
// The callback's return value is ignored (raise to cancel, e.g. grasp.CancelledError).
class ProgressBridge {
 public:
  explicit ProgressBridge(py::object fn) : fn_(std::move(fn)) {}
  ProgressBridge(const ProgressBridge&) = delete;
  ProgressBridge& operator=(const ProgressBridge&) = delete;
  ~ProgressBridge();

  // Called by the C++ code, without the GIL; returns false to cancel.
  bool report(const py::handle& stage, double fraction) noexcept;
  bool report(int stage, double fraction) noexcept;

  // Runs `body` with the GIL released, then re-raises a stored Python exception (in preference
  // to the C++ cancellation it caused) or the C++ exception.
  template <class Body>
  void run(Body&& body) {
    std::exception_ptr failure;
    {
      py::gil_scoped_release nogil;
      try {
        body();
      } catch (...) {
        failure = std::current_exception();
      }
    }
    if (type_) {
      PyErr_Restore(type_, value_, traceback_);
      type_ = value_ = traceback_ = nullptr;
      throw py::error_already_set();
    }
    if (failure) std::rethrow_exception(failure);
  }

 private:
  py::object fn_;
  PyObject* type_ = nullptr;
  PyObject* value_ = nullptr;
  PyObject* traceback_ = nullptr;
};

}  // namespace grasp::py_bind

namespace pybind11::detail {
template <>
struct type_caster<grasp::py_bind::FrameArg> {
  PYBIND11_TYPE_CASTER(grasp::py_bind::FrameArg, _("grasp.Frame | numpy.ndarray[float32[H, W, 3]]"));
  bool load(handle src, bool) {
    value.obj = reinterpret_borrow<object>(src);
    return true;
  }
  static handle cast(const grasp::py_bind::FrameArg& f, return_value_policy, handle) { return f.obj.inc_ref(); }
};
}  // namespace pybind11::detail
