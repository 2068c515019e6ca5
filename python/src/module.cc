// The extension module strider._strider; the package strider (python/strider/)
// builds the Gymnasium-style API on it (docs/python.md).
#include <pybind11/pybind11.h>

#include "python/src/bindings.h"

PYBIND11_MODULE(_strider, m) {
  m.doc() = "strider's walker, vector environment and trained policies (C++).";
  pybind11::register_exception<strider::python::ResetNeeded>(m, "ResetNeeded", PyExc_RuntimeError);
  strider::python::BindSingleEnv(m);
  strider::python::BindVectorEnv(m);
  strider::python::BindPolicy(m);
}
