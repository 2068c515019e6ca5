// Parses a half-open seed range "A:B" (A < B), or a single seed "A" (= A:A+1),
// and tells which of strider's seed ranges it falls in.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/status.h"
#include "common/es_seeds.h"

namespace strider::app {

struct SeedRange {
  uint64_t begin = 0;
  uint64_t end = 0;  // exclusive
};

StatusOr<SeedRange> ParseSeedRange(const std::string& text);

// The seed sets (common/es_seeds.h: training, validation, test, unassigned)
// that hold at least one seed of `range`, in that order.
std::vector<common::SeedSet> SeedSetsOf(const SeedRange& range);

}  // namespace strider::app
