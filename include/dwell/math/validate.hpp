#pragma once
// Construction-time input checks shared by every layer (never on the per-tick
// path). Each failure is one line naming where, the parameter, its value and
// the rule, e.g.
//   "Theorem 3.1 (3-17): V_M = -1 is invalid; expected > 0",
//   "holonomic tracking controller (3-10): k1 = [[1, 0], [0, -1]] is invalid;
//    expected symmetric positive definite (min eigenvalue -1)".

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>

#include "dwell/error.hpp"
#include "dwell/math/vector.hpp"

namespace dwell::detail {

[[noreturn]] inline void Fail(std::string_view where, std::string_view name, std::string_view value,
                              std::string_view expected) {
  throw InvalidParameter(std::string(name),
                         fmt::format("{}: {} = {} is invalid; expected {}", where, name, value, expected));
}

[[noreturn]] inline void Fail(std::string_view where, std::string_view name, double value,
                              std::string_view expected) {
  Fail(where, name, fmt::format("{}", value), expected);
}

inline std::string FormatMatrix(const Mat& m) {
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

inline void RequireFinite(std::string_view where, std::string_view name, double value) {
  if (!std::isfinite(value)) Fail(where, name, fmt::format("{}", value), "a finite number");
}
inline void RequirePositive(std::string_view where, std::string_view name, double value) {
  RequireFinite(where, name, value);
  if (!(value > 0.0)) Fail(where, name, fmt::format("{}", value), "> 0");
}
inline void RequireNonNegative(std::string_view where, std::string_view name, double value) {
  RequireFinite(where, name, value);
  if (!(value >= 0.0)) Fail(where, name, fmt::format("{}", value), ">= 0");
}
/// value <= limit, where limit is the parameter `limit_name`.
inline void RequireAtMost(std::string_view where, std::string_view name, double value, std::string_view limit_name,
                          double limit) {
  if (!(value <= limit)) Fail(where, name, value, fmt::format("<= {} = {}", limit_name, limit));
}
inline void RequireLess(std::string_view where, std::string_view name, double value, std::string_view limit_name,
                        double limit) {
  if (!(value < limit)) Fail(where, name, value, fmt::format("< {} = {}", limit_name, limit));
}

/// Runs `check` (which throws InvalidParameter) and turns it into the
/// IsValid(std::string* error) convention.
template <class Check>
bool CatchInvalid(Check&& check, std::string* error) {
  try {
    check();
  } catch (const InvalidParameter& e) {
    if (error != nullptr) *error = e.what();
    return false;
  }
  if (error != nullptr) error->clear();
  return true;
}

/// A state dimension n in min_dim..kMaxStateDim, reported as the parameter "dim".
inline void RequireStateDim(std::string_view where, int dim, int min_dim = 1) {
  if (dim < min_dim || dim > kMaxStateDim) {
    Fail(where, "dim", std::to_string(dim), fmt::format("an integer in {}..{} (kMaxStateDim)", min_dim, kMaxStateDim));
  }
}

inline void RequireDimension(std::string_view where, std::string_view name, int dim) {
  if (dim < 1 || dim > kMaxStateDim)
    Fail(where, name, fmt::format("{}", dim), fmt::format("1 <= {} <= kMaxStateDim = {}", name, kMaxStateDim));
}

struct GainEigenvalues {
  double min;
  double max;
};

/// K square, finite, symmetric (to 1e-12 relative) and positive definite; and
/// K.rows() == expected_dim when expected_dim >= 0.
inline GainEigenvalues RequireSymmetricPositiveDefinite(std::string_view where, std::string_view name, const Mat& K,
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

/// k when K = k I exactly (a scalar gain), else nothing: lets a per-tick
/// computation replace K x by k x, which gives the same values (the product's
/// off-diagonal terms are exact zeros).
inline std::optional<double> ScalarOf(const Mat& K) {
  if (K.rows() < 1 || K.rows() != K.cols() || K != K(0, 0) * Mat::Identity(K.rows(), K.cols())) return std::nullopt;
  return K(0, 0);
}

/// k I_dim for a scalar gain k > 0.
inline Mat ScalarGain(std::string_view where, std::string_view name, int dim, double k) {
  RequireDimension(where, "dim", dim);
  RequirePositive(where, name, k);
  return Mat::Identity(dim, dim) * k;
}

}  // namespace dwell::detail
