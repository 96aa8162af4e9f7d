#include "dwell/supervisor/designs/unicycle_design.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "dwell/models/drift.hpp"
#include "dwell/models/dynamics.hpp"
#include "dwell/models/input_map.hpp"
#include "dwell/supervisor/designs/design_state.hpp"

namespace dwell::supervisor {
namespace {

using planning::SwitchingPhase;

/// A value the condition can take: finite, or 1e150 (≫ V_M) when it is not,
/// so that the budgets are 0 and the worst-case bound is huge rather
/// than the policy refusing a non-finite value (per-tick code never throws).
double Finite(double x) { return std::isfinite(x) ? x : 1e150; }

const UnicycleDesignConfig& Checked(const UnicycleDesignConfig& config) {
  if (auto error = config.Validate(); !error.empty()) throw std::invalid_argument("supervisor: " + error);
  return config;
}

estimation::Estimator MakeEstimator(const UnicycleDesignConfig& c) {
  // q̂' = S(q̂) v + R (2-7) with R = k3 e2 + d̄ sgn(e2) (2-28) in view, proj(S(q̂) v) (2-8) otherwise.
  models::Dynamics unicycle(std::make_shared<const models::ZeroDrift>(3), std::make_shared<const models::UnicycleInput>());
  return estimation::Estimator(std::move(unicycle), {estimation::CorrectionMode::kObserver, c.observer.substeps},
                               estimation::RobustifyingTerm::SlidingMode(3, c.observer.k3, c.observer.d_bar),
                               c.predictor_projection);
}

}  // namespace

std::string UnicycleDesignConfig::Validate() const {
  if (!path) return "path is missing";
  if (path->dim() != 3) return fmt::format("path dimension {}; expected 3 (the pose)", path->dim());
  if (std::string error; !controller.IsValid(&error)) return "controller: " + error;
  if (!(observer.k3 > 0.0) || !std::isfinite(observer.k3)) {
    return fmt::format("estimator.k3 = {}; expected > 0", observer.k3);
  }
  if (!(observer.d_bar >= 0.0) || !std::isfinite(observer.d_bar)) {
    return fmt::format("estimator.d_bar = {}; expected >= 0", observer.d_bar);
  }
  if (observer.substeps < 1) return fmt::format("estimator.substeps = {}; expected >= 1", observer.substeps);
  if (auto e = PolicyConfig().Validate(); !e.empty()) return "dwell." + e;
  const std::vector<double>& losses = planner.predicted_losses_s;
  for (std::size_t i = 0; i < losses.size(); ++i) {
    if (!std::isfinite(losses[i]) || (i > 0 && !(losses[i] > losses[i - 1]))) {
      return fmt::format("planner: predicted loss {} at {} s; expected finite and after the one before", i, losses[i]);
    }
  }
  if (!(planner.max_angular_radps >= 0.0) || !std::isfinite(planner.max_angular_radps)) {
    return fmt::format("planner: max_angular_radps = {}; expected > 0 or 0 (no limit)", planner.max_angular_radps);
  }
  if (!std::isfinite(planner.landmark_x_m) || !std::isfinite(planner.landmark_y_m) ||
      !std::isfinite(planner.camera_offset_rad)) {
    return fmt::format("planner: landmark ({}, {}) or camera offset {}; expected finite", planner.landmark_x_m,
                       planner.landmark_y_m, planner.camera_offset_rad);
  }
  return {};
}

DwellPolicyConfig UnicycleDesignConfig::PolicyConfig() const {
  // Theorem 2.1 (2-35)-(2-40): λ_s = 2 min(k1, k2, k3), λ_u = 2c + 1, ε = ½d̄².
  DwellPolicyConfig c;
  static_cast<DwellConditionConfig&>(c) = dwell;
  c.condition = DwellCondition::kThm21;
  c.tracking_gain = controller.k1;
  c.second_tracking_gain = controller.k2;
  c.observer_gain = observer.k3;
  return c;
}

ErrorNorms UnicycleDesign::ConditionErrors(double V1, double e1_norm, double e2_norm, double e) {
  ErrorNorms errors;
  errors.e_hat = Finite(e1_norm);         // ‖e1‖ (2-9)
  errors.e_tilde = Finite(e2_norm);       // ‖e2‖ (2-11)
  errors.e = Finite(e);
  errors.tracking_lyapunov = Finite(V1);  // V1 (2-30): the policy's V_σ = V1 + ½‖e2‖² (2-32)
  return errors;
}

double UnicycleDesign::MinVisibilityDwell(const ErrorNorms& at_entry) const {
  const double V = policy_.BoundedValue(at_entry);
  if (!std::isfinite(V) || V < 0.0) return std::numeric_limits<double>::infinity();
  return policy_.MinDwell(at_entry);  // (2-35)
}

double UnicycleDesign::MaxLossOfVisibilityDwell(const ErrorNorms& at_exit) const {
  const double V = policy_.BoundedValue(at_exit);
  if (!std::isfinite(V) || V < 0.0) return 0.0;
  return policy_.MaxDwell(at_exit);  // (2-36); 0 when V_σ(t_u) >= V_M
}

UnicycleDesign::UnicycleDesign(const UnicycleDesignConfig& config)
    : config_(Checked(config)),
      policy_(config.PolicyConfig()),
      estimator_(MakeEstimator(config)),
      controller_(config.controller),
      info_{"chapter2",
            "observer (2-7)/(2-28) while the landmark is seen, predictor (2-8) otherwise, Dixon controller "
            "(2-9)-(2-25), Bezier path (2-6); budgets (2-35), (2-36), (2-40) on V_sigma (2-32)",
            {"V1", "V2", "V_sigma", "w", "z_tilde_norm", "delta_d", "omega_zd", "zd_radius_error"},
            "planner_events"} {}

std::vector<RunCounter> UnicycleDesign::RunCounters(const DesignState& state) const {
  const UnicyclePlannerCounts& p = static_cast<const UnicycleState&>(state).planner_counts;
  return {{"holds", static_cast<double>(p.holds), true, ""},
          {"held_s", p.held_s, false, "s"},
          {"budget_exhausted_turns", static_cast<double>(p.budget_exhausted_turns), true, ""},
          {"turn_s", p.turn_s, false, "s"}};
}

std::unique_ptr<DesignState> UnicycleDesign::MakeState() const { return MakeStateOf<UnicycleState>(*this); }

void UnicycleDesign::Reset(double t0, const Vec& x_hat0, DesignState& state) const {
  auto& s = static_cast<UnicycleState&>(state);
  s.estimate = estimator_.MakeState(t0, x_hat0);
  s.control = controller_.MakeState(t0);
  s.out = {};
  s.out.v = Vec::Zero(2);
  s.out.e1 = Vec::Zero(3);
  s.out.z = Vec::Zero(2);
  s.out.z_d = s.control.z_d;
  s.out.z_tilde = Vec::Zero(2);
  s.out.u_a = Vec::Zero(2);
  s.out.u = Vec::Zero(2);
  s.have_output = false;
  s.control_invalid = false;
  s.reference.q_d = Vec::Zero(3);
  s.reference.v_d = Vec::Zero(2);
  s.reference.v_d_dot = Vec::Zero(2);
  s.planar = {};
  s.q_d_dot = Vec::Zero(3);
  s.e2 = Vec::Zero(3);
  s.e2_norm = 0.0;
  s.measured_e = 0.0;
  s.measured_this_tick = false;
  s.V1 = s.V2 = s.V_sigma = 0.0;
  s.last_measured_errors = {};
  s.seen_once = false;
  s.lost = false;
  s.phase = SwitchingPhase::kIdle;
  s.path_time_s = t0;
  s.paused_s = 0.0;
  s.last_act_s = t0;
  s.acted = false;
  s.holding = false;
  s.turning = false;
  s.next_loss = 0;
  s.planner_counts = {};
}

void UnicycleDesign::Estimate(double t, const Vec& held_command, const Vec* odometry,
                              const estimation::Measurement* measurement, DesignState& state,
                              DesignFaults& faults) const {
  auto& s = static_cast<UnicycleState&>(state);
  if (s.control_invalid) {  // the last Act's controller refused its inputs
    ++faults.invalid_ticks;
    s.control_invalid = false;
  }
  // z_d over the last period: (2-22) with the last command's ω_zd held.
  if (s.have_output && t > s.control.time_s) {
    faults.invalid_ticks += controller_.Advance(s.control, t - s.control.time_s, s.out).ok() ? 0 : 1;
  }
  // q̂ over the last period with v held: (2-7) with the last tick's R, or (2-8).
  if (t > s.estimate.time_s) {
    const estimation::EstimatorStatus status =
        estimator_.PropagateWith(s.estimate, t - s.estimate.time_s, held_command, odometry, nullptr);
    faults.rejected_odometry += status.odometry_rejected ? 1 : 0;
    faults.invalid_ticks += status.invalid_input ? 1 : 0;
  }
  // This tick's measurement: e2 = y − q̂ (2-11) before the correction, then R (2-28).
  const Vec* y = measurement != nullptr ? &measurement->state : nullptr;  // the whole pose (required_measurement)
  faults.invalid_ticks += estimator_.CorrectWith(s.estimate, t, y).invalid_input ? 1 : 0;
  s.measured_this_tick = measurement != nullptr && s.estimate.mode == estimation::FeedbackMode::kAvailable;
  if (s.measured_this_tick) {
    CopyVec(s.estimate.e_tilde, s.e2);
    s.e2_norm = s.estimate.e_tilde_norm;
    s.seen_once = true;
  }
}

void UnicycleDesign::Act(const TickEvents& tick, const BudgetClock& clock, BudgetClockState& cs, DesignState& state,
                         Vec& command, DesignReport& report) const {
  auto& s = static_cast<UnicycleState&>(state);
  const double t = tick.t;
  const UnicyclePlannerConfig& planner = config_.planner;

  // The path clock s(t): it stood over the last period if that period was
  // paused (a hold or a turn); else s = t − the time paused so far (s = t
  // exactly while nothing was ever paused: the text).
  const double period_s = s.acted ? t - s.last_act_s : 0.0;
  if (s.holding) s.planner_counts.held_s += period_s;
  if (s.turning) s.planner_counts.turn_s += period_s;
  double path_t = t;
  if (s.holding || s.turning) {
    path_t = s.path_time_s;
    s.paused_s = t - path_t;
  } else if (s.paused_s > 0.0) {
    path_t = t - s.paused_s;
  }
  s.path_time_s = path_t;
  s.last_act_s = t;
  s.acted = true;

  // The reference (2-6) at s(t).
  config_.path->EvaluateReference(path_t, s.planar);
  ForEachEntry(3, [&](Eigen::Index i) {
    s.reference.q_d[i] = s.planar.q_d[i];
    s.q_d_dot[i] = s.planar.q_d_dot[i];
  });
  s.reference.v_d[0] = s.planar.v_d[0];
  s.reference.v_d[1] = s.planar.v_d[1];
  s.reference.v_d_dot[0] = s.planar.v_d_dot[0];
  s.reference.v_d_dot[1] = s.planar.v_d_dot[1];

  // The controller (2-9)-(2-21) on q̂ with the R the observer applies this tick (zero in (2-8)).
  control::UnicycleTrackingStatus status =
      controller_.Compute(s.control, t, s.estimate.x_hat, s.reference, s.estimate.v_r, s.out);

  // V_σ = V1 + V2 (2-30)-(2-32); V2 from the newest measured e2. V1 and e1
  // depend on q̂, q_d and z_d, not on v_d: a pause below leaves them as they are.
  s.V1 = s.out.V1;
  s.V2 = 0.5 * s.e2_norm * s.e2_norm;
  s.V_sigma = s.V1 + s.V2;
  const double e1_norm = s.out.e1.norm();
  const FeedbackMonitorState& monitor = *tick.monitor;
  if (s.measured_this_tick) s.measured_e = Distance(monitor.newest, s.reference.q_d);
  const ErrorNorms errors = ConditionErrors(s.V1, e1_norm, s.e2_norm, s.measured_this_tick ? s.measured_e : e1_norm);
  if (s.measured_this_tick) s.last_measured_errors = errors;

  // The budgets of Theorem 2.1.
  if (monitor.entered) {
    clock.StartMinDwell(MinVisibilityDwell(errors), cs);  // (2-35) from V_σ(t_a)
    s.lost = false;
  }
  if (monitor.exited && s.seen_once) {
    // Lost: t_u is the last measurement; (2-36) from V_σ(t_u), (2-40) from then on (the clock).
    clock.StartExcursion(monitor.last_exit_s, MaxLossOfVisibilityDwell(s.last_measured_errors),
                         s.last_measured_errors, cs);
    s.lost = true;
  }

  // The planner. face_landmark: Δt_u (2-36) of the loss under way has run
  // out (its budget left, as the clock counts it, is <= 0) and the landmark
  // is still lost.
  const bool turn = planner.on_budget_exhausted == BudgetExhaustedAction::kFaceLandmark && s.lost && !tick.feedback &&
                    cs.max_dwell_s - (t - cs.excursion_start_s) <= 0.0;
  bool hold = false;
  if (planner.hold_before_loss && tick.feedback && !turn) {
    // The next predicted loss in path time: at t_u + (the pause so far) in t.
    const std::vector<double>& losses = planner.predicted_losses_s;
    while (s.next_loss < losses.size() && losses[s.next_loss] <= path_t) ++s.next_loss;
    const bool loss_within_tick = s.next_loss < losses.size() && losses[s.next_loss] - path_t <= period_s;
    // (2-34) V_σ <= V_T and (2-35) Δt_a since the last regain: both must hold to go on.
    const bool threshold_met = s.V_sigma <= config_.dwell.V_T;
    const bool min_dwell_served = t - monitor.last_entry_s >= cs.min_dwell_s;
    hold = loss_within_tick && !(threshold_met && min_dwell_served);
  }
  if (hold || turn) {
    // The path stands: regulation to the frozen q_d(s) (v_d = 0), which
    // (2-9)-(2-25) cover; V1 and e1 are those computed above.
    ForEachEntry(3, [&](Eigen::Index i) { s.q_d_dot[i] = 0.0; });
    s.reference.v_d.setZero(2);
    s.reference.v_d_dot.setZero(2);
    status = controller_.Compute(s.control, t, s.estimate.x_hat, s.reference, s.estimate.v_r, s.out);
  }
  if (hold && !s.holding) ++s.planner_counts.holds;
  if (turn && !s.turning) ++s.planner_counts.budget_exhausted_turns;
  s.holding = hold;
  s.turning = turn;

  if (status.ok()) {
    CopyVec(s.out.v, command);  // (2-17)
    s.have_output = true;
    if (turn) {
      // Stop and turn toward the landmark: v2 = k2 β, β its signed bearing from the camera axis at q̂.
      const Vec& q = s.estimate.x_hat;
      const double bearing = std::remainder(
          std::atan2(planner.landmark_y_m - q[1], planner.landmark_x_m - q[0]) - q[2] - planner.camera_offset_rad,
          2.0 * std::numbers::pi);
      double rate = config_.controller.k2 * bearing;
      if (planner.max_angular_radps > 0.0) rate = std::clamp(rate, -planner.max_angular_radps, planner.max_angular_radps);
      command[0] = 0.0;
      command[1] = rate;
    }
  } else {
    // Nothing was computed (a non-finite q̂ or reference): the robot is told
    // to stop, z_d is not advanced, and the next Estimate counts the tick.
    command.setZero(2);
    s.have_output = false;
    s.control_invalid = true;
  }

  s.phase = tick.feedback ? SwitchingPhase::kInside : (s.seen_once ? SwitchingPhase::kU2 : SwitchingPhase::kIdle);
  if (turn) s.phase = SwitchingPhase::kAtCushion;  // budget used up, off the path
  report.phase = s.phase;
  report.excursion_under_way = s.lost;
  report.errors = errors;
  report.x_hat_source = &s.estimate.x_hat;
  report.x_sigma_source = &s.reference.q_d;
  report.x_sigma_dot_source = &s.q_d_dot;

  auto& v = report.design_values;
  v[kV1] = s.V1;            // (2-30)
  v[kV2] = s.V2;            // (2-31)
  v[kVSigma] = s.V_sigma;   // (2-32)
  v[kW] = s.out.w;          // (2-10)
  v[kZTildeNorm] = s.out.z_tilde.norm();  // (2-19)
  v[kDeltaD] = s.out.delta_d;             // (2-24)
  v[kOmegaZd] = s.out.z_d_angle_rate;     // (2-22)
  // z_dᵀz_d − ρ²δ_d² (2-22) at this tick (ρ = 1 unless z_d(0) is literal).
  const double rho_delta = s.control.radius_ratio * s.out.delta_d;
  v[kZdRadiusError] = s.out.z_d.squaredNorm() - rho_delta * rho_delta;
}

DesignPtr MakeUnicycleDesign(const UnicycleDesignConfig& config) {
  return std::make_shared<const UnicycleDesign>(config);
}

}  // namespace dwell::supervisor
