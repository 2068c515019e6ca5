#include "common/lstm_cell.h"

#include <cassert>
#include <cmath>
#include <utility>

namespace strider::common {
namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

}  // namespace

LstmCell::LstmCell(int input, int size, int offset) : n_(input), h_(size), offset_(offset) {
  assert(n_ >= 1 && h_ >= 1);
}

void LstmCell::Step(const std::vector<double>& p, const Eigen::MatrixXd& x,
                    const Eigen::MatrixXd& h, const Eigen::MatrixXd& c, Eigen::MatrixXd* h_out,
                    Eigen::MatrixXd* c_out, Cache* cache) const {
  StepFromProjection(p, ProjectInput(p, x), h, c, h_out, c_out, cache);
  if (cache != nullptr) cache->x = x;
}

Eigen::MatrixXd LstmCell::ProjectInput(const std::vector<double>& p,
                                       const Eigen::MatrixXd& x) const {
  Eigen::Map<const RowMajor> wx(p.data() + offset_, 4 * h_, n_);
  return x * wx.transpose();
}

void LstmCell::StepFromProjection(const std::vector<double>& p, Eigen::MatrixXd z,
                                  const Eigen::MatrixXd& h, const Eigen::MatrixXd& c,
                                  Eigen::MatrixXd* h_out, Eigen::MatrixXd* c_out,
                                  Cache* cache) const {
  const int g4 = 4 * h_;
  Eigen::Map<const RowMajor> wh(p.data() + offset_ + g4 * n_, g4, h_);
  Eigen::Map<const Eigen::VectorXd> b(p.data() + offset_ + g4 * (n_ + h_), g4);
  z.noalias() += h * wh.transpose();
  z.rowwise() += b.transpose();
  // sig(v) = 0.5 + 0.5 tanh(0.5 v) on the i, f and o blocks; tanh on g.
  Eigen::MatrixXd gates(z.rows(), g4);
  gates.leftCols(2 * h_) = (0.5 + 0.5 * (0.5 * z.leftCols(2 * h_).array()).tanh()).matrix();
  gates.middleCols(2 * h_, h_) = z.middleCols(2 * h_, h_).array().tanh().matrix();
  gates.rightCols(h_) = (0.5 + 0.5 * (0.5 * z.rightCols(h_).array()).tanh()).matrix();
  const auto i = gates.leftCols(h_).array(), f = gates.middleCols(h_, h_).array();
  const auto g = gates.middleCols(2 * h_, h_).array(), o = gates.rightCols(h_).array();
  *c_out = (f * c.array() + i * g).matrix();
  Eigen::MatrixXd tanh_c = c_out->array().tanh().matrix();
  *h_out = (o * tanh_c.array()).matrix();
  if (cache != nullptr) {
    cache->x.resize(0, 0);
    cache->h_prev = h;
    cache->c_prev = c;
    cache->gates = std::move(gates);
    cache->tanh_c = std::move(tanh_c);
  }
}

void LstmCell::Backward(const std::vector<double>& p, const Cache& k, const Eigen::MatrixXd& dh_out,
                        const Eigen::MatrixXd& dc_out, std::vector<double>* grad,
                        Eigen::MatrixXd* dh_prev, Eigen::MatrixXd* dc_prev,
                        Eigen::MatrixXd* dz_out) const {
  const int g4 = 4 * h_;
  const auto i = k.gates.leftCols(h_).array(), f = k.gates.middleCols(h_, h_).array();
  const auto g = k.gates.middleCols(2 * h_, h_).array(), o = k.gates.rightCols(h_).array();
  const auto tc = k.tanh_c.array();
  // Through h' = o * tanh(c') into c', then c' = f * c + i * g.
  const Eigen::ArrayXXd dc = dc_out.array() + dh_out.array() * o * (1.0 - tc.square());
  Eigen::MatrixXd dz(k.gates.rows(), g4);
  dz.leftCols(h_) = (dc * g * i * (1.0 - i)).matrix();
  dz.middleCols(h_, h_) = (dc * k.c_prev.array() * f * (1.0 - f)).matrix();
  dz.middleCols(2 * h_, h_) = (dc * i * (1.0 - g.square())).matrix();
  dz.rightCols(h_) = (dh_out.array() * tc * o * (1.0 - o)).matrix();
  Eigen::Map<RowMajor> gwx(grad->data() + offset_, g4, n_);
  Eigen::Map<RowMajor> gwh(grad->data() + offset_ + g4 * n_, g4, h_);
  Eigen::Map<Eigen::VectorXd> gb(grad->data() + offset_ + g4 * (n_ + h_), g4);
  if (dz_out == nullptr) gwx.noalias() += dz.transpose() * k.x;
  gwh.noalias() += dz.transpose() * k.h_prev;
  gb += dz.colwise().sum().transpose();
  Eigen::Map<const RowMajor> wh(p.data() + offset_ + g4 * n_, g4, h_);
  *dh_prev = dz * wh;
  *dc_prev = (dc * f).matrix();
  if (dz_out != nullptr) *dz_out = std::move(dz);
}

void LstmCell::BackwardInput(const std::vector<double>& p, const Eigen::MatrixXd& x,
                             const Eigen::MatrixXd& dz, std::vector<double>* grad,
                             Eigen::MatrixXd* dx) const {
  const int g4 = 4 * h_;
  Eigen::Map<RowMajor> gwx(grad->data() + offset_, g4, n_);
  gwx.noalias() += dz.transpose() * x;
  *dx = dz * Eigen::Map<const RowMajor>(p.data() + offset_, g4, n_);
}

void LstmCell::Init(const NoiseSource& noise, uint64_t* block, float* p) const {
  const int g4 = 4 * h_;
  float* wx = p + offset_;
  float* wh = wx + g4 * n_;
  float* b = wh + g4 * h_;
  noise.Fill(0, (*block)++, wx, static_cast<size_t>(g4 * n_));
  noise.Fill(0, (*block)++, wh, static_cast<size_t>(g4 * h_));
  const double sx = 1.0 / std::sqrt(static_cast<double>(n_));
  const double sh = 1.0 / std::sqrt(static_cast<double>(h_));
  for (int k = 0; k < g4 * n_; ++k) wx[k] = static_cast<float>(wx[k] * sx);
  for (int k = 0; k < g4 * h_; ++k) wh[k] = static_cast<float>(wh[k] * sh);
  for (int k = 0; k < g4; ++k) b[k] = k >= h_ && k < 2 * h_ ? 1.0f : 0.0f;
}

}  // namespace strider::common
