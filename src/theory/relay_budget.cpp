#include "dwell/theory/relay_budget.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "dwell/math/roots.hpp"
#include "dwell/math/validate.hpp"
#include "dwell/theory/dwell_time.hpp"

namespace dwell::theory {
namespace {

bool NonNegativeFinite(double x) { return x >= 0.0 && std::isfinite(x); }

}  // namespace

RelayConstants RelayConstantsOf(double weight_norm_bound, double basis_lipschitz, double basis_sup_norm) {
  // (5-40): c1 = ‖W‖ Lip σ, c2 = Lip σ, c3 = sup ‖σ‖.
  return {weight_norm_bound * basis_lipschitz, basis_lipschitz, basis_sup_norm};
}

RelayRates RelayRatesAtExit(const RelayConstants& c, double weight_error_bound, double ehat_norm_at_exit,
                            double eps_bar, double d_bar_r) {
  // (5-46): δ_r^u = ‖W̃(t_u)‖ (c2 ‖ê_r(t_u)‖ + c3) + ε̄ + d̄_r, λ_r^u = c1.
  return {c.c1, weight_error_bound * (c.c2 * ehat_norm_at_exit + c.c3) + eps_bar + d_bar_r};
}

double RelayMaxDwell(const RelayRates& r, double V_bound, double V_at_exit) {
  const double lambda = r.lambda_r_u, delta = r.delta_r_u;
  if (!NonNegativeFinite(lambda) || !NonNegativeFinite(delta) || !NonNegativeFinite(V_at_exit) ||
      !(V_bound > 0.0) || !std::isfinite(V_bound) || V_at_exit >= V_bound) {
    return 0.0;
  }
  return MaxDwellAffineGrowth(lambda, delta, V_bound, V_at_exit);  // (5-15), (5-17) solved for Δt
}

RelayBudgets RelayBudgetsAtExit(const RelayRates& rates, double etilde_I, double etilde_M, double V_at_exit) {
  return {RelayMaxDwell(rates, etilde_I, V_at_exit), RelayMaxDwell(rates, etilde_M, V_at_exit)};
}

double RelayWorstCase(const RelayRates& r, double V_at_exit, double elapsed_s) {
  if (!NonNegativeFinite(r.lambda_r_u) || !NonNegativeFinite(r.delta_r_u) || !NonNegativeFinite(V_at_exit) ||
      !NonNegativeFinite(elapsed_s)) {
    return std::numeric_limits<double>::infinity();
  }
  return AffineGrowthBound(r.lambda_r_u, r.delta_r_u, V_at_exit, elapsed_s);  // (5-17)
}

RelayRates PrintedRelayRates(double to_target_s, double in_F_by_s, double etilde_I, double etilde_M) {
  constexpr std::string_view where = "printed relay rates (5-15)";
  detail::RequirePositive(where, "to_target_s", to_target_s);
  detail::RequirePositive(where, "etilde_I", etilde_I);
  detail::RequireLess(where, "etilde_I", etilde_I, "etilde_M", etilde_M);
  detail::RequireLess(where, "to_target_s", to_target_s, "in_F_by_s", in_F_by_s);
  const double ratio = to_target_s / in_F_by_s;
  if (!(ratio > etilde_I / etilde_M)) {
    detail::Fail(where, "to_target_s", to_target_s,
                 fmt::format("> in_F_by_s etilde_I/etilde_M = {} (no rates give a smaller ratio)",
                             in_F_by_s * etilde_I / etilde_M));
  }
  // t_I/t_M = ln(1 + r V_I)/ln(1 + r V_M) with r = λ/δ: increasing from V_I/V_M to 1.
  const auto mismatch = [&](double log_r) {
    const double r = std::exp(log_r);
    return std::log1p(r * etilde_I) / std::log1p(r * etilde_M) - ratio;
  };
  double lo = -30.0, hi = 30.0;
  const double log_r = math::FindRootBracketed(mismatch, lo, hi, 200).root;
  const double r = std::exp(log_r);
  const double lambda = std::log1p(r * etilde_I) / to_target_s;  // (5-15) with V_r̃(t_u) = 0
  return {lambda, lambda / r};
}

double RelayWeightErrorBound::InitialLyapunovRoot() const {
  return weight_bound / std::sqrt(2.0 * gamma_min);  // √(½ W̄²/λ_min(Γ)), (5-43) with Γ
}

double RelayWeightErrorBound::WeightErrorBound(double u) const {
  return std::min(weight_bound, std::sqrt(2.0 * gamma_max) * u);  // (5-45) with Γ, capped by Assumption 5.7
}

double RelayWeightErrorBound::Step(double u, double stack_lambda_min, double disturbance_excitation,
                                   double gradient_term, double dt_s) const {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s) || !NonNegativeFinite(stack_lambda_min) ||
      !NonNegativeFinite(disturbance_excitation) || !NonNegativeFinite(gradient_term) || !std::isfinite(u)) {
    return u;
  }
  const double a = k_cl * stack_lambda_min * gamma_min;  // half of V_W̃'s rate 2 k_CL λ_min λ_min(Γ)
  const double b = 0.5 * std::sqrt(2.0 * gamma_max) * (k_cl * disturbance_excitation + gradient_term);
  if (a <= 0.0) return u + b * dt_s;
  const double decay = std::exp(-a * dt_s);
  return u * decay + (b / a) * (1.0 - decay);
}

}  // namespace dwell::theory
