// Mlp: parameter count, Forward against a naive loop (tanh, and leaky ReLU
// hidden layers with a softsign output), alignment-independent bits, no
// allocation per call, deterministic initialisation.
#include "common/mlp.h"

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "common/noise.h"
#include "tests/support/float_hash.h"
#include "tests/support/malloc_counter.h"
#include "tests/support/noise_vector.h"

namespace strider::common {
namespace {

// The layout and maths of mlp.h, written out plainly (double accumulation).
std::vector<float> NaiveForward(const MlpShape& shape, const std::vector<float>& p,
                                const std::vector<float>& input) {
  std::vector<int> widths = {shape.input};
  widths.insert(widths.end(), shape.hidden.begin(), shape.hidden.end());
  widths.push_back(shape.output);
  std::vector<float> x = input;
  size_t off = 0;
  for (size_t l = 0; l + 1 < widths.size(); ++l) {
    const int in = widths[l];
    const int out = widths[l + 1];
    std::vector<float> y(static_cast<size_t>(out));
    for (int o = 0; o < out; ++o) {
      double acc = p[off + static_cast<size_t>(out * in + o)];  // bias
      for (int i = 0; i < in; ++i) acc += static_cast<double>(p[off + o * in + i]) * x[i];
      y[o] = static_cast<float>(std::tanh(acc));
    }
    off += static_cast<size_t>(out * in + out);
    x = y;
  }
  return x;
}

using testing::RandomVector;

TEST(Mlp, NumParamsOfTheDefaultShape) {
  const Mlp mlp(MlpShape{});
  EXPECT_EQ(mlp.num_params(), 24 * 40 + 40 + 40 * 40 + 40 + 40 * 4 + 4);
  EXPECT_EQ(mlp.num_params(), 2804);
  EXPECT_EQ(Mlp(MlpShape{.input = 3, .hidden = {}, .output = 2}).num_params(), 8);
}

TEST(Mlp, ForwardMatchesNaiveLoop) {
  const std::vector<MlpShape> shapes = {MlpShape{},
                                        MlpShape{.input = 24, .hidden = {64, 64}, .output = 4},
                                        MlpShape{.input = 5, .hidden = {}, .output = 3},
                                        MlpShape{.input = 7, .hidden = {1}, .output = 1},
                                        MlpShape{.input = 13, .hidden = {9, 17, 3}, .output = 2}};
  for (const MlpShape& shape : shapes) {
    const Mlp mlp(shape);
    const auto p = RandomVector(11, static_cast<size_t>(mlp.num_params()), 0.3f);
    for (uint64_t k = 0; k < 20; ++k) {
      const auto x = RandomVector(100 + k, static_cast<size_t>(shape.input), 1.0f);
      std::vector<float> y(static_cast<size_t>(shape.output));
      mlp.Forward(p.data(), x.data(), y.data());
      const auto want = NaiveForward(shape, p, x);
      for (size_t o = 0; o < y.size(); ++o) {
        EXPECT_NEAR(y[o], want[o], 2e-6) << shape.input << " " << k << " " << o;
        EXPECT_GE(y[o], -1.0f);
        EXPECT_LE(y[o], 1.0f);
      }
    }
  }
}

// The other units: v > 0 ? v : 0.1 v on the hidden layers, v / (1 + |v|)
// on the output, written out plainly in double.
TEST(Mlp, LeakyReluHiddenLayersAndASoftsignOutputMatchNaiveLoop) {
  const MlpShape shape{.input = 13,
                       .hidden = {9, 17},
                       .output = 4,
                       .hidden_unit = Unit::kLeakyRelu,
                       .output_unit = Unit::kSoftsign};
  const Mlp mlp(shape);
  const auto p = RandomVector(12, static_cast<size_t>(mlp.num_params()), 0.5f);
  for (uint64_t k = 0; k < 20; ++k) {
    const auto x = RandomVector(200 + k, 13, 2.0f);
    std::vector<double> h(x.begin(), x.end());
    size_t off = 0;
    const int widths[] = {13, 9, 17, 4};
    for (int l = 0; l < 3; ++l) {
      const int in = widths[l], out = widths[l + 1];
      std::vector<double> next(static_cast<size_t>(out));
      for (int o = 0; o < out; ++o) {
        double acc = p[off + static_cast<size_t>(out * in + o)];
        for (int i = 0; i < in; ++i) acc += static_cast<double>(p[off + o * in + i]) * h[i];
        next[o] = l == 2 ? acc / (1 + std::abs(acc)) : (acc > 0 ? acc : 0.1 * acc);
      }
      off += static_cast<size_t>(out * in + out);
      h = next;
    }
    std::vector<float> y(4);
    mlp.Forward(p.data(), x.data(), y.data());
    for (size_t o = 0; o < 4; ++o) EXPECT_NEAR(y[o], h[o], 2e-6) << k << " " << o;
  }
}

TEST(Mlp, BitsDoNotDependOnTheDataAlignment) {
  for (const MlpShape& shape : {MlpShape{}, MlpShape{.input = 7, .hidden = {1}, .output = 1},
                                MlpShape{.input = 13, .hidden = {9, 17, 3}, .output = 2}}) {
    const Mlp mlp(shape);
    const size_t np = static_cast<size_t>(mlp.num_params());
    const size_t ni = static_cast<size_t>(shape.input);
    const auto p = RandomVector(3, np, 0.3f);
    const auto x = RandomVector(4, ni, 1.0f);
    std::vector<float> ref(static_cast<size_t>(shape.output));
    mlp.Forward(p.data(), x.data(), ref.data());
    std::vector<float> pbuf(np + 8);
    std::vector<float> xbuf(ni + 8);
    std::vector<float> y(ref.size());
    for (size_t shift = 1; shift < 8; ++shift) {
      std::memcpy(pbuf.data() + shift, p.data(), np * sizeof(float));
      std::memcpy(xbuf.data() + (8 - shift), x.data(), ni * sizeof(float));
      mlp.Forward(pbuf.data() + shift, xbuf.data() + (8 - shift), y.data());
      EXPECT_EQ(0, std::memcmp(y.data(), ref.data(), y.size() * sizeof(float))) << shift;
    }
  }
}

TEST(Mlp, PinnedForwardBits) {
  // Pinned from this build: guards the policy's bits across machines (and
  // warns when an Eigen upgrade changes its GEMV summation order).
  const Mlp mlp(MlpShape{});
  const auto p = mlp.InitParams(2024);
  std::vector<float> out;
  for (uint64_t k = 0; k < 50; ++k) {
    const auto x = RandomVector(500 + k, 24, 1.0f);
    std::vector<float> y(4);
    mlp.Forward(p.data(), x.data(), y.data());
    out.insert(out.end(), y.begin(), y.end());
  }
  EXPECT_EQ(testing::Fnv1a(p.data(), p.size()), 0x420e706682661261ull);
  EXPECT_EQ(testing::Fnv1a(out.data(), out.size()), 0xb1eb1ce315eac3bbull);
}

TEST(Mlp, ForwardAllocatesNothing) {
  const Mlp mlp(MlpShape{});
  const auto p = mlp.InitParams(1);
  const auto x = RandomVector(2, 24, 1.0f);
  std::vector<float> y(4);
  mlp.Forward(p.data(), x.data(), y.data());
  const long before = testing::MallocCount();
  for (int k = 0; k < 1000; ++k) mlp.Forward(p.data(), x.data(), y.data());
  EXPECT_EQ(testing::MallocCount() - before, 0);
}

TEST(Mlp, InitParamsIsDeterministicWithZeroBiasesAndScaledWeights) {
  const Mlp mlp(MlpShape{});
  const auto a = mlp.InitParams(7);
  const auto b = mlp.InitParams(7);
  const auto c = mlp.InitParams(8);
  ASSERT_EQ(a.size(), 2804u);
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(float)));
  EXPECT_NE(0, std::memcmp(a.data(), c.data(), a.size() * sizeof(float)));
  // Layer 0: 960 weights ~ N(0, 1/24), then 40 zero biases.
  std::vector<float> raw(a.size());
  NoiseSource(7).Fill(0, 0, raw.data(), raw.size());
  EXPECT_EQ(a[5], raw[5] * (1.0f / std::sqrt(24.0f)));
  EXPECT_EQ(a[1000 + 7], raw[1000 + 7] * (1.0f / std::sqrt(40.0f)));
  double sumsq = 0.0;
  for (size_t k = 0; k < 960; ++k) sumsq += static_cast<double>(a[k]) * a[k];
  EXPECT_NEAR(sumsq / 960.0, 1.0 / 24.0, 0.01);
  for (size_t k = 960; k < 1000; ++k) EXPECT_EQ(a[k], 0.0f);
  for (size_t k = 2600; k < 2640; ++k) EXPECT_EQ(a[k], 0.0f);
  for (size_t k = 2800; k < 2804; ++k) EXPECT_EQ(a[k], 0.0f);
}

}  // namespace
}  // namespace strider::common
