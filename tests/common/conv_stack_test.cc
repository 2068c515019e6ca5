// The float convolutions (common/conv_stack.h) and the LSTM policy with them
// before its cell (common/lstm_policy.h): the source's lengths and sizes, the
// layout against a plain loop in double, alignment-independent and pinned
// bits, no allocation per step, the initialisation, and an MLP warm-started
// into a convolutional LSTM acting exactly as the MLP.
#include "common/conv_stack.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "common/lstm_policy.h"
#include "common/noise.h"
#include "tests/support/lstm_checks.h"
#include "tests/support/malloc_counter.h"
#include "tests/support/naive_mlp.h"
#include "tests/support/noise_vector.h"

namespace strider::common {
namespace {

using testing::RandomVector;

double Sig(double v) { return 1.0 / (1.0 + std::exp(-v)); }

// conv_stack.h written out plainly, in double: zero-padded input, then
// y[o][j] = lrelu(b[o] + sum W[o][c][k] x[c][j + k - K/2]).
std::vector<double> NaiveConv(const ConvShape& s, const float* p, std::vector<double> x) {
  for (int l = 0; l < s.layers(); ++l) {
    const int cin = s.channels_in(l), lin = s.length_in(l), cout = s.filters[l];
    const int kw = s.kernels[l], pad = kw / 2, lout = lin + 2 * pad - kw + 1;
    std::vector<double> y(static_cast<size_t>(cout * lout));
    for (int o = 0; o < cout; ++o) {
      for (int j = 0; j < lout; ++j) {
        double acc = p[cout * cin * kw + o];
        for (int c = 0; c < cin; ++c)
          for (int k = 0; k < kw; ++k) {
            const int src = j + k - pad;
            if (src >= 0 && src < lin)
              acc += static_cast<double>(p[(o * cin + c) * kw + k]) * x[c * lin + src];
          }
        y[o * lout + j] = acc > 0 ? acc : 0.1 * acc;
      }
    }
    p += s.layer_params(l);
    x = y;
  }
  return x;
}

// One step of lstm_policy.h with convolutions, in double: [h' | c' | action].
std::vector<double> NaiveConvLstmStep(const LstmShape& s, const std::vector<float>& p,
                                      const std::vector<float>& x,
                                      const std::vector<double>& state) {
  const std::vector<double> u = NaiveConv(s.conv, p.data(), {x.begin(), x.end()});
  const int f = static_cast<int>(u.size()), hs = s.cell, n = s.input;
  const size_t wx = static_cast<size_t>(s.conv.num_params());
  const size_t wh = wx + static_cast<size_t>(4 * hs * f), b = wh + static_cast<size_t>(4 * hs * hs);
  std::vector<double> out(static_cast<size_t>(2 * hs));
  std::vector<double> head_in(x.begin(), x.end());  // the head reads the raw input
  for (int k = 0; k < hs; ++k) {
    double z[4];
    for (int q = 0; q < 4; ++q) {
      const int r = q * hs + k;
      z[q] = p[b + r];
      for (int j = 0; j < f; ++j) z[q] += static_cast<double>(p[wx + r * f + j]) * u[j];
      for (int m = 0; m < hs; ++m) z[q] += static_cast<double>(p[wh + r * hs + m]) * state[m];
    }
    const double c = Sig(z[1]) * state[hs + k] + Sig(z[0]) * std::tanh(z[2]);
    out[hs + k] = c;
    out[k] = Sig(z[3]) * std::tanh(c);
  }
  for (int k = 0; k < hs; ++k) head_in.push_back(out[k]);
  std::vector<int> widths = {n + hs};
  widths.insert(widths.end(), s.head_hidden.begin(), s.head_hidden.end());
  widths.push_back(s.output);
  const std::vector<double> y =
      testing::NaiveMlp(p.data() + b + 4 * hs, widths, head_in, s.hidden_unit, s.output_unit);
  out.insert(out.end(), y.begin(), y.end());
  return out;
}

// dgriff777/a3c_continuous's A3C_CONV front end.
ConvShape SourceShape() {
  return ConvShape{
      .channels = 4, .length = 24, .filters = {32, 32, 64, 64}, .kernels = {3, 3, 2, 1}};
}

// A small convolutional LSTM with the source's units.
LstmShape SmallConvLstm() {
  return LstmShape{.input = 72,
                   .cell = 6,
                   .head_hidden = {5},
                   .output = 4,
                   .conv = {.channels = 3, .length = 24, .filters = {4, 3}, .kernels = {3, 2}},
                   .hidden_unit = Unit::kLeakyRelu,
                   .output_unit = Unit::kSoftsign};
}

TEST(ConvStack, TheSourcesStackMakes1600FeaturesFromFourFrames) {
  const ConvShape s = SourceShape();
  EXPECT_EQ(s.input_size(), 96);
  EXPECT_EQ(s.length_in(1), 24);  // kernel 3, padding 1
  EXPECT_EQ(s.length_in(2), 24);
  EXPECT_EQ(s.length_in(3), 25);  // kernel 2, padding 1
  EXPECT_EQ(s.length_in(4), 25);  // kernel 1, padding 0
  EXPECT_EQ(s.output_size(), 1600);
  EXPECT_EQ(s.num_params(),
            (32 * 4 * 3 + 32) + (32 * 32 * 3 + 32) + (64 * 32 * 2 + 64) + (64 * 64 * 1 + 64));
  EXPECT_EQ(ConvStack(s).num_params(), 11840);
}

TEST(ConvStack, ForwardMatchesNaiveLoop) {
  const std::vector<ConvShape> shapes = {
      SourceShape(), ConvShape{.channels = 1, .length = 24, .filters = {2}, .kernels = {5}},
      ConvShape{.channels = 2, .length = 7, .filters = {3, 1, 2}, .kernels = {4, 1, 2}}};
  uint64_t seed = 10;
  for (const ConvShape& s : shapes) {
    const ConvStack conv(s);
    const auto p = RandomVector(seed++, static_cast<size_t>(conv.num_params()), 0.3f);
    const auto x = RandomVector(seed++, static_cast<size_t>(s.input_size()), 2.0f);
    std::vector<float> y(static_cast<size_t>(conv.output_size()));
    conv.Forward(p.data(), x.data(), y.data());
    const std::vector<double> want = NaiveConv(s, p.data(), {x.begin(), x.end()});
    ASSERT_EQ(want.size(), y.size());
    double largest = 0;
    for (size_t k = 0; k < y.size(); ++k) {
      EXPECT_NEAR(y[k], want[k], 1e-5 * (1 + std::abs(want[k]))) << k;
      largest = std::max(largest, std::abs(want[k]));
    }
    EXPECT_GT(largest, 0.1);  // the outputs were not all near 0
  }
}

TEST(ConvStack, BitsDoNotDependOnTheDataAlignment) {
  const ConvStack conv(SourceShape());
  const size_t np = static_cast<size_t>(conv.num_params()), ni = 96, no = 1600;
  const auto p = RandomVector(3, np, 0.3f);
  const auto x = RandomVector(4, ni, 1.0f);
  std::vector<float> ref(no), y(no), pbuf(np + 8), xbuf(ni + 8);
  conv.Forward(p.data(), x.data(), ref.data());
  for (size_t shift = 1; shift < 8; ++shift) {
    std::memcpy(pbuf.data() + shift, p.data(), np * sizeof(float));
    std::memcpy(xbuf.data() + (8 - shift), x.data(), ni * sizeof(float));
    const ConvStack copy(SourceShape());
    copy.Forward(pbuf.data() + shift, xbuf.data() + (8 - shift), y.data());
    EXPECT_EQ(0, std::memcmp(y.data(), ref.data(), no * sizeof(float))) << shift;
  }
}

TEST(ConvStack, ScaleInitIsHesScaleWithZeroBiases) {
  const ConvShape s = SourceShape();
  const ConvStack conv(s);
  std::vector<float> p = RandomVector(5, static_cast<size_t>(conv.num_params()), 1.0f);
  const std::vector<float> raw = p;
  conv.ScaleInit(p.data());
  EXPECT_EQ(p[7], raw[7] * std::sqrt(2.0f / 12.0f));  // layer 0: fan-in 4 x 3
  EXPECT_EQ(p[32 * 12], 0.0f);                        // its first bias
  const int second = s.layer_params(0);
  EXPECT_EQ(p[second + 5], raw[second + 5] * std::sqrt(2.0f / 96.0f));  // 32 x 3
}

TEST(ConvLstmPolicy, OffsetsPutTheConvolutionsFirst) {
  // The source's network: 4 frames, its convolutions, an LSTM of 128.
  const LstmPolicy lstm(
      LstmShape{.input = 96, .cell = 128, .head_hidden = {64}, .output = 4, .conv = SourceShape()});
  EXPECT_EQ(lstm.cell_input(), 1600);
  EXPECT_EQ(lstm.conv_offset(), 0);
  EXPECT_EQ(lstm.wx_offset(), 11840);
  EXPECT_EQ(lstm.wh_offset(), 11840 + 4 * 128 * 1600);
  EXPECT_EQ(lstm.bias_offset(), lstm.wh_offset() + 4 * 128 * 128);
  EXPECT_EQ(lstm.head_offset(), lstm.bias_offset() + 4 * 128);
  EXPECT_EQ(lstm.head().shape().input, 96 + 128);  // [raw input ; h']
  EXPECT_EQ(lstm.num_params(), 11840 + 4 * 128 * (1600 + 128 + 1) + (224 * 64 + 64) + (64 * 4 + 4));
}

TEST(ConvLstmPolicy, StepIsTheConvolutionsThenTheCellAndTheHeadReadsTheRawInput) {
  const LstmShape s = SmallConvLstm();
  const LstmPolicy lstm(s);
  const auto p = RandomVector(7, static_cast<size_t>(lstm.num_params()), 0.3f);
  std::vector<float> state(12, 0.0f), y(4);
  std::vector<double> want_state(12, 0.0);
  for (uint64_t t = 0; t < 8; ++t) {
    const auto x = RandomVector(40 + t, 72, 1.5f);
    lstm.Step(p.data(), x.data(), state.data(), y.data());
    const std::vector<double> want = NaiveConvLstmStep(s, p, x, want_state);
    for (int k = 0; k < 12; ++k) EXPECT_NEAR(state[k], want[k], 1e-5) << t << " " << k;
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(y[k], want[12 + k], 1e-5) << t << " " << k;
    want_state.assign(want.begin(), want.begin() + 12);
  }
}

TEST(ConvLstmPolicy, BitsDoNotDependOnTheDataAlignment) {
  const LstmShape s = SmallConvLstm();
  const LstmPolicy lstm(s);
  const size_t np = static_cast<size_t>(lstm.num_params());
  const auto p = RandomVector(3, np, 0.3f);
  const auto x = RandomVector(4, 72, 1.0f);
  const std::vector<float> start = RandomVector(5, 12, 0.5f);
  std::vector<float> ref_state = start, ref(4), pbuf(np + 8), xbuf(72 + 8), sbuf(12 + 8), y(4);
  lstm.Step(p.data(), x.data(), ref_state.data(), ref.data());
  for (size_t shift = 1; shift < 8; ++shift) {
    std::memcpy(pbuf.data() + shift, p.data(), np * sizeof(float));
    std::memcpy(xbuf.data() + (8 - shift), x.data(), 72 * sizeof(float));
    std::memcpy(sbuf.data() + shift, start.data(), 12 * sizeof(float));
    const LstmPolicy copy(s);
    copy.Step(pbuf.data() + shift, xbuf.data() + (8 - shift), sbuf.data() + shift, y.data());
    EXPECT_EQ(0, std::memcmp(y.data(), ref.data(), 4 * sizeof(float))) << shift;
    EXPECT_EQ(0, std::memcmp(sbuf.data() + shift, ref_state.data(), 12 * sizeof(float))) << shift;
  }
}

TEST(ConvLstmPolicy, PinnedForwardBits) {
  // Pinned from this build, as lstm_policy_test pins the plain LSTM: a
  // 50-step sequence from a zero state with the initial parameters of seed
  // 2024 of the source's convolutions and units (a smaller cell and head).
  LstmShape s{.input = 96,
              .cell = 16,
              .head_hidden = {16},
              .output = 4,
              .conv = SourceShape(),
              .hidden_unit = Unit::kLeakyRelu,
              .output_unit = Unit::kSoftsign};
  const testing::ForwardHashes h =
      testing::PinnedForward(LstmPolicy(s), /*input=*/96, /*state_size=*/32, /*scale=*/3.0f);
  EXPECT_EQ(h.params, 0x242ca1aff9cafbc6ull);
  EXPECT_EQ(h.outputs, 0x8674135a56b5c418ull);
  EXPECT_EQ(h.state, 0x9b4c907c4e0f6086ull);
}

TEST(ConvLstmPolicy, StepAllocatesNothing) {
  testing::ExpectStepAllocatesNothing(LstmPolicy(SmallConvLstm()), /*input=*/72,
                                      /*state_size=*/12, testing::MallocCount);
}

TEST(ConvLstmPolicy, InitParamsScalesTheConvolutionsAndTheCellFromOneNoiseBlock) {
  const LstmShape s = SmallConvLstm();
  const LstmPolicy lstm(s);
  const auto a = lstm.InitParams(7);
  std::vector<float> raw(static_cast<size_t>(lstm.bias_offset()));
  NoiseSource(7).Fill(0, 0, raw.data(), raw.size());
  EXPECT_EQ(a[2], raw[2] * std::sqrt(2.0f / 9.0f));  // conv layer 0: fan-in 3 x 3
  EXPECT_EQ(a[4 * 9], 0.0f);                         // its first bias
  const int f = lstm.cell_input();
  EXPECT_EQ(f, 3 * 25);
  EXPECT_EQ(a[lstm.wx_offset() + 5], raw[lstm.wx_offset() + 5] * (1.0f / std::sqrt(75.0f)));
  EXPECT_EQ(a[lstm.wh_offset() + 3], raw[lstm.wh_offset() + 3] * (1.0f / std::sqrt(6.0f)));
  EXPECT_EQ(a[lstm.bias_offset() + 6], 1.0f);  // the forget gate opens
}

// The head reads the raw input: an MLP of the same input and units fits it
// whatever the convolutions and the cell compute.
TEST(ConvLstmPolicy, FromMlpActsAsTheMlpWhateverTheConvolutionsAndTheCellDo) {
  const LstmShape s = SmallConvLstm();
  const MlpShape ms{.input = 72,
                    .hidden = {5},
                    .output = 4,
                    .hidden_unit = Unit::kLeakyRelu,
                    .output_unit = Unit::kSoftsign};
  const Mlp mlp(ms);
  const LstmPolicy lstm(s);
  const auto mp = RandomVector(21, static_cast<size_t>(mlp.num_params()), 0.4f);
  const auto p = LstmFromMlp(lstm, lstm.InitParams(5), mlp, mp.data());
  ASSERT_EQ(static_cast<int>(p.size()), lstm.num_params());
  std::vector<float> state(12, 0.0f), y(4), want(4);
  for (uint64_t t = 0; t < 20; ++t) {
    const auto x = RandomVector(300 + t, 72, 2.0f);
    lstm.Step(p.data(), x.data(), state.data(), y.data());
    mlp.Forward(mp.data(), x.data(), want.data());
    EXPECT_EQ(0, std::memcmp(y.data(), want.data(), 4 * sizeof(float))) << t;
  }
  double hsum = 0;  // the cell did run on the convolutions' output
  for (int k = 0; k < 6; ++k) hsum += std::abs(state[k]);
  EXPECT_GT(hsum, 0.01);
  // Other units are another function: refused.
  const Mlp tanh_mlp(MlpShape{.input = 72, .hidden = {5}, .output = 4});
  EXPECT_TRUE(LstmFromMlp(lstm, lstm.InitParams(5), tanh_mlp, mp.data()).empty());
}

}  // namespace
}  // namespace strider::common
