#include "common/normalizer.h"

#include <cassert>
#include <cmath>

namespace strider::common {
namespace {
constexpr double kVarianceFloor = 1e-2;
constexpr float kClip = 5.0f;
}  // namespace

ObsStats::ObsStats(int dim)
    : sum(static_cast<size_t>(dim), 0.0), sumsq(static_cast<size_t>(dim), 0.0) {
  assert(dim >= 0);
}

void ObsStats::Add(const float* obs) {
  for (size_t i = 0; i < sum.size(); ++i) {
    const double x = static_cast<double>(obs[i]);
    sum[i] += x;
    sumsq[i] += x * x;
  }
  count += 1.0;
}

void ObsStats::Merge(const ObsStats& other) {
  assert(other.sum.size() == sum.size() && other.sumsq.size() == sumsq.size());
  for (size_t i = 0; i < sum.size(); ++i) {
    sum[i] += other.sum[i];
    sumsq[i] += other.sumsq[i];
  }
  count += other.count;
}

ObsNormalizer::ObsNormalizer(int dim)
    : mean_(static_cast<size_t>(dim), 0.0f), std_(static_cast<size_t>(dim), 1.0f) {
  assert(dim >= 0);
}

void ObsNormalizer::Update(const ObsStats& total) {
  assert(total.sum.size() == mean_.size() && total.sumsq.size() == mean_.size());
  for (size_t i = 0; i < mean_.size(); ++i) {
    if (total.count <= 0.0) {
      mean_[i] = 0.0f;
      std_[i] = 1.0f;
      continue;
    }
    const double mean = total.sum[i] / total.count;
    const double var = total.sumsq[i] / total.count - mean * mean;
    mean_[i] = static_cast<float>(mean);
    // std::max(var, floor) would return var for NaN; this form gives the floor.
    std_[i] = static_cast<float>(std::sqrt(var > kVarianceFloor ? var : kVarianceFloor));
  }
}

void ObsNormalizer::Set(std::vector<float> mean, std::vector<float> std) {
  assert(mean.size() == mean_.size() && std.size() == std_.size());
  mean_ = std::move(mean);
  std_ = std::move(std);
}

void ObsNormalizer::Apply(const float* obs, float* out) const {
  for (size_t i = 0; i < mean_.size(); ++i) {
    const float z = (obs[i] - mean_[i]) / std_[i];
    out[i] = z < -kClip ? -kClip : (z > kClip ? kClip : z);
  }
}

}  // namespace strider::common
