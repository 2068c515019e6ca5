// strider._strider.Policy and evaluate(): a trained checkpoint (ES MLP, ES
// LSTM or A3C's noise-free mean network, worker/checkpoint_policy.h) run by the
// project's one policy runner (common/policy_runner.h), never a second
// forward pass. A Policy keeps one runner per batch row: a row's episode
// starts (the runner's Reset: history and recurrent state restart) at its
// first call, after reset(), or where episode_start is true; later calls
// continue it (Act).
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "common/policy_network.h"
#include "common/policy_runner.h"
#include "python/src/bindings.h"
#include "python/src/status_error.h"
#include "worker/checkpoint_policy.h"

namespace strider::python {
namespace {

namespace py = pybind11;

class Policy {
 public:
  explicit Policy(const std::string& path) {
    auto loaded = worker::LoadCheckpointPolicy(path);
    if (!loaded.ok()) ThrowStatus(loaded.status());
    policy_ = std::move(*loaded);
  }

  // obs: (24,) or (B, 24), float32 or float64; returns float32 actions of
  // the same leading shape.
  py::array_t<float> Call(py::handle object, std::optional<py::array_t<bool>> episode_start) {
    if (!py::isinstance<py::array>(object)) {
      throw py::type_error("policy(obs): obs must be a numpy array of float32 or float64, not " +
                           py::str(py::type::of(object)).cast<std::string>());
    }
    const auto obs = py::reinterpret_borrow<py::array>(object);
    const char kind = obs.dtype().kind();
    const py::ssize_t item = obs.dtype().itemsize();
    if (kind != 'f' || (item != 4 && item != 8)) {
      throw py::type_error("policy(obs): obs has dtype " +
                           py::str(obs.dtype()).cast<std::string>() + ": pass float32 or float64");
    }
    const bool flat = obs.ndim() == 1;
    if (!((flat && obs.shape(0) == common::kPolicyObsSize) ||
          (obs.ndim() == 2 && obs.shape(1) == common::kPolicyObsSize))) {
      throw py::value_error(
          "policy(obs): obs must have shape (24,) or (batch, 24): the raw observations (the "
          "policy stacks its own history; make the environment with history=1)");
    }
    const py::ssize_t rows = flat ? 1 : obs.shape(0);
    if (episode_start && (episode_start->ndim() != 1 || episode_start->shape(0) != rows)) {
      throw py::value_error(
          "policy(obs, episode_start): episode_start must be a bool array of "
          "shape (" +
          std::to_string(rows) + ",), one flag per row of obs");
    }
    if (static_cast<py::ssize_t>(runners_.size()) != rows) {  // a new batch: every row starts
      runners_.clear();
      for (py::ssize_t i = 0; i < rows; ++i) runners_.emplace_back(policy_.config);
      started_.assign(rows, false);
    }
    py::array_t<float> actions(flat ? std::vector<py::ssize_t>{common::kPolicyActionSize}
                                    : std::vector<py::ssize_t>{rows, common::kPolicyActionSize});
    float* out = actions.mutable_data();
    const char* base = static_cast<const char*>(obs.data());
    const py::ssize_t rs = flat ? 0 : obs.strides(0), cs = obs.strides(flat ? 0 : 1);
    std::array<float, common::kPolicyObsSize> row{};
    for (py::ssize_t i = 0; i < rows; ++i) {
      for (int j = 0; j < common::kPolicyObsSize; ++j) {
        const char* p = base + i * rs + j * cs;
        row[j] = item == 8 ? static_cast<float>(*reinterpret_cast<const double*>(p))
                           : *reinterpret_cast<const float*>(p);
        if (!std::isfinite(row[j])) {
          throw py::value_error("policy(obs): obs[" + std::to_string(i) + ", " + std::to_string(j) +
                                "] is not finite");
        }
      }
      const bool start = !started_[i] || (episode_start && episode_start->at(i));
      const common::PolicyAction a =
          start ? runners_[i].Reset(policy_.params.data(), policy_.normalizer, row.data())
                : runners_[i].Act(row.data());
      started_[i] = true;
      std::copy(a.begin(), a.end(), out + i * common::kPolicyActionSize);
    }
    return actions;
  }

  void Reset() { started_.assign(started_.size(), false); }

  const worker::CheckpointPolicy& checkpoint() const { return policy_; }

 private:
  worker::CheckpointPolicy policy_;
  std::vector<common::PolicyRunner> runners_;
  std::vector<bool> started_;
};

// The true return of one noise-free episode per seed, as `strider evaluate`
// runs them (worker::RunPolicyOutcomes).
py::array_t<double> Evaluate(const std::string& path, const std::vector<uint64_t>& seeds,
                             int threads, std::optional<bool> hardcore) {
  auto policy = worker::LoadCheckpointPolicy(path);
  if (!policy.ok()) ThrowStatus(policy.status());
  if (hardcore) policy->config.hardcore = *hardcore;
  if (threads < 0) throw py::value_error("threads must be >= 0 (0 = one per core)");
  if (threads == 0) threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<double> returns;
  {
    py::gil_scoped_release nogil;
    returns = worker::RunPolicyEpisodes(*policy, seeds, threads, {});
  }
  return py::array_t<double>(returns.size(), returns.data());
}

}  // namespace

void BindPolicy(py::module_& m) {
  py::class_<Policy>(m, "Policy", "A trained checkpoint as a callable: batched obs -> actions.")
      .def(py::init<const std::string&>(), py::arg("path"))
      .def("__call__", &Policy::Call, py::arg("obs"), py::arg("episode_start") = py::none())
      .def("reset", &Policy::Reset, "Every row starts a new episode at its next call.")
      .def_property_readonly("algorithm", [](const Policy& p) { return p.checkpoint().algorithm; })
      .def_property_readonly("generation",
                             [](const Policy& p) { return p.checkpoint().generation; })
      .def_property_readonly("hardcore",
                             [](const Policy& p) { return p.checkpoint().config.hardcore; })
      .def_property_readonly(
          "kind",
          [](const Policy& p) { return common::PolicyKindName(p.checkpoint().config.policy); })
      .def_property_readonly("history",
                             [](const Policy& p) { return p.checkpoint().config.history; })
      .def_property_readonly("num_params",
                             [](const Policy& p) { return p.checkpoint().params.size(); })
      .def_property_readonly("description", [](const Policy& p) {
        return common::DescribePolicy(p.checkpoint().config);
      });
  m.def("evaluate", &Evaluate, py::arg("path"), py::arg("seeds"), py::arg("threads") = 0,
        py::arg("hardcore") = py::none(),
        "The true return of one noise-free episode per seed, as `strider evaluate` computes it.");
}

}  // namespace strider::python
