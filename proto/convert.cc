#include "proto/convert.h"

#include <cmath>

#include "config/config_kind.h"
#include "proto/settings_wire.h"

namespace strider::proto {
namespace {

// The wire's enum numbers are the C++ values (SettingsToWire sends them so).
static_assert(wire::POLICY_MLP == static_cast<int>(common::PolicyKind::kMlp) &&
              wire::POLICY_LSTM == static_cast<int>(common::PolicyKind::kLstm) &&
              wire::POLICY_MIXTURE == static_cast<int>(common::PolicyKind::kMixture));
static_assert(wire::ACTIVATION_TANH == static_cast<int>(common::Activation::kTanh) &&
              wire::ACTIVATION_LEAKY_RELU == static_cast<int>(common::Activation::kLeakyRelu));
static_assert(wire::MEAN_OUTPUT_TANH == static_cast<int>(common::MeanOutput::kTanh) &&
              wire::MEAN_OUTPUT_SOFTSIGN == static_cast<int>(common::MeanOutput::kSoftsign));
static_assert(wire::OBS_TRANSFORM_NORMALIZE == static_cast<int>(common::ObsTransform::kNormalize) &&
              wire::OBS_TRANSFORM_CLIP_SCALE == static_cast<int>(common::ObsTransform::kClipScale));

// A config from its message by its kind's table, validated.
template <typename C>
StatusOr<C> ConfigFromWire(const typename WireOf<C>::type& m) {
  C c;
  if (Status s = SettingsFromWire(m, config::kKind<C>.table(), &c); !s.ok()) return s;
  if (Status s = config::kKind<C>.validate(c); !s.ok()) return s;
  return c;
}

}  // namespace

template <typename C>
void ToWire(const C& c, typename WireOf<C>::type* out) {
  SettingsToWire(c, config::kKind<C>.table(), out);
}

StatusOr<config::EsConfig> FromWire(const wire::EsConfigMsg& m) {
  return ConfigFromWire<config::EsConfig>(m);
}
StatusOr<config::A3cConfig> FromWire(const wire::A3cConfigMsg& m) {
  return ConfigFromWire<config::A3cConfig>(m);
}

template <typename C>
bool SameConfig(const C& a, const C& b) {
  typename WireOf<C>::type ma, mb;
  ToWire(a, &ma);
  ToWire(b, &mb);
  return ma.SerializeAsString() == mb.SerializeAsString();
}

template void ToWire(const config::EsConfig&, wire::EsConfigMsg*);
template void ToWire(const config::A3cConfig&, wire::A3cConfigMsg*);
template bool SameConfig(const config::EsConfig&, const config::EsConfig&);
template bool SameConfig(const config::A3cConfig&, const config::A3cConfig&);

void ToWire(const common::ObsStats& s, wire::ObsStatsMsg* out) {
  out->mutable_sum()->Assign(s.sum.begin(), s.sum.end());
  out->mutable_sumsq()->Assign(s.sumsq.begin(), s.sumsq.end());
  out->set_count(s.count);
}

StatusOr<common::ObsStats> FromWire(const wire::ObsStatsMsg& m, int dim) {
  if (m.sum_size() != dim || m.sumsq_size() != dim) {
    return Status::CorruptData("observation statistics have " + std::to_string(m.sum_size()) + "/" +
                               std::to_string(m.sumsq_size()) + " entries, expected " +
                               std::to_string(dim));
  }
  const double count = m.count();
  if (!std::isfinite(count) || count < 0 || count > 0x1p53 || std::floor(count) != count) {
    return Status::CorruptData("observation statistics count is not a whole number in [0, 2^53]");
  }
  common::ObsStats s(dim);
  for (int k = 0; k < dim; ++k) {
    if (!std::isfinite(m.sum(k)) || !std::isfinite(m.sumsq(k)) || m.sumsq(k) < 0) {
      return Status::CorruptData("observation statistics entry " + std::to_string(k) +
                                 " is not finite (or its sum of squares is negative)");
    }
    // Bounded as sums of `count` observations within +-kMaxAbsObservation
    // are, so that the normaliser built from them (and from any merge of
    // them) is finite in float.
    if (std::abs(m.sum(k)) > count * kMaxAbsObservation ||
        m.sumsq(k) > count * kMaxAbsObservation * kMaxAbsObservation) {
      return Status::CorruptData("observation statistics entry " + std::to_string(k) +
                                 " is too large for " + std::to_string(count) + " observations");
    }
    s.sum[k] = m.sum(k);
    s.sumsq[k] = m.sumsq(k);
  }
  s.count = m.count();
  return s;
}

}  // namespace strider::proto
