// One walker as the Python environments see it: the C++ BipedalWalker, its
// terrain generator (numpy's PCG64, readable and settable, so that the single
// env's np_random can be the same generator), the optional observation
// history (the last k observations stacked, oldest first, zero-padded after a
// reset: common::ObservationHistory on the raw observation), the running
// episode return and length, and whether the episode is over. The single and
// the vector environment are made of these. Not thread-safe: one thread at a
// time per slot.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "common/obs_history.h"
#include "env/walker.h"

namespace strider::python {

struct EnvSpec {
  bool hardcore = false;
  int history = 1;            // observations stacked, in [1, kMaxHistory]
  int max_episode_steps = 0;  // 0 = the registered 1600 / 2000
  env::TerrainOptions terrain{};
};

inline constexpr int kMaxHistory = 64;

// The spec from the Python constructors' keywords (`obstacles`: "all" or a
// list such as "stump,pit"); throws ValueError naming the bad field and the
// allowed values.
EnvSpec MakeEnvSpec(bool hardcore, int history, int max_episode_steps, double difficulty,
                    const std::string& obstacles);

struct SlotStep {
  double reward = 0;
  bool terminated = false;
  bool truncated = false;
};

class EnvSlot {
 public:
  explicit EnvSlot(const EnvSpec& spec);

  int obs_size() const { return history_.size(); }
  // Starts an episode (seeded, or continuing the generator of the last seeded
  // reset as the reference does) and writes its observation, obs_size() floats.
  void Reset(std::optional<uint64_t> seed, float* obs);
  // The terrain generator: the reference's np_random. Reset draws the next
  // terrain from it; set_rng_state makes the next unseeded Reset continue
  // from another generator's state.
  const env::Pcg64State& rng_state() const { return rng_.state(); }
  void set_rng_state(const env::Pcg64State& state);
  // One step of a finite action; requires an episode that is not over.
  SlotStep Step(const env::Action& action, float* obs);

  bool started() const { return started_; }
  bool over() const { return over_; }
  double episode_return() const { return return_; }
  int episode_length() const { return length_; }
  const env::BipedalWalker& walker() const { return walker_; }

 private:
  void Write(float* obs) const;

  env::BipedalWalker walker_;
  env::Generator rng_{0};  // a seed of 0 until the first seeded reset, as the walker's
  common::ObservationHistory history_;
  bool started_ = false;
  bool over_ = false;
  double return_ = 0;
  int length_ = 0;
};

}  // namespace strider::python
