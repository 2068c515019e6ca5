#include "common/dense_net.h"

#include <cassert>
#include <cmath>
#include <utility>

namespace strider::common {
namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

}  // namespace

Eigen::MatrixXd ApplyUnit(Unit unit, const Eigen::MatrixXd& z) {
  switch (unit) {
    case Unit::kTanh:
      return z.array().tanh().matrix();
    case Unit::kLeakyRelu:
      return (z.array() > 0).select(z, static_cast<double>(kLeakySlope) * z);
    case Unit::kSoftsign:
      return (z.array() / (1.0 + z.array().abs())).matrix();
    case Unit::kLinear:
      break;
  }
  return z;
}

Eigen::ArrayXXd UnitSlope(Unit unit, const Eigen::MatrixXd& y) {
  switch (unit) {
    case Unit::kTanh:
      return 1.0 - y.array().square();
    case Unit::kLeakyRelu:
      return (y.array() > 0)
          .select(Eigen::ArrayXXd::Ones(y.rows(), y.cols()),
                  Eigen::ArrayXXd::Constant(y.rows(), y.cols(), static_cast<double>(kLeakySlope)));
    case Unit::kSoftsign:
      return (1.0 - y.array().abs()).square();
    case Unit::kLinear:
      break;
  }
  return Eigen::ArrayXXd::Ones(y.rows(), y.cols());
}

DenseNet::DenseNet(std::vector<int> widths, int offset, Unit hidden_unit)
    : widths_(std::move(widths)), offset_(offset), hidden_unit_(hidden_unit) {
  assert(widths_.size() >= 2);
  for (size_t l = 0; l + 1 < widths_.size(); ++l)
    size_ += widths_[l + 1] * widths_[l] + widths_[l + 1];
}

void DenseNet::Forward(const std::vector<double>& p, const Eigen::MatrixXd& x, Unit output_unit,
                       std::vector<Eigen::MatrixXd>* acts) const {
  acts->resize(widths_.size());
  (*acts)[0] = x;
  int off = offset_;
  const size_t layers = widths_.size() - 1;
  for (size_t l = 0; l < layers; ++l) {
    const int in = widths_[l], out = widths_[l + 1];
    Eigen::Map<const RowMajor> w(p.data() + off, out, in);
    Eigen::Map<const Eigen::VectorXd> b(p.data() + off + out * in, out);
    Eigen::MatrixXd z = (*acts)[l] * w.transpose();
    z.rowwise() += b.transpose();
    (*acts)[l + 1] = ApplyUnit(l + 1 < layers ? hidden_unit_ : output_unit, z);
    off += out * in + out;
  }
}

void DenseNet::Backward(const std::vector<double>& p, const std::vector<Eigen::MatrixXd>& acts,
                        Eigen::MatrixXd d, std::vector<double>* grad,
                        Eigen::MatrixXd* d_input) const {
  const size_t layers = widths_.size() - 1;
  std::vector<int> offsets(layers);
  int off = offset_;
  for (size_t l = 0; l < layers; ++l) {
    offsets[l] = off;
    off += widths_[l + 1] * widths_[l] + widths_[l + 1];
  }
  for (size_t l = layers; l-- > 0;) {
    const int in = widths_[l], out = widths_[l + 1];
    Eigen::Map<RowMajor> gw(grad->data() + offsets[l], out, in);
    Eigen::Map<Eigen::VectorXd> gb(grad->data() + offsets[l] + out * in, out);
    gw += d.transpose() * acts[l];
    gb += d.colwise().sum().transpose();
    Eigen::Map<const RowMajor> w(p.data() + offsets[l], out, in);
    if (l == 0) {
      if (d_input != nullptr) *d_input = d * w;  // the input has no activation
      break;
    }
    const Eigen::MatrixXd da = d * w;  // through the layer's input, a hidden unit's output
    d = (da.array() * UnitSlope(hidden_unit_, acts[l])).matrix();
  }
}

void DenseNet::Init(const NoiseSource& noise, uint64_t* block, double output_scale,
                    float* p) const {
  int off = offset_;
  for (size_t l = 0; l + 1 < widths_.size(); ++l) {
    const int in = widths_[l], out = widths_[l + 1];
    noise.Fill(0, (*block)++, p + off, static_cast<size_t>(out * in));
    double scale = 1.0 / std::sqrt(static_cast<double>(in));
    if (l + 2 == widths_.size()) scale *= output_scale;
    for (int k = 0; k < out * in; ++k) p[off + k] = static_cast<float>(p[off + k] * scale);
    off += out * in + out;  // biases stay 0 (the caller's vector starts at 0)
  }
}

}  // namespace strider::common
