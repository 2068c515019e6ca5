// The extension module strider._strider; the package strider (python/strider/)
// builds the Gymnasium-style API on it (docs/python.md).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>

#include "env/spaces.h"
#include "python/src/bindings.h"

namespace {

// The spaces' bounds and the registered ids, from env/spaces.h: Python
// copies none of them (python/strider/spaces.py, env.py).
void BindSpaces(pybind11::module_& m) {
  namespace py = pybind11;
  using namespace strider::env;
  auto floats = [](const auto& a) { return py::array_t<float>(a.size(), a.data()); };
  m.attr("OBS_LOW") = floats(kObsLow);
  m.attr("OBS_HIGH") = floats(kObsHigh);
  m.attr("ACT_LOW") = floats(kActionLow);
  m.attr("ACT_HIGH") = floats(kActionHigh);
  py::dict ids;  // "strider/<Gymnasium's id>" -> (hardcore, max_episode_steps)
  for (const RegisteredEnv& e : kRegisteredEnvs)
    ids[py::str("strider/" + std::string(e.id))] = py::make_tuple(e.hardcore, e.max_episode_steps);
  m.attr("ENV_IDS") = ids;
  m.attr("REWARD_THRESHOLD") = kRewardThreshold;
}

}  // namespace

PYBIND11_MODULE(_strider, m) {
  m.doc() = "strider's walker, vector environment and trained policies (C++).";
  pybind11::register_exception<strider::python::ResetNeeded>(m, "ResetNeeded", PyExc_RuntimeError);
  strider::python::BindSingleEnv(m);
  strider::python::BindVectorEnv(m);
  strider::python::BindPolicy(m);
  BindSpaces(m);
}
