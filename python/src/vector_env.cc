// strider._strider.VectorEnv: num_envs walkers stepped together by C++
// threads with the GIL released, batched numpy arrays in and out (each
// thread writes its environments' rows straight into the returned arrays).
// Autoreset follows Gymnasium's three modes (gymnasium.vector.AutoresetMode):
// - NextStep: the step after the one that ended an episode resets that
//   environment (unseeded: its generator continues) and ignores its action;
//   the row is the new episode's first observation, reward 0, flags false.
// - SameStep: the step that ends an episode also resets it; the row is the
//   new episode's first observation, the reward and flags the ended one's,
//   and info holds its last observation: info["final_obs"] (an object array,
//   None elsewhere), info["final_info"] ({}: the walker's info is empty) and
//   the masks "_final_obs" and "_final_info".
// - Disabled: never; stepping an environment whose episode ended raises
//   ResetNeeded until reset(mask) restarts it.
// reset(seeds, mask) restarts the masked environments (all without a mask)
// and returns every row: the others keep their last observation.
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
#include "python/src/frame_renderer.h"
#include "python/src/step_pool.h"

namespace strider::python {
namespace {

using namespace pybind11::literals;

constexpr int kMaxEnvs = 65536;

enum class Autoreset { kNextStep, kSameStep, kDisabled };

// Gymnasium's AutoresetMode values.
Autoreset ParseAutoreset(const std::string& mode) {
  if (mode == "NextStep") return Autoreset::kNextStep;
  if (mode == "SameStep") return Autoreset::kSameStep;
  if (mode == "Disabled") return Autoreset::kDisabled;
  throw py::value_error("autoreset_mode '" + mode +
                        "': must be one of NextStep, SameStep, Disabled "
                        "(gymnasium.vector.AutoresetMode)");
}

// The rows a reset restarts: all of them, or those of a bool mask.
std::vector<char> ResetRows(const std::optional<py::array_t<bool>>& mask, int num_envs) {
  std::vector<char> rows(num_envs, 1);
  if (!mask) return rows;
  if (mask->ndim() != 1 || mask->shape(0) != num_envs) {
    throw py::value_error("reset_mask must be a bool array of shape (" + std::to_string(num_envs) +
                          ",)");
  }
  for (int i = 0; i < num_envs; ++i) rows[i] = mask->at(i);
  return rows;
}

class VectorEnv {
 public:
  VectorEnv(const EnvSpec& spec, int num_envs, int num_threads, Autoreset mode)
      : num_envs_(num_envs), mode_(mode), pool_(num_threads) {
    slots_.reserve(num_envs);
    for (int i = 0; i < num_envs; ++i) slots_.emplace_back(spec);
    obs_size_ = slots_[0].obs_size();
    last_obs_.resize(Offset(num_envs));
    final_obs_.resize(Offset(num_envs));
    ended_.resize(num_envs);
  }

  // `seeds`: one per environment, None to continue its generator; `mask`:
  // the environments to restart (None: all).
  py::tuple Reset(const std::vector<std::optional<uint64_t>>& seeds,
                  const std::optional<py::array_t<bool>>& mask) {
    if (static_cast<int>(seeds.size()) != num_envs_) {
      throw py::value_error("reset: " + std::to_string(seeds.size()) + " seeds for " +
                            std::to_string(num_envs_) + " environments");
    }
    const std::vector<char> rows = ResetRows(mask, num_envs_);
    if (!started_ && std::count(rows.begin(), rows.end(), 0) > 0) {
      throw ResetNeeded(
          "reset(options={'reset_mask': ...}) before the first full reset(): "
          "call reset() without a mask first");
    }
    {
      py::gil_scoped_release nogil;
      pool_.Run(num_envs_, [&](int i) {
        if (rows[i]) slots_[i].Reset(seeds[i], last_obs_.data() + Offset(i));
      });
    }
    started_ = true;
    py::array_t<float> obs({num_envs_, obs_size_});
    std::copy(last_obs_.begin(), last_obs_.end(), obs.mutable_data());
    return py::make_tuple(std::move(obs), py::dict());
  }

  py::tuple Step(py::handle actions) {
    if (!started_) throw ResetNeeded("step() before reset(): call reset() first");
    const ActionBatch batch(actions, num_envs_, false, "actions");
    if (mode_ == Autoreset::kDisabled) CheckNoneEnded();
    py::array_t<float> obs({num_envs_, obs_size_});
    py::array_t<double> rewards(num_envs_);
    py::array_t<bool> terminated(num_envs_);
    py::array_t<bool> truncated(num_envs_);
    Rows out{obs.mutable_data(), rewards.mutable_data(), terminated.mutable_data(),
             truncated.mutable_data()};
    int any_ended = 0;
    {
      py::gil_scoped_release nogil;
      pool_.Run(num_envs_, [&](int i) { StepOne(i, batch, out); });
      for (int i = 0; i < num_envs_; ++i) any_ended += ended_[i];
    }
    py::dict info;
    if (any_ended > 0) AddFinalObs(info);
    return py::make_tuple(std::move(obs), std::move(rewards), std::move(terminated),
                          std::move(truncated), info);
  }

  // One frame per environment, in order (as Gymnasium's vector envs render).
  py::tuple Render(double scale) {
    py::tuple frames(num_envs_);
    for (int i = 0; i < num_envs_; ++i) frames[i] = frames_.Draw(slots_[i], scale);
    return frames;
  }

  int num_envs() const { return num_envs_; }
  int num_threads() const { return pool_.num_threads(); }
  int obs_size() const { return obs_size_; }
  bool started() const { return started_; }

 private:
  struct Rows {
    float* obs;
    double* rewards;
    bool* terminated;
    bool* truncated;
  };

  size_t Offset(int i) const { return static_cast<size_t>(i) * obs_size_; }

  // DISABLED: an ended episode must be reset by the caller before a step.
  void CheckNoneEnded() const {
    for (int i = 0; i < num_envs_; ++i) {
      if (!slots_[i].over()) continue;
      throw ResetNeeded("step(): environment " + std::to_string(i) +
                        "'s episode ended at the last step and autoreset_mode is Disabled: "
                        "reset it first with reset(options={'reset_mask': terminated | "
                        "truncated}); nothing was stepped");
    }
  }

  // Environment i's step, by one of the pool's threads.
  void StepOne(int i, const ActionBatch& batch, const Rows& out) {
    EnvSlot& slot = slots_[i];
    float* row = out.obs + Offset(i);
    ended_[i] = 0;
    if (mode_ == Autoreset::kNextStep && slot.over()) {
      slot.Reset(std::nullopt, row);
      out.rewards[i] = 0.0;
      out.terminated[i] = out.truncated[i] = false;
    } else {
      const SlotStep r = slot.Step(batch.row(i), row);
      out.rewards[i] = r.reward;
      out.terminated[i] = r.terminated;
      out.truncated[i] = r.truncated;
      if (mode_ == Autoreset::kSameStep && slot.over()) {
        ended_[i] = 1;
        std::copy(row, row + obs_size_, final_obs_.begin() + Offset(i));
        slot.Reset(std::nullopt, row);
      }
    }
    std::copy(row, row + obs_size_, last_obs_.begin() + Offset(i));
  }

  // SAME_STEP's info, as Gymnasium's vector envs build it for the walker
  // (whose own info is empty).
  void AddFinalObs(py::dict& info) const {
    py::module_ np = py::module_::import("numpy");
    py::array final_obs = np.attr("full")(num_envs_, py::none(), "dtype"_a = "object");
    py::array_t<bool> mask(num_envs_);
    bool* m = mask.mutable_data();
    for (int i = 0; i < num_envs_; ++i) {
      m[i] = ended_[i] != 0;
      if (m[i]) final_obs[py::int_(i)] = py::array_t<float>(obs_size_, &final_obs_[Offset(i)]);
    }
    info["final_obs"] = final_obs;
    info["_final_obs"] = mask;
    info["final_info"] = py::dict();
    info["_final_info"] = np.attr("array")(mask);
  }

  int num_envs_;
  int obs_size_ = 0;
  Autoreset mode_;
  std::vector<EnvSlot> slots_;
  StepPool pool_;
  FrameRenderer frames_;
  bool started_ = false;
  std::vector<float> last_obs_;  // every row's last observation (for masked resets)
  // Written by the threads of one step, read after it.
  std::vector<float> final_obs_;
  std::vector<char> ended_;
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
                       int max_episode_steps, double difficulty, const std::string& obstacles,
                       const std::string& autoreset_mode) {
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
             const Autoreset mode = ParseAutoreset(autoreset_mode);
             return std::make_unique<VectorEnv>(spec, num_envs, std::min(num_threads, num_envs),
                                                mode);
           }),
           py::arg("num_envs"), py::arg("num_threads"), py::arg("hardcore") = false,
           py::arg("history") = 1, py::arg("max_episode_steps") = 0, py::arg("difficulty") = 1.0,
           py::arg("obstacles") = "all", py::arg("autoreset_mode") = "NextStep")
      .def("reset", &VectorEnv::Reset, py::arg("seeds"), py::arg("mask") = py::none())
      .def("step", &VectorEnv::Step, py::arg("actions"))
      .def("render", &VectorEnv::Render, py::arg("scale") = 1.0)
      .def_property_readonly("num_envs", &VectorEnv::num_envs)
      .def_property_readonly("num_threads", &VectorEnv::num_threads)
      .def_property_readonly("obs_size", &VectorEnv::obs_size)
      .def_property_readonly("started", &VectorEnv::started);
  m.def("cpp_steps_per_second", &CppStepsPerSecond, py::arg("seconds"), py::arg("hardcore") = false,
        "Steps and seconds of the C++ single-thread loop (random actions, resets included), "
        "for the benchmark.");
}

}  // namespace strider::python
