#include "dwell/supervisor/dwell_policy.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dwell::supervisor {

DwellCondition ParseDwellCondition(const std::string& name) { return theory::FindOnlineCondition(name).online->id; }
std::string ToString(DwellCondition condition) { return theory::ConditionOf(condition).name; }
bool UsesResetMap(DwellCondition c) { return theory::OnlineFormOf(c).reset_map; }
bool BoundsLyapunovValue(DwellCondition c) {
  return theory::OnlineFormOf(c).bounded == theory::BoundedQuantity::kLyapunovValue;
}

std::string CheckObserverGain(DwellCondition condition, double observer_gain, double lipschitz, std::string_view name) {
  if (UsesResetMap(condition) || observer_gain > lipschitz) return {};
  return fmt::format("{} = {}; expected > lipschitz constant c = {} ({})", name, observer_gain, lipschitz,
                     BoundsLyapunovValue(condition) ? "Theorem 3.1" : "Section 4.5");
}

std::string CheckBoundRatio(DwellCondition condition, double e_M, double ehat_T) {
  if (BoundsLyapunovValue(condition) || UsesResetMap(condition) || e_M >= 2.0 * ehat_T) return {};
  return fmt::format("e_M = {}; expected >= 2 ehat_T = {} (Section 4.3)", e_M, 2.0 * ehat_T);
}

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
  if (condition == DwellCondition::kThm21) {  // Theorem 2.1: k1, k2, k3 > 0 (2-39), V_T < V_M (2-34)
    for (auto error : {positive("tracking_gain", tracking_gain), positive("second_tracking_gain", second_tracking_gain),
                       positive("observer_gain", observer_gain), positive("V_M", V_M), positive("V_T", V_T)}) {
      if (!error.empty()) return error;
    }
    if (!(V_T < V_M)) return fmt::format("V_T = {}; expected < V_M = {}", V_T, V_M);
    return {};
  }
  if (BoundsLyapunovValue(condition)) {
    for (auto error : {positive("tracking_gain", tracking_gain), positive("V_M", V_M), positive("V_T", V_T)}) {
      if (!error.empty()) return error;
    }
    if (auto error = CheckObserverGain(condition, observer_gain, lipschitz); !error.empty()) return error;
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
  if (auto error = CheckObserverGain(condition, observer_gain, lipschitz); !error.empty()) return error;
  return CheckBoundRatio(condition, e_M, ehat_T);
}

DwellPolicy::DwellPolicy(const DwellPolicyConfig& config)
    : config_(config), form_(&theory::OnlineFormOf(config.condition)) {
  if (auto error = config.Validate(); !error.empty()) throw std::invalid_argument("dwell policy: " + error);
  constants_.rates = form_->rates(
      {config.tracking_gain, config.observer_gain, config.lipschitz, config.d_bar, config.second_tracking_gain});
  constants_.d_bar = config.d_bar;
  const bool bounds_V = form_->bounded == theory::BoundedQuantity::kLyapunovValue ||
                        form_->bounded == theory::BoundedQuantity::kDesignLyapunovValue;  // chapters 3 and 2: V_M, V_T
  constants_.upper_bound = bounds_V ? config.V_M : config.e_M;
  constants_.threshold = bounds_V ? config.V_T : config.ehat_T;
}

double DwellPolicy::MinDwell(const ErrorNorms& at_entry) const { return form_->min_dwell(constants_, at_entry); }
double DwellPolicy::MaxDwell(const ErrorNorms& at_exit) const { return form_->max_dwell(constants_, at_exit); }
double DwellPolicy::WorstCaseBound(const ErrorNorms& at_exit, double elapsed_s) const {
  return form_->worst_case(constants_, at_exit, elapsed_s);
}

}  // namespace dwell::supervisor
