// Conversions between the maths' structs (common/) and their wire messages.
// From-wire conversions validate what they read.
#pragma once

#include "base/status.h"
#include "common/normalizer.h"
#include "config/a3c_config.h"
#include "config/es_config.h"
#include "proto/wire.pb.h"

namespace strider::proto {

void ToWire(const config::EsConfig& c, wire::EsConfigMsg* out);
// Fails if the message holds an invalid configuration.
StatusOr<config::EsConfig> FromWire(const wire::EsConfigMsg& m);

// Equal configurations (compared through their wire form).
bool SameEsConfig(const config::EsConfig& a, const config::EsConfig& b);

void ToWire(const config::A3cConfig& c, wire::A3cConfigMsg* out);
// Fails if the message holds an invalid configuration.
StatusOr<config::A3cConfig> FromWire(const wire::A3cConfigMsg& m);
bool SameA3cConfig(const config::A3cConfig& a, const config::A3cConfig& b);

void ToWire(const common::ObsStats& s, wire::ObsStatsMsg* out);
// Fails unless the sums have `dim` entries, are finite, the count is a whole
// number in [0, 2^53], and the sums are no larger than `count` observations
// of magnitude kMaxAbsObservation give (the walker's stay far below).
inline constexpr double kMaxAbsObservation = 1e6;
StatusOr<common::ObsStats> FromWire(const wire::ObsStatsMsg& m, int dim);

}  // namespace strider::proto
