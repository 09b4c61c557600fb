// grasp._grasp: the C++ core for Python. One bind_<area> per file, called in dependency order
// (errors first, so every later binding can raise them).
#include <pybind11/pybind11.h>

#include "bindings.h"

PYBIND11_MODULE(_grasp, m) {
  namespace gb = grasp::py_bind;
  m.doc() = "Bindings of the grasp C++ core (use the `grasp` package, which re-exports them).";
  m.attr("__version__") = GRASP_VERSION_STRING;
  gb::bind_errors(m);
  gb::bind_frame(m);
  gb::bind_options(m);
  gb::bind_dataset(m);
  gb::bind_plugins(m);
  gb::bind_context(m);
#ifdef GRASP_PY_WITH_SIM
  gb::bind_sim(m);
#endif
}
