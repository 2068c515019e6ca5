// Units 0 .. n-1 of a generation, ids only: what the scheduler's tests
// (tests/coordinator/unit_scheduler_test.cc, unit_scheduler_index_test.cc)
// hand to UnitScheduler::StartGeneration.
#pragma once

#include <cstdint>
#include <vector>

#include "coordinator/unit_scheduler.h"

namespace strider::testing {

inline std::vector<coordinator::UnitSpec> Units(int n) {
  std::vector<coordinator::UnitSpec> u(n);
  for (int k = 0; k < n; ++k) u[k].id = static_cast<uint64_t>(k);
  return u;
}

}  // namespace strider::testing
