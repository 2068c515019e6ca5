#pragma once
// Eigen views of the policies' flat float buffers (no copies): a row-major
// weight matrix inside the parameter vector, and input/output vectors. The
// ES policies (common/mlp.cc, common/lstm_policy.cc) compute through these.

#include <Eigen/Core>

namespace strider::common {

using RowMajorMap =
    Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;
using ConstVecMap = Eigen::Map<const Eigen::VectorXf>;
using VecMap = Eigen::Map<Eigen::VectorXf>;

}  // namespace strider::common
