#include "dwell/learning/network.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "dwell/math/validate.hpp"

namespace dwell::learning {
namespace {

constexpr const char* kWhere = "neural network update law (5-29)";

std::string FormatDense(const Eigen::MatrixXd& m) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    out += i == 0 ? "[" : ", [";
    for (Eigen::Index j = 0; j < m.cols(); ++j) out += fmt::format("{}{}", j == 0 ? "" : ", ", m(i, j));
    out += "]";
  }
  return out + "]";
}

/// diag(Γ) after checking Γ: square of size L+1, finite, diagonal, entries > 0.
BasisVec CheckLearningRate(const Eigen::MatrixXd& gamma, int size) {
  BasisVec diagonal(size);
  if (gamma.size() == 0) {
    diagonal.setOnes();
    return diagonal;
  }
  if (gamma.rows() != size || gamma.cols() != size)
    detail::Fail(kWhere, "learning_rate", fmt::format("a {}x{} matrix", gamma.rows(), gamma.cols()),
                 fmt::format("{}x{} (L + 1, the basis size)", size, size));
  if (!gamma.allFinite()) detail::Fail(kWhere, "learning_rate", FormatDense(gamma), "finite entries");
  if (!gamma.isDiagonal(0.0)) detail::Fail(kWhere, "learning_rate", FormatDense(gamma), "a diagonal matrix");
  const double smallest = gamma.diagonal().minCoeff();
  if (!(smallest > 0.0))
    detail::Fail(kWhere, "learning_rate", FormatDense(gamma),
                 fmt::format("positive definite (min eigenvalue {})", smallest));
  diagonal = gamma.diagonal();
  return diagonal;
}

math::NormBall MakeBall(const NetworkGains& gains) {
  detail::RequirePositive(kWhere, "weight_bound", gains.weight_bound);
  detail::RequirePositive(kWhere, "projection_margin", gains.projection_margin);
  return math::NormBall(gains.weight_bound, gains.projection_margin);
}

}  // namespace

Network::Network(TanhBasis basis, const NetworkGains& gains)
    : basis_(std::move(basis)),
      gamma_(CheckLearningRate(gains.learning_rate, basis_.size())),
      ball_(MakeBall(gains)),
      k_cl_(gains.concurrent_learning_gain),
      substeps_(gains.substeps) {
  detail::RequireNonNegative(kWhere, "concurrent_learning_gain", k_cl_);
  if (substeps_ < 1) detail::Fail(kWhere, "substeps", std::to_string(substeps_), "an integer >= 1");
  gamma_min_ = gamma_.minCoeff();
  gamma_max_ = gamma_.maxCoeff();
  const int rows = basis_size(), cols = state_dim();
  projection_gamma_.resize(static_cast<Eigen::Index>(rows) * cols);
  for (int j = 0; j < cols; ++j) projection_gamma_.segment(static_cast<Eigen::Index>(j) * rows, rows) = gamma_;
}

NetworkState Network::MakeState() const {
  NetworkState state;
  state.W_hat.setZero(basis_size(), state_dim());
  return state;
}

NetworkState Network::MakeState(const Eigen::MatrixXd& initial) const {
  if (initial.rows() != basis_size() || initial.cols() != state_dim())
    detail::Fail(kWhere, "initial_weights", fmt::format("a {}x{} matrix", initial.rows(), initial.cols()),
                 fmt::format("{}x{} ((L + 1) x n)", basis_size(), state_dim()));
  if (!initial.allFinite()) detail::Fail(kWhere, "initial_weights", "a matrix with non-finite entries", "finite entries");
  const double norm = initial.norm();
  if (!(norm <= weight_bound()))
    detail::Fail(kWhere, "initial_weights", fmt::format("a matrix with |W|_F = {}", norm),
                 fmt::format("|W|_F <= weight_bound = {} (the projection's set)", weight_bound()));
  NetworkState state;
  state.W_hat = initial;
  return state;
}

void Network::Estimate(const NetworkState& state, const Vec& x, Vec& f_hat) const {
  BasisVec sigma;
  basis_.Evaluate(x, sigma);
  Estimate(state.W_hat, sigma, f_hat);
}

void Network::Estimate(const WeightMat& W_hat, const BasisVec& sigma, Vec& f_hat) {
  const Eigen::Index rows = W_hat.rows();
  f_hat.resize(W_hat.cols());
  ForEachEntry(W_hat.cols(), [&](Eigen::Index j) {
    double sum = 0.0;
    for (Eigen::Index i = 0; i < rows; ++i) sum += W_hat(i, j) * sigma[i];  // (5-24): f̂_j = Σ_i Ŵ_ij σ_i
    f_hat[j] = sum;
  });
}

std::string Network::Describe() const {
  return fmt::format("{}; Gamma in [{}, {}], W_bar = {}, k_CL = {}", basis_.Describe(), gamma_min_, gamma_max_,
                     weight_bound(), k_cl_);
}

}  // namespace dwell::learning
