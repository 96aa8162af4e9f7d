#pragma once
/// Chapter 5's explorer (§5.3.2, §5.4.2): a unicycle (5-47) that follows the
/// reference vehicle (5-48) far from F and gets its planar position only as
/// an update from a relay within communication range, as a supervisor::Design.
///
/// Per tick (the supervisor calls Estimate, then Act):
///   Estimate: q̂ over the last period by the predictor (5-49) with the held
///             command v: its exact solution with v held and the heading the
///             explorer measured at the period's start (θ̂(τ) = θ + v2 τ, the
///             position along the arc); then this tick's measurement: the
///             heading, always measured (Assumption 5.8), replaces θ̂; at an
///             in-range tick the update φ_e:
///               x̂_e,xy ← x̂_r,xy + (x_e − x_r)_xy                    (Theorem 5.2)
///             the relay's estimate plus the measured relative position, as
///             the relay sends it (MakeExplorerUpdate). Then ẽ_e,xy = x_e,xy −
///             x̂_r,xy − (x_e − x_r)_xy = ẽ_r,xy exactly (Theorem 5.2's proof).
///             `reset: every_tick` applies φ_e at every in-range tick (the
///             text), `first_tick` only at the first tick of a contact.
///   Act:      the reference q_d, q̇_d at t (the circle with its tangent
///             heading); the controller (control/explorer_tracking.hpp) on q̂;
///             the budget: the deadline of the next update,
///               t_deadline = t_update + Δt_e^u,
///               Δt_e^u = (ẽ_e,M − ‖ẽ_e(t_update)‖)/d̄_e              (Remark 5.1)
///             or (5-18) with λ_e^u > 0, from the actual reset error: the
///             relay's own bound on ‖ẽ_r‖ at the contact
///             (the update's Measurement::error_bound), ẽ_r,I (the worst
///             case V_r̃,I) when the update carries none. The clock's excursion
///             starts at the last update of a contact (the first tick without
///             one; with `first_tick` at the update itself), and its bound is
///             (5-19), ‖ẽ_e(t_update)‖ + d̄_e (t − t_update) at λ_e^u = 0.
///
/// Why Remark 5.1 (λ_e^u = 0). The heading is measured, so the predictor runs
/// on the true S(θ_e) and ẽ̇_e = d_e: V_ẽ = ‖ẽ_e‖ grows only by the
/// disturbance, V̇_ẽ <= d̄_e (§5.4.2). `lambda_e_u` > 0 gives Theorem 5.2's
/// (5-18) instead (the online form thm5.2). Within a tick the predictor holds
/// the heading measured at the tick's start plus v2 τ, which differs from
/// (5-49)'s continuous θ_e by the heading disturbance over one tick only.
///
/// Measurements. The supervisor's monitor requires the heading alone
/// (required_measurement = {2}), so every tick's heading is accepted and the
/// monitor's mode is "feedback" throughout; what the chapter calls the
/// explorer's p_e = a_e (an update) is decided here, by the measurement's mask
/// marking x and y too: MakeExplorerHeadingMeasurement builds the heading
/// alone (mask {2}), MakeExplorerUpdate the update (mask all, with the relay's
/// bound as its error_bound). An update whose x, y or bound is not finite is
/// counted (DesignFaults::invalid_ticks) and not applied / not trusted. Odometry
/// is not used: (5-49) runs on the command.
///
/// The report: phase SwitchingPhase::kInside at an update tick ("in range"),
/// kU2 on the path otherwise; errors e_hat = ‖q̂ − q_d‖, e_tilde = the bound on
/// ‖ẽ_e‖ (the design never sees ẽ_e), e = e_hat; x_σ = q_d, ẋ_σ = q̇_d; the
/// design values of Value. There is no threshold (the status's is 0): ẽ_r,I
/// is the worst-case reset error, named by the condition's reset_bound_name
/// (the run metadata's bound_names.reset and reset_bound). Over a run, the
/// updates and those that fell back to ẽ_r,I (RunCounters, "update_events").
///
/// Not for an explorer with a drift f_e (Theorem 5.2 with λ_e^u > 0 and a
/// model in the predictor), nor for the relay (relay_design.hpp). Estimate and
/// Act never allocate and never throw; a tick whose command or reference is not
/// finite is counted in DesignFaults::invalid_ticks.

#include <array>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "dwell/config_field.hpp"
#include "dwell/control/explorer_tracking.hpp"
#include "dwell/estimation/measurement.hpp"
#include "dwell/planning/circle_path.hpp"
#include "dwell/supervisor/design.hpp"
#include "dwell/supervisor/dwell_policy.hpp"

namespace dwell::supervisor {

/// When φ_e applies within a contact.
enum class ExplorerResetPolicy {
  kEveryTick,  ///< at every in-range tick (the text); "every_tick"
  kFirstTick,  ///< at the first tick of each contact only; "first_tick"
};
inline constexpr std::array<std::pair<ExplorerResetPolicy, std::string_view>, 2> kExplorerResetPolicyNames{
    {{ExplorerResetPolicy::kEveryTick, "every_tick"}, {ExplorerResetPolicy::kFirstTick, "first_tick"}}};
std::string_view ToString(ExplorerResetPolicy policy);

/// The explorer's bounds and disturbance (a scenario's `dwell:` section for it).
struct ExplorerBoundsConfig {
  double d_bar_e = 0.0067;       ///< d̄_e: Euclidean bound on ‖d_e‖ (§5.5), δ_e^u of (5-14)
  double lambda_e_u = 0.0;       ///< λ_e^u of (5-14): 0 with the heading measured (Remark 5.1)
  double etilde_e_M = 0.4;       ///< ẽ_e,M: bound on ‖ẽ_e‖ (§5.5: 0.4)
  double etilde_r_I = 0.2;       ///< ẽ_r,I: worst-case reset error, the relay's bound at contact (§5.5)
  double initial_etilde = 0.0;   ///< ‖ẽ_e(t0)‖ bound at the start (Assumption 5.3: 0)
  /// e_e,M of Theorem 5.4: 0 (no check), or > ẽ_e,M: (5-22) is checked at
  /// construction with λ_e^a of the controller and Δt_e^u of Remark 5.1 at ẽ_r,I.
  double e_e_M = 0.0;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(DWELL_FIELD(d_bar_e).Rule(">= 0").Meaning("d_bar_e, Euclidean bound on the explorer's disturbance (5-14)"));
    a->Visit(DWELL_FIELD(lambda_e_u).Rule(">= 0").Meaning(
        "lambda_e^u of (5-14): 0 with the heading measured (Remark 5.1), > 0 for Theorem 5.2's (5-18)"));
    a->Visit(DWELL_FIELD(etilde_e_M).Rule("> 0").Meaning("e_tilde_e,M, bound on |e_tilde_e| (Theorem 5.2)"));
    a->Visit(DWELL_FIELD(etilde_r_I).Rule(">= 0").Meaning(
        "e_tilde_r,I, worst-case reset error: the relay's bound at contact, < e_tilde_e,M"));
    a->Visit(DWELL_FIELD(initial_etilde).Rule(">= 0").Meaning("bound on |e_tilde_e(t0)| (Assumption 5.3: 0)"));
    a->Visit(DWELL_FIELD(e_e_M).Rule(">= 0").Meaning(
        "e_e,M of Theorem 5.4: 0 (not checked) or > e_tilde_e,M, with (5-22) checked against lambda_e^a"));
  }
};

/// What the explorer design is made of.
struct ExplorerDesignConfig {
  /// The reference vehicle (5-48): a circle over (x, y, θ) with its tangent
  /// heading (embedding dim 3, x 0, y 1, heading 2).
  std::shared_ptr<const planning::CirclePath> path;
  control::ExplorerTrackingConfig controller;  ///< c1, c2, c3 of the tracking law
  ExplorerBoundsConfig dwell;
  ExplorerResetPolicy reset = ExplorerResetPolicy::kEveryTick;

  /// The dwell policy's config: rem5.1 (λ_e^u = 0) or thm5.2, d̄_e, e_M = ẽ_e,M; no threshold
  /// (ehat_T = 0: ẽ_r,I is not one, see ExplorerDesign::WorstCaseResetError).
  DwellPolicyConfig PolicyConfig() const;
  /// Empty when valid, else a one-line reason naming the field, its value and the rule.
  std::string Validate() const;
};

/// The per-tick values of the explorer design.
struct ExplorerState final : DesignState {
  Vec x_hat;    ///< q̂_e (dim 3)
  Vec q_d;      ///< q_d(t) (dim 3), the report's x_σ
  Vec q_d_dot;  ///< q̇_d(t), the report's ẋ_σ
  control::ExplorerTrackingOutput out;  ///< the last Compute
  double time_s = 0.0;          ///< time of x_hat
  double t0_s = 0.0;            ///< Reset's t0
  bool acted = false;           ///< an Act has run since Reset
  bool update_this_tick = false;  ///< the measurement of this tick carried (x, y)
  bool reset_this_tick = false;   ///< φ_e applied this tick
  bool in_contact = false;        ///< the last tick carried an update
  bool awaiting_start = false;    ///< a contact ended: its excursion starts at the next Act
  bool excursion = false;         ///< the budget to the next update is running
  bool control_invalid = false;   ///< the last Act refused its inputs (counted at the next Estimate)
  double last_update_s = 0.0;     ///< t_e,j^a of the last φ_e (t0 before any)
  double reset_error_bound = 0.0; ///< bound on ‖ẽ_e(last_update_s)‖ = the relay's bound then (or ẽ_r,I)
  double max_dwell_s = 0.0;       ///< Δt_e^u from that bound
  double etilde_bound = 0.0;      ///< (5-19) now
  int updates = 0;                ///< φ_e applied since Reset
  int worst_case_updates = 0;     ///< of them, without a usable error_bound (ẽ_r,I used)
  std::unique_ptr<DesignState> Clone() const override { return std::make_unique<ExplorerState>(*this); }
};

class ExplorerDesign final : public Design {
 public:
  /// Design-value indices (DesignInfo::value_names, in this order).
  enum Value : int {
    kEtildeBound,      ///< "etilde_e_bound": (5-19) now
    kResetErrorBound,  ///< "reset_error_bound": ‖ẽ_e(t_e,j^a)‖ <= the relay's bound at the last update
    kDeadline,         ///< "deadline_s": t_e,j^a + Δt_e^u
    kSinceUpdate,      ///< "since_update_s": t − t_e,j^a
    kUpdates,          ///< "updates": φ_e applied so far
    kHeadingError,     ///< "theta_e": θ_d − θ̂
    kAlongTrack,       ///< "x_e": along-track error in q̂'s frame
    kCrossTrack,       ///< "y_e"
    kValueCount
  };

  /// Throws std::invalid_argument ("supervisor: " + the reason) when config.Validate() is not empty.
  explicit ExplorerDesign(const ExplorerDesignConfig& config);

  int dim() const override { return 3; }        // q_e = (x, y, θ) (5-47)
  int input_dim() const override { return 2; }  // v_e = (v1, v2)
  /// The heading alone (Assumption 5.8); the planar components come with an update.
  estimation::ComponentMask required_measurement() const override { return estimation::ComponentMask::Of({2}); }
  const DesignInfo& info() const override { return info_; }
  const DwellPolicy& policy() const override { return policy_; }
  const ExplorerDesignConfig& config() const { return config_; }
  const control::ExplorerTrackingController& controller() const { return controller_; }
  /// λ_e^a of the controller on the configured circle (explorer_tracking.hpp).
  double ConvergenceRate() const { return controller_.ConvergenceRate(config_.path->options().angular_rate_rad_s); }
  /// Δt_e^u from a reset error bound (m): Remark 5.1 or (5-18); 0 at or above ẽ_e,M.
  double MaxTimeBetweenUpdates(double reset_error_bound_m) const;
  /// ẽ_r,I (m): the reset error an update without the relay's bound assumes (dwell.etilde_r_I;
  /// the condition's reset_bound_name). Not a threshold: the policy has none (Threshold() is 0).
  double WorstCaseResetError() const { return config_.dwell.etilde_r_I; }

  std::unique_ptr<DesignState> MakeState() const override;
  void Reset(double t0, const Vec& x_hat0, DesignState& state) const override;
  void Estimate(double t, const Vec& held_command, const Vec* odometry, const estimation::Measurement* measurement,
                DesignState& state, DesignFaults& faults) const override;
  void Act(const TickEvents& tick, const BudgetClock& clock, BudgetClockState& clock_state, DesignState& state,
           Vec& command, DesignReport& report) const override;
  /// The updates over the run as "update_events": updates (φ_e applied) and
  /// worst_case_updates (of them, those without a usable bound from the relay,
  /// whose deadline assumed ẽ_r,I: safe, but shorter than the relay's bound gives).
  std::vector<RunCounter> RunCounters(const DesignState& state) const override;

 private:
  ExplorerDesignConfig config_;
  DwellPolicy policy_;
  control::ExplorerTrackingController controller_;
  DesignInfo info_;
};

/// Throws std::invalid_argument when the config is invalid.
DesignPtr MakeExplorerDesign(const ExplorerDesignConfig& config);

/// The explorer's heading alone at t (Assumption 5.8): mask {2}; x and y are not measured (NaN, so that
/// reading them by mistake is loud; the design reads the mask).
estimation::Measurement MakeExplorerHeadingMeasurement(double t, double theta_rad);
/// An update at a contact tick t: state (x̂_r,x + Δx, x̂_r,y + Δy, θ) with
/// (Δx, Δy) = (x_e − x_r)_xy the relative position the relay measures and θ
/// the explorer's own heading; mask all. relay_x_hat: the relay's estimate
/// (its x, y in components 0, 1); relay_etilde_bound_m: the relay's bound on
/// ‖ẽ_r(t)‖, the update's error (§5.5: sent with the reset signal), or none
/// (the explorer then assumes the worst case ẽ_r,I).
estimation::Measurement MakeExplorerUpdate(double t, const Vec& relay_x_hat, double relative_x_m, double relative_y_m,
                                           double theta_rad, std::optional<double> relay_etilde_bound_m = std::nullopt);

}  // namespace dwell::supervisor
