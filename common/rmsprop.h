// RMSProp (Tieleman and Hinton 2012), as A2C implementations use it:
//   v = rho v + (1 - rho) g^2;   params -= step_size * g / (sqrt(v) + epsilon)
// State in double. Not thread-safe; the parameter server owns one.
#pragma once

#include <vector>

#include "base/status.h"

namespace strider::common {

struct RmsPropOptions {
  double step_size = 7e-4;
  double rho = 0.99;
  double epsilon = 1e-5;
};

class RmsProp {
 public:
  RmsProp(int n, RmsPropOptions options) : options_(options), v_(static_cast<size_t>(n), 0.0) {}
  // gradient.size() == params.size() == n (asserted). `step_scale` multiplies
  // the step (learning-rate schedules).
  void Step(const std::vector<double>& gradient, std::vector<float>& params,
            double step_scale = 1.0);
  const std::vector<double>& v() const { return v_; }
  // Fails, changing nothing, unless v has n finite non-negative entries.
  Status Restore(std::vector<double> v);

 private:
  RmsPropOptions options_;
  std::vector<double> v_;
};

}  // namespace strider::common
