#pragma once
/// Chapter 2's check at load: the visibility plan of the nominal reference
/// q_d(t) over the run (planning/visibility_plan.hpp) with each predicted loss
/// of the landmark against Theorem 2.1's worst-case maximum loss dwell.
///
/// V_σ(t_u) at a loss is unknown before the run; (2-34) promises
/// V_σ(t_u) <= V_T, so the worst case of (2-36) is
///   Δt_u = (1/λ_u) ln((V_M + ε/λ_u)/(V_T + ε/λ_u)),  λ_u = 2c + 1, ε = ½d̄² (2-38),
/// evaluated by the scenario's own dwell policy (the function its supervisor
/// evaluates at each actual loss, with V_σ(t_u) = V_T). A loss of the plan
/// within it is "ok", longer "over". This is what `dwell run` prints before it
/// simulates, what `dwell run --check-only` stops after, and summary.json's
/// "visibility_plan". Use for chapter 2 scenarios only (design chapter2): the
/// holonomic designs plan their excursions online against the region's shape
/// and have no nominal visibility to check.

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "dwell/planning/visibility_plan.hpp"
#include "dwell/scenario/scenario.hpp"

namespace dwell::scenario {

/// The grid the plan brackets crossings on: 10 ms (a crossing pair closer
/// than that shows as an extremum and is still found, visibility_plan.hpp).
inline constexpr double kVisibilityGridStepS = 1e-2;

struct VisibilityCheck {
  planning::VisibilityPlan plan;  ///< over [0, duration_s], each loss against max_loss_s
  double V_M = 0.0;               ///< (2-33)
  double V_T = 0.0;               ///< (2-34): the worst-case V_σ(t_u)
  double lambda_u = 0.0;          ///< 2c + 1 (2-38)
  double epsilon = 0.0;           ///< ½d̄² (2-38)
  double c = 0.0;                 ///< c of (2-38) (dwell.lipschitz)
  double max_loss_s = 0.0;        ///< (2-36) at V_σ(t_u) = V_T
};

/// The check of a chapter 2 scenario; std::nullopt for the holonomic designs.
std::optional<VisibilityCheck> CheckVisibility(const Scenario& scenario);

/// summary.json's "visibility_plan": the constants, the budget and one object
/// per interval ({"kind": "visible"|"lost", "start_s", "end_s", "length_s",
/// "from_start", "to_end"} and, for a loss, "budget_s" and "within_budget").
nlohmann::json VisibilityCheckJson(const VisibilityCheck& check);

/// The table `dwell run` prints: a title line with the budget and its
/// constants, a header, one aligned line per interval (kind, start - end,
/// length, and for a loss the budget and ok/over), and a verdict line; every
/// line ends with '\n'.
std::string FormatVisibilityCheck(const VisibilityCheck& check);

}  // namespace dwell::scenario
