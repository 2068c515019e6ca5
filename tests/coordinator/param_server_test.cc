// The A3C parameter server's rules: versions, staleness bound and
// histogram, duplicates, invalid pushes, down-weighting, clipping.
#include "coordinator/param_server.h"

#include <cmath>

#include <gtest/gtest.h>

namespace strider::coordinator {
namespace {

Push Make(const std::string& w, uint64_t seq, uint64_t version, double g = 1.0, int n = 3) {
  return Push{w, seq, version, std::vector<double>(static_cast<size_t>(n), g)};
}

ParamServerOptions Opts(int max_staleness = 2) {
  ParamServerOptions o;
  o.max_staleness = max_staleness;
  o.max_grad_norm = 0;
  o.optimizer.step_size = 0.1;
  return o;
}

TEST(ParamServer, EachAppliedPushBumpsTheVersionAndMovesAgainstTheGradient) {
  ParamServer s({0, 0, 0}, Opts());
  EXPECT_EQ(s.Apply(Make("a", 1, 0)), PushOutcome::kApplied);
  EXPECT_EQ(s.version(), 1u);
  for (float p : s.params()) EXPECT_LT(p, 0.0f);
}

TEST(ParamServer, StalenessBeyondTheBoundIsDroppedAndCounted) {
  ParamServer s({0, 0, 0}, Opts(2));
  for (uint64_t k = 1; k <= 4; ++k)
    ASSERT_EQ(s.Apply(Make("fast", k, k - 1)), PushOutcome::kApplied);
  EXPECT_EQ(s.Apply(Make("slow", 1, 2)), PushOutcome::kApplied);       // staleness 2: allowed
  EXPECT_EQ(s.Apply(Make("slow", 2, 1)), PushOutcome::kDroppedStale);  // staleness 4
  EXPECT_EQ(s.version(), 5u);
  const auto& h = s.staleness_histogram();
  ASSERT_EQ(h.size(), 4u);  // 0, 1, 2, beyond
  EXPECT_EQ(h[0], 4u);
  EXPECT_EQ(h[2], 1u);
  EXPECT_EQ(h[3], 1u);
  EXPECT_EQ(s.count(PushOutcome::kDroppedStale), 1u);
}

TEST(ParamServer, RepeatedOrOlderSequenceNumbersAreDuplicates) {
  ParamServer s({0, 0, 0}, Opts());
  EXPECT_EQ(s.Apply(Make("a", 5, 0)), PushOutcome::kApplied);
  const auto before = s.params();
  EXPECT_EQ(s.Apply(Make("a", 5, 1)), PushOutcome::kDuplicate);
  EXPECT_EQ(s.Apply(Make("a", 3, 1)), PushOutcome::kDuplicate);
  EXPECT_EQ(s.params(), before);
  EXPECT_EQ(s.version(), 1u);
  EXPECT_EQ(s.Apply(Make("b", 5, 1)), PushOutcome::kApplied);  // per worker
  s.ForgetWorker("a");
  EXPECT_EQ(s.Apply(Make("a", 1, 2)), PushOutcome::kApplied);  // a new connection
}

TEST(ParamServer, WrongSizeNaNAndFutureVersionsAreInvalid) {
  ParamServer s({0, 0, 0}, Opts());
  EXPECT_EQ(s.Apply(Make("a", 1, 0, 1.0, 2)), PushOutcome::kInvalid);
  EXPECT_EQ(s.Apply(Make("a", 2, 0, NAN)), PushOutcome::kInvalid);
  EXPECT_EQ(s.Apply(Make("a", 3, 7)), PushOutcome::kInvalid);
  EXPECT_EQ(s.version(), 0u);
  EXPECT_EQ(s.count(PushOutcome::kInvalid), 3u);
  EXPECT_EQ(s.Apply(Make("a", 4, 0)), PushOutcome::kApplied);  // an invalid push uses no seq
}

TEST(ParamServer, InverseWeightingShrinksStaleSteps) {
  ParamServerOptions o = Opts(4);
  o.optimizer.rho = 0.99;
  o.optimizer.epsilon = 0;
  ParamServerOptions inv = o;
  inv.weighting = StaleWeighting::kInverse;
  ParamServer plain({0, 0, 0}, o), weighted({0, 0, 0}, inv);
  for (ParamServer* s : {&plain, &weighted}) {
    s->Apply(Make("x", 1, 0, 1.0));  // fresh
    s->Apply(Make("y", 1, 0, 1.0));  // staleness 1
  }
  // By hand: v1 = 0.01 g^2, step1 = 0.1 g / sqrt(v1); then g2 = g / 2 when weighted.
  auto expected = [](double g2) {
    const double v1 = 0.01, v2 = 0.99 * v1 + 0.01 * g2 * g2;
    return -(0.1 / std::sqrt(v1) + 0.1 * g2 / std::sqrt(v2));
  };
  EXPECT_NEAR(plain.params()[0], expected(1.0), 1e-5);
  EXPECT_NEAR(weighted.params()[0], expected(0.5), 1e-5);
  EXPECT_GT(weighted.params()[0], plain.params()[0]);  // a smaller step
}

TEST(ParamServer, ClipsEachPushToTheMaximumNorm) {
  ParamServerOptions o = Opts();
  o.max_grad_norm = 1.0;
  o.optimizer.rho = 0.5;
  // The second push's size shows through RMSProp's running average: clipped
  // to norm 1 it acts exactly like a push of norm 1.
  const double unit_entry = 1.0 / std::sqrt(3.0);
  ParamServer big({0, 0, 0}, o), unit({0, 0, 0}, o);
  for (ParamServer* s : {&big, &unit}) s->Apply(Make("a", 1, 0, unit_entry));
  big.Apply(Make("a", 2, 1, 100.0));
  unit.Apply(Make("a", 2, 1, unit_entry));
  for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(big.params()[k], unit.params()[k]);
  o.max_grad_norm = 0;  // without clipping the big push moves further
  ParamServer raw({0, 0, 0}, o);
  raw.Apply(Make("a", 1, 0, unit_entry));
  raw.Apply(Make("a", 2, 1, 100.0));
  EXPECT_LT(raw.params()[0], big.params()[0] - 0.01f);
}

}  // namespace
}  // namespace strider::coordinator
