// Adam in the form OpenAI-ES uses, minimising: the ES gradient (es.h) is
// already the direction to descend. State in double so that the update does
// not depend on float rounding of the moments; parameters stay float.
//
// Per Step, with t counted from 1 and b1^t, b2^t kept as running products
// (one multiplication per step, so a restored optimiser recomputes them with
// the same multiplications and continues bit for bit):
//   a = step_size * sqrt(1 - b2^t) / (1 - b1^t)
//   m = b1 m + (1 - b1) g
//   v = b2 v + (1 - b2) g^2
//   params -= a m / (sqrt(v) + epsilon)      (in double, rounded once to float)
//
// Thread-safety: none; one Adam per trainer, used by one thread.
#pragma once

#include <cstdint>
#include <vector>

#include "base/status.h"

namespace strider::common {

struct AdamOptions {
  double step_size = 0.01;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
};

class Adam {
 public:
  // n parameters. Options must satisfy 0 <= beta < 1, step_size, epsilon > 0
  // (asserted: they come from code or validated flags).
  Adam(int n, AdamOptions options);

  // One update. gradient.size() == params.size() == n (asserted).
  void Step(const std::vector<double>& gradient, std::vector<float>& params);

  int64_t t() const { return t_; }
  const std::vector<double>& m() const { return m_; }
  const std::vector<double>& v() const { return v_; }
  const AdamOptions& options() const { return options_; }

  // Restores the state saved from t(), m(), v() (e.g. from a checkpoint,
  // hence checked rather than asserted): 0 <= t <= kMaxSteps, m and v of size
  // n, finite, v >= 0. On error the state is unchanged. Replays the running
  // products b1^t, b2^t multiplication by multiplication, stopping once they
  // reach their fixed point in the subnormals: O(min(t, ~10^6)) for beta2 =
  // 0.999 (longer only for betas much closer to 1).
  static constexpr int64_t kMaxSteps = int64_t{1} << 40;
  Status Restore(int64_t t, std::vector<double> m, std::vector<double> v);

 private:
  int n_;
  AdamOptions options_;
  int64_t t_ = 0;
  double beta1_pow_ = 1.0;  // beta1^t
  double beta2_pow_ = 1.0;  // beta2^t
  std::vector<double> m_, v_;
};

}  // namespace strider::common
