#include "common/conv_net.h"

#include <cassert>
#include <cmath>
#include <utility>

#include "common/units.h"

namespace strider::common {
namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
constexpr double kSlope = kLeakySlope;  // the float path's 0.1f, exactly

// One layer's geometry.
struct Layer {
  int cin, lin, cout, kw, lout, pad;
};

Layer LayerOf(const ConvShape& s, int l) {
  const int kw = s.kernels[l];
  return {s.channels_in(l), s.length_in(l), s.filters[l], kw, s.length_in(l + 1), kw / 2};
}

// The patches of x (rows x cin lin): row r * lout + j holds x_r[c][j + k - pad]
// at column c kw + k (0 outside the input).
RowMajor Patches(const Eigen::MatrixXd& x, const Layer& g) {
  RowMajor p = RowMajor::Zero(x.rows() * g.lout, g.cin * g.kw);
  for (Eigen::Index r = 0; r < x.rows(); ++r)
    for (int j = 0; j < g.lout; ++j)
      for (int c = 0; c < g.cin; ++c)
        for (int k = 0; k < g.kw; ++k) {
          const int src = j + k - g.pad;
          if (src >= 0 && src < g.lin) p(r * g.lout + j, c * g.kw + k) = x(r, c * g.lin + src);
        }
  return p;
}

}  // namespace

ConvNet::ConvNet(ConvShape shape, int offset) : shape_(std::move(shape)), offset_(offset) {
  assert(shape_.kernels.size() == shape_.filters.size());
}

int ConvNet::LayerOffset(int l) const {
  int off = offset_;
  for (int k = 0; k < l; ++k) off += shape_.layer_params(k);
  return off;
}

void ConvNet::Forward(const std::vector<double>& p, const Eigen::MatrixXd& x,
                      std::vector<Eigen::MatrixXd>* acts) const {
  acts->resize(static_cast<size_t>(layers()) + 1);
  (*acts)[0] = x;
  for (int l = 0; l < layers(); ++l) {
    const Layer g = LayerOf(shape_, l);
    const int off = LayerOffset(l);
    Eigen::Map<const RowMajor> w(p.data() + off, g.cout, g.cin * g.kw);
    Eigen::Map<const Eigen::VectorXd> b(p.data() + off + g.cout * g.cin * g.kw, g.cout);
    const Eigen::MatrixXd z = Patches((*acts)[l], g) * w.transpose();
    Eigen::MatrixXd& y = (*acts)[static_cast<size_t>(l) + 1];
    y.resize(x.rows(), g.cout * g.lout);
    for (Eigen::Index r = 0; r < x.rows(); ++r)
      for (int o = 0; o < g.cout; ++o)
        for (int j = 0; j < g.lout; ++j) {
          const double v = z(r * g.lout + j, o) + b(o);
          y(r, o * g.lout + j) = v > 0 ? v : kSlope * v;
        }
  }
}

void ConvNet::Backward(const std::vector<double>& p, const std::vector<Eigen::MatrixXd>& acts,
                       Eigen::MatrixXd d, std::vector<double>* grad) const {
  for (int l = layers(); l-- > 0;) {
    const Layer g = LayerOf(shape_, l);
    const int off = LayerOffset(l);
    const Eigen::MatrixXd& y = acts[static_cast<size_t>(l) + 1];
    const Eigen::Index rows = y.rows();
    // Through the leaky ReLU (its output has its input's sign), into patch rows.
    Eigen::MatrixXd dz(rows * g.lout, g.cout);
    for (Eigen::Index r = 0; r < rows; ++r)
      for (int o = 0; o < g.cout; ++o)
        for (int j = 0; j < g.lout; ++j) {
          const Eigen::Index col = o * g.lout + j;
          dz(r * g.lout + j, o) = d(r, col) * (y(r, col) > 0 ? 1.0 : kSlope);
        }
    const RowMajor patches = Patches(acts[l], g);
    Eigen::Map<RowMajor> gw(grad->data() + off, g.cout, g.cin * g.kw);
    Eigen::Map<Eigen::VectorXd> gb(grad->data() + off + g.cout * g.cin * g.kw, g.cout);
    gw.noalias() += dz.transpose() * patches;
    gb += dz.colwise().sum().transpose();
    if (l == 0) break;
    Eigen::Map<const RowMajor> w(p.data() + off, g.cout, g.cin * g.kw);
    const Eigen::MatrixXd dp = dz * w;  // d loss / d each patch entry
    d = Eigen::MatrixXd::Zero(rows, g.cin * g.lin);
    for (Eigen::Index r = 0; r < rows; ++r)
      for (int j = 0; j < g.lout; ++j)
        for (int c = 0; c < g.cin; ++c)
          for (int k = 0; k < g.kw; ++k) {
            const int src = j + k - g.pad;
            if (src >= 0 && src < g.lin) d(r, c * g.lin + src) += dp(r * g.lout + j, c * g.kw + k);
          }
  }
}

void ConvNet::Init(const NoiseSource& noise, uint64_t* block, float* p) const {
  for (int l = 0; l < layers(); ++l) {
    const Layer g = LayerOf(shape_, l);
    float* w = p + LayerOffset(l);
    const int weights = g.cout * g.cin * g.kw;
    noise.Fill(0, (*block)++, w, static_cast<size_t>(weights));
    const double scale = std::sqrt(2.0 / static_cast<double>(g.cin * g.kw));
    for (int k = 0; k < weights; ++k) w[k] = static_cast<float>(w[k] * scale);
    for (int k = 0; k < g.cout; ++k) w[weights + k] = 0.0f;
  }
}

}  // namespace strider::common
