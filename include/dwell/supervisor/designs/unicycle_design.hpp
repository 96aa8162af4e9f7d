#pragma once
/// Chapter 2's design: a unicycle that tracks a Bézier path while the
/// landmark of its camera comes and goes, as a supervisor::Design.
///
/// Per tick (the supervisor calls Estimate, then Act):
///   Estimate: z_d advanced by (2-22) over the last period with the rate of
///             the last command held (UnicycleTrackingController::Advance);
///             q̂ over the period with the held command v: the observer
///             (2-7) with R of (2-28) if the last tick saw the landmark, the
///             predictor (2-8) (projected if a box is given) otherwise; then
///             this tick's measurement y = q: e2 = y − q̂ (2-11) before the
///             correction, and R = k3 e2 + d̄ sgn(e2) (2-28) for this tick.
///   Act:      the reference q_d, q̇_d, v_d at t from the spline (2-6); the
///             controller (2-9)-(2-25) on q̂ with the R the observer applies
///             this tick (zero while the predictor runs); the command v
///             (2-17); the budgets: at each regain t_a (the monitor's entry)
///             the minimum visibility dwell Δt_a (2-35) from V_σ(t_a), at
///             each loss the maximum loss-of-visibility dwell Δt_u (2-36)
///             from V_σ(t_u), t_u = the last measurement (StartExcursion);
///             the clock propagates the worst-case bound (2-40) while lost.
///
/// V_σ = V1 + V2 (2-32): V1 = ½w² + ½z̃ᵀz̃ (2-30) from the controller (known
/// every tick: it is a function of q̂, q_d and z_d), V2 = ½‖e2‖² (2-31) with
/// e2 known only when the landmark is seen (before that tick's correction,
/// like chapter 3's ẽ); while it is lost the last measured e2 is used (the
/// true V2 grows, bounded by (2-40) through the clock).
///
/// Phase. There is no switching trajectory: the reference is the path itself
/// at all times, and the design does not plan its visibility online. The
/// report's phase says which of (2-39)'s two subsystems is active:
/// SwitchingPhase::kInside ("inside") while the landmark is seen (p = a),
/// SwitchingPhase::kU2 ("u2", on the path) while it is lost (p = u), and
/// SwitchingPhase::kIdle before the first measurement. The excursion is
/// under way from a loss until the next regain (the budget left then counts
/// Δt_u down), so a run's cycle analysis counts time on the path while lost.
///
/// The report's errors: e_hat = ‖e1‖ = ‖q̂ − q_d‖ (2-9), e_tilde = ‖e2‖,
/// e = ‖y − q_d‖ when measured (else ‖e1‖); its x_σ is q_d and ẋ_σ is q̇_d.
///
/// Planner (UnicyclePlannerConfig; both off by default, the text). The
/// reference is read at the path clock s(t) = t − (time paused so far), so a
/// pause re-times the rest of the path. hold_before_loss: while the landmark
/// is seen and the next predicted loss of the nominal path (the visibility
/// plan's t_u, in path time, i.e. at t_u + the pause so far) is within one
/// tick of s, the path clock stops (v_d = v̇_d = 0: the controller regulates
/// to the frozen q_d(s)) until V_σ <= V_T (2-34) and the minimum dwell Δt_a
/// (2-35) since the last regain are both met. on_budget_exhausted:
/// face_landmark: once Δt_u (2-36) of the loss under way has run out with the
/// landmark still lost, the command is v1 = 0 and v2 = k2 β (β the signed
/// bearing of the landmark from the camera axis at q̂, saturated at the
/// base's ω_max when it has one) until the landmark is seen again; the path
/// clock stands meanwhile, and the phase is SwitchingPhase::kAtCushion
/// ("budget used up; holding"). Each such turn is counted
/// (UnicyclePlannerCounts); its regain is late and stays late in the run's
/// cycles (the budget clock is not restarted).
///
/// Not for a holonomic agent (HolonomicDesign), nor for a path re-planned
/// online beyond pausing it. Estimate and Act never allocate and never throw; a
/// tick whose inputs the controller or the estimator refuse is counted in
/// DesignFaults::invalid_ticks (a run that overflows shows there and in its
/// non-finite values, nothing saturates the commands).

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "dwell/config_field.hpp"
#include "dwell/control/unicycle_tracking.hpp"
#include "dwell/estimation/estimator.hpp"
#include "dwell/math/projection.hpp"
#include "dwell/planning/bezier_path.hpp"
#include "dwell/supervisor/design.hpp"
#include "dwell/supervisor/dwell_policy.hpp"

namespace dwell::supervisor {

/// The observer's update term (2-28) and the estimator's integration (a
/// scenario's `estimator:` section for this design).
struct UnicycleObserverConfig {
  double k3 = 20.0;    ///< k3 of (2-28) (§2.4: 20)
  double d_bar = 0.0;  ///< d̄ of the sgn term of (2-28): a per-component bound on d (0: the term is off)
  int substeps = 4;    ///< RK4 steps per tick for q̂

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(DWELL_FIELD(k3).Rule("> 0").Meaning("k3 of R = k3 e2 + d̄ sgn(e2) (2-28); e2 decays at k3 (2-38)"));
    a->Visit(DWELL_FIELD(d_bar).Rule(">= 0").Meaning(
        "d̄ of the sgn term of (2-28), a per-component bound on d; it enters f (2-14) through R, divided by δ_d²"));
    a->Visit(DWELL_FIELD(substeps).Rule(">= 1").Meaning("RK4 steps per tick for q̂"));
  }
};

/// What the planner does when a loss's maximum dwell Δt_u (2-36) runs out
/// with the landmark still lost.
enum class BudgetExhaustedAction {
  kContinue,      ///< keep tracking the path (the text); "continue"
  kFaceLandmark,  ///< stop (v1 = 0) and turn toward the landmark until it is seen; "face_landmark"
};
inline constexpr std::array<std::pair<BudgetExhaustedAction, std::string_view>, 2> kBudgetExhaustedActionNames{
    {{BudgetExhaustedAction::kContinue, "continue"}, {BudgetExhaustedAction::kFaceLandmark, "face_landmark"}}};

/// The online planner of the design (a scenario's `planner:` section, with
/// the facts the loader adds from the plan at load, the region and the base).
struct UnicyclePlannerConfig {
  bool hold_before_loss = false;  ///< pause the path before a predicted loss until (2-34), (2-35) hold
  BudgetExhaustedAction on_budget_exhausted = BudgetExhaustedAction::kContinue;
  /// The predicted losses t_u of the nominal path q_d(t), in path time (s),
  /// ascending: the starts of the visibility plan's lost intervals
  /// (scenario/visibility_check.hpp). Read by hold_before_loss only.
  std::vector<double> predicted_losses_s;
  /// The landmark and the camera axis θ_cam (the region's), for face_landmark's bearing.
  double landmark_x_m = 0.0, landmark_y_m = 0.0, camera_offset_rad = 0.0;
  /// ω_max of the base (> 0), or 0: face_landmark's turn is not saturated.
  double max_angular_radps = 0.0;

  /// The scenario keys (`planner.hold_before_loss`, `planner.on_budget_exhausted`).
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(DWELL_FIELD(hold_before_loss).Meaning(
        "before a predicted loss of the nominal path (shifted by the pause so far), pause the path (v_d = 0) while the "
        "landmark is seen until V_sigma <= V_T (2-34) and the min dwell (2-35) hold; false: the text"));
    a->Visit(DWELL_FIELD(on_budget_exhausted).Names(kBudgetExhaustedActionNames).Meaning(
        "when the max loss dwell (2-36) runs out with the landmark lost: `continue` on the path (the text) or "
        "`face_landmark` (v1 = 0, turn toward it at k2 x bearing, saturated at the base's ω_max; counted, still late)"));
  }
};

/// What the unicycle design is made of.
struct UnicycleDesignConfig {
  std::shared_ptr<const planning::BezierPath> path;  ///< the desired trajectory (2-6), over the pose
  control::UnicycleTrackingConfig controller;        ///< k1, k2, α0, α1, ε1, z_d(0) of (2-20)-(2-24)
  UnicycleObserverConfig observer;                   ///< k3 and d̄ of (2-28)
  /// Theorem 2.1's constants: `lipschitz` is c of λ_u = 2c + 1 (2-38), `d_bar`
  /// the Euclidean bound ‖d‖ <= d̄ of (2-5) in ε = ½d̄² (2-38), V_M and V_T
  /// the bounds (2-33), (2-34). `condition` is ignored: it is thm2.1.
  DwellConditionConfig dwell;
  /// The proj of (2-8): a box on chosen components of q̂ (e.g. x, y); none: the identity.
  std::optional<math::ComponentBox> predictor_projection;
  UnicyclePlannerConfig planner;  ///< hold_before_loss, on_budget_exhausted (both off: the text)

  /// The dwell policy's config: `dwell` with the gains of Theorem 2.1.
  DwellPolicyConfig PolicyConfig() const;
  /// Empty when valid, else a one-line reason naming the field, its value and the rule.
  std::string Validate() const;
};

/// What the planner did over a run (UnicycleState::planner_counts).
struct UnicyclePlannerCounts {
  int holds = 0;                   ///< pauses begun before a predicted loss (hold_before_loss)
  double held_s = 0.0;             ///< time the path stood in them
  int budget_exhausted_turns = 0;  ///< losses whose Δt_u ran out, met by a turn toward the landmark
  double turn_s = 0.0;             ///< time spent turning (the path stood)
};

/// The per-tick values of the unicycle design.
struct UnicycleState final : DesignState {
  estimation::EstimatorState estimate;
  control::UnicycleTrackingState control;
  control::UnicycleTrackingOutput out;   ///< the last Compute
  bool have_output = false;              ///< out holds a command whose ω_zd Advance may apply
  bool control_invalid = false;          ///< the last Compute refused its inputs (counted at the next Estimate)
  control::UnicycleReference reference;  ///< q_d, v_d, v̇_d at the last Act
  planning::UnicycleReference planar;    ///< the spline's sample (scratch)
  Vec q_d_dot;                           ///< q̇_d (2-6): the report's ẋ_σ
  Vec e2;                                ///< y − q̂ at the newest measured tick, before its correction (2-11)
  double e2_norm = 0.0;
  double measured_e = 0.0;               ///< ‖y − q_d‖ at this tick when measured
  bool measured_this_tick = false;
  double V1 = 0.0, V2 = 0.0, V_sigma = 0.0;  ///< (2-30)-(2-32) at the last Act
  ErrorNorms last_measured_errors;       ///< the condition's errors at the newest measured tick (V_σ(t_u))
  bool seen_once = false;                ///< a measurement has arrived since Reset
  bool lost = false;                     ///< the landmark is lost: the excursion (and its Δt_u) is under way
  planning::SwitchingPhase phase = planning::SwitchingPhase::kIdle;
  // The planner (UnicyclePlannerConfig).
  double path_time_s = 0.0;        ///< s(t): the path's time at the last Act
  double paused_s = 0.0;           ///< t − s(t) once the last pause has ended
  double last_act_s = 0.0;         ///< t of the last Act
  bool acted = false;              ///< an Act has run since Reset
  bool holding = false;            ///< the last Act paused the path before a predicted loss
  bool turning = false;            ///< the last Act turned toward the landmark (budget exhausted)
  std::size_t next_loss = 0;       ///< index of the next predicted loss in path time
  UnicyclePlannerCounts planner_counts;
  std::unique_ptr<DesignState> Clone() const override { return std::make_unique<UnicycleState>(*this); }
};

class UnicycleDesign final : public Design {
 public:
  /// Design-value indices (DesignInfo::value_names, in this order).
  enum Value : int { kV1, kV2, kVSigma, kW, kZTildeNorm, kDeltaD, kOmegaZd, kZdRadiusError, kValueCount };

  /// Throws std::invalid_argument ("supervisor: " + the reason) when config.Validate() is not empty.
  explicit UnicycleDesign(const UnicycleDesignConfig& config);

  int dim() const override { return 3; }        // the pose q = (x, y, θ) (2-2)
  int input_dim() const override { return 2; }  // v = (v1, v2) (2-4)
  /// The pose, all three components (Assumption 2.1: q from the image).
  estimation::ComponentMask required_measurement() const override { return estimation::ComponentMask::FirstN(3); }
  const DesignInfo& info() const override { return info_; }
  const DwellPolicy& policy() const override { return policy_; }
  const UnicycleDesignConfig& config() const { return config_; }
  const estimation::Estimator& estimator() const { return estimator_; }
  const control::UnicycleTrackingController& controller() const { return controller_; }

  std::unique_ptr<DesignState> MakeState() const override;
  void Reset(double t0, const Vec& x_hat0, DesignState& state) const override;
  void Estimate(double t, const Vec& held_command, const Vec* odometry, const estimation::Measurement* measurement,
                DesignState& state, DesignFaults& faults) const override;
  void Act(const TickEvents& tick, const BudgetClock& clock, BudgetClockState& clock_state, DesignState& state,
           Vec& command, DesignReport& report) const override;
  /// The planner's counts (UnicyclePlannerCounts) as "planner_events": holds,
  /// held_s, budget_exhausted_turns, turn_s.
  std::vector<RunCounter> RunCounters(const DesignState& state) const override;

  /// The errors Theorem 2.1's policy reads, from V1 (2-30), ‖e1‖, ‖e2‖ and
  /// ‖y − q_d‖: the one place the design's values meet the condition (its
  /// BoundedValue is V_σ = V1 + ½‖e2‖² (2-32)).
  static ErrorNorms ConditionErrors(double V1, double e1_norm, double e2_norm, double e);
  /// Δt_a (2-35) from the errors at a regain; +∞ when V_σ is not finite (never served).
  double MinVisibilityDwell(const ErrorNorms& at_entry) const;
  /// Δt_u (2-36) from the errors at a loss; 0 when V_σ(t_u) >= V_M or is not finite.
  double MaxLossOfVisibilityDwell(const ErrorNorms& at_exit) const;

 private:
  UnicycleDesignConfig config_;
  DwellPolicy policy_;
  estimation::Estimator estimator_;
  control::UnicycleTrackingController controller_;
  DesignInfo info_;
};

/// Throws std::invalid_argument when the config is invalid.
DesignPtr MakeUnicycleDesign(const UnicycleDesignConfig& config);

}  // namespace dwell::supervisor
