// The input stage (common/obs_transform.h): normalize is the normaliser's
// Apply bit for bit; clip_scale clips to +-3.15 and maps onto +-10 without
// statistics; and the policy runner applies the config's transform, so a
// clip_scale policy acts the same whatever normaliser it is handed.
#include "common/obs_transform.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "common/policy_runner.h"
#include "config/es_config.h"

namespace strider::common {
namespace {

ObsNormalizer Skewed() {
  ObsNormalizer n(kPolicyObsSize);
  std::vector<float> mean(kPolicyObsSize), sd(kPolicyObsSize);
  for (int k = 0; k < kPolicyObsSize; ++k) {
    mean[static_cast<size_t>(k)] = 0.3f * static_cast<float>(k % 4);
    sd[static_cast<size_t>(k)] = 0.2f + 0.1f * static_cast<float>(k % 3);
  }
  n.Set(mean, sd);
  return n;
}

std::vector<float> Observation(float scale) {
  std::vector<float> obs(kPolicyObsSize);
  for (int k = 0; k < kPolicyObsSize; ++k)
    obs[static_cast<size_t>(k)] = scale * static_cast<float>(k - 12) / 3.0f;
  return obs;
}

TEST(ObsTransform, NormalizeIsTheNormalisersApply) {
  const ObsNormalizer n = Skewed();
  const std::vector<float> obs = Observation(1.0f);
  std::vector<float> a(kPolicyObsSize), b(kPolicyObsSize);
  TransformObs(ObsTransform::kNormalize, n, obs.data(), a.data());
  n.Apply(obs.data(), b.data());
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(float)));
}

TEST(ObsTransform, ClipScaleClipsToThreePointOneFiveAndMapsOntoTen) {
  std::vector<float> obs(kPolicyObsSize, 0.0f), out(kPolicyObsSize);
  obs[0] = 3.15f;
  obs[1] = -3.15f;
  obs[2] = 100.0f;
  obs[3] = -7.0f;
  obs[4] = 1.0f;
  obs[5] = std::numeric_limits<float>::quiet_NaN();
  TransformObs(ObsTransform::kClipScale, Skewed(), obs.data(), out.data());
  EXPECT_NEAR(out[0], 10.0f, 1e-5f);
  EXPECT_NEAR(out[1], -10.0f, 1e-5f);
  EXPECT_EQ(out[2], out[0]);  // clipped
  EXPECT_EQ(out[3], out[1]);
  EXPECT_EQ(out[4], 10.0f / 3.15f);  // the float nearest, one multiplication
  EXPECT_TRUE(std::isnan(out[5]));
  EXPECT_EQ(out[6], 0.0f);  // no mean subtracted
}

TEST(ObsTransform, TheRunnerAppliesTheConfigsTransformAndAClipScalePolicyIgnoresTheNormaliser) {
  config::EsConfig c;
  c.history = 2;
  c.obs_transform = ObsTransform::kClipScale;
  PolicyRunner a(c), b(c);
  const std::vector<float> params = a.network().InitParams(3);
  const ObsNormalizer identity(kPolicyObsSize), skewed = Skewed();
  for (float scale : {1.0f, 4.0f, -2.0f}) {
    const std::vector<float> obs = Observation(scale);
    const PolicyAction x =
        scale == 1.0f ? a.Reset(params.data(), identity, obs.data()) : a.Act(obs.data());
    const PolicyAction y =
        scale == 1.0f ? b.Reset(params.data(), skewed, obs.data()) : b.Act(obs.data());
    EXPECT_EQ(x, y) << scale;
  }
  // With normalize (the default) the normaliser matters.
  c.obs_transform = ObsTransform::kNormalize;
  PolicyRunner d(c), e(c);
  const std::vector<float> obs = Observation(1.0f);
  EXPECT_NE(d.Reset(params.data(), identity, obs.data()),
            e.Reset(params.data(), skewed, obs.data()));
}

}  // namespace
}  // namespace strider::common
