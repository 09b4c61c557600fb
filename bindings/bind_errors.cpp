// Errors across the boundary: grasp::Error becomes the grasp.errors subclass for its status
// (defined in Python, python/grasp/errors.py, so that they are ordinary documented classes);
// Python exceptions raised in callbacks travel the other way through ProgressBridge.
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "core/model.h"

namespace grasp::py_bind {

void set_python_error(Status status, const char* message) {
  try {
    py::object errors = py::module_::import("grasp.errors");
    py::object exc = errors.attr("error_for_status")(static_cast<int>(status), message);
    PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(exc.ptr())), exc.ptr());
  } catch (py::error_already_set&) {
    // grasp.errors is unavailable (the module imported on its own): keep the message.
    PyErr_SetString(PyExc_RuntimeError, (std::string(status_name(int(status))) + ": " + message).c_str());
  }
}

void set_readonly(py::array& a) {
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
}

ProgressBridge::~ProgressBridge() {
  if (type_ || value_ || traceback_) {
    py::gil_scoped_acquire gil;
    Py_XDECREF(type_);
    Py_XDECREF(value_);
    Py_XDECREF(traceback_);
  }
}

bool ProgressBridge::report(int stage, double fraction) noexcept {
  py::gil_scoped_acquire gil;
  try {
    return report(py::cast(static_cast<TrainStage>(stage)), fraction);
  } catch (py::error_already_set& e) {
    e.restore();
    PyErr_Fetch(&type_, &value_, &traceback_);
    return false;
  }
}

bool ProgressBridge::report(const py::handle& stage, double fraction) noexcept {
  py::gil_scoped_acquire gil;
  if (type_) return false;  // already failing: stop as soon as possible
  // Ctrl-C (and other signal handlers) run here, on the main thread.
  if (PyErr_CheckSignals() != 0) {
    PyErr_Fetch(&type_, &value_, &traceback_);
    return false;
  }
  if (fn_.is_none()) return true;
  PyObject* f = PyFloat_FromDouble(fraction);
  if (!f) {
    PyErr_Fetch(&type_, &value_, &traceback_);
    return false;
  }
  PyObject* r = PyObject_CallFunctionObjArgs(fn_.ptr(), stage.ptr(), f, nullptr);
  Py_DECREF(f);
  if (!r) {
    PyErr_Fetch(&type_, &value_, &traceback_);
    return false;
  }
  // The return value is ignored: callbacks are often lambdas returning whatever their last
  // call returns (tqdm's update() returns True when it redraws). Cancelling is raising.
  Py_DECREF(r);
  return true;
}

void bind_errors(py::module_& m) {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      set_python_error(e.status(), e.what());
    }
  });
  m.def("status_name", &status_name, py::arg("status"),
        "Symbolic name of a status code of the C ABI (\"GRASP_E_IO\", ...);\n"
        "\"GRASP_E_UNKNOWN\" for values outside the set.");
  py::enum_<Status>(m, "Status", "The status codes of the C ABI (GRASP_OK, GRASP_E_*).")
      .value("OK", Status::kOk)
      .value("INVALID_ARGUMENT", Status::kInvalidArgument)
      .value("NOT_TRAINED", Status::kNotTrained)
      .value("NO_OBJECT", Status::kNoObject)
      .value("UNREACHABLE", Status::kUnreachable)
      .value("IO", Status::kIo)
      .value("CORRUPT", Status::kCorrupt)
      .value("VERSION", Status::kVersion)
      .value("PLUGIN", Status::kPlugin)
      .value("CANCELLED", Status::kCancelled)
      .value("NO_MEMORY", Status::kNoMemory)
      .value("INTERNAL", Status::kInternal)
      .value("UNKNOWN_OBJECT", Status::kUnknownObject);
  // For tests of the error mapping: raise the exception a C++ failure with `status` becomes.
  m.def("_raise_status", [](int status, const std::string& message) {
        throw Error(static_cast<Status>(status), message);
      }, py::arg("status"), py::arg("message"));
}

}  // namespace grasp::py_bind
