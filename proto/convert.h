// Conversions between the maths' structs (common/) and their wire messages.
// From-wire conversions validate what they read.
#pragma once

#include "common/es_config.h"
#include "common/normalizer.h"
#include "common/status.h"
#include "proto/wire.pb.h"

namespace strider::proto {

void ToWire(const common::EsConfig& c, wire::EsConfigMsg* out);
// Fails if the message holds an invalid configuration.
StatusOr<common::EsConfig> FromWire(const wire::EsConfigMsg& m);

// Equal configurations (compared through their wire form).
bool SameEsConfig(const common::EsConfig& a, const common::EsConfig& b);

void ToWire(const common::ObsStats& s, wire::ObsStatsMsg* out);
// Fails unless the sums have `dim` entries, are finite, and the count is a
// non-negative finite number.
StatusOr<common::ObsStats> FromWire(const wire::ObsStatsMsg& m, int dim);

}  // namespace strider::proto
