#include "dwell/control/explorer_tracking.hpp"

#include <algorithm>
#include <cmath>
#include <string_view>

#include "dwell/math/validate.hpp"

namespace dwell::control {
namespace {

constexpr std::string_view kWhere = "explorer tracking controller (Panteley et al. 1998, on (5-48))";

bool FiniteOfSize(const Vec& v, Eigen::Index n) {
  if (v.size() != n) return false;
  bool finite = true;
  ForEachEntry(n, [&](Eigen::Index i) { finite = finite && std::isfinite(v[i]); });
  return finite;
}

}  // namespace

void ExplorerTrackingConfig::Validate() const {
  detail::RequirePositive(kWhere, "c1", c1);
  detail::RequirePositive(kWhere, "c2", c2);
  detail::RequireFinite(kWhere, "c3", c3);
  if (!(c3 > -1.0)) detail::Fail(kWhere, "c3", c3, "> -1 (A = [[-c2, (1 + c3) omega_ref], [-omega_ref, 0]] Hurwitz)");
}

bool ExplorerTrackingConfig::IsValid(std::string* error) const {
  return detail::CatchInvalid([this] { Validate(); }, error);
}

ExplorerTrackingController::ExplorerTrackingController(const ExplorerTrackingConfig& config) : config_(config) {
  config_.Validate();
}

bool ExplorerTrackingController::Compute(const Vec& q_hat, const Vec& q_d, const Vec& q_d_dot,
                                         ExplorerTrackingOutput& out) const {
  if (!FiniteOfSize(q_hat, 3) || !FiniteOfSize(q_d, 3) || !FiniteOfSize(q_d_dot, 3)) return false;
  const double c = std::cos(q_hat[2]), s = std::sin(q_hat[2]);
  const double dx = q_d[0] - q_hat[0], dy = q_d[1] - q_hat[1];
  out.x_e = c * dx + s * dy;   // R(θ̂)ᵀ (p_d − p̂)
  out.y_e = -s * dx + c * dy;
  out.theta_e = q_d[2] - q_hat[2];
  out.v_ref = std::cos(q_d[2]) * q_d_dot[0] + std::sin(q_d[2]) * q_d_dot[1];  // (5-48): ṗ_ref = v_ref (cos, sin)
  out.omega_ref = q_d_dot[2];
  out.v.resize(2);
  out.v[0] = out.v_ref * std::cos(out.theta_e) + config_.c2 * out.x_e - config_.c3 * out.omega_ref * out.y_e;
  out.v[1] = out.omega_ref + config_.c1 * out.theta_e;
  return true;
}

double ExplorerTrackingController::PositionRate(double omega_ref_rad_s) const {
  if (!std::isfinite(omega_ref_rad_s) || omega_ref_rad_s == 0.0) return 0.0;
  // Roots of s² + c2 s + (1 + c3) ω_ref² = 0 (header comment).
  const double stiffness = (1.0 + config_.c3) * omega_ref_rad_s * omega_ref_rad_s;
  const double discriminant = config_.c2 * config_.c2 - 4.0 * stiffness;
  if (discriminant <= 0.0) return 0.5 * config_.c2;
  return 0.5 * (config_.c2 - std::sqrt(discriminant));
}

double ExplorerTrackingController::ConvergenceRate(double omega_ref_rad_s) const {
  return std::min(config_.c1, PositionRate(omega_ref_rad_s));  // λ_e^a = min(c1, σ)
}

}  // namespace dwell::control
