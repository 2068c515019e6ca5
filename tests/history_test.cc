#include "env/history.h"

#include <gtest/gtest.h>

namespace strider::env {
namespace {

Observation Filled(float v) {
  Observation o{};
  o.fill(v);
  return o;
}

TEST(ObservationHistory, KOneIsThePlainObservation) {
  ObservationHistory h(1);
  h.Reset(Filled(3));
  h.Push(Filled(4));
  ASSERT_EQ(h.size(), kObsSize);
  for (float v : h.stacked()) EXPECT_EQ(v, 4.0f);
}

TEST(ObservationHistory, ZeroPaddedAfterResetNewestLast) {
  ObservationHistory h(3);
  h.Reset(Filled(1));
  ASSERT_EQ(h.size(), 3 * kObsSize);
  for (int k = 0; k < 2 * kObsSize; ++k) EXPECT_EQ(h.stacked()[k], 0.0f);
  for (int k = 2 * kObsSize; k < 3 * kObsSize; ++k) EXPECT_EQ(h.stacked()[k], 1.0f);
}

TEST(ObservationHistory, KeepsTheLastKOldestFirst) {
  ObservationHistory h(3);
  h.Reset(Filled(1));
  h.Push(Filled(2));
  h.Push(Filled(3));
  h.Push(Filled(4));
  EXPECT_EQ(h.stacked()[0], 2.0f);
  EXPECT_EQ(h.stacked()[kObsSize], 3.0f);
  EXPECT_EQ(h.stacked()[2 * kObsSize + kObsSize - 1], 4.0f);
}

TEST(ObservationHistory, ResetForgetsThePreviousEpisode) {
  ObservationHistory h(2);
  h.Reset(Filled(1));
  h.Push(Filled(2));
  h.Reset(Filled(9));
  EXPECT_EQ(h.stacked()[0], 0.0f);
  EXPECT_EQ(h.stacked()[kObsSize], 9.0f);
}

}  // namespace
}  // namespace strider::env
