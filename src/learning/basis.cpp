#include "dwell/learning/basis.hpp"

#include <fmt/format.h>

#include <Eigen/SVD>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/uniform_real_distribution.hpp>
#include <cmath>

#include "dwell/math/validate.hpp"

namespace dwell::learning {
namespace {

constexpr const char* kWhere = "tanh basis (5-23)";

void RequireCount(const char* name, int value, int max_value) {
  if (value < 1 || value > max_value)
    detail::Fail(kWhere, name, std::to_string(value), fmt::format("an integer in 1..{}", max_value));
}

}  // namespace

TanhBasis::TanhBasis(const TanhBasisConfig& config) {
  RequireCount("input_dim", config.input_dim, kMaxStateDim);
  RequireCount("neurons", config.neurons, kMaxNeurons);
  detail::RequirePositive(kWhere, "input_scale", config.input_scale);
  detail::RequireNonNegative(kWhere, "bias_scale", config.bias_scale);
  boost::random::mt19937_64 rng(config.seed);
  A_.resize(config.neurons, config.input_dim);
  b_.resize(config.neurons);
  boost::random::uniform_real_distribution<double> a_draw(-config.input_scale, config.input_scale);
  for (int i = 0; i < config.neurons; ++i)
    for (int j = 0; j < config.input_dim; ++j) A_(i, j) = a_draw(rng);  // row by row
  if (config.bias_scale > 0.0) {
    boost::random::uniform_real_distribution<double> b_draw(-config.bias_scale, config.bias_scale);
    for (int i = 0; i < config.neurons; ++i) b_[i] = b_draw(rng);
  } else {
    b_.setZero();
  }
  seed_ = config.seed;
  drawn_ = true;
  input_scale_ = config.input_scale;
  bias_scale_ = config.bias_scale;
  Finish();
}

TanhBasis::TanhBasis(const Eigen::MatrixXd& input_weights, const Eigen::VectorXd& biases) {
  const auto rows = input_weights.rows(), cols = input_weights.cols();
  if (rows < 1 || rows > kMaxNeurons || cols < 1 || cols > kMaxStateDim)
    detail::Fail(kWhere, "input_weights", fmt::format("a {}x{} matrix", rows, cols),
                 fmt::format("L x n with 1 <= L <= {} and 1 <= n <= {}", kMaxNeurons, kMaxStateDim));
  if (!input_weights.allFinite()) detail::Fail(kWhere, "input_weights", "a matrix with non-finite entries", "finite entries");
  if (biases.size() != rows)
    detail::Fail(kWhere, "biases", fmt::format("{} entries", biases.size()),
                 fmt::format("{} (one per neuron, the rows of input_weights)", rows));
  if (!biases.allFinite()) detail::Fail(kWhere, "biases", "a vector with non-finite entries", "finite entries");
  A_ = input_weights;
  b_ = biases;
  Finish();
}

void TanhBasis::Finish() {
  const Eigen::MatrixXd A = A_;
  lipschitz_ = Eigen::JacobiSVD<Eigen::MatrixXd>(A).singularValues()(0);  // ‖A‖₂
  sup_norm_ = std::sqrt(static_cast<double>(size()));                    // ‖σ‖ < √(L+1)
}

void TanhBasis::Evaluate(const Vec& x, BasisVec& out) const {
  const Eigen::Index L = A_.rows();
  const Eigen::Index n = A_.cols();
  out.resize(L + 1);
  for (Eigen::Index i = 0; i < L; ++i) {
    double z = b_[i];
    ForEachEntry(n, [&](Eigen::Index j) { z += A_(i, j) * x[j]; });
    out[i] = std::tanh(z);  // (5-23): σ_i(x) = tanh(a_iᵀ x + b_i)
  }
  out[L] = 1.0;  // the bias unit
}

std::string TanhBasis::Describe() const {
  if (drawn_)
    return fmt::format("tanh basis, L = {} neurons + bias, n = {}, A ~ U[-{}, {}), b ~ U[-{}, {}), seed {}", neurons(),
                       input_dim(), input_scale_, input_scale_, bias_scale_, bias_scale_, seed_);
  return fmt::format("tanh basis, L = {} neurons + bias, n = {}, given A and b", neurons(), input_dim());
}

}  // namespace dwell::learning
