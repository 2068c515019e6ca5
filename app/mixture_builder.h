// What `strider mix` does, as functions the tests call: two trained policies
// into one mixture policy (common/mixture_policy.h), and its gate fitted to
// where the terrain holds the obstacle the second expert is for.
//
// The gate is fitted by imitation with aggregated data (DAgger): round 0
// rolls the mixture out with the terrain's own answer as its gate (the
// "oracle": expert B within [hull - behind, hull + ahead] of an obstacle of
// the chosen kind, expert A elsewhere), records every state's policy input
// with that label, and fits the gate; each later round rolls out with the
// fitted gate acting, labels the states it visits the same way, adds them,
// and fits again. The terrain is known in training only; the gate sees the
// policy's input alone, and the result is an ordinary ES checkpoint that
// `evaluate`, `render`, `inspect` and `train --init-from` take.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "base/status.h"
#include "common/gate_fit.h"
#include "env/course.h"
#include "worker/checkpoint_policy.h"

namespace strider::app {

// Experts A and B (ES or A3C checkpoints; MLP or LSTM, the same history and
// hidden layers, and the same lstm_size where both are LSTMs) into one
// mixture: each MLP lifted to an LSTM that acts as it does (LstmFromMlp),
// B's normalisation carried inside (SetExpertBNormalization), A's
// normaliser and statistics the mixture's, the gate at its initialisation
// from `seed`. `config` is A's with policy = mixture and gate_hidden.
StatusOr<worker::CheckpointPolicy> MixExperts(const worker::CheckpointPolicy& a,
                                              const worker::CheckpointPolicy& b, int gate_hidden,
                                              uint64_t seed);

// Where the oracle gate picks expert B.
struct GateLabel {
  env::CourseFeature feature = env::CourseFeature::kStump;
  double behind = 1.0;  // metres behind the hull's origin
  double ahead = 3.0;   // metres ahead of it
  // Not where an obstacle of this kind is within the same window too (say
  // pits, which expert A crosses and B falls into); kGrass = no exception.
  env::CourseFeature except = env::CourseFeature::kGrass;
};

// The oracle's answer for a hull at `hull_x` on a course with `obstacles`.
bool WantExpertB(const std::vector<env::CourseObstacle>& obstacles, const GateLabel& label,
                 double hull_x);

struct GateRollouts {
  std::vector<float> inputs;    // one policy input (n floats) per step, episode by episode
  std::vector<uint8_t> labels;  // the oracle's answer for each
  std::vector<double> returns;  // each episode's true return
  int finished = 0;
  int fallen = 0;
  double gate_agreement = 0;  // share of steps where the acting gate agreed with the oracle
};

// One noise-free episode per seed of `mixture` on its task (the true
// terrain), on `threads` threads, the gate acting (`oracle` false) or the
// oracle in its place (true); the data in seed order whatever the threads.
// `progress` (may be empty) gets the episodes done so far.
GateRollouts RollOutGate(const worker::CheckpointPolicy& mixture,
                         const std::vector<uint64_t>& seeds, bool oracle, const GateLabel& label,
                         int threads, const std::function<void(size_t done)>& progress);

// The gate's parameters of `mixture` (a copy) and back.
std::vector<float> GateParams(const worker::CheckpointPolicy& mixture);
void SetGateParams(const std::vector<float>& gate, worker::CheckpointPolicy* mixture);

// An ES checkpoint (generation 0, no optimiser state) of `policy`, for
// `train --init-from` and the other commands that read checkpoints.
Status WriteMixtureCheckpoint(const worker::CheckpointPolicy& policy, const std::string& path);

}  // namespace strider::app
