#include "dwell/supervisor/dwell_policy.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace dwell::supervisor {
namespace {

constexpr std::array<std::pair<DwellCondition, const char*>, 7> kNames{{
    {DwellCondition::kThm31, "thm3.1"},
    {DwellCondition::kRem31, "rem3.1"},
    {DwellCondition::kThm41, "thm4.1"},
    {DwellCondition::kRem41, "rem4.1"},
    {DwellCondition::kRem42, "rem4.2"},
    {DwellCondition::kThm41Reset, "thm4.1-reset"},
    {DwellCondition::kRem42Reset, "rem4.2-reset"},
}};

}  // namespace

DwellCondition ParseDwellCondition(const std::string& name) {
  for (const auto& [c, n] : kNames) {
    if (name == n) return c;
  }
  std::string names;
  for (const auto& [c, n] : kNames) names += (names.empty() ? "" : ", ") + std::string(n);
  throw std::invalid_argument(fmt::format("dwell condition '{}' is unknown; expected one of: {}", name, names));
}

std::string ToString(DwellCondition condition) {
  for (const auto& [c, n] : kNames) {
    if (c == condition) return n;
  }
  return "?";
}

bool UsesResetMap(DwellCondition c) { return c == DwellCondition::kThm41Reset || c == DwellCondition::kRem42Reset; }
bool BoundsLyapunovValue(DwellCondition c) { return c == DwellCondition::kThm31 || c == DwellCondition::kRem31; }

std::string DwellPolicyConfig::Validate() const {
  const auto positive = [](const char* name, double v) -> std::string {
    return v > 0.0 && std::isfinite(v) ? "" : fmt::format("{} = {}; expected > 0", name, v);
  };
  const auto non_negative = [](const char* name, double v) -> std::string {
    return v >= 0.0 && std::isfinite(v) ? "" : fmt::format("{} = {}; expected >= 0", name, v);
  };
  for (auto error : {non_negative("lipschitz", lipschitz), non_negative("d_bar", d_bar)}) {
    if (!error.empty()) return error;
  }
  if (BoundsLyapunovValue(condition)) {
    for (auto error : {positive("tracking_gain", tracking_gain), positive("V_M", V_M), positive("V_T", V_T)}) {
      if (!error.empty()) return error;
    }
    if (!(observer_gain > lipschitz)) {
      return fmt::format("observer_gain = {}; expected > lipschitz constant c = {} (Theorem 3.1)", observer_gain, lipschitz);
    }
    if (!(V_T < V_M)) return fmt::format("V_T = {}; expected < V_M = {}", V_T, V_M);
    return {};
  }
  for (auto error : {positive("e_M", e_M)}) {
    if (!error.empty()) return error;
  }
  if (UsesResetMap(condition)) return {};
  for (auto error : {positive("tracking_gain", tracking_gain), positive("ehat_T", ehat_T)}) {
    if (!error.empty()) return error;
  }
  if (!(observer_gain > lipschitz)) {
    return fmt::format("observer_gain = {}; expected > lipschitz constant c = {} (Section 4.5)", observer_gain, lipschitz);
  }
  if (!(e_M >= 2.0 * ehat_T)) return fmt::format("e_M = {}; expected >= 2 ehat_T = {} (Section 4.3)", e_M, 2.0 * ehat_T);
  return {};
}

DwellPolicy::DwellPolicy(const DwellPolicyConfig& config) : config_(config) {
  if (auto error = config.Validate(); !error.empty()) throw std::invalid_argument("dwell policy: " + error);
  if (BoundsLyapunovValue(config.condition)) {
    const auto r = theory::Thm31RatesFromGains(config.tracking_gain, config.observer_gain, config.lipschitz, config.d_bar);
    rates_ = {r.lambda_s, r.lambda_s, r.lambda_u, r.drift};
  } else {
    // §4.5 rates; with reset maps only λ_u and δ are used (λ_s, λ_ẽ kept positive placeholders).
    const double k = config.tracking_gain > 0.0 ? config.tracking_gain : 1.0;
    const double k_etilde = config.observer_gain > config.lipschitz ? config.observer_gain : config.lipschitz + 1.0;
    rates_ = theory::Sec45RatesFromGains(k, k_etilde, config.lipschitz, config.d_bar);
  }
}

double DwellPolicy::MinDwell(const ErrorNorms& at_entry) const {
  switch (config_.condition) {
    case DwellCondition::kThm31:
    case DwellCondition::kRem31:
      return theory::Thm31MinFeedbackDwell(rates_.lambda_s, config_.V_T, at_entry.LyapunovValue());  // (3-16)
    case DwellCondition::kThm41:
    case DwellCondition::kRem41:
    case DwellCondition::kRem42:
      return theory::Thm41MinFeedbackDwell(rates_.lambda_s, rates_.lambda_etilde, config_.ehat_T, at_entry.e,
                                           at_entry.e_tilde);  // (4-10)
    case DwellCondition::kThm41Reset:
    case DwellCondition::kRem42Reset:
      return 0.0;  // reset maps: Δt_a >= 0 (§4.3)
  }
  return 0.0;
}

double DwellPolicy::MaxDwell(const ErrorNorms& x) const {
  const auto& c = config_;
  if (BoundsLyapunovValue(c.condition)) {
    const double V = x.LyapunovValue();
    if (V >= c.V_M) return 0.0;
    return c.condition == DwellCondition::kThm31
               ? theory::Thm31MaxLossOfFeedbackDwell(rates_.lambda_u, c.d_bar, c.V_M, V)  // (3-17)
               : theory::Rem31MaxLossOfFeedbackDwell(c.d_bar, c.V_M, V, x.e_tilde);       // Remark 3.1
  }
  const bool reset = UsesResetMap(c.condition);
  const theory::Thm41ExitState exit{c.e_M, reset ? 0.0 : x.e_hat, x.e_tilde};
  if (exit.ehat_norm_at_exit + exit.etilde_norm_at_exit >= c.e_M) return 0.0;
  switch (c.condition) {
    case DwellCondition::kThm41: return theory::Thm41MaxLossOfFeedbackDwell(rates_, exit);  // (4-11)
    case DwellCondition::kRem41: return theory::Rem41MaxLossOfFeedbackDwell(rates_.lambda_u, rates_.delta, exit);
    case DwellCondition::kRem42:
    case DwellCondition::kRem42Reset: return theory::Rem42MaxLossOfFeedbackDwell(c.d_bar, exit);  // Remark 4.2
    case DwellCondition::kThm41Reset:
      return theory::Thm41ResetMapMaxLossOfFeedbackDwell(rates_.lambda_u, rates_.delta, c.e_M, x.e_tilde);
    default: return 0.0;
  }
}

double DwellPolicy::WorstCaseBound(const ErrorNorms& x, double tau) const {
  const auto& c = config_;
  switch (c.condition) {
    case DwellCondition::kThm31:
      return theory::AffineGrowthBound(rates_.lambda_u, rates_.delta, x.LyapunovValue(), tau);  // (3-22)
    case DwellCondition::kRem31:
      // Remark 3.1: V <= ½ d̄² τ² + d̄ ‖e2(t_u)‖ τ + V(t_u).
      return 0.5 * c.d_bar * c.d_bar * tau * tau + c.d_bar * x.e_tilde * tau + x.LyapunovValue();
    case DwellCondition::kThm41:
    case DwellCondition::kRem41:
      return theory::Thm41ErrorBound(rates_, {c.e_M, x.e_hat, x.e_tilde}, tau);  // (4-14)-(4-15)
    case DwellCondition::kThm41Reset:
      return theory::Thm41ErrorBound(rates_, {c.e_M, 0.0, x.e_tilde}, tau);
    case DwellCondition::kRem42:
      // Remark 4.2's second inequality, the one its maximum dwell solves: ‖ê(t_u)‖ + ‖ẽ(t_u)‖ + d̄ τ.
      return x.e_hat + x.e_tilde + c.d_bar * tau;
    case DwellCondition::kRem42Reset:
      return x.e_tilde + c.d_bar * tau;
  }
  return 0.0;
}

double DwellPolicy::UpperBound() const { return BoundsLyapunovValue(config_.condition) ? config_.V_M : config_.e_M; }
double DwellPolicy::Threshold() const {
  return BoundsLyapunovValue(config_.condition) ? config_.V_T : config_.ehat_T;
}

}  // namespace dwell::supervisor
