// Chapter 2's visibility check at load: the plan of q_d(t) through the
// camera's field of view and Theorem 2.1's worst-case budget per loss.
#include "dwell/scenario/visibility_check.hpp"

#include <fmt/format.h>

#include <cmath>

#include "dwell/sim/run_output.hpp"
#include "dwell/supervisor/dwell_policy.hpp"

namespace dwell::scenario {

std::optional<VisibilityCheck> CheckVisibility(const Scenario& s) {
  if (!s.unicycle) return std::nullopt;
  const supervisor::UnicycleDesignConfig& design = s.unicycle->design;
  // The dwell policy the supervisor runs: its (2-36) at V_σ(t_u) = V_T, the
  // worst case (2-34) allows, since V_σ(t_u) itself is known only in the run.
  const supervisor::DwellPolicy policy(design.PolicyConfig());
  theory::ErrorNorms at_exit;
  at_exit.tracking_lyapunov = design.dwell.V_T;  // V_σ = V1 + ½‖e2‖² (2-32) = V_T
  VisibilityCheck check;
  check.V_M = policy.UpperBound();
  check.V_T = policy.Threshold();
  check.lambda_u = policy.rates().lambda_u;  // 2c + 1 (2-38)
  check.epsilon = policy.rates().delta;      // ½d̄² (2-38)
  check.c = design.dwell.lipschitz;
  check.max_loss_s = policy.MaxDwell(at_exit);  // (2-36)
  planning::VisibilityPlanOptions options;
  options.start_s = 0.0;
  options.end_s = s.simulation.duration_s;
  options.grid_step_s = kVisibilityGridStepS;
  check.plan = planning::PlanVisibility(*design.path, *s.region, check.max_loss_s, options);
  return check;
}

nlohmann::json VisibilityCheckJson(const VisibilityCheck& check) {
  nlohmann::json intervals = nlohmann::json::array();
  for (const auto& i : check.plan.intervals) {
    nlohmann::json j = {{"kind", i.visible ? "visible" : "lost"},
                        {"start_s", i.start_s},
                        {"end_s", i.end_s},
                        {"length_s", i.length_s()},
                        {"from_start", i.from_start},
                        {"to_end", i.to_end}};
    if (!i.visible) {
      j["budget_s"] = sim::RealToJson(check.max_loss_s);
      j["within_budget"] = i.within_budget;
    }
    intervals.push_back(std::move(j));
  }
  return {{"reference", "nominal path q_d(t) (2-6) through the camera's field of view, at load"},
          {"condition", "thm2.1"},
          {"budget", "(2-36) at V_sigma(t_u) = V_T (2-34), the worst case before the run"},
          {"V_M", check.V_M},
          {"V_T", check.V_T},
          {"c", check.c},
          {"lambda_u", check.lambda_u},
          {"epsilon", check.epsilon},
          {"max_loss_s", sim::RealToJson(check.max_loss_s)},
          {"grid_step_s", check.plan.options.grid_step_s},
          {"losses", check.plan.LossCount()},
          {"losses_over_budget", check.plan.LossesOverBudget()},
          {"within_budget", check.plan.AllLossesWithinBudget()},
          {"intervals", std::move(intervals)}};
}

std::string FormatVisibilityCheck(const VisibilityCheck& check) {
  const planning::VisibilityPlan& plan = check.plan;
  std::string text = fmt::format(
      "visibility of the landmark along q_d(t) over [{:g}, {:g}] s (Theorem 2.1: max loss (2-36) {:.3f} s from "
      "V_sigma(t_u) = V_T = {:g}, V_M = {:g}, lambda_u = {:g}, eps = {:g})\n",
      plan.options.start_s, plan.options.end_s, check.max_loss_s, check.V_T, check.V_M, check.lambda_u, check.epsilon);
  text += fmt::format("  {:<8} {:>19}  {:>9}  {:>9}\n", "", "interval [s]", "length s", "budget s");
  for (const auto& i : plan.intervals) {
    const std::string span = fmt::format("{:8.3f} - {:8.3f}", i.start_s, i.end_s);
    if (i.visible) {
      text += fmt::format("  {:<8} {:>19}  {:>9.3f}\n", "visible", span, i.length_s());
      continue;
    }
    std::string note;
    if (i.from_start) note += " (lost at the start)";
    if (i.to_end) note += " (lost to the end of the run)";
    text += fmt::format("  {:<8} {:>19}  {:>9.3f}  {:>9.3f}  {}{}\n", "lost", span, i.length_s(), check.max_loss_s,
                        i.within_budget ? "ok" : "over", note);
  }
  const std::size_t losses = plan.LossCount(), over = plan.LossesOverBudget();
  if (losses == 0) {
    text += "  no predicted loss of the landmark\n";
  } else if (over == 0) {
    text += fmt::format("  every predicted loss within budget ({} of {})\n", losses, losses);
  } else {
    text += fmt::format("  {} of {} predicted losses over budget\n", over, losses);
  }
  return text;
}

}  // namespace dwell::scenario
