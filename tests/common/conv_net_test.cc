// The double convolutions of the A3C actor (common/conv_net.h): the float
// stack's function on the same block, the hand-written backward pass against
// central finite differences layer by layer (padding, an even kernel, a
// 1-wide kernel, the leaky ReLU's both sides), and the initialisation.
#include "common/conv_net.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "common/conv_stack.h"
#include "common/noise.h"
#include "tests/support/finite_difference.h"
#include "tests/support/noise_vector.h"

namespace strider::common {
namespace {

constexpr int kOffset = 3;  // the block sits after other parameters

ConvShape Shape() {
  return ConvShape{.channels = 2, .length = 6, .filters = {3, 4, 2}, .kernels = {3, 2, 1}};
}

using testing::RandomVector;

Eigen::MatrixXd RandomMatrix(uint64_t seed, int rows, int cols, double scale) {
  const std::vector<float> v = RandomVector(seed, static_cast<size_t>(rows * cols), 1.0f);
  Eigen::MatrixXd m(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) m(r, c) = scale * v[static_cast<size_t>(r * cols + c)];
  return m;
}

TEST(ConvNet, ForwardIsTheFloatStack) {
  const ConvShape s = Shape();
  const ConvNet net(s, kOffset);
  const ConvStack stack(s);
  const std::vector<float> pf = RandomVector(1, static_cast<size_t>(kOffset + net.size()), 0.5f);
  const std::vector<double> p(pf.begin(), pf.end());
  const Eigen::MatrixXd x = RandomMatrix(2, 4, s.input_size(), 2.0);
  std::vector<Eigen::MatrixXd> acts;
  net.Forward(p, x, &acts);
  ASSERT_EQ(acts.size(), 4u);
  ASSERT_EQ(acts.back().cols(), net.output_size());
  EXPECT_EQ(net.output_size(), 2 * 7);  // lengths 6, 6, 7, 7
  for (int r = 0; r < 4; ++r) {
    std::vector<float> in(static_cast<size_t>(s.input_size())), out(14);
    for (int k = 0; k < s.input_size(); ++k)
      in[static_cast<size_t>(k)] = static_cast<float>(x(r, k));
    stack.Forward(pf.data() + kOffset, in.data(), out.data());
    for (int k = 0; k < 14; ++k) EXPECT_NEAR(acts.back()(r, k), out[static_cast<size_t>(k)], 1e-5);
  }
}

TEST(ConvNet, BackwardMatchesFiniteDifferencesForEveryLayer) {
  const ConvShape s = Shape();
  const ConvNet net(s, kOffset);
  const int n = kOffset + net.size();
  const std::vector<float> pf = RandomVector(3, static_cast<size_t>(n), 0.6f);
  std::vector<double> p(pf.begin(), pf.end());
  // Biases off zero, so that both sides of the leaky ReLU are used.
  for (int k = kOffset; k < n; ++k) p[static_cast<size_t>(k)] += 0.05;
  const Eigen::MatrixXd x = RandomMatrix(4, 5, s.input_size(), 1.5);
  const Eigen::MatrixXd weight = RandomMatrix(5, 5, net.output_size(), 1.0);
  // loss = sum(weight .* output).
  auto objective = [&](const std::vector<double>& q) {
    std::vector<Eigen::MatrixXd> acts;
    net.Forward(q, x, &acts);
    return (acts.back().array() * weight.array()).sum();
  };
  std::vector<Eigen::MatrixXd> acts;
  net.Forward(p, x, &acts);
  int negative = 0;
  for (size_t l = 1; l < acts.size(); ++l)
    negative += static_cast<int>((acts[l].array() < 0).count());
  EXPECT_GT(negative, 10);  // the leaky side is exercised
  std::vector<double> grad(static_cast<size_t>(n), 0.0);
  net.Backward(p, acts, weight, &grad);
  for (int k = 0; k < kOffset; ++k) EXPECT_EQ(grad[static_cast<size_t>(k)], 0.0);
  int off = kOffset;
  for (int l = 0; l < s.layers(); ++l) {
    const int weights = s.filters[l] * s.channels_in(l) * s.kernels[l];
    for (const auto& [name, begin, end] :
         {std::tuple{"W", off, off + weights},
          std::tuple{"b", off + weights, off + s.layer_params(l)}}) {
      const testing::BlockError e =
          testing::CompareWithFiniteDifferences(p, grad, begin, end, objective);
      EXPECT_LT(e.worst, 1e-6) << "layer " << l << " " << name << " (largest " << e.scale << ")";
      EXPECT_GT(e.scale, 1e-6) << "layer " << l << " " << name << " has no gradient to check";
    }
    off += s.layer_params(l);
  }
}

TEST(ConvNet, InitIsHesScaleWithZeroBiasesOneNoiseBlockPerLayer) {
  const ConvShape s = Shape();
  const ConvNet net(s, kOffset);
  std::vector<float> p(static_cast<size_t>(kOffset + net.size()), 9.0f);
  const NoiseSource noise(4);
  uint64_t block = 2;
  net.Init(noise, &block, p.data());
  EXPECT_EQ(block, 5u);
  EXPECT_EQ(p[0], 9.0f);  // outside the block
  std::vector<float> raw(18);
  noise.Fill(0, 2, raw.data(), raw.size());
  EXPECT_EQ(p[kOffset + 4], static_cast<float>(raw[4] * std::sqrt(2.0 / 6.0)));
  EXPECT_EQ(p[kOffset + 18], 0.0f);  // layer 0's first bias
}

}  // namespace
}  // namespace strider::common
