#include "common/rmsprop.h"

#include <cassert>
#include <cmath>

namespace strider::common {

void RmsProp::Step(const std::vector<double>& g, std::vector<float>& params, double step_scale) {
  assert(g.size() == v_.size() && params.size() == v_.size());
  const double lr = options_.step_size * step_scale;
  for (size_t k = 0; k < v_.size(); ++k) {
    v_[k] = options_.rho * v_[k] + (1.0 - options_.rho) * g[k] * g[k];
    params[k] = static_cast<float>(static_cast<double>(params[k]) -
                                   lr * g[k] / (std::sqrt(v_[k]) + options_.epsilon));
  }
}

Status RmsProp::Restore(std::vector<double> v) {
  if (v.size() != v_.size()) {
    return Status::CorruptData("RMSProp state has " + std::to_string(v.size()) +
                               " entries, expected " + std::to_string(v_.size()));
  }
  for (double x : v) {
    if (!std::isfinite(x) || x < 0)
      return Status::CorruptData("RMSProp state is not finite and >= 0");
  }
  v_ = std::move(v);
  return Status::Ok();
}

}  // namespace strider::common
