#pragma once
// Input checks shared by every layer. Each failure is one line naming where,
// the parameter, its value and the rule, e.g.
//   "Theorem 3.1 (3-17): V_M = -1 is invalid; expected > 0",
//   "holonomic tracking controller (3-10): k1 = [[1, 0], [0, -1]] is invalid;
//    expected symmetric positive definite (min eigenvalue -1)".
// The rest is compiled once in dwell_math (src/math/validate.cpp): the eigenvalue check
// instantiates Eigen's SelfAdjointEigenSolver, seconds of compile time in
// every file that would include it inline.

#include <cmath>
#include <optional>
#include <string>
#include <string_view>

#include "dwell/error.hpp"
#include "dwell/math/vector.hpp"

namespace dwell::detail {

[[noreturn]] void Fail(std::string_view where, std::string_view name, std::string_view value, std::string_view expected);
[[noreturn]] void Fail(std::string_view where, std::string_view name, double value, std::string_view expected);

/// "[[a, b], [c, d]]" with fmt's shortest round-trip form of each entry.
std::string FormatMatrix(const Mat& m);

// The scalar checks are inline: the theory's bounds call them on every tick
// (AffineGrowthBound, (2-40) and (3-22)), where a passing check must cost a
// compare, not a call; only the failure (Fail, above) is out of line.
inline void RequireFinite(std::string_view where, std::string_view name, double value) {
  if (!std::isfinite(value)) [[unlikely]] Fail(where, name, value, "a finite number");
}
inline void RequirePositive(std::string_view where, std::string_view name, double value) {
  RequireFinite(where, name, value);
  if (!(value > 0.0)) [[unlikely]] Fail(where, name, value, "> 0");
}
inline void RequireNonNegative(std::string_view where, std::string_view name, double value) {
  RequireFinite(where, name, value);
  if (!(value >= 0.0)) [[unlikely]] Fail(where, name, value, ">= 0");
}
/// value <= limit, where limit is the parameter `limit_name`.
[[noreturn]] void FailLimit(std::string_view where, std::string_view name, double value, std::string_view relation,
                            std::string_view limit_name, double limit);
inline void RequireAtMost(std::string_view where, std::string_view name, double value, std::string_view limit_name,
                          double limit) {
  if (!(value <= limit)) [[unlikely]] FailLimit(where, name, value, "<=", limit_name, limit);
}
inline void RequireLess(std::string_view where, std::string_view name, double value, std::string_view limit_name,
                        double limit) {
  if (!(value < limit)) [[unlikely]] FailLimit(where, name, value, "<", limit_name, limit);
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
void RequireStateDim(std::string_view where, int dim, int min_dim = 1);
void RequireDimension(std::string_view where, std::string_view name, int dim);

struct GainEigenvalues {
  double min;
  double max;
};

/// K square, finite, symmetric (to 1e-12 relative) and positive definite; and
/// K.rows() == expected_dim when expected_dim >= 0.
GainEigenvalues RequireSymmetricPositiveDefinite(std::string_view where, std::string_view name, const Mat& K,
                                                 int expected_dim);

/// k when K = k I exactly (a scalar gain), else nothing: lets a per-tick
/// computation replace K x by k x, which gives the same values (the product's
/// off-diagonal terms are exact zeros).
std::optional<double> ScalarOf(const Mat& K);

/// k I_dim for a scalar gain k > 0.
Mat ScalarGain(std::string_view where, std::string_view name, int dim, double k);

}  // namespace dwell::detail
