// LstmPolicy (common/lstm_policy.h): the layout against a hand-written loop,
// the gate order, alignment-independent and pinned bits, no allocation per
// step, the initialisation, and the MLP embedding of a warm start.
#include "common/lstm_policy.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "common/es_seeds.h"
#include "common/noise.h"
#include "tests/support/lstm_checks.h"
#include "tests/support/malloc_counter.h"
#include "tests/support/naive_mlp.h"
#include "tests/support/noise_vector.h"

namespace strider::common {
namespace {

using testing::RandomVector;

double Sig(double v) { return 1.0 / (1.0 + std::exp(-v)); }

// The layout and maths of lstm_policy.h written out plainly, in double with
// libm: one step from `state` [h | c], returning [h' | c' | action].
std::vector<double> NaiveStep(const LstmShape& s, const std::vector<float>& p,
                              const std::vector<float>& x, const std::vector<float>& state) {
  const int n = s.input, hs = s.cell;
  const size_t wh = static_cast<size_t>(4 * hs * n), b = wh + static_cast<size_t>(4 * hs * hs);
  std::vector<double> z(static_cast<size_t>(4 * hs));
  for (int r = 0; r < 4 * hs; ++r) {
    double acc = p[b + r];
    for (int j = 0; j < n; ++j) acc += static_cast<double>(p[r * n + j]) * x[j];
    for (int k = 0; k < hs; ++k) acc += static_cast<double>(p[wh + r * hs + k]) * state[k];
    z[r] = acc;
  }
  std::vector<double> out(static_cast<size_t>(2 * hs));
  std::vector<float> head_in(x);
  for (int k = 0; k < hs; ++k) {
    const double i = Sig(z[k]), f = Sig(z[hs + k]), g = std::tanh(z[2 * hs + k]),
                 o = Sig(z[3 * hs + k]);
    const double c = f * state[hs + k] + i * g;
    out[hs + k] = c;
    out[k] = o * std::tanh(c);
    head_in.push_back(static_cast<float>(out[k]));
  }
  // The head: common::Mlp's layout (mlp.h), tanh on every layer.
  std::vector<int> widths = {n + hs};
  widths.insert(widths.end(), s.head_hidden.begin(), s.head_hidden.end());
  widths.push_back(s.output);
  const std::vector<double> y = testing::NaiveMlp(
      p.data() + b + 4 * hs, widths, {head_in.begin(), head_in.end()}, Unit::kTanh, Unit::kTanh);
  out.insert(out.end(), y.begin(), y.end());
  return out;
}

TEST(LstmPolicy, NumParamsAndOffsetsFollowTheLayout) {
  const LstmPolicy lstm(LstmShape{});  // n 24, H 32, head 56 -> 40 -> 40 -> 4
  EXPECT_EQ(lstm.wh_offset(), 4 * 32 * 24);
  EXPECT_EQ(lstm.bias_offset(), 4 * 32 * 24 + 4 * 32 * 32);
  EXPECT_EQ(lstm.head_offset(), 4 * 32 * 24 + 4 * 32 * 32 + 4 * 32);
  EXPECT_EQ(lstm.head().num_params(), 56 * 40 + 40 + 40 * 40 + 40 + 40 * 4 + 4);
  EXPECT_EQ(lstm.num_params(), 7296 + 4084);
  EXPECT_EQ(lstm.state_size(), 64);
}

TEST(LstmPolicy, StepMatchesNaiveLoop) {
  const std::vector<LstmShape> shapes = {
      LstmShape{}, LstmShape{.input = 48, .cell = 5, .head_hidden = {7}, .output = 4},
      LstmShape{.input = 3, .cell = 1, .head_hidden = {1}, .output = 2},
      LstmShape{.input = 13, .cell = 9, .head_hidden = {6, 3}, .output = 1}};
  for (const LstmShape& s : shapes) {
    const LstmPolicy lstm(s);
    // Random parameters (forget bias included) large enough to leave the
    // gates' linear range; the state is carried over 20 steps.
    const auto p = RandomVector(11, static_cast<size_t>(lstm.num_params()), 0.5f);
    std::vector<float> state(static_cast<size_t>(lstm.state_size()), 0.0f);
    std::vector<float> action(static_cast<size_t>(s.output));
    for (uint64_t t = 0; t < 20; ++t) {
      const auto x = RandomVector(100 + t, static_cast<size_t>(s.input), 1.0f);
      const auto want = NaiveStep(s, p, x, state);
      lstm.Step(p.data(), x.data(), state.data(), action.data());
      for (int k = 0; k < 2 * s.cell; ++k) {
        EXPECT_NEAR(state[k], want[k], 1e-6 * std::max(1.0, std::abs(want[k])))
            << s.input << " step " << t << " state " << k;
      }
      for (int o = 0; o < s.output; ++o) {
        EXPECT_NEAR(action[o], want[2 * s.cell + o], 2e-6) << s.input << " step " << t;
      }
      // Naive's state from here on is ours: the rounding does not accumulate.
    }
  }
}

// Biases only (every weight 0): the four blocks in the order [i | f | g | o].
TEST(LstmPolicy, GateBlocksAreInputForgetCellOutputInThatOrder) {
  const LstmShape s{.input = 2, .cell = 1, .head_hidden = {1}, .output = 1};
  const LstmPolicy lstm(s);
  std::vector<float> p(static_cast<size_t>(lstm.num_params()), 0.0f);
  float* b = p.data() + lstm.bias_offset();
  const float x[2] = {0.3f, -0.2f};
  float action[1];
  // i open, f shut, g = tanh(0.5), o open: c' = tanh(0.5), h' = tanh(c').
  b[0] = 30, b[1] = -30, b[2] = 0.5f, b[3] = 30;
  std::vector<float> state = {0.7f, 2.0f};
  lstm.Step(p.data(), x, state.data(), action);
  EXPECT_FLOAT_EQ(state[1], std::tanh(0.5f));
  EXPECT_FLOAT_EQ(state[0], std::tanh(std::tanh(0.5f)));
  // i shut, f open: the cell keeps c; o shut: h' = 0.
  b[0] = -30, b[1] = 30, b[2] = 0.5f, b[3] = -30;
  state = {0.7f, 2.0f};
  lstm.Step(p.data(), x, state.data(), action);
  EXPECT_FLOAT_EQ(state[1], 2.0f);
  EXPECT_NEAR(state[0], 0.0f, 1e-12);
  // Half-open gates: sig(0) = 0.5 exactly: c' = 0.5 c + 0.5 tanh(g), h' = 0.5 tanh(c').
  b[0] = 0, b[1] = 0, b[2] = -1.0f, b[3] = 0;
  state = {0.0f, 1.0f};
  lstm.Step(p.data(), x, state.data(), action);
  EXPECT_FLOAT_EQ(state[1], 0.5f + 0.5f * std::tanh(-1.0f));
  EXPECT_FLOAT_EQ(state[0], 0.5f * std::tanh(0.5f + 0.5f * std::tanh(-1.0f)));
}

// Wx reads x, Wh reads h (row r of block q is gate q of unit r - qH).
TEST(LstmPolicy, WxReadsTheInputAndWhTheHiddenState) {
  const LstmShape s{.input = 2, .cell = 2, .head_hidden = {1}, .output = 1};
  const LstmPolicy lstm(s);
  std::vector<float> p(static_cast<size_t>(lstm.num_params()), 0.0f);
  float* b = p.data() + lstm.bias_offset();
  for (int k = 0; k < 2; ++k) b[k] = 30, b[2 + k] = -30, b[6 + k] = 30;  // i, o open; f shut
  // g of unit 1 (row 2H + 1 = 5) = tanh(x[1] * 1 + h[0] * 2).
  p[lstm.wx_offset() + 5 * 2 + 1] = 1.0f;
  p[lstm.wh_offset() + 5 * 2 + 0] = 2.0f;
  const float x[2] = {9.0f, 0.25f};
  std::vector<float> state = {0.1f, -0.4f, 0.0f, 0.0f};
  float action[1];
  lstm.Step(p.data(), x, state.data(), action);
  EXPECT_NEAR(state[2], 0.0f, 1e-12);                      // unit 0: g = tanh(0)
  EXPECT_FLOAT_EQ(state[3], std::tanh(0.25f + 2 * 0.1f));  // unit 1
}

TEST(LstmPolicy, BitsDoNotDependOnTheDataAlignment) {
  const LstmShape s{.input = 48, .cell = 7, .head_hidden = {9, 5}, .output = 4};
  const LstmPolicy lstm(s);
  const size_t np = static_cast<size_t>(lstm.num_params());
  const size_t ni = static_cast<size_t>(s.input);
  const auto p = RandomVector(3, np, 0.3f);
  const auto x = RandomVector(4, ni, 1.0f);
  const std::vector<float> start = RandomVector(5, 14, 0.5f);
  std::vector<float> ref_state = start, ref(4);
  lstm.Step(p.data(), x.data(), ref_state.data(), ref.data());
  std::vector<float> pbuf(np + 8), xbuf(ni + 8), sbuf(14 + 8), y(4);
  for (size_t shift = 1; shift < 8; ++shift) {
    std::memcpy(pbuf.data() + shift, p.data(), np * sizeof(float));
    std::memcpy(xbuf.data() + (8 - shift), x.data(), ni * sizeof(float));
    std::memcpy(sbuf.data() + shift, start.data(), 14 * sizeof(float));
    const LstmPolicy copy(s);  // another object too
    copy.Step(pbuf.data() + shift, xbuf.data() + (8 - shift), sbuf.data() + shift, y.data());
    EXPECT_EQ(0, std::memcmp(y.data(), ref.data(), 4 * sizeof(float))) << shift;
    EXPECT_EQ(0, std::memcmp(sbuf.data() + shift, ref_state.data(), 14 * sizeof(float))) << shift;
  }
}

TEST(LstmPolicy, PinnedForwardBits) {
  // Pinned from this build, as mlp_test pins the MLP: a 50-step sequence from
  // a zero state with the initial parameters of seed 2024.
  const testing::ForwardHashes h = testing::PinnedForward(LstmPolicy(LstmShape{}), /*input=*/24,
                                                          /*state_size=*/64, /*scale=*/1.0f);
  EXPECT_EQ(h.params, 0x1418f5aa4985344cull);
  EXPECT_EQ(h.outputs, 0x4edbd4b41e0db23dull);
  EXPECT_EQ(h.state, 0xb19874f01b3850b1ull);
}

TEST(LstmPolicy, StepAllocatesNothing) {
  testing::ExpectStepAllocatesNothing(LstmPolicy(LstmShape{}), /*input=*/24, /*state_size=*/64,
                                      testing::MallocCount);
}

TEST(LstmPolicy, InitParamsScalesTheCellOpensTheForgetGateAndInitsTheHeadAsAnMlp) {
  const LstmShape s{.input = 48, .cell = 8, .head_hidden = {16}, .output = 4};
  const LstmPolicy lstm(s);
  const auto a = lstm.InitParams(7);
  EXPECT_EQ(a, lstm.InitParams(7));
  EXPECT_NE(a, lstm.InitParams(8));
  std::vector<float> raw(static_cast<size_t>(lstm.bias_offset()));
  NoiseSource(7).Fill(0, 0, raw.data(), raw.size());
  EXPECT_EQ(a[5], raw[5] * (1.0f / std::sqrt(48.0f)));
  EXPECT_EQ(a[lstm.wh_offset() + 3], raw[lstm.wh_offset() + 3] * (1.0f / std::sqrt(8.0f)));
  for (int k = 0; k < 32; ++k) {
    EXPECT_EQ(a[lstm.bias_offset() + k], (k >= 8 && k < 16) ? 1.0f : 0.0f) << k;
  }
  const auto head = Mlp(LstmHeadShape(s)).InitParams(SplitMix64(7));
  ASSERT_EQ(static_cast<int>(head.size()) + lstm.head_offset(), lstm.num_params());
  EXPECT_EQ(0, std::memcmp(a.data() + lstm.head_offset(), head.data(), head.size() * 4));
}

TEST(LstmPolicy, FromMlpActsAsTheMlpWhateverTheCellDoes) {
  for (int history : {1, 3}) {
    const MlpShape ms{.input = 24 * history, .hidden = {40, 40}, .output = 4};
    const Mlp mlp(ms);
    const LstmPolicy lstm(LstmShape{.input = ms.input, .cell = 16, .head_hidden = ms.hidden});
    const auto mp = RandomVector(21, static_cast<size_t>(mlp.num_params()), 0.4f);
    const auto p = LstmFromMlp(lstm, lstm.InitParams(5), mlp, mp.data());
    ASSERT_EQ(static_cast<int>(p.size()), lstm.num_params());
    std::vector<float> state(32, 0.0f), y(4), want(4);
    for (uint64_t t = 0; t < 30; ++t) {
      const auto x = RandomVector(300 + t, static_cast<size_t>(ms.input), 2.0f);
      lstm.Step(p.data(), x.data(), state.data(), y.data());
      mlp.Forward(mp.data(), x.data(), want.data());
      EXPECT_EQ(0, std::memcmp(y.data(), want.data(), 4 * sizeof(float))) << history << " " << t;
    }
    double hsum = 0;  // the cell did run: h' is not zero
    for (int k = 0; k < 16; ++k) hsum += std::abs(state[k]);
    EXPECT_GT(hsum, 0.01);
  }
  const Mlp other(MlpShape{.input = 24, .hidden = {40}, .output = 4});
  const LstmPolicy lstm(LstmShape{});
  EXPECT_TRUE(LstmFromMlp(lstm, lstm.InitParams(5), other,
                          std::vector<float>(static_cast<size_t>(other.num_params())).data())
                  .empty());
}

}  // namespace
}  // namespace strider::common
