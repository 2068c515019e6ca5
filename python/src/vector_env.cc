// strider._strider.VectorEnv: num_envs walkers stepped together by C++
// threads with the GIL released, batched numpy arrays in and out (each
// thread writes its environments' rows straight into the returned arrays).
// Autoreset is Gymnasium's SAME_STEP mode: an environment whose episode ends
// in a step is reset (unseeded: its generator continues) inside that step;
// the step returns the new episode's first observation, and info holds the
// last one in info["final_obs"] and its episode return and length in
// info["final_info"] (object arrays, None elsewhere; masks "_final_obs" and
// "_final_info").
#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "env/scripted_policy.h"
#include "python/src/action_input.h"
#include "python/src/bindings.h"
#include "python/src/env_slot.h"
#include "python/src/step_pool.h"

namespace strider::python {
namespace {

using namespace pybind11::literals;

constexpr int kMaxEnvs = 65536;

class VectorEnv {
 public:
  VectorEnv(const EnvSpec& spec, int num_envs, int num_threads)
      : num_envs_(num_envs), pool_(num_threads) {
    slots_.reserve(num_envs);
    for (int i = 0; i < num_envs; ++i) slots_.emplace_back(spec);
    obs_size_ = slots_[0].obs_size();
    final_obs_.resize(static_cast<size_t>(num_envs) * obs_size_);
    ended_.resize(num_envs);
    final_return_.resize(num_envs);
    final_length_.resize(num_envs);
  }

  // `seeds`: one per environment, None to continue its generator.
  py::tuple Reset(const std::vector<std::optional<uint64_t>>& seeds) {
    if (static_cast<int>(seeds.size()) != num_envs_) {
      throw py::value_error("reset: " + std::to_string(seeds.size()) + " seeds for " +
                            std::to_string(num_envs_) + " environments");
    }
    py::array_t<float> obs({num_envs_, obs_size_});
    float* o = obs.mutable_data();
    {
      py::gil_scoped_release nogil;
      pool_.Run(num_envs_,
                [&](int i) { slots_[i].Reset(seeds[i], o + static_cast<size_t>(i) * obs_size_); });
    }
    started_ = true;
    return py::make_tuple(std::move(obs), py::dict());
  }

  py::tuple Step(py::handle actions) {
    if (!started_) throw ResetNeeded("step() before reset(): call reset() first");
    const ActionBatch batch(actions, num_envs_, false, "actions");
    py::array_t<float> obs({num_envs_, obs_size_});
    py::array_t<double> rewards(num_envs_);
    py::array_t<bool> terminated(num_envs_);
    py::array_t<bool> truncated(num_envs_);
    float* o = obs.mutable_data();
    double* rw = rewards.mutable_data();
    bool* te = terminated.mutable_data();
    bool* tr = truncated.mutable_data();
    int any_ended = 0;
    {
      py::gil_scoped_release nogil;
      pool_.Run(num_envs_, [&](int i) {
        EnvSlot& slot = slots_[i];
        float* row = o + static_cast<size_t>(i) * obs_size_;
        const SlotStep r = slot.Step(batch.row(i), row);
        rw[i] = r.reward;
        te[i] = r.terminated;
        tr[i] = r.truncated;
        ended_[i] = slot.over();
        if (slot.over()) {
          std::copy(row, row + obs_size_, final_obs_.begin() + static_cast<size_t>(i) * obs_size_);
          final_return_[i] = slot.episode_return();
          final_length_[i] = slot.episode_length();
          slot.Reset(std::nullopt, row);
        }
      });
      for (int i = 0; i < num_envs_; ++i) any_ended += ended_[i];
    }
    py::dict info;
    if (any_ended > 0) {
      py::module_ np = py::module_::import("numpy");
      py::array final_obs = np.attr("empty")(num_envs_, "dtype"_a = "object");
      py::array final_info = np.attr("empty")(num_envs_, "dtype"_a = "object");
      py::array_t<bool> mask(num_envs_);
      bool* m = mask.mutable_data();
      for (int i = 0; i < num_envs_; ++i) {
        m[i] = ended_[i] != 0;
        if (!m[i]) continue;
        py::array_t<float> last(obs_size_, final_obs_.data() + static_cast<size_t>(i) * obs_size_);
        py::dict episode;
        episode["r"] = final_return_[i];
        episode["l"] = final_length_[i];
        py::dict one;
        one["episode"] = episode;
        final_obs[py::int_(i)] = last;
        final_info[py::int_(i)] = one;
      }
      info["final_obs"] = final_obs;
      info["_final_obs"] = mask;
      info["final_info"] = final_info;
      info["_final_info"] = np.attr("array")(mask);
    }
    return py::make_tuple(std::move(obs), std::move(rewards), std::move(terminated),
                          std::move(truncated), info);
  }

  int num_envs() const { return num_envs_; }
  int num_threads() const { return pool_.num_threads(); }
  int obs_size() const { return obs_size_; }

 private:
  int num_envs_;
  int obs_size_ = 0;
  std::vector<EnvSlot> slots_;
  StepPool pool_;
  bool started_ = false;
  // Written by the threads of one step, read after it.
  std::vector<float> final_obs_;
  std::vector<char> ended_;
  std::vector<double> final_return_;
  std::vector<int> final_length_;
};

// The C++ single-thread loop the Python benchmark compares with: random
// actions (env::ScriptedPolicy, as `strider bench env`), episode after
// episode, resets included (as the vector environment's autoreset has them).
py::tuple CppStepsPerSecond(double seconds, bool hardcore) {
  long long steps = 0;
  double elapsed = 0;
  {
    py::gil_scoped_release nogil;
    env::BipedalWalker walker(env::WalkerOptions{.hardcore = hardcore});
    env::ScriptedPolicy policy(env::ScriptedPolicyKind::kRandom);
    const auto t0 = std::chrono::steady_clock::now();
    for (uint64_t seed = 0; elapsed < seconds; ++seed) {
      env::Observation obs = walker.Reset(seed);
      policy.Reset(seed);
      for (;;) {
        const env::StepResult r = *walker.Step(policy.Act(obs));
        ++steps;
        obs = r.obs;
        if (r.terminated || r.truncated) break;
      }
      elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
  }
  return py::make_tuple(steps, elapsed);
}

}  // namespace

void BindVectorEnv(py::module_& m) {
  py::class_<VectorEnv>(m, "VectorEnv", "num_envs walkers (strider.VectorEnv wraps it).")
      .def(py::init([](int num_envs, int num_threads, bool hardcore, int history,
                       int max_episode_steps, double difficulty, const std::string& obstacles) {
             if (num_envs < 1 || num_envs > kMaxEnvs) {
               throw py::value_error("num_envs " + std::to_string(num_envs) + ": must be in [1, " +
                                     std::to_string(kMaxEnvs) + "]");
             }
             if (num_threads < 1 || num_threads > 1024) {
               throw py::value_error("num_threads " + std::to_string(num_threads) +
                                     ": must be in [1, 1024] (about one per core)");
             }
             const EnvSpec spec =
                 MakeEnvSpec(hardcore, history, max_episode_steps, difficulty, obstacles);
             return std::make_unique<VectorEnv>(spec, num_envs, std::min(num_threads, num_envs));
           }),
           py::arg("num_envs"), py::arg("num_threads"), py::arg("hardcore") = false,
           py::arg("history") = 1, py::arg("max_episode_steps") = 0, py::arg("difficulty") = 1.0,
           py::arg("obstacles") = "all")
      .def("reset", &VectorEnv::Reset, py::arg("seeds"))
      .def("step", &VectorEnv::Step, py::arg("actions"))
      .def_property_readonly("num_envs", &VectorEnv::num_envs)
      .def_property_readonly("num_threads", &VectorEnv::num_threads)
      .def_property_readonly("obs_size", &VectorEnv::obs_size);
  m.def("cpp_steps_per_second", &CppStepsPerSecond, py::arg("seconds"), py::arg("hardcore") = false,
        "Steps and seconds of the C++ single-thread loop (random actions, resets included), "
        "for the benchmark.");
}

}  // namespace strider::python
