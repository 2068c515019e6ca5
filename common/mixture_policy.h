// A gated mixture of two recurrent experts over one flat float parameter
// vector, for ES: two LstmPolicy networks of the same shape (A and B), each
// with its own state, and a small gate network that says, from the input,
// how much of B's action to take. Built by `strider mix` from two trained
// policies (say a walker that crosses pits and stairs and one that climbs
// stumps), its gate fitted to where each obstacle is; ES can then train the
// whole vector as any other policy.
//
// One step, input x (n floats, normalised by the run's normaliser, A's):
//   xB = clamp(x * scale + shift, -5, 5)    B's own normalisation of the raw
//                                           observation, elementwise
//   aA = A.Step(x)    aB = B.Step(xB)       both experts step every time, so
//                                           each one's memory stays current
//   g  = (1 + Gate(x)) / 2                  Gate: common::Mlp n -> gate_hidden -> 1,
//                                           tanh on every layer, so g in [0, 1]
//   action = aA + g * (aB - aA)
//
// Parameter layout (num_params() floats), offsets in floats:
//   0                 A: LstmPolicy's layout (expert_params() floats)
//   b_offset()        B: the same
//   scale_offset()    scale: n
//   shift_offset()    shift: n
//   gate_offset()     the gate: common::Mlp's layout
// State: [A's (h, c) | B's (h, c)], zero at an episode's start.
//
// Determinism: as LstmPolicy and Mlp (their Eigen GEMVs, DetTanh,
// -ffp-contract=off); the mixing is elementwise in float. Same inputs, same
// bits on any thread; tests/common/mixture_policy_test.cc pins them.
//
// Thread-safety: Step writes per-object scratch; one MixturePolicy per thread.
#pragma once

#include <cstdint>
#include <vector>

#include "common/lstm_policy.h"
#include "common/mlp.h"

namespace strider::common {

struct MixtureShape {
  LstmShape expert;      // both experts'
  int gate_hidden = 16;  // the gate's one hidden layer
};

class MixturePolicy {
 public:
  explicit MixturePolicy(MixtureShape shape);

  const MixtureShape& shape() const { return shape_; }
  int num_params() const { return num_params_; }
  int state_size() const { return 2 * expert_.state_size(); }
  int expert_params() const { return expert_.num_params(); }
  int b_offset() const { return expert_.num_params(); }
  int scale_offset() const { return 2 * expert_.num_params(); }
  int shift_offset() const { return scale_offset() + shape_.expert.input; }
  int gate_offset() const { return shift_offset() + shape_.expert.input; }
  const LstmPolicy& expert() const { return expert_; }
  const Mlp& gate() const { return gate_; }

  // One step; as LstmPolicy::Step, with state state_size() floats.
  // Allocates nothing. Not thread-safe per object.
  void Step(const float* params, const float* input, float* state, float* action) const;
  // The gate's g in [0, 1] for `input` (n floats); as Step computes it.
  float Gate(const float* params, const float* input) const;

  // Deterministic initialisation: A = expert InitParams(seed), B = expert
  // InitParams(SplitMix64(seed)), scale 1, shift 0, the gate Mlp::InitParams
  // of another key.
  std::vector<float> InitParams(uint64_t seed) const;

 private:
  MixtureShape shape_;
  LstmPolicy expert_;
  Mlp gate_;
  int num_params_ = 0;
  mutable std::vector<float> xb_;       // B's input
  mutable std::vector<float> actions_;  // aA then aB
};

// The gate's shape for a mixture shape: input n, one hidden layer, output 1.
MlpShape MixtureGateShape(const MixtureShape& shape);

// B's input transform for expert B normalised by (mean_b, std_b) inside a
// mixture whose input is normalised by (mean_a, std_a): scale = std_a /
// std_b, shift = (mean_a - mean_b) / std_b, so that x * scale + shift is B's
// normalisation of the raw observation wherever A's did not clip. Written
// into params at scale_offset() and shift_offset().
void SetExpertBNormalization(const MixturePolicy& mixture, const std::vector<float>& mean_a,
                             const std::vector<float>& std_a, const std::vector<float>& mean_b,
                             const std::vector<float>& std_b, float* params);

}  // namespace strider::common
