// Conversions between the maths' structs (common/) and their wire messages.
// From-wire conversions validate what they read.
#pragma once

#include "base/status.h"
#include "common/normalizer.h"
#include "config/a3c_config.h"
#include "config/es_config.h"
#include "proto/wire.pb.h"

namespace strider::proto {

// A run configuration's wire message (config::EsConfig: wire::EsConfigMsg).
template <typename C>
struct WireOf {};
template <>
struct WireOf<config::EsConfig> {
  using type = wire::EsConfigMsg;
};
template <>
struct WireOf<config::A3cConfig> {
  using type = wire::A3cConfigMsg;
};

// A run configuration into its message, by its kind's settings table.
template <typename C>
void ToWire(const C& c, typename WireOf<C>::type* out);
// Fail if the message holds an invalid configuration.
StatusOr<config::EsConfig> FromWire(const wire::EsConfigMsg& m);
StatusOr<config::A3cConfig> FromWire(const wire::A3cConfigMsg& m);
// Equal configurations (compared through their wire form).
template <typename C>
bool SameConfig(const C& a, const C& b);

void ToWire(const common::ObsStats& s, wire::ObsStatsMsg* out);
// Fails unless the sums have `dim` entries, are finite, the count is a whole
// number in [0, 2^53], and the sums are no larger than `count` observations
// of magnitude kMaxAbsObservation give (the walker's stay far below).
inline constexpr double kMaxAbsObservation = 1e6;
StatusOr<common::ObsStats> FromWire(const wire::ObsStatsMsg& m, int dim);

}  // namespace strider::proto
