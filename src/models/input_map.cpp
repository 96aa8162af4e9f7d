#include "dwell/models/input_map.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string_view>
#include <utility>

#include "dwell/math/validate.hpp"

namespace dwell::models {
namespace {

using dwell::detail::Fail;
using dwell::detail::RequireStateDim;

/// J = 0 ∈ R^{n×n} without Eigen's run-time-size set-up.
void ZeroSquare(Eigen::Index n, Mat& J) {
  J.resize(n, n);
  ForEachEntry(n, [&](Eigen::Index j) { ForEachEntry(n, [&](Eigen::Index i) { J(i, j) = 0.0; }); });
}

}  // namespace

IdentityInput::IdentityInput(int dim) : dim_(dim) { RequireStateDim("IdentityInput", dim); }

void IdentityInput::Apply(const Vec& /*x*/, const Vec& u, Vec& out) const { CopyVec(u, out); }

void IdentityInput::Evaluate(const Vec& /*x*/, Mat& B) const { B = Mat::Identity(dim_, dim_); }

void IdentityInput::ApplyJacobian(const Vec& /*x*/, const Vec& /*u*/, Mat& J) const { ZeroSquare(dim_, J); }

std::string IdentityInput::Describe() const { return fmt::format("identity (holonomic), n = {}", dim_); }

ConstantInput::ConstantInput(Mat B) : B_(std::move(B)) {
  constexpr std::string_view kWhere = "ConstantInput";
  if (B_.rows() < 1 || B_.cols() < 1 || B_.cols() > B_.rows()) {
    Fail(kWhere, "B", fmt::format("a {}x{} matrix", B_.rows(), B_.cols()),
         fmt::format("n x m with 1 <= m <= n <= {} (kMaxStateDim)", kMaxStateDim));
  }
  if (!B_.allFinite()) Fail(kWhere, "B", dwell::detail::FormatMatrix(B_), "finite entries");
}

void ConstantInput::Apply(const Vec& /*x*/, const Vec& u, Vec& out) const {
  const Eigen::Index n = B_.rows(), m = B_.cols();
  out.resize(n);
  ForEachEntry(n, [&](Eigen::Index i) {
    double sum = 0.0;
    ForEachEntry(m, [&](Eigen::Index j) { sum += B_(i, j) * u[j]; });
    out[i] = sum;
  });
}

void ConstantInput::Evaluate(const Vec& /*x*/, Mat& B) const { B = B_; }

void ConstantInput::ApplyJacobian(const Vec& /*x*/, const Vec& /*u*/, Mat& J) const { ZeroSquare(B_.rows(), J); }

std::string ConstantInput::Describe() const {
  return fmt::format("constant B = {}, n = {}, m = {}", dwell::detail::FormatMatrix(B_), B_.rows(), B_.cols());
}

UnicycleInput::UnicycleInput(int dim, Components components) : dim_(dim), components_(components) {
  constexpr std::string_view kWhere = "UnicycleInput";
  RequireStateDim(kWhere, dim, 3);
  const auto [ix, iy, ith] = components_;
  const auto in_range = [&](int i) { return i >= 0 && i < dim; };
  if (!in_range(ix) || !in_range(iy) || !in_range(ith) || ix == iy || ix == ith || iy == ith) {
    Fail(kWhere, "components", fmt::format("(x {}, y {}, theta {})", ix, iy, ith),
         fmt::format("three distinct indices in [0, {})", dim));
  }
}

void UnicycleInput::Apply(const Vec& x, const Vec& u, Vec& out) const {
  ZeroEntries(dim_, out);
  const double theta = x[components_.theta];  // unwrapped: only cos and sin are taken
  out[components_.x] = u[0] * std::cos(theta);  // (2-3) first column: v1 cos θ
  out[components_.y] = u[0] * std::sin(theta);  //                     v1 sin θ
  out[components_.theta] = u[1];                // (2-3) second column: θ̇ = v2 (2-4)
}

void UnicycleInput::Evaluate(const Vec& x, Mat& B) const {
  B.resize(dim_, 2);
  ForEachEntry(dim_, [&](Eigen::Index i) { B(i, 0) = B(i, 1) = 0.0; });
  const double theta = x[components_.theta];
  B(components_.x, 0) = std::cos(theta);  // (2-3)
  B(components_.y, 0) = std::sin(theta);
  B(components_.theta, 1) = 1.0;
}

void UnicycleInput::ApplyJacobian(const Vec& x, const Vec& u, Mat& J) const {
  ZeroSquare(dim_, J);
  const double theta = x[components_.theta];
  J(components_.x, components_.theta) = -u[0] * std::sin(theta);  // ∂(v1 cos θ)/∂θ
  J(components_.y, components_.theta) = u[0] * std::cos(theta);   // ∂(v1 sin θ)/∂θ
}

std::string UnicycleInput::Describe() const {
  return fmt::format("unicycle S(q) (2-3) on components (x {}, y {}, theta {}), n = {}, m = 2", components_.x,
                     components_.y, components_.theta, dim_);
}

}  // namespace dwell::models
