// The Python environments' walker slot (env_slot.h): the keywords checked,
// the terrain drawn from the slot's own generator, the history and the
// episode's return and length kept.
#include "python/src/env_slot.h"

#include <algorithm>

#include <pybind11/pybind11.h>

#include "python/src/generator_state.h"
#include "python/src/status_error.h"

namespace strider::python {

EnvSpec MakeEnvSpec(bool hardcore, int history, int max_episode_steps, double difficulty,
                    const std::string& obstacles) {
  EnvSpec spec{.hardcore = hardcore,
               .history = history,
               .max_episode_steps = max_episode_steps,
               .terrain = {.difficulty = difficulty}};
  auto mask = env::ParseObstacleMask(obstacles);
  if (!mask.ok()) ThrowStatus(mask.status());
  spec.terrain.obstacles = *mask;
  if (spec.history < 1 || spec.history > kMaxHistory) {
    throw pybind11::value_error("history " + std::to_string(spec.history) +
                                ": the number of stacked observations must be in [1, " +
                                std::to_string(kMaxHistory) + "]");
  }
  if (spec.max_episode_steps < 0) {
    throw pybind11::value_error("max_episode_steps " + std::to_string(spec.max_episode_steps) +
                                ": must be >= 1, or 0 for the registered limit (1600 normal, "
                                "2000 hardcore)");
  }
  if (Status s = env::ValidateTerrainOptions(spec.terrain); !s.ok()) {
    ThrowStatus(s);
  }
  if (!spec.terrain.reference() && !spec.hardcore) {
    throw pybind11::value_error(
        "difficulty and obstacles change the hardcore course: make "
        "strider/BipedalWalkerHardcore-v3 (hardcore=True)");
  }
  return spec;
}

EnvSlot::EnvSlot(const EnvSpec& spec)
    // One b2World for the env's life, as Gymnasium's: the same bits as its
    // env through every reset, not only the first (env/walker.h).
    : walker_(env::WalkerOptions{.hardcore = spec.hardcore,
                                 .max_episode_steps = spec.max_episode_steps,
                                 .terrain = spec.terrain,
                                 .world = env::WorldLifetime::kReused}),
      history_(spec.history) {}

void EnvSlot::Write(float* obs) const {
  const auto& s = history_.stacked();
  std::copy(s.begin(), s.end(), obs);
}

void EnvSlot::set_rng_state(const env::Pcg64State& state) { rng_.bits().set_state(state); }

void EnvSlot::Reset(std::optional<uint64_t> seed, float* obs) {
  // What walker_.Reset(seed) and Reset() do, with the generator kept here:
  // reset(seed=s) is a new Generator(s), reset() continues it.
  if (seed) rng_ = env::Generator(*seed);
  const env::WalkerOptions& options = walker_.options();
  const env::Observation first =
      walker_.ResetWithTerrain(env::GenerateTerrain(rng_, options.hardcore, options.terrain));
  history_.Reset(first.data());
  started_ = true;
  over_ = false;
  return_ = 0;
  length_ = 0;
  Write(obs);
}

SlotStep EnvSlot::Step(const env::Action& action, float* obs) {
  // The caller checked the action (ActionBatch): Step cannot fail.
  const env::StepResult r = *walker_.Step(action);
  history_.Push(r.obs.data());
  return_ += r.reward;
  ++length_;
  over_ = r.terminated || r.truncated;
  Write(obs);
  return {r.reward, r.terminated, r.truncated};
}

}  // namespace strider::python
