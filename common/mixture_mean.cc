#include "common/mixture_mean.h"

#include <cassert>
#include <utility>

namespace strider::common {
namespace {

using Expert = MixtureMean::Trace::Expert;

std::vector<int> HeadWidths(const MixtureMeanShape& s) {
  std::vector<int> w{s.input + s.cell};
  w.insert(w.end(), s.head_hidden.begin(), s.head_hidden.end());
  w.push_back(s.output);
  return w;
}

// One expert over E sequences: its input u's projection by Wx for every row
// in one product, the cell through time, all sequences side by side (the
// state 0 after an episode end), then its head on [u ; h'] of every row.
void ExpertForward(const LstmCell& cell, const DenseNet& head, Unit output_unit,
                   const std::vector<double>& p, const Eigen::MatrixXd& u, int steps,
                   const std::vector<bool>& ends, Eigen::MatrixXd h, Eigen::MatrixXd c,
                   Expert* tr) {
  const int rows = static_cast<int>(u.rows()), n = static_cast<int>(u.cols()), hs = cell.size();
  const int envs = rows / steps;
  auto row = [steps](int e, int t) { return e * steps + t; };
  tr->zx = cell.ProjectInput(p, u);
  tr->caches.resize(static_cast<size_t>(steps));
  Eigen::MatrixXd in(rows, n + hs), z(envs, 4 * hs), h_next, c_next;
  in.leftCols(n) = u;
  for (int t = 0; t < steps; ++t) {
    for (int e = 0; e < envs; ++e) z.row(e) = tr->zx.row(row(e, t));
    cell.StepFromProjection(p, z, h, c, &h_next, &c_next, &tr->caches[static_cast<size_t>(t)]);
    for (int e = 0; e < envs; ++e) {
      in.row(row(e, t)).tail(hs) = h_next.row(e);
      if (ends[static_cast<size_t>(row(e, t))]) {  // the next episode starts at 0
        h_next.row(e).setZero();
        c_next.row(e).setZero();
      }
    }
    std::swap(h, h_next);
    std::swap(c, c_next);
  }
  head.Forward(p, in, output_unit, &tr->head);
}

// Its backward pass, given d loss / d its head's output (after the output
// unit): adds the head's and the cell's gradient (through time, truncated at
// each sequence's start and at episode ends) to grad and returns d loss / d u
// (rows x n: through the head's x-columns and through Wx).
Eigen::MatrixXd ExpertBackward(const LstmCell& cell, const DenseNet& head, Unit output_unit,
                               const std::vector<double>& p, const Expert& tr, int steps,
                               const std::vector<bool>& ends, const Eigen::MatrixXd& d_out,
                               std::vector<double>* grad) {
  const Eigen::MatrixXd& in = tr.head.front();
  const int rows = static_cast<int>(in.rows()), hs = cell.size();
  const int n = static_cast<int>(in.cols()) - hs, envs = rows / steps;
  auto row = [steps](int e, int t) { return e * steps + t; };
  Eigen::MatrixXd d_in;
  head.Backward(p, tr.head, (d_out.array() * UnitSlope(output_unit, tr.head.back())).matrix(), grad,
                &d_in);
  // d h'_t = the head's + the next step's (unless an episode ended at t: the
  // next step started from a constant 0).
  Eigen::MatrixXd dh = Eigen::MatrixXd::Zero(envs, hs), dc = dh, dh_out(envs, hs), dh_prev, dc_prev;
  Eigen::MatrixXd dz, dz_all(rows, 4 * hs);
  for (int t = steps; t-- > 0;) {
    for (int e = 0; e < envs; ++e) dh_out.row(e) = d_in.row(row(e, t)).tail(hs) + dh.row(e);
    cell.Backward(p, tr.caches[static_cast<size_t>(t)], dh_out, dc, grad, &dh_prev, &dc_prev, &dz);
    for (int e = 0; e < envs; ++e) dz_all.row(row(e, t)) = dz.row(e);
    if (t == 0) break;  // the initial state is a constant
    for (int e = 0; e < envs; ++e) {
      if (ends[static_cast<size_t>(row(e, t - 1))]) {
        dh_prev.row(e).setZero();
        dc_prev.row(e).setZero();
      }
    }
    std::swap(dh, dh_prev);
    std::swap(dc, dc_prev);
  }
  Eigen::MatrixXd du;
  cell.BackwardInput(p, in.leftCols(n), dz_all, grad, &du);
  return du + d_in.leftCols(n);
}

}  // namespace

MixtureMean::MixtureMean(MixtureMeanShape shape, int offset)
    : shape_(std::move(shape)), offset_(offset) {
  const int n = shape_.input, hs = shape_.cell;
  assert(n >= 1 && hs >= 1 && shape_.output >= 1 && shape_.gate_hidden >= 1);
  cell_a_ = LstmCell(n, hs, offset_);
  head_a_ = DenseNet(HeadWidths(shape_), offset_ + cell_a_.num_params(), shape_.hidden_unit);
  cell_b_ = LstmCell(n, hs, b_offset());
  head_b_ = DenseNet(HeadWidths(shape_), b_offset() + cell_b_.num_params(), shape_.hidden_unit);
  gate_ = DenseNet({n, shape_.gate_hidden, 1}, gate_offset(), Unit::kTanh);
  size_ = gate_offset() + gate_.size() - offset_;
}

void MixtureMean::Init(const NoiseSource& noise, uint64_t* block, float* p) const {
  cell_a_.Init(noise, block, p);
  head_a_.Init(noise, block, 0.01, p);
  cell_b_.Init(noise, block, p);
  head_b_.Init(noise, block, 0.01, p);
  for (int k = 0; k < shape_.input; ++k) {
    p[scale_offset() + k] = 1.0f;
    p[shift_offset() + k] = 0.0f;
  }
  gate_.Init(noise, block, 1.0, p);
}

Eigen::MatrixXd MixtureMean::InputB(const std::vector<double>& p, const Eigen::MatrixXd& x,
                                    Eigen::ArrayXXd* inside) const {
  const int n = shape_.input;
  Eigen::Map<const Eigen::RowVectorXd> scale(p.data() + scale_offset(), n);
  Eigen::Map<const Eigen::RowVectorXd> shift(p.data() + shift_offset(), n);
  const Eigen::ArrayXXd v = (x.array().rowwise() * scale.array()).rowwise() + shift.array();
  if (inside != nullptr) *inside = (v > -5.0 && v < 5.0).cast<double>();
  return v.max(-5.0).min(5.0).matrix();
}

void MixtureMean::Step(const std::vector<double>& p, const Eigen::MatrixXd& x, Eigen::MatrixXd* h,
                       Eigen::MatrixXd* c, Eigen::MatrixXd* mean) const {
  const int n = shape_.input, hs = shape_.cell;
  const Eigen::MatrixXd xb = InputB(p, x, nullptr);
  Eigen::MatrixXd ha, ca, hb, cb;
  cell_a_.Step(p, x, h->leftCols(hs), c->leftCols(hs), &ha, &ca, nullptr);
  cell_b_.Step(p, xb, h->rightCols(hs), c->rightCols(hs), &hb, &cb, nullptr);
  h->leftCols(hs) = ha;
  h->rightCols(hs) = hb;
  c->leftCols(hs) = ca;
  c->rightCols(hs) = cb;
  if (mean == nullptr) return;
  std::vector<Eigen::MatrixXd> acts, gate;
  Eigen::MatrixXd in(x.rows(), n + hs);
  in << x, ha;
  head_a_.Forward(p, in, shape_.output_unit, &acts);
  const Eigen::MatrixXd aa = std::move(acts.back());
  in << xb, hb;
  head_b_.Forward(p, in, shape_.output_unit, &acts);
  gate_.Forward(p, x, Unit::kTanh, &gate);
  const Eigen::ArrayXd g = 0.5 + 0.5 * gate.back().col(0).array();
  *mean = aa + ((acts.back() - aa).array().colwise() * g).matrix();
}

void MixtureMean::Forward(const std::vector<double>& p, const Eigen::MatrixXd& x, int steps,
                          const std::vector<bool>& ends, const Eigen::MatrixXd& h0,
                          const Eigen::MatrixXd& c0, Trace* trace, Eigen::MatrixXd* mean,
                          Eigen::MatrixXd* h_rows) const {
  const int hs = shape_.cell;
  assert(steps > 0 && x.rows() % steps == 0 && static_cast<int>(ends.size()) == x.rows());
  assert(h0.rows() == x.rows() / steps && h0.cols() == 2 * hs && c0.cols() == 2 * hs);
  trace->steps = steps;
  trace->ends = ends;
  const Eigen::MatrixXd xb = InputB(p, x, &trace->inside);
  ExpertForward(cell_a_, head_a_, shape_.output_unit, p, x, steps, ends, h0.leftCols(hs),
                c0.leftCols(hs), &trace->a);
  ExpertForward(cell_b_, head_b_, shape_.output_unit, p, xb, steps, ends, h0.rightCols(hs),
                c0.rightCols(hs), &trace->b);
  gate_.Forward(p, x, Unit::kTanh, &trace->gate);
  const Eigen::MatrixXd& aa = trace->a.head.back();
  const Eigen::ArrayXd g = 0.5 + 0.5 * trace->gate.back().col(0).array();
  *mean = aa + ((trace->b.head.back() - aa).array().colwise() * g).matrix();
  h_rows->resize(x.rows(), 2 * hs);
  h_rows->leftCols(hs) = trace->a.head.front().rightCols(hs);
  h_rows->rightCols(hs) = trace->b.head.front().rightCols(hs);
}

void MixtureMean::Backward(const std::vector<double>& p, const Trace& trace,
                           const Eigen::MatrixXd& d_mean, std::vector<double>* grad) const {
  const int n = shape_.input;
  const Eigen::MatrixXd& aa = trace.a.head.back();
  const Eigen::MatrixXd& ab = trace.b.head.back();
  const Eigen::ArrayXd t = trace.gate.back().col(0).array();
  const Eigen::ArrayXd g = 0.5 + 0.5 * t;
  // mean = aA + g (aB - aA): d aA = (1 - g) d mean, d aB = g d mean, d g =
  // sum_k d mean_k (aB_k - aA_k), and g = (1 + t) / 2 with t the gate's tanh.
  const Eigen::ArrayXd dg = (d_mean.array() * (ab - aa).array()).rowwise().sum();
  gate_.Backward(p, trace.gate, (0.5 * dg * (1.0 - t.square())).matrix(), grad, nullptr);
  ExpertBackward(cell_a_, head_a_, shape_.output_unit, p, trace.a, trace.steps, trace.ends,
                 (d_mean.array().colwise() * (1.0 - g)).matrix(), grad);
  const Eigen::MatrixXd dxb =
      ExpertBackward(cell_b_, head_b_, shape_.output_unit, p, trace.b, trace.steps, trace.ends,
                     (d_mean.array().colwise() * g).matrix(), grad);
  // xB = clamp(x * scale + shift): through the clamp where it does not hold.
  const Eigen::ArrayXXd dv = dxb.array() * trace.inside;
  const Eigen::ArrayXXd x = trace.a.head.front().leftCols(n).array();
  Eigen::Map<Eigen::RowVectorXd>(grad->data() + scale_offset(), n) +=
      (dv * x).colwise().sum().matrix();
  Eigen::Map<Eigen::RowVectorXd>(grad->data() + shift_offset(), n) += dv.colwise().sum().matrix();
}

}  // namespace strider::common
