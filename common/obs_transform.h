// What a policy's input stage does to each raw observation before the
// history stack (config key `obs_transform`), in one place for every caller
// that turns observations into a network's input: the policy runner
// (common/policy_runner.h: ES workers, the A3C server's evaluations,
// `strider evaluate` and `render`, the Python policy) and the A3C learner
// (worker/a3c_learner.h).
//
//   normalize   ObsNormalizer::Apply: (obs - mean) / std clipped to +-5, with
//               the run's running statistics (the default).
//   clip_scale  clamp(obs, -3.15, 3.15) * (10 / 3.15): dgriff777/a3c_continuous's
//               MaxMinFilter, a fixed map onto [-10, 10] that needs no
//               statistics (the run still gathers them, unused).
//
// Determinism: clip_scale is a clamp and one float multiplication by the
// float nearest 10 / 3.15, the same bits everywhere; NaN stays NaN.
// Pure functions: thread-safe.
#pragma once

#include <optional>
#include <string_view>

#include "base/enum_names.h"
#include "common/normalizer.h"

namespace strider::common {

enum class ObsTransform { kNormalize, kClipScale };

inline constexpr EnumName<ObsTransform> kObsTransformNames[] = {
    {ObsTransform::kNormalize, "normalize"}, {ObsTransform::kClipScale, "clip_scale"}};
inline constexpr const char* kObsTransformChoices = "\"normalize\" or \"clip_scale\"";
inline const char* ObsTransformName(ObsTransform t) { return NameOf(kObsTransformNames, t); }
inline std::optional<ObsTransform> ParseObsTransform(std::string_view name) {
  return ValueOf(kObsTransformNames, name);
}

inline constexpr float kClipScaleBound = 3.15f;                     // raw values clipped to +-this
inline constexpr float kClipScaleFactor = 10.0f / kClipScaleBound;  // then scaled onto +-10

// The policy's view of one raw observation (normalizer.dim() floats) into
// `out` (may alias obs). `normalizer` is read only for kNormalize.
void TransformObs(ObsTransform transform, const ObsNormalizer& normalizer, const float* obs,
                  float* out);

}  // namespace strider::common
