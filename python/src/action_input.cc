#include "python/src/action_input.h"

#include <cmath>
#include <string>

namespace strider::python {
namespace {

std::string ShapeText(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) {
    if (d > 0) s += ", ";
    s += std::to_string(a.shape(d));
  }
  return s + (a.ndim() == 1 ? ",)" : ")");
}

std::string Expected(py::ssize_t rows, bool allow_flat) {
  const std::string batch = "(" + std::to_string(rows) + ", 4)";
  return allow_flat && rows == 1 ? "(4,) or (1, 4)" : batch;
}

}  // namespace

ActionBatch::ActionBatch(py::handle object, py::ssize_t rows, bool allow_flat, const char* what)
    : rows_(rows) {
  if (object.is_none()) {
    throw py::type_error(std::string(what) + " is None: pass " +
                         (rows == 1 && allow_flat
                              ? "4 floats"
                              : "an array of shape (" + std::to_string(rows) + ", 4)"));
  }
  if (py::isinstance<py::array>(object)) {
    array_ = py::reinterpret_borrow<py::array>(object);
    const char kind = array_.dtype().kind();
    const py::ssize_t size = array_.dtype().itemsize();
    if (kind != 'f' || (size != 4 && size != 8)) {
      throw py::type_error(std::string(what) + " has dtype " +
                           py::str(array_.dtype()).cast<std::string>() +
                           ": pass float32 or float64 (for example action.astype(np.float32))");
    }
  } else {
    // A list or tuple: converted once to float64 (non-numbers raise TypeError).
    try {
      array_ = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(object);
    } catch (const py::error_already_set&) {
      array_ = py::array();
    }
    if (!array_) {
      throw py::type_error(std::string(what) + " must be a numpy array or a sequence of " +
                           "numbers, not " + py::str(py::type::of(object)).cast<std::string>());
    }
    if (array_.dtype().kind() != 'f') {
      throw py::type_error(std::string(what) + " holds non-numbers: pass float32 or float64");
    }
  }
  is_double_ = array_.dtype().itemsize() == 8;
  const bool flat = array_.ndim() == 1 && array_.shape(0) == env::kActionSize;
  const bool batch =
      array_.ndim() == 2 && array_.shape(0) == rows && array_.shape(1) == env::kActionSize;
  if (!(batch || (flat && allow_flat && rows == 1))) {
    throw py::value_error(std::string(what) + " has shape " + ShapeText(array_) + ": expected " +
                          Expected(rows, allow_flat) + " (4 torques in [-1, 1] per environment)");
  }
  base_ = static_cast<const char*>(array_.data());
  if (flat) {
    row_stride_ = 0;
    col_stride_ = array_.strides(0);
  } else {
    row_stride_ = array_.strides(0);
    col_stride_ = array_.strides(1);
  }
  for (py::ssize_t i = 0; i < rows_; ++i) {
    for (int j = 0; j < env::kActionSize; ++j) {
      const double v = at(i, j);
      if (!std::isfinite(v)) {
        const std::string where = rows_ == 1 && flat
                                      ? "[" + std::to_string(j) + "]"
                                      : "[" + std::to_string(i) + ", " + std::to_string(j) + "]";
        throw py::value_error(std::string(what) + where + " is " + std::to_string(v) +
                              ": every entry must be finite (torques in [-1, 1]; larger "
                              "values saturate); nothing was stepped");
      }
    }
  }
}

}  // namespace strider::python
