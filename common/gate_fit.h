// Fits a mixture's gate (common/mixture_policy.h) to labelled inputs by
// supervised learning: which expert should act in each state. The gate is a
// common::Mlp n -> h -> 1 with tanh on both layers and g = (1 + out) / 2; the
// loss is the binary cross-entropy of g against the labels, minimised with
// Adam over shuffled minibatches. Used by `strider mix`, where the labels
// say where the terrain holds the obstacle the second expert was trained on
// (privileged training-time knowledge; the gate itself sees only the
// policy's input).
//
// Determinism: double arithmetic in a fixed order and a shuffle from
// `seed`: the same data and options give the same parameters.
#pragma once

#include <cstdint>
#include <vector>

#include "common/mlp.h"

namespace strider::common {

struct GateFitOptions {
  int epochs = 10;
  int batch = 256;
  double step_size = 3e-3;
  uint64_t seed = 1;
};

struct GateFitResult {
  double loss = 0;      // mean cross-entropy over the data after the last epoch
  double accuracy = 0;  // share of samples with (g >= 0.5) == label
};

// `gate`: shape n -> h -> 1 (asserted). `inputs`: samples x n floats, row
// by row; `labels`: one 0/1 per sample. `params` (gate.num_params()) is the
// start and receives the fit. No samples: params unchanged, result zero.
GateFitResult FitGate(const Mlp& gate, const std::vector<float>& inputs,
                      const std::vector<uint8_t>& labels, const GateFitOptions& options,
                      std::vector<float>& params);

// The accuracy of `params` on samples, as above, computed with Mlp::Forward
// (the float network the policy runs).
double GateAccuracy(const Mlp& gate, const std::vector<float>& inputs,
                    const std::vector<uint8_t>& labels, const std::vector<float>& params);

}  // namespace strider::common
