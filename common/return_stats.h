// The summary of a set of episode returns: count, mean, population standard
// deviation, min and max, accumulated in the order the returns are added
// (a sum and a sum of squares; std = sqrt(max(0, sum_sq / n - mean^2))).
// Every such figure strider prints (`evaluate`, `rollout`, `select`, the ES
// and A3C runs' evaluation rows) is this one, so that the same episodes in the
// same order give the same digits wherever they are summarised.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace strider::common {

class ReturnStats {
 public:
  void Add(double ret) {
    ++count_;
    sum_ += ret;
    sum_sq_ += ret * ret;
    min_ = std::min(min_, ret);
    max_ = std::max(max_, ret);
  }

  size_t count() const { return count_; }
  // NaN with no returns, as 0 / 0; callers with none say so before asking.
  double mean() const { return sum_ / static_cast<double>(count_); }
  double std() const {
    const double m = mean();
    return std::sqrt(std::max(0.0, sum_sq_ / static_cast<double>(count_) - m * m));
  }
  double min() const { return min_; }  // +inf with no returns
  double max() const { return max_; }  // -inf with no returns

 private:
  size_t count_ = 0;
  double sum_ = 0, sum_sq_ = 0;
  double min_ = std::numeric_limits<double>::infinity();
  double max_ = -std::numeric_limits<double>::infinity();
};

}  // namespace strider::common
