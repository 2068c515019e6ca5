// Checks a hand-written gradient against central finite differences, one
// block of the parameter vector at a time (the actor-critic tests).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace strider::testing {

struct BlockError {
  double worst = 0;     // the largest |fd - grad| over the block, relative to `scale`
  double scale = 1e-8;  // the block's largest gradient entry (at least 1e-8)
};

// Over p[begin, end): central differences of `objective` with step h against
// `grad`. With h = 1e-6 the differences carry about 1e-10 of rounding.
template <typename Objective>
BlockError CompareWithFiniteDifferences(const std::vector<double>& p,
                                        const std::vector<double>& grad, int begin, int end,
                                        Objective objective, double h = 1e-6) {
  BlockError e;
  for (int k = begin; k < end; ++k) e.scale = std::max(e.scale, std::abs(grad[size_t(k)]));
  for (int k = begin; k < end; ++k) {
    std::vector<double> up = p, down = p;
    up[size_t(k)] += h;
    down[size_t(k)] -= h;
    const double fd = (objective(up) - objective(down)) / (2 * h);
    e.worst = std::max(e.worst, std::abs(fd - grad[size_t(k)]) / e.scale);
  }
  return e;
}

}  // namespace strider::testing
