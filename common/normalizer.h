// Observation normalisation for ES policies, OpenAI-ES style: workers
// accumulate raw sums of the observations they see (ObsStats, mergeable in
// any grouping), the coordinator merges them into a running total and
// publishes a normaliser built from that total with the next parameters.
//
// Determinism: sums are in double and Merge is elementwise addition, so the
// total depends on the merge order only through rounding; the coordinator
// merges in a fixed order (e.g. by pair index) to get the same bits.
//
// Thread-safety: plain value types; no internal synchronisation.
#pragma once

#include <vector>

namespace strider::common {

struct ObsStats {
  std::vector<double> sum, sumsq;  // per component: sum of x, sum of x^2
  double count = 0;                // number of observations added

  explicit ObsStats(int dim = 0);
  int dim() const { return static_cast<int>(sum.size()); }
  // obs: dim() floats.
  void Add(const float* obs);
  // other.dim() == dim() (asserted; a peer's stats are checked on receipt).
  void Merge(const ObsStats& other);
};

class ObsNormalizer {
 public:
  // Identity until the first Update: mean 0, std 1.
  explicit ObsNormalizer(int dim);

  // Replaces mean and std with those of the accumulated total:
  //   mean = sum / count
  //   std  = sqrt(max(sumsq / count - mean^2, 1e-2))
  // i.e. OpenAI-ES's RunningStat floor on the variance (std >= 0.1), which
  // keeps near-constant components (the lidar's far readings) from being
  // blown up. count == 0 gives mean 0, std 1. total.dim() == dim() (asserted).
  void Update(const ObsStats& total);
  // Takes a published mean and std as they are (a worker receives them with a
  // generation; ValidateGenerationData has checked them). Sizes equal dim().
  void Set(std::vector<float> mean, std::vector<float> std);

  const std::vector<float>& mean() const { return mean_; }
  const std::vector<float>& std() const { return std_; }
  int dim() const { return static_cast<int>(mean_.size()); }

  // out[i] = clamp((obs[i] - mean[i]) / std[i], -5, 5) in float. NaN stays
  // NaN. out may alias obs.
  void Apply(const float* obs, float* out) const;

 private:
  std::vector<float> mean_, std_;
};

}  // namespace strider::common
