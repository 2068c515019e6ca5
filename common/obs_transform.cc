#include "common/obs_transform.h"

namespace strider::common {

void TransformObs(ObsTransform transform, const ObsNormalizer& normalizer, const float* obs,
                  float* out) {
  if (transform == ObsTransform::kNormalize) return normalizer.Apply(obs, out);
  for (int i = 0; i < normalizer.dim(); ++i) {
    const float v = obs[i];
    const float c =
        v < -kClipScaleBound ? -kClipScaleBound : (v > kClipScaleBound ? kClipScaleBound : v);
    out[i] = c * kClipScaleFactor;
  }
}

}  // namespace strider::common
