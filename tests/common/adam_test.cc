#include "common/adam.h"
#include "tests/support/status_matchers.h"

#include <cmath>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

namespace strider::common {
namespace {

// Gradient of f(x) = sum_i c_i (x_i - t_i)^2.
std::vector<double> QuadraticGradient(const std::vector<float>& x) {
  std::vector<double> g(x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    const double c = 1.0 + static_cast<double>(i);
    const double t = 0.5 * static_cast<double>(i) - 1.0;
    g[i] = 2.0 * c * (static_cast<double>(x[i]) - t);
  }
  return g;
}

TEST(Adam, MinimisesAQuadratic) {
  Adam adam(5, AdamOptions{.step_size = 0.05});
  std::vector<float> x(5, 3.0f);
  for (int k = 0; k < 2000; ++k) adam.Step(QuadraticGradient(x), x);
  for (size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(x[i], 0.5 * static_cast<double>(i) - 1.0, 1e-2);
  EXPECT_EQ(adam.t(), 2000);
}

TEST(Adam, FirstStepMovesByStepSizeAgainstTheGradient) {
  // t = 1: mhat = g, vhat = g^2, so the step is -step_size * sign(g) (up to eps).
  Adam adam(2, AdamOptions{});
  std::vector<float> x = {1.0f, 1.0f};
  adam.Step({4.0, -0.25}, x);
  EXPECT_NEAR(x[0], 1.0 - 0.01, 1e-6);
  EXPECT_NEAR(x[1], 1.0 + 0.01, 1e-6);
}

TEST(Adam, RestoreContinuesBitForBit) {
  Adam a(5, AdamOptions{});
  std::vector<float> xa(5, 2.0f);
  for (int k = 0; k < 300; ++k) a.Step(QuadraticGradient(xa), xa);

  Adam b(5, AdamOptions{});
  ASSERT_OK(b.Restore(a.t(), a.m(), a.v()));
  EXPECT_EQ(b.t(), a.t());
  EXPECT_EQ(b.m(), a.m());
  EXPECT_EQ(b.v(), a.v());
  std::vector<float> xb = xa;
  for (int k = 0; k < 300; ++k) {
    a.Step(QuadraticGradient(xa), xa);
    b.Step(QuadraticGradient(xb), xb);
  }
  EXPECT_EQ(0, std::memcmp(xa.data(), xb.data(), xa.size() * sizeof(float)));
  EXPECT_EQ(a.m(), b.m());
  EXPECT_EQ(a.v(), b.v());
}

TEST(Adam, RestoreAfterTheProductsUnderflowIsQuick) {
  Adam a(1, AdamOptions{});
  ASSERT_OK(a.Restore(Adam::kMaxSteps, {0.1}, {0.01}));
  std::vector<float> x = {0.0f};
  a.Step({1.0}, x);
  EXPECT_TRUE(std::isfinite(x[0]));
}

TEST(Adam, RestoreRejectsBadState) {
  Adam a(2, AdamOptions{});
  EXPECT_FALSE(a.Restore(-1, {0, 0}, {0, 0}).ok());
  EXPECT_FALSE(a.Restore(Adam::kMaxSteps + 1, {0, 0}, {0, 0}).ok());
  EXPECT_FALSE(a.Restore(3, {0}, {0, 0}).ok());
  EXPECT_FALSE(a.Restore(3, {0, 0}, {0, -1}).ok());
  EXPECT_FALSE(a.Restore(3, {0, NAN}, {0, 0}).ok());
  EXPECT_EQ(a.t(), 0);  // unchanged
  const Status s = a.Restore(3, {0}, {0, 0});
  EXPECT_NE(s.message().find("2 parameters"), std::string::npos) << s.message();
}

// Found by fuzz/checkpoint_fuzz.cc: a first moment of 8e283 with v = 0 made
// the next step infinite. Moments Step made always pass.
TEST(Adam, RestoreRejectsAFirstMomentItsSecondCannotExplain) {
  Adam a(1, AdamOptions{});
  const Status s = a.Restore(3, {8e283}, {0});
  EXPECT_NE(s.message().find("larger than its second moment allows"), std::string::npos)
      << s.message();
  EXPECT_FALSE(a.Restore(3, {1.0}, {0.001}).ok());
  Adam b(1, AdamOptions{});
  std::vector<float> x = {0.0f};
  for (double g : {1e-3, -5.0, 1e6, 0.0, 0.0, 3.0}) {
    b.Step({g}, x);
    EXPECT_TRUE(a.Restore(b.t(), b.m(), b.v()).ok()) << b.m()[0] << " " << b.v()[0];
  }
}

}  // namespace
}  // namespace strider::common
