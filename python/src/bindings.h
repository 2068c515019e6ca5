// The pieces of the `_strider` extension module (module.cc puts them
// together), and the exception they share.
#pragma once

#include <stdexcept>

#include <pybind11/pybind11.h>

namespace strider::python {

// step() before reset(), or after the episode ended: strider.ResetNeeded, a
// RuntimeError.
class ResetNeeded : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void BindSingleEnv(pybind11::module_& m);
void BindVectorEnv(pybind11::module_& m);
void BindPolicy(pybind11::module_& m);

}  // namespace strider::python
