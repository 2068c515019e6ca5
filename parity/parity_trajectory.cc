#include "parity/parity_trajectory.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace strider::parity {

void ExpectBodyState(CheckGroup& g, const env::BodyState& ours, const Field& golden) {
  if (!golden.ExpectSize(6)) return;
  const float v[6] = {ours.x, ours.y, ours.angle, ours.vx, ours.vy, ours.omega};
  for (size_t j = 0; j < 6; ++j) g.ExpectF32(v[j], golden[j]);
}

void ExpectJointStates(CheckGroup& g, const std::array<env::JointState, 4>& ours,
                       const Field& golden) {
  if (!golden.ExpectSize(4)) return;
  for (size_t j = 0; j < 4; ++j) {
    if (!golden[j].ExpectSize(2)) continue;
    g.ExpectF32(ours[j].angle, golden[j][0]);
    g.ExpectF32(ours[j].speed, golden[j][1]);
  }
}

void ExpectObservation(CheckGroup& g, const env::Observation& ours, const Field& golden) {
  if (!golden.ExpectSize(env::kObsSize)) return;
  for (size_t k = 0; k < ours.size(); ++k) g.ExpectF32(ours[k], golden[k]);
}

namespace {

// max |ours - golden| over the observation; 0 if the golden cannot be read.
double ObsDrift(const env::Observation& ours, const Field& golden) {
  if (!golden.ok() || golden.Size() != ours.size()) return 0;
  double d = 0;
  for (size_t k = 0; k < ours.size(); ++k) {
    const size_t errors = golden.error_count();
    const float want = golden[k].F32();
    if (golden.error_count() != errors) return 0;
    d = std::max(d, std::abs(static_cast<double>(ours[k]) - static_cast<double>(want)));
  }
  return d;
}

}  // namespace

void TrajectoryReplay::NoteMismatches(int t, int64_t before, const env::Observation& ours,
                                      const Field& obs) {
  if (m_.first_mismatch >= 0 || group_.mismatches() == before) return;
  m_.first_mismatch = t;
  m_.first_mismatch_obs_drift = ObsDrift(ours, obs);
}

void TrajectoryReplay::CompareReset(const Field& reset) {
  const int64_t before = group_.mismatches();
  const Field state = reset["state_after_reset"];
  if (state.ExpectSize(5)) {
    const auto ours = walker_.body_states();
    for (size_t k = 0; k < 5; ++k) ExpectBodyState(group_, ours[k], state[k]);
  }
  ExpectJointStates(group_, walker_.joint_states(), reset["joint_state_after_reset"]);
  group_.ExpectBool(walker_.hull_awake(), reset["awake_after_reset"]);
  group_.ExpectBool(walker_.game_over(), reset["game_over_after_reset"]);
  const Field contact = reset["ground_contact_after_reset"];
  if (contact.ExpectSize(2)) {
    group_.ExpectBool(walker_.shin_contact()[0], contact[0]);
    group_.ExpectBool(walker_.shin_contact()[1], contact[1]);
  }
  group_.Expect(walker_.prev_shaping().has_value(),
                reset.Where() + ": our reset left no prev_shaping");
  if (walker_.prev_shaping()) {
    group_.ExpectF64(*walker_.prev_shaping(), reset["prev_shaping_after_reset"]);
  }
  ExpectObservation(group_, reset_obs_, reset["obs"]);
  NoteMismatches(0, before, reset_obs_, reset["obs"]);
}

void TrajectoryReplay::Step(const env::Action& action, const Field& step) {
  ++m_.ref_steps;
  const size_t errors = step.error_count();
  const double recorded_reward = step["reward"].F64();
  if (step.error_count() == errors) m_.ref_return += recorded_reward;
  const int t = m_.ref_steps;
  if (ended_) {
    group_.Expect(false, step.Where() + ": our episode ended at step " +
                             std::to_string(m_.our_steps) + ", the recording goes on");
    if (m_.first_mismatch < 0) m_.first_mismatch = t;
    return;
  }
  const auto result = walker_.Step(action);
  if (!result.ok()) {  // a recorded action that is not finite
    group_.Expect(false, step.Where() + ": " + result.status().message());
    ended_ = true;
    if (m_.first_mismatch < 0) m_.first_mismatch = t;
    return;
  }
  ++m_.our_steps;
  m_.our_return += result->reward;
  ended_ = result->terminated || result->truncated;
  const int64_t before = group_.mismatches();
  ExpectObservation(group_, result->obs, step["obs"]);
  group_.ExpectF64(result->reward, step["reward"]);
  group_.ExpectBool(result->terminated, step["terminated"]);
  group_.ExpectBool(result->truncated, step["truncated"]);
  group_.ExpectBool(walker_.game_over(), step["game_over"]);
  ExpectBodyState(group_, walker_.body_states()[0], step["hull"]);
  ExpectJointStates(group_, walker_.joint_states(), step["joints"]);
  group_.ExpectBool(walker_.hull_awake(), step["awake"]);
  NoteMismatches(t, before, result->obs, step["obs"]);
}

}  // namespace strider::parity
