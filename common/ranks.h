// OpenAI-ES fitness shaping: returns replaced by their centred ranks, so the
// update ignores the returns' scale and outliers (a lucky 300 counts as much
// as a 10 above the rest).
//
// Pure function: thread-safe.
#pragma once

#include <vector>

namespace strider::common {

// rank_i in 0..n-1 by ascending return, ties broken by index (the earlier
// index gets the lower rank), mapped to rank_i / (n - 1) - 0.5, so the result
// spans [-0.5, 0.5] and sums to 0 (up to rounding). n = 1 gives {0}, n = 0 gives {}. A NaN
// return ranks below every number (NaNs among themselves by index), so a
// broken episode counts as the worst instead of corrupting the sort.
std::vector<float> CenteredRanks(const std::vector<double>& returns);

}  // namespace strider::common
