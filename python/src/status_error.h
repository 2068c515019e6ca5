// A strider Status as the Python exception of its kind, raised from a
// binding: FileNotFoundError for a file that is not there (kNotFound),
// OSError for a read or write that failed (kIoError), ValueError for
// everything else (a bad argument, a damaged file, a refused message).
#pragma once

#include <pybind11/pybind11.h>

#include "base/status.h"

namespace strider::python {

[[noreturn]] inline void ThrowStatus(const Status& s) {
  switch (s.code()) {
    case StatusCode::kNotFound:
      PyErr_SetString(PyExc_FileNotFoundError, s.message().c_str());
      throw pybind11::error_already_set();
    case StatusCode::kIoError:
      PyErr_SetString(PyExc_OSError, s.message().c_str());
      throw pybind11::error_already_set();
    default:
      throw pybind11::value_error(s.message());
  }
}

}  // namespace strider::python
