// Parses a half-open seed range "A:B" (A < B), or a single seed "A" (= A:A+1).
#pragma once

#include <cstdint>
#include <string>

#include "common/status.h"

namespace strider::app {

struct SeedRange {
  uint64_t begin = 0;
  uint64_t end = 0;  // exclusive
};

StatusOr<SeedRange> ParseSeedRange(const std::string& text);

}  // namespace strider::app
