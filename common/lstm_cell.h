// The LSTM cell of the A3C recurrent actor, in double, forward and backward
// by hand on Eigen, over one block of a flat parameter vector. Rows are
// environments stepped together. One step, input x (n), state (h, c) (H each):
//
//   z  = Wx x + Wh h + b                  (4H), gate blocks in order [i | f | g | o]
//   i = sig(z_i)  f = sig(z_f)  g = tanh(z_g)  o = sig(z_o)
//   c' = f * c + i * g ;  h' = o * tanh(c')
//
// with sig(v) = 0.5 + 0.5 tanh(0.5 v). Block layout (the ES LSTM policy's):
//   [Wx: 4H x n, row-major][Wh: 4H x H, row-major][b: 4H]
//
// Thread-safety: const methods only; caches live with the caller.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Dense>

#include "common/noise.h"

namespace strider::common {

class LstmCell {
 public:
  LstmCell() = default;
  // input n >= 1, size H >= 1; the block starts at `offset`.
  LstmCell(int input, int size, int offset);

  int input() const { return n_; }
  int size() const { return h_; }
  int offset() const { return offset_; }
  int num_params() const { return 4 * h_ * (n_ + h_ + 1); }

  // What one step's backward pass needs (E rows each).
  struct Cache {
    Eigen::MatrixXd x, h_prev, c_prev;  // the step's inputs
    Eigen::MatrixXd gates;              // E x 4H: i, f, g, o after their activations
    Eigen::MatrixXd tanh_c;             // tanh(c')
  };

  // One step of E rows: x (E x n), h, c (E x H) -> h_out, c_out (E x H; may
  // not alias the inputs). With cache non-null, keeps what Backward needs.
  void Step(const std::vector<double>& p, const Eigen::MatrixXd& x, const Eigen::MatrixXd& h,
            const Eigen::MatrixXd& c, Eigen::MatrixXd* h_out, Eigen::MatrixXd* c_out,
            Cache* cache) const;

  // The same split in two, for a wide input seen at many steps at once: its
  // projection x Wx^T (rows x 4H) for every row in one product, then a step
  // from E rows of it (Step is exactly this, bit for bit). The cache of
  // StepFromProjection holds no x: its Backward must be given dz_out, and
  // the rows' BackwardInput done by the caller.
  Eigen::MatrixXd ProjectInput(const std::vector<double>& p, const Eigen::MatrixXd& x) const;
  void StepFromProjection(const std::vector<double>& p, Eigen::MatrixXd zx,
                          const Eigen::MatrixXd& h, const Eigen::MatrixXd& c,
                          Eigen::MatrixXd* h_out, Eigen::MatrixXd* c_out, Cache* cache) const;

  // The backward pass of one step: given d loss / d h' and d loss / d c'
  // (E x H), adds d loss / d (Wx, Wh, b) to grad (all num_params) and returns
  // d loss / d h and d loss / d c of the step's input state. With dz_out
  // non-null, Wx's part is left out and d loss / d z (E x 4H) returned
  // instead, for BackwardInput.
  void Backward(const std::vector<double>& p, const Cache& cache, const Eigen::MatrixXd& dh_out,
                const Eigen::MatrixXd& dc_out, std::vector<double>* grad, Eigen::MatrixXd* dh_prev,
                Eigen::MatrixXd* dc_prev, Eigen::MatrixXd* dz_out = nullptr) const;
  // Wx's part for many rows at once: adds dz^T x to Wx's gradient and returns
  // d loss / d x = dz Wx (rows x n), given the rows' inputs and their d z.
  void BackwardInput(const std::vector<double>& p, const Eigen::MatrixXd& x,
                     const Eigen::MatrixXd& dz, std::vector<double>* grad,
                     Eigen::MatrixXd* dx) const;

  // Wx ~ N(0, 1/n) and Wh ~ N(0, 1/H) from noise.Fill(0, *block, ...) (one
  // block number each, incremented), b = 0 except the forget block = 1 (the
  // cell starts by keeping its memory). p points at the whole vector.
  void Init(const NoiseSource& noise, uint64_t* block, float* p) const;

 private:
  int n_ = 0, h_ = 0, offset_ = 0;
};

}  // namespace strider::common
