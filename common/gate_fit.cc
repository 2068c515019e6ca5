#include "common/gate_fit.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>

#include "common/adam.h"
#include "common/es_seeds.h"

namespace strider::common {
namespace {

// g and the loss of one sample, filling the hidden activations `hid` (h).
double Forward(const std::vector<float>& p, int n, int h, const float* x, std::vector<double>& hid,
               double* g) {
  for (int j = 0; j < h; ++j) {
    double u = p[static_cast<size_t>(h) * n + j];  // b0[j]
    const float* w = p.data() + static_cast<size_t>(j) * n;
    for (int i = 0; i < n; ++i) u += static_cast<double>(w[i]) * x[i];
    hid[j] = std::tanh(u);
  }
  const size_t w1 = static_cast<size_t>(h) * n + h;
  double u = p[w1 + h];
  for (int j = 0; j < h; ++j) u += p[w1 + j] * hid[j];
  *g = 0.5 * (1 + std::tanh(u));
  return u;
}

}  // namespace

GateFitResult FitGate(const Mlp& gate, const std::vector<float>& inputs,
                      const std::vector<uint8_t>& labels, const GateFitOptions& o,
                      std::vector<float>& params) {
  const MlpShape& s = gate.shape();
  assert(s.hidden.size() == 1 && s.output == 1);
  assert(static_cast<int>(params.size()) == gate.num_params());
  const int n = s.input, h = s.hidden[0];
  const size_t count = labels.size();
  assert(inputs.size() == count * static_cast<size_t>(n));
  GateFitResult r;
  if (count == 0) return r;
  const size_t w1 = static_cast<size_t>(h) * n + h;
  Adam adam(gate.num_params(), AdamOptions{.step_size = o.step_size});
  std::vector<size_t> order(count);
  std::iota(order.begin(), order.end(), size_t{0});
  std::vector<double> grad(params.size()), hid(static_cast<size_t>(h)),
      dhid(static_cast<size_t>(h));
  uint64_t key = SplitMix64(o.seed ^ 0x67617465666974ull);
  for (int epoch = 0; epoch < o.epochs; ++epoch) {
    // Fisher-Yates with SplitMix64: the same order on every machine.
    for (size_t k = count - 1; k > 0; --k) {
      key = SplitMix64(key);
      std::swap(order[k], order[key % (k + 1)]);
    }
    for (size_t start = 0; start < count; start += static_cast<size_t>(o.batch)) {
      const size_t end = std::min(count, start + static_cast<size_t>(o.batch));
      std::fill(grad.begin(), grad.end(), 0.0);
      for (size_t b = start; b < end; ++b) {
        const float* x = inputs.data() + order[b] * n;
        double g = 0;
        Forward(params, n, h, x, hid, &g);
        const double du = 2 * (g - labels[order[b]]);  // d(cross-entropy)/d(pre-tanh output)
        for (int j = 0; j < h; ++j) {
          grad[w1 + j] += du * hid[j];
          dhid[j] = du * params[w1 + j] * (1 - hid[j] * hid[j]);
        }
        grad[w1 + h] += du;
        for (int j = 0; j < h; ++j) {
          double* gw = grad.data() + static_cast<size_t>(j) * n;
          for (int i = 0; i < n; ++i) gw[i] += dhid[j] * x[i];
          grad[static_cast<size_t>(h) * n + j] += dhid[j];
        }
      }
      // Adam (adam.h) minimises: the mean gradient of the loss.
      const double scale = 1.0 / static_cast<double>(end - start);
      for (double& v : grad) v *= scale;
      adam.Step(grad, params);
    }
  }
  double loss = 0;
  size_t right = 0;
  for (size_t k = 0; k < count; ++k) {
    double g = 0;
    Forward(params, n, h, inputs.data() + k * n, hid, &g);
    const double gc = std::clamp(g, 1e-12, 1 - 1e-12);
    loss -= labels[k] ? std::log(gc) : std::log(1 - gc);
    right += (g >= 0.5) == (labels[k] != 0);
  }
  r.loss = loss / static_cast<double>(count);
  r.accuracy = static_cast<double>(right) / static_cast<double>(count);
  return r;
}

double GateAccuracy(const Mlp& gate, const std::vector<float>& inputs,
                    const std::vector<uint8_t>& labels, const std::vector<float>& params) {
  const int n = gate.shape().input;
  if (labels.empty()) return 0;
  size_t right = 0;
  float t = 0;
  for (size_t k = 0; k < labels.size(); ++k) {
    gate.Forward(params.data(), inputs.data() + k * n, &t);
    right += (0.5f + 0.5f * t >= 0.5f) == (labels[k] != 0);
  }
  return static_cast<double>(right) / static_cast<double>(labels.size());
}

}  // namespace strider::common
