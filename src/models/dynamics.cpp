#include "dwell/models/dynamics.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <string_view>
#include <utility>

#include "dwell/math/validate.hpp"

namespace dwell::models {
namespace {

constexpr std::string_view kWhere = "Dynamics";

std::shared_ptr<const Drift> RequireDrift(std::shared_ptr<const Drift> drift) {
  if (!drift) dwell::detail::Fail(kWhere, "drift", "null", "a drift f(x, t)");
  return drift;
}

std::shared_ptr<const InputMap> IdentityFor(const std::shared_ptr<const Drift>& drift) {
  return std::make_shared<const IdentityInput>(RequireDrift(drift)->dim());
}

}  // namespace

Dynamics::Dynamics(std::shared_ptr<const Drift> drift)
    : Dynamics(drift, IdentityFor(drift)) {}

Dynamics::Dynamics(std::shared_ptr<const Drift> drift, std::shared_ptr<const InputMap> input_map)
    : drift_(RequireDrift(std::move(drift))), input_map_(std::move(input_map)) {
  if (!input_map_) dwell::detail::Fail(kWhere, "input_map", "null", "an input map B(x)");
  dim_ = drift_->dim();
  if (input_map_->dim() != dim_) {
    dwell::detail::Fail(kWhere, "input_map.dim", fmt::format("{}", input_map_->dim()),
                        fmt::format("{} (the drift's state dimension n)", dim_));
  }
  input_dim_ = input_map_->input_dim();
  holonomic_ = input_map_->IsIdentity() && input_dim_ == dim_;
  state_independent_ = input_map_->StateIndependent();
}

void Dynamics::Evaluate(const Vec& x, double t, const Vec& u, Vec& dxdt) const {
  Vec input;
  input_map_->Apply(x, u, input);
  drift_->Evaluate(x, t, dxdt);
  ForEachEntry(dim_, [&](Eigen::Index i) { dxdt[i] += input[i]; });  // f(x, t) + B(x) u
}

void Dynamics::Evaluate(const Vec& x, double t, const Vec& u, const Vec& d, Vec& dxdt) const {
  Vec input;
  input_map_->Apply(x, u, input);
  ForEachEntry(dim_, [&](Eigen::Index i) { input[i] += d[i]; });
  drift_->Evaluate(x, t, dxdt);
  ForEachEntry(dim_, [&](Eigen::Index i) { dxdt[i] += input[i]; });  // f(x, t) + (B(x) u + d)
}

double Dynamics::LipschitzConstant(const Vec& u) const {
  const double c = drift_->LipschitzConstant();
  if (state_independent_) return c;
  const double l_b = input_map_->LipschitzConstant();
  if (!std::isfinite(c) || !std::isfinite(l_b)) return std::numeric_limits<double>::infinity();
  double squared = 0.0;
  ForEachEntry(u.size(), [&](Eigen::Index i) { squared += u[i] * u[i]; });
  return c + l_b * std::sqrt(squared);
}

std::string Dynamics::Describe() const {
  return fmt::format("{}; input {}", drift_->Describe(), input_map_->Describe());
}

}  // namespace dwell::models
