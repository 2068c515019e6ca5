#include "parity/parity_replay.h"

#include <algorithm>
#include <cmath>

namespace strider::parity {
namespace {

double ObsDrift(const env::Observation& a, const env::Observation& b) {
  double d = 0;
  for (int k = 0; k < env::kObsSize; ++k) {
    d = std::max(d, std::abs(static_cast<double>(a[k]) - static_cast<double>(b[k])));
  }
  return d;
}

double StateDrift(const std::array<env::BodyState, 5>& a, const std::array<env::BodyState, 5>& b) {
  double d = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    const float va[6] = {a[k].x, a[k].y, a[k].angle, a[k].vx, a[k].vy, a[k].omega};
    const float vb[6] = {b[k].x, b[k].y, b[k].angle, b[k].vx, b[k].vy, b[k].omega};
    for (int j = 0; j < 6; ++j) {
      d = std::max(d, std::abs(static_cast<double>(va[j]) - static_cast<double>(vb[j])));
    }
  }
  return d;
}

}  // namespace

ReplayMeasures Replay(env::BipedalWalker& walker, const env::Observation& reset_obs,
                      const RecordedEpisode& recorded, env::ScriptedPolicy& continuation) {
  ReplayMeasures m;
  m.ref_steps = recorded.steps_total;
  m.ref_return = recorded.ret;
  m.ref_terminated = recorded.terminated;
  m.reset_state_drift = StateDrift(walker.body_states(), recorded.state_after_reset);
  m.reset_obs_drift = ObsDrift(reset_obs, recorded.reset_obs);

  const size_t n = recorded.steps.size();
  env::Observation obs = reset_obs;
  for (size_t t = 1;; ++t) {
    env::Action action{};
    if (t <= n) {
      action = recorded.steps[t - 1].action;
    } else {
      action = continuation.Act(obs);
      m.continued_past_recording = true;
    }
    const auto result = walker.Step(action);
    if (!result.ok()) break;  // cannot happen: recorded actions are finite
    obs = result->obs;
    ++m.our_steps;
    m.our_return += result->reward;
    if (t <= n) {
      const RecordedStep& r = recorded.steps[t - 1];
      const double drift = ObsDrift(obs, r.obs);
      const double hull_x =
          std::abs(static_cast<double>(walker.body_states()[0].x) - static_cast<double>(r.hull_x));
      m.common_steps = static_cast<int>(t);
      if (t == 1) m.step1_drift = drift;
      if (t <= 10) {
        m.steps1_10_drift = std::max(m.steps1_10_drift, drift);
        m.steps1_10_hull_x_drift = std::max(m.steps1_10_hull_x_drift, hull_x);
      }
      if (m.first_over_1e3 == 0 && drift > 1e-3) m.first_over_1e3 = static_cast<int>(t);
      if (m.first_over_1e1 == 0 && drift > 1e-1) m.first_over_1e1 = static_cast<int>(t);
    }
    if (result->terminated || result->truncated) {
      m.our_terminated = result->terminated;
      break;
    }
  }
  return m;
}

}  // namespace strider::parity
