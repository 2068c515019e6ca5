// Open-loop replay of a recorded episode on our environment (measured, not
// exact: the reference runs Box2D 2.3, we run 2.4.1, SEMANTICS.md section 16).
#pragma once

#include <array>
#include <vector>

#include "env/scripted_policy.h"
#include "env/walker.h"
#include "parity/parity_report.h"

namespace strider::parity {

// One step line's values (zeros where the line could not be read).
struct RecordedStep {
  env::Action action{};
  env::Observation obs{};
  float hull_x = 0;
  double reward = 0;
  bool terminated = false;
  bool truncated = false;
};

// What the recording says, as plain values.
struct RecordedEpisode {
  std::array<env::BodyState, 5> state_after_reset{};
  env::Observation reset_obs{};
  std::vector<RecordedStep> steps;
  int steps_total = 0;      // steps.size()
  double ret = 0;           // the recorded rewards summed in step order
  bool terminated = false;  // the last step's flag
};

// Compares `walker`, just reset on the episode's seed (which returned
// `reset_obs`), with the recording,
// then steps it with the recorded actions until it terminates or truncates.
// Past the end of the recording it takes `continuation`'s actions on its own
// observations (`continuation` must have produced the recorded actions, so
// that zero and random carry on their streams and heuristic its state).
ReplayMeasures Replay(env::BipedalWalker& walker, const env::Observation& reset_obs,
                      const RecordedEpisode& recorded, env::ScriptedPolicy& continuation);

}  // namespace strider::parity
