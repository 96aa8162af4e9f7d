#include "dwell/math/validate.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace dwell::detail {

void Fail(std::string_view where, std::string_view name, std::string_view value, std::string_view expected) {
  throw InvalidParameter(std::string(name),
                         fmt::format("{}: {} = {} is invalid; expected {}", where, name, value, expected));
}

void Fail(std::string_view where, std::string_view name, double value, std::string_view expected) {
  Fail(where, name, fmt::format("{}", value), expected);
}

std::string FormatMatrix(const Mat& m) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    out += i == 0 ? "[" : ", [";
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      if (j > 0) out += ", ";
      out += fmt::format("{}", m(i, j));
    }
    out += "]";
  }
  return out + "]";
}

void FailLimit(std::string_view where, std::string_view name, double value, std::string_view relation,
               std::string_view limit_name, double limit) {
  Fail(where, name, value, fmt::format("{} {} = {}", relation, limit_name, limit));
}

void RequireStateDim(std::string_view where, int dim, int min_dim) {
  if (dim < min_dim || dim > kMaxStateDim) {
    Fail(where, "dim", std::to_string(dim), fmt::format("an integer in {}..{} (kMaxStateDim)", min_dim, kMaxStateDim));
  }
}

void RequireDimension(std::string_view where, std::string_view name, int dim) {
  if (dim < 1 || dim > kMaxStateDim)
    Fail(where, name, fmt::format("{}", dim), fmt::format("1 <= {} <= kMaxStateDim = {}", name, kMaxStateDim));
}

GainEigenvalues RequireSymmetricPositiveDefinite(std::string_view where, std::string_view name, const Mat& K,
                                                 int expected_dim) {
  if (K.rows() != K.cols() || K.rows() < 1)
    Fail(where, name, fmt::format("a {}x{} matrix", K.rows(), K.cols()), "a non-empty square matrix");
  if (expected_dim >= 0 && K.rows() != expected_dim)
    Fail(where, name, fmt::format("a {}x{} matrix", K.rows(), K.cols()),
         fmt::format("{}x{} (the state dimension)", expected_dim, expected_dim));
  if (!K.allFinite()) Fail(where, name, FormatMatrix(K), "finite entries");
  const double scale = std::max(1.0, K.cwiseAbs().maxCoeff());
  if ((K - K.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale)
    Fail(where, name, FormatMatrix(K), "a symmetric matrix");
  const Eigen::SelfAdjointEigenSolver<Mat> eig(K, Eigen::EigenvaluesOnly);
  const GainEigenvalues ev{eig.eigenvalues().minCoeff(), eig.eigenvalues().maxCoeff()};
  if (!(ev.min > 0.0))
    Fail(where, name, FormatMatrix(K), fmt::format("symmetric positive definite (min eigenvalue {})", ev.min));
  return ev;
}

std::optional<double> ScalarOf(const Mat& K) {
  if (K.rows() < 1 || K.rows() != K.cols() || K != K(0, 0) * Mat::Identity(K.rows(), K.cols())) return std::nullopt;
  return K(0, 0);
}

Mat ScalarGain(std::string_view where, std::string_view name, int dim, double k) {
  RequireDimension(where, "dim", dim);
  RequirePositive(where, name, k);
  return Mat::Identity(dim, dim) * k;
}

}  // namespace dwell::detail
