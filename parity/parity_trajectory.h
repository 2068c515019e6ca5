// The trajectory from reset(seed): our environment, reset on the episode's
// seed, stepped with the recorded actions, every value compared bit for bit
// with the recording: the state right after reset, then at every step the
// observation (f32), reward (f64), terminated, truncated, game_over, the hull
// and joint state and the hull's awake flag. The reference runs Box2D 2.3, as
// strider does (env/box2d.cmake), so nothing here has a tolerance.
#pragma once

#include <array>

#include "env/walker.h"
#include "parity/golden_json.h"
#include "parity/parity_report.h"

namespace strider::parity {

// Bitwise comparisons of our state with a golden line's: a body's
// [x, y, angle, vx, vy, omega], the 4 joints' [angle, speed], an observation.
void ExpectBodyState(CheckGroup& g, const env::BodyState& ours, const Field& golden);
void ExpectJointStates(CheckGroup& g, const std::array<env::JointState, 4>& ours,
                       const Field& golden);
void ExpectObservation(CheckGroup& g, const env::Observation& ours, const Field& golden);

class TrajectoryReplay {
 public:
  // `walker` (borrowed) was just reset on the episode's seed and returned
  // `reset_obs`; the comparisons go to `group`.
  TrajectoryReplay(env::BipedalWalker& walker, const env::Observation& reset_obs, CheckGroup& group)
      : walker_(walker), reset_obs_(reset_obs), group_(group) {}

  // The reset line's state_after_reset, joint_state_after_reset,
  // awake_after_reset, game_over_after_reset, ground_contact_after_reset,
  // prev_shaping_after_reset and obs.
  void CompareReset(const Field& reset);
  // Steps our walker with `action` (the step line's, already read) and
  // compares the result with the line. Once our episode has ended, a further
  // recorded step is one mismatch.
  void Step(const env::Action& action, const Field& step);

  const TrajectoryMeasures& measures() const { return m_; }

 private:
  // Notes the first step (0 = reset) at which the group saw a mismatch.
  void NoteMismatches(int t, int64_t before, const env::Observation& ours, const Field& obs);

  env::BipedalWalker& walker_;
  env::Observation reset_obs_;
  CheckGroup& group_;
  TrajectoryMeasures m_;
  bool ended_ = false;
};

}  // namespace strider::parity
