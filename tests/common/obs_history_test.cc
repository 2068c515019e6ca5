// The policy's observation history (common/obs_history.h).
#include "common/obs_history.h"

#include <array>

#include <gtest/gtest.h>

namespace strider::common {
namespace {

constexpr int kObsSize = kPolicyObsSize;

std::array<float, kObsSize> Filled(float v) {
  std::array<float, kObsSize> o{};
  o.fill(v);
  return o;
}

TEST(ObservationHistory, KOneIsThePlainObservation) {
  ObservationHistory h(1);
  h.Reset(Filled(3).data());
  h.Push(Filled(4).data());
  ASSERT_EQ(h.size(), kObsSize);
  for (float v : h.stacked()) EXPECT_EQ(v, 4.0f);
}

TEST(ObservationHistory, ZeroPaddedAfterResetNewestLast) {
  ObservationHistory h(3);
  h.Reset(Filled(1).data());
  ASSERT_EQ(h.size(), 3 * kObsSize);
  for (int k = 0; k < 2 * kObsSize; ++k) EXPECT_EQ(h.stacked()[k], 0.0f);
  for (int k = 2 * kObsSize; k < 3 * kObsSize; ++k) EXPECT_EQ(h.stacked()[k], 1.0f);
}

TEST(ObservationHistory, KeepsTheLastKOldestFirst) {
  ObservationHistory h(3);
  h.Reset(Filled(1).data());
  h.Push(Filled(2).data());
  h.Push(Filled(3).data());
  h.Push(Filled(4).data());
  EXPECT_EQ(h.stacked()[0], 2.0f);
  EXPECT_EQ(h.stacked()[kObsSize], 3.0f);
  EXPECT_EQ(h.stacked()[2 * kObsSize + kObsSize - 1], 4.0f);
}

TEST(ObservationHistory, ResetForgetsThePreviousEpisode) {
  ObservationHistory h(2);
  h.Reset(Filled(1).data());
  h.Push(Filled(2).data());
  h.Reset(Filled(9).data());
  EXPECT_EQ(h.stacked()[0], 0.0f);
  EXPECT_EQ(h.stacked()[kObsSize], 9.0f);
}

}  // namespace
}  // namespace strider::common
