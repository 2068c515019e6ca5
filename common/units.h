// The units a policy network's layers may apply, and the two config choices
// that pick them (`activation` for the hidden layers, `mean_output` for the
// policy's output layer), shared by the float ES networks (common/mlp.h,
// common/lstm_policy.h, common/conv_stack.h) and the double A3C ones
// (common/dense_net.h, common/conv_net.h).
//
//   tanh        DetTanh (common/detmath.h) in float, std::tanh in double
//   leaky_relu  v > 0 ? v : 0.1 v     (dgriff777/a3c_continuous's slope)
//   softsign    v / (1 + |v|)         (the same source's action mean)
//   linear      v                     (the A3C value net's output only)
//
// Determinism: leaky_relu and softsign are one or two correctly rounded IEEE
// operations, so in float they are the same bits everywhere (with
// -ffp-contract=off, as the project builds). NaN stays NaN. Pure functions.
#pragma once

#include <optional>
#include <string_view>

#include "base/enum_names.h"
#include "common/detmath.h"

namespace strider::common {

enum class Unit { kLinear, kTanh, kLeakyRelu, kSoftsign };

// The hidden layers' activation (config key `activation`).
enum class Activation { kTanh, kLeakyRelu };
// The squashing of the policy's output layer (config key `mean_output`).
enum class MeanOutput { kTanh, kSoftsign };

inline constexpr EnumName<Activation> kActivationNames[] = {{Activation::kTanh, "tanh"},
                                                            {Activation::kLeakyRelu, "leaky_relu"}};
inline constexpr EnumName<MeanOutput> kMeanOutputNames[] = {{MeanOutput::kTanh, "tanh"},
                                                            {MeanOutput::kSoftsign, "softsign"}};
inline constexpr const char* kActivationChoices = "\"tanh\" or \"leaky_relu\"";
inline constexpr const char* kMeanOutputChoices = "\"tanh\" or \"softsign\"";

inline const char* ActivationName(Activation a) { return NameOf(kActivationNames, a); }
inline const char* MeanOutputName(MeanOutput m) { return NameOf(kMeanOutputNames, m); }
inline std::optional<Activation> ParseActivation(std::string_view name) {
  return ValueOf(kActivationNames, name);
}
inline std::optional<MeanOutput> ParseMeanOutput(std::string_view name) {
  return ValueOf(kMeanOutputNames, name);
}

inline Unit UnitOf(Activation a) {
  return a == Activation::kLeakyRelu ? Unit::kLeakyRelu : Unit::kTanh;
}
inline Unit UnitOf(MeanOutput m) {
  return m == MeanOutput::kSoftsign ? Unit::kSoftsign : Unit::kTanh;
}

inline constexpr float kLeakySlope = 0.1f;

inline float LeakyRelu(float v) { return v > 0.0f ? v : kLeakySlope * v; }
inline float Softsign(float v) { return v / (1.0f + (v < 0.0f ? -v : v)); }

// Applies `unit` to y[0..n) in place, in float (tanh: DetTanh).
inline void ApplyUnit(Unit unit, float* y, int n) {
  switch (unit) {
    case Unit::kTanh:
      for (int k = 0; k < n; ++k) y[k] = DetTanh(y[k]);
      break;
    case Unit::kLeakyRelu:
      for (int k = 0; k < n; ++k) y[k] = LeakyRelu(y[k]);
      break;
    case Unit::kSoftsign:
      for (int k = 0; k < n; ++k) y[k] = Softsign(y[k]);
      break;
    case Unit::kLinear:
      break;
  }
}

}  // namespace strider::common
