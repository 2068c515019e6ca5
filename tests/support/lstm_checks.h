// What the LSTM policy's tests check of both the plain LSTM
// (tests/common/lstm_policy_test.cc) and the convolutional one
// (tests/common/conv_stack_test.cc): the pinned forward bits (its initial
// parameters of seed 2024 and a 50-step sequence from a zero state, hashed;
// each test holds its own expected hashes), and a Step that allocates nothing.
#pragma once

#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "common/lstm_policy.h"
#include "tests/support/float_hash.h"
#include "tests/support/noise_vector.h"

namespace strider::testing {

struct ForwardHashes {
  uint64_t params, outputs, state;
};

// The hashes of lstm's initial parameters of seed 2024, of its 4 outputs at
// each of 50 steps from a zero state (of `state_size` floats; the input at
// step t RandomVector(500 + t, input, scale)), and of the final state.
inline ForwardHashes PinnedForward(const common::LstmPolicy& lstm, size_t input, size_t state_size,
                                   float scale) {
  const auto p = lstm.InitParams(2024);
  std::vector<float> state(state_size, 0.0f), out;
  for (uint64_t t = 0; t < 50; ++t) {
    const auto x = RandomVector(500 + t, input, scale);
    std::vector<float> y(4);
    lstm.Step(p.data(), x.data(), state.data(), y.data());
    out.insert(out.end(), y.begin(), y.end());
  }
  return {Fnv1a(p), Fnv1a(out), Fnv1a(state)};
}

// 1000 steps of lstm (after a first, which may set things up) allocate
// nothing: malloc_count() (the binary's tests/support/malloc_counter.h
// MallocCount) is the same after them. The state has `state_size` floats, the
// input `input`.
template <typename MallocCount>
void ExpectStepAllocatesNothing(const common::LstmPolicy& lstm, size_t input, size_t state_size,
                                MallocCount malloc_count) {
  const auto p = lstm.InitParams(1);
  const auto x = RandomVector(2, input, 1.0f);
  std::vector<float> state(state_size, 0.0f), y(4);
  lstm.Step(p.data(), x.data(), state.data(), y.data());
  const long before = malloc_count();
  for (int k = 0; k < 1000; ++k) lstm.Step(p.data(), x.data(), state.data(), y.data());
  EXPECT_EQ(malloc_count() - before, 0);
}

}  // namespace strider::testing
