// Actions from Python, checked before anything is stepped: a numpy array (or
// a list) of float32 or float64, of the expected shape, every entry finite.
// A bad action raises ValueError (shape, NaN, infinity) or TypeError (dtype)
// naming what was wrong and what to pass, and changes no environment.
#pragma once

#include <cstddef>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "env/observation.h"

namespace strider::python {

namespace py = pybind11;

// A batch of actions, rows x 4, read in place (any strides, no copy) from a
// float32 or float64 array that the caller keeps alive. Readable without the
// GIL.
class ActionBatch {
 public:
  // `rows` actions of 4 entries: shape (rows, 4), or (4,) when `rows` is 1
  // and `allow_flat`. `what` names the argument in errors ("action").
  ActionBatch(py::handle object, py::ssize_t rows, bool allow_flat, const char* what);

  py::ssize_t rows() const { return rows_; }
  env::Action row(py::ssize_t i) const {
    env::Action a;
    for (int j = 0; j < env::kActionSize; ++j) a[j] = at(i, j);
    return a;
  }

 private:
  double at(py::ssize_t i, int j) const {
    const char* p = base_ + i * row_stride_ + j * col_stride_;
    return is_double_ ? *reinterpret_cast<const double*>(p)
                      : static_cast<double>(*reinterpret_cast<const float*>(p));
  }

  py::array array_;  // keeps the data alive
  const char* base_ = nullptr;
  py::ssize_t rows_ = 0;
  py::ssize_t row_stride_ = 0;
  py::ssize_t col_stride_ = 0;
  bool is_double_ = true;
};

}  // namespace strider::python
