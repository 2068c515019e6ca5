#include "common/adam.h"

#include <cassert>
#include <cmath>
#include <string>
#include <utility>

namespace strider::common {

Adam::Adam(int n, AdamOptions options)
    : n_(n), options_(options), m_(static_cast<size_t>(n), 0.0), v_(static_cast<size_t>(n), 0.0) {
  assert(n >= 0);
  assert(options.beta1 >= 0.0 && options.beta1 < 1.0);
  assert(options.beta2 >= 0.0 && options.beta2 < 1.0);
  assert(options.step_size > 0.0 && options.epsilon > 0.0);
}

void Adam::Step(const std::vector<double>& gradient, std::vector<float>& params) {
  assert(gradient.size() == static_cast<size_t>(n_) && params.size() == static_cast<size_t>(n_));
  const double b1 = options_.beta1;
  const double b2 = options_.beta2;
  ++t_;
  beta1_pow_ *= b1;
  beta2_pow_ *= b2;
  const double a = options_.step_size * std::sqrt(1.0 - beta2_pow_) / (1.0 - beta1_pow_);
  for (size_t i = 0; i < m_.size(); ++i) {
    const double g = gradient[i];
    m_[i] = b1 * m_[i] + (1.0 - b1) * g;
    v_[i] = b2 * v_[i] + (1.0 - b2) * (g * g);
    const double step = -a * m_[i] / (std::sqrt(v_[i]) + options_.epsilon);
    params[i] = static_cast<float>(static_cast<double>(params[i]) + step);
  }
}

Status Adam::Restore(int64_t t, std::vector<double> m, std::vector<double> v) {
  if (t < 0 || t > kMaxSteps) {
    return Status::CorruptData("adam: step count " + std::to_string(t) + " outside [0, 2^40]");
  }
  if (m.size() != static_cast<size_t>(n_) || v.size() != static_cast<size_t>(n_)) {
    return Status::CorruptData("adam: state has " + std::to_string(m.size()) + " / " +
                               std::to_string(v.size()) + " moments, the optimiser " +
                               std::to_string(n_) + " parameters");
  }
  for (size_t i = 0; i < m.size(); ++i) {
    if (!std::isfinite(m[i]) || !std::isfinite(v[i]) || v[i] < 0.0) {
      return Status::CorruptData("adam: moment " + std::to_string(i) + " is not finite (or v < 0)");
    }
  }
  // Moments that Step made satisfy m^2 <= C v with C = (1 - b1)^2 / ((1 - b2)
  // (1 - b1^2 / b2)) (Cauchy-Schwarz over the gradients' weights; 52.9 for
  // 0.9 and 0.999), which bounds every step by step_size * sqrt(C) / (1 - b1^t).
  // A pair far beyond that (a first moment with no second one) would make a
  // step of any size, up to infinite parameters: refused, with room for rounding.
  const double b1 = options_.beta1, b2 = options_.beta2;
  if (b1 * b1 < b2) {
    const double c = (1 - b1) * (1 - b1) / ((1 - b2) * (1 - b1 * b1 / b2));
    for (size_t i = 0; i < m.size(); ++i) {
      if (m[i] * m[i] > 2 * c * v[i] + 1e-300) {
        return Status::CorruptData("adam: moment " + std::to_string(i) +
                                   " is larger than its second moment allows (not Adam's state)");
      }
    }
  }
  // The same multiplications Step made. The products decay into the
  // subnormals and then stop changing (p * beta rounds back to p), after
  // which more steps cannot change them: stop there, so the loop is short
  // (under 800k steps for beta 0.999) whatever t is.
  double p1 = 1.0;
  double p2 = 1.0;
  for (int64_t k = 0; k < t; ++k) {
    const double n1 = p1 * options_.beta1;
    const double n2 = p2 * options_.beta2;
    if (n1 == p1 && n2 == p2) break;
    p1 = n1;
    p2 = n2;
  }
  t_ = t;
  beta1_pow_ = p1;
  beta2_pow_ = p2;
  m_ = std::move(m);
  v_ = std::move(v);
  return Status::Ok();
}

}  // namespace strider::common
