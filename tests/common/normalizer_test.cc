#include "common/normalizer.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "common/noise.h"

namespace strider::common {
namespace {

TEST(ObsStats, MergeOfHalvesEqualsWhole) {
  const int dim = 6;
  const int n = 1000;
  std::vector<float> obs(static_cast<size_t>(dim * n));
  NoiseSource(3).Fill(0, 0, obs.data(), obs.size());
  for (size_t k = 0; k < obs.size(); ++k) obs[k] = obs[k] * 2.0f + static_cast<float>(k % dim);

  ObsStats whole(dim), first(dim), second(dim);
  for (int i = 0; i < n; ++i) {
    whole.Add(&obs[static_cast<size_t>(i * dim)]);
    (i < 400 ? first : second).Add(&obs[static_cast<size_t>(i * dim)]);
  }
  ObsStats merged(dim);
  merged.Merge(first);
  merged.Merge(second);
  EXPECT_EQ(merged.count, whole.count);
  for (int d = 0; d < dim; ++d) {
    EXPECT_NEAR(merged.sum[d], whole.sum[d], 1e-9 * std::fabs(whole.sumsq[d]));
    EXPECT_NEAR(merged.sumsq[d], whole.sumsq[d], 1e-12 * whole.sumsq[d]);
  }
  ObsNormalizer a(dim), b(dim);
  a.Update(whole);
  b.Update(merged);
  for (int d = 0; d < dim; ++d) {
    EXPECT_NEAR(a.mean()[d], b.mean()[d], 1e-6);
    EXPECT_NEAR(a.std()[d], b.std()[d], 1e-6);
    // 1000 draws of N(d, 4): the mean's standard error is 0.063; 0.35 is 5.5 of them.
    EXPECT_NEAR(a.mean()[d], static_cast<float>(d), 0.35);
    EXPECT_NEAR(a.std()[d], 2.0f, 0.15);
  }
}

TEST(ObsNormalizer, IdentityBeforeUpdateAndForZeroCount) {
  ObsNormalizer norm(3);
  EXPECT_EQ(norm.mean(), std::vector<float>(3, 0.0f));
  EXPECT_EQ(norm.std(), std::vector<float>(3, 1.0f));
  norm.Update(ObsStats(3));
  EXPECT_EQ(norm.std(), std::vector<float>(3, 1.0f));
  const float obs[3] = {0.5f, -2.0f, 7.0f};
  float out[3];
  norm.Apply(obs, out);
  EXPECT_EQ(out[0], 0.5f);
  EXPECT_EQ(out[1], -2.0f);
  EXPECT_EQ(out[2], 5.0f);  // clipped
}

TEST(ObsNormalizer, ApplyStandardisesClipsAndFloorsTheVariance) {
  ObsStats s(2);
  const float a[2] = {1.0f, 4.0f};
  const float b[2] = {3.0f, 4.0f};  // component 1 constant: variance 0 -> floor
  s.Add(a);
  s.Add(b);
  ObsNormalizer norm(2);
  norm.Update(s);
  EXPECT_EQ(norm.mean()[0], 2.0f);
  EXPECT_EQ(norm.std()[0], 1.0f);
  EXPECT_EQ(norm.mean()[1], 4.0f);
  EXPECT_EQ(norm.std()[1], static_cast<float>(std::sqrt(1e-2)));
  const float obs[2] = {0.5f, 4.3f};
  float out[2];
  norm.Apply(obs, out);
  EXPECT_EQ(out[0], -1.5f);
  EXPECT_NEAR(out[1], 3.0f, 1e-5);
  const float far[2] = {100.0f, -100.0f};
  norm.Apply(far, out);
  EXPECT_EQ(out[0], 5.0f);
  EXPECT_EQ(out[1], -5.0f);
  // In place.
  float io[2] = {2.0f, 4.0f};
  norm.Apply(io, io);
  EXPECT_EQ(io[0], 0.0f);
  EXPECT_EQ(io[1], 0.0f);
}

}  // namespace
}  // namespace strider::common
