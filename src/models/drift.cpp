#include "dwell/models/drift.hpp"

#include <fmt/format.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <optional>
#include <string_view>
#include <utility>

#include "dwell/error.hpp"
#include "dwell/math/validate.hpp"

namespace dwell::models {
namespace {

using dwell::detail::Fail;  // one line: "LinearDrift: A = 2x3 is invalid; expected a square matrix ..."
using dwell::detail::RequireStateDim;

/// "0.5 I3" when A is a multiple of the identity, else the rows.
std::string FormatMatrix(const Mat& A) {
  if (const std::optional<double> k = dwell::detail::ScalarOf(A)) return fmt::format("{} I{}", *k, A.rows());
  return dwell::detail::FormatMatrix(A);
}

}  // namespace

ZeroDrift::ZeroDrift(int dim) : dim_(dim) { RequireStateDim("ZeroDrift", dim); }

void ZeroDrift::Evaluate(const Vec& /*x*/, double /*t*/, Vec& f) const { ZeroEntries(dim_, f); }

std::string ZeroDrift::Describe() const { return fmt::format("zero drift (single integrator), n = {}", dim_); }

LinearDrift::LinearDrift(Mat A) : A_(std::move(A)), lipschitz_(0.0), diagonal_(false) {
  constexpr std::string_view kWhere = "LinearDrift";
  if (A_.rows() != A_.cols() || A_.rows() < 1) {
    Fail(kWhere, "A", fmt::format("{}x{}", A_.rows(), A_.cols()),
         fmt::format("a square matrix with 1 to {} (kMaxStateDim) rows", kMaxStateDim));
  }
  if (!A_.allFinite()) Fail(kWhere, "A", FormatMatrix(A_), "finite entries");
  // ‖Ax − Ay‖ ≤ ‖A‖₂ ‖x − y‖, and equality holds along the top right singular vector:
  // the smallest c of (3-19) / (4-9) for this drift.
  const Eigen::JacobiSVD<Mat> svd(A_);
  lipschitz_ = svd.singularValues()(0);
  diagonal_entries_ = A_.diagonal();
  diagonal_ = true;
  for (Eigen::Index r = 0; r < A_.rows(); ++r) {
    for (Eigen::Index c = 0; c < A_.cols(); ++c) diagonal_ = diagonal_ && (r == c || A_(r, c) == 0.0);
  }
}

// Explicit loops over n (ForEachEntry): on the simulator's hot path (9 calls
// per tick) they cost a fraction of Eigen's runtime-sized product. f may alias x.
void LinearDrift::Evaluate(const Vec& x, double /*t*/, Vec& f) const {
  const Eigen::Index n = A_.rows();
  if (diagonal_) {
    f.resize(n);
    const double* a = diagonal_entries_.data();
    const double* in = x.data();
    double* out = f.data();
    ForEachEntry(n, [&](Eigen::Index i) { out[i] = a[i] * in[i]; });
    return;
  }
  double out[kMaxStateDim];
  ForEachEntry(n, [&](Eigen::Index i) {
    double sum = 0.0;
    ForEachEntry(n, [&](Eigen::Index j) { sum += A_(i, j) * x[j]; });
    out[i] = sum;
  });
  f.resize(n);
  ForEachEntry(n, [&](Eigen::Index i) { f[i] = out[i]; });
}

std::string LinearDrift::Describe() const { return "linear A = " + FormatMatrix(A_); }

FunctionDrift::FunctionDrift(int dim, Function f, double lipschitz_constant, std::string description)
    : dim_(dim), f_(std::move(f)), lipschitz_(lipschitz_constant), description_(std::move(description)) {
  constexpr std::string_view kWhere = "FunctionDrift";
  RequireStateDim(kWhere, dim);
  if (!f_) Fail(kWhere, "f", "empty", "a callable");
  if (!std::isfinite(lipschitz_) || lipschitz_ < 0.0) {
    Fail(kWhere, "lipschitz_constant", fmt::format("{}", lipschitz_), "a finite number >= 0");
  }
  if (description_.empty()) description_ = fmt::format("user drift, n = {}, c = {}", dim_, lipschitz_);
}

void FunctionDrift::Evaluate(const Vec& x, double t, Vec& f) const {
  f.resize(dim_);
  f_(x, t, f);
}

}  // namespace dwell::models
