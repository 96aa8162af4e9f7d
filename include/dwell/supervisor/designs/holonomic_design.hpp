#pragma once
/// The parts every holonomic design of chapters 3 and 4 shares, and the
/// designs themselves:
///  - HolonomicEstimation: x̂ by the observer (3-5)-(3-6) / (4-18)-(4-19) in F,
///    the predictor (3-7) / (4-18) outside, or the reset map x̂ ← x (§4.3);
///    with the reference x_σ evaluated on the switching trajectory after the
///    correction, and the errors (3-3), (3-4), (4-1) measured then;
///  - the cycle of the observer design (an entry computes Δt_a (3-16)/(4-10);
///    the inside phase starts when the return partition reached the cushion
///    with feedback; the excursion starts once Δt_a is over and the threshold
///    (2-34) holds, with Δt_u (3-17)/(4-11) from the errors then) and of the
///    reset design (an entry restarts the excursion from x(t_a), (4-21));
///  - HolonomicDesign<Derived>: a Design from those parts and the derived
///    design's controller (a CRTP hook, so the per-tick call is direct).
/// Chapter3Design ((3-10)) and Chapter4Design ((4-17)) are the two designs.
///
/// The cycle, its readings of the text and the budget's meaning are in
/// docs/FIDELITY.md; supervisor.hpp says when Step calls what.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "dwell/config_field.hpp"
#include "dwell/control/generalized_tracking.hpp"
#include "dwell/control/holonomic_tracking.hpp"
#include "dwell/estimation/estimator.hpp"
#include "dwell/models/drift.hpp"
#include "dwell/planning/switching_trajectory.hpp"
#include "dwell/supervisor/design.hpp"
#include "dwell/supervisor/dwell_policy.hpp"

namespace dwell::supervisor {

/// When the minimum dwell's clock starts (docs/FIDELITY.md).
enum class MinDwellClock { kPhysicalEntry, kEndOfReturn };

inline constexpr std::array<std::pair<estimation::RobustifyingForm, std::string_view>, 2> kRobustifyingFormNames{
    {{estimation::RobustifyingForm::kSlidingMode, "sliding_mode"}, {estimation::RobustifyingForm::kHighGain, "high_gain"}}};

/// The observer's correction (3-6) / (4-19) and the estimator's integration
/// (a scenario's `estimator:` section). Unused with reset maps but substeps.
struct HolonomicObserverConfig {
  estimation::RobustifyingForm form = estimation::RobustifyingForm::kSlidingMode;
  double gain = 0.0;     ///< k2 (3-6) or k_ẽ (4-19): > c, the drift's Lipschitz constant
  double d_bar = 0.0;    ///< d̄ of the sgn / high-gain term: per-component bound on d
  double epsilon = 0.1;  ///< ε of the high-gain term (footnote 1, ch. 3)
  int substeps = 1;      ///< RK4 steps per tick for x̂

  /// The correction's fields (not with reset maps).
  template <class Archive>
  void SerializeCorrection(Archive* a) {
    a->Visit(DWELL_FIELD(form).Names(kRobustifyingFormNames).Meaning(
        "`sliding_mode`: k ẽ + d̄ sgn(ẽ) (3-6)/(4-19); `high_gain`: (k + d̄²/ε) ẽ (footnote 1, ch. 3)"));
    a->Visit(DWELL_FIELD(gain).Required().Rule("> 0").Meaning(
        "k2 (3-6) or k_ẽ (4-19), times I; must exceed the model's Lipschitz constant"));
    a->Visit(DWELL_FIELD(d_bar).Rule(">= 0").Auto("the disturbance's per-component bound ‖d‖_∞").Meaning(
        "d̄ of the sgn / high-gain term"));
    a->Visit(DWELL_FIELD(epsilon).Rule("> 0").Meaning("ε of the high-gain form"));
  }
  template <class Archive>
  void SerializeIntegration(Archive* a) {
    a->Visit(DWELL_FIELD(substeps).Rule(">= 1").Meaning("RK4 steps per tick for x̂"));
  }
  template <class Archive>
  void Serialize(Archive* a) {
    SerializeCorrection(a);
    SerializeIntegration(a);
  }
};

/// The tracking controller (3-10) / (4-17) (a scenario's `controller:` section).
struct HolonomicControllerConfig {
  double gain = 0.0;       ///< k1 (3-10) or k (4-17), times I
  double epsilon = 0.02;   ///< ε of (4-17); its d̄ is the dwell condition's d_bar

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(DWELL_FIELD(gain).Required().Rule("> 0").Meaning(
        "k1 of (3-10) (chapter-3 conditions) or k of (4-17) (chapter 4), times I"));
    a->Visit(DWELL_FIELD(epsilon).Rule("> 0").Meaning("ε of (4-17) (chapter 4)"));
  }
};

/// What a chapter 3 or 4 design is made of.
struct HolonomicDesignConfig {
  std::shared_ptr<const models::Drift> model;  ///< the agent's model f of (3-1)
  std::shared_ptr<const planning::SwitchingTrajectory> trajectory;
  DwellConditionConfig dwell;          ///< condition, c, d̄ and bounds
  HolonomicObserverConfig observer;
  HolonomicControllerConfig controller;
  MinDwellClock min_dwell_clock = MinDwellClock::kPhysicalEntry;
  /// The dwell policy's config: `dwell` with the controller's and the observer's gains.
  DwellPolicyConfig PolicyConfig() const;
  /// Empty when valid, else a one-line reason naming the field.
  std::string Validate() const;
};

/// The per-tick values of a holonomic design.
struct HolonomicState final : DesignState {
  estimation::EstimatorState estimate;
  planning::SwitchingSchedule schedule;
  planning::SwitchingSample sample;
  planning::SwitchingPhase phase = planning::SwitchingPhase::kIdle;  ///< as reported at the end of the last tick
  Vec x_sigma, x_sigma_dot;
  bool inside_pending = false;       ///< entry seen; the inside phase waits for the return partition to end
  ErrorNorms last_measured_errors;   ///< at the newest measured tick
  Vec drift;                         ///< f at the controller's input, last evaluated at drift_time_s
  double drift_time_s = 0.0;
  bool have_drift = false;           ///< drift = f(x̂, drift_time_s) for the current x̂
  std::unique_ptr<DesignState> Clone() const override { return std::make_unique<HolonomicState>(*this); }
};

/// Throws std::invalid_argument ("supervisor: " + the reason) when `config` is invalid.
void CheckHolonomicDesignConfig(const HolonomicDesignConfig& config);

/// x̂ and the reference x_σ of a holonomic design (see the header comment).
class HolonomicEstimation {
 public:
  /// Throws std::invalid_argument when the config is invalid.
  explicit HolonomicEstimation(const HolonomicDesignConfig& config);

  int dim() const { return estimator_.dim(); }
  const estimation::Estimator& estimator() const { return estimator_; }
  const planning::SwitchingTrajectory& trajectory() const { return *trajectory_; }

  void Reset(double t0, const Vec& x_hat0, HolonomicState& s) const;
  /// x̂ to t with `held_command` (reusing f(x̂) the controller evaluated at the
  /// same x̂ and time), this tick's correction, x_σ(t), and the errors when measured.
  void Estimate(double t, const Vec& held_command, const Vec* odometry, const Vec* measurement, HolonomicState& s,
                DesignFaults& faults) const;
  /// ‖ê‖ (3-3)/(4-2); with a measurement y this tick ‖ẽ‖ (3-4)/(4-3) before
  /// its correction and ‖e‖ (4-1), else the last measured ‖ẽ‖ and ‖e‖ := ‖ê‖.
  ErrorNorms EstimatedErrors(const HolonomicState& s, const Vec* measurement) const;

 private:
  std::shared_ptr<const planning::SwitchingTrajectory> trajectory_;
  estimation::Estimator estimator_;
};

/// The planner's cycle of a holonomic design. Each returns true when it
/// changed the trajectory's schedule.
class HolonomicCycle {
 public:
  HolonomicCycle(std::shared_ptr<const planning::SwitchingTrajectory> trajectory, bool reset_map,
                 MinDwellClock min_dwell_clock)
      : trajectory_(std::move(trajectory)), reset_map_(reset_map), min_dwell_clock_(min_dwell_clock) {}

  /// Feedback regained at t with the measurement y: Δt_a (observer design) or
  /// the reset-map excursion restarted from y (4-21).
  bool OnEntry(double t, const Vec& y, HolonomicState& s, const BudgetClock& clock, BudgetClockState& cs) const;
  /// The inside phase, the excursion, or an excursion forced by lost feedback.
  bool Update(const TickEvents& tick, HolonomicState& s, const BudgetClock& clock, BudgetClockState& cs) const;
  /// Entry, then Update, then x_σ again if the schedule changed. Returns whether it did.
  bool Plan(const TickEvents& tick, HolonomicState& s, const BudgetClock& clock, BudgetClockState& cs) const;
  /// The design's report after the controller ran (errors, phase, budget counting).
  void Report(const TickEvents& tick, const HolonomicEstimation& estimation, bool replanned, HolonomicState& s,
              DesignReport& report) const;

  bool reset_map() const { return reset_map_; }

 private:
  bool BeginExcursion(double t, const ErrorNorms& errors, double already_elapsed_s, HolonomicState& s,
                      const BudgetClock& clock, BudgetClockState& cs) const;

  std::shared_ptr<const planning::SwitchingTrajectory> trajectory_;
  bool reset_map_;
  MinDwellClock min_dwell_clock_;
};

/// A Design from HolonomicEstimation, HolonomicCycle and the controller of
/// `Derived`, which implements
///   void Control(double t, const Vec* measurement, HolonomicState& s, Vec& command) const;
/// and may fill report.design_values in
///   void FillValues(const HolonomicState& s, const ErrorNorms& errors, DesignReport& report) const;
template <class Derived>
class HolonomicDesign : public Design {
 public:
  int dim() const final { return estimation_.dim(); }
  int input_dim() const final { return estimation_.dim(); }  // B = I: v ∈ Rⁿ (3-1)
  const DesignInfo& info() const final { return info_; }
  const DwellPolicy& policy() const final { return policy_; }
  const HolonomicDesignConfig& config() const { return config_; }
  const HolonomicEstimation& estimation() const { return estimation_; }

  std::unique_ptr<DesignState> MakeState() const final {
    auto s = std::make_unique<HolonomicState>();
    estimation_.Reset(0.0, Vec::Zero(dim()), *s);
    return s;
  }
  void Reset(double t0, const Vec& x_hat0, DesignState& state) const final {
    estimation_.Reset(t0, x_hat0, static_cast<HolonomicState&>(state));
  }
  void Estimate(double t, const Vec& held_command, const Vec* odometry, const estimation::Measurement* measurement,
                DesignState& state, DesignFaults& faults) const final {
    // Every component is required (the default required_measurement): the whole state is measured.
    estimation_.Estimate(t, held_command, odometry, measurement != nullptr ? &measurement->state : nullptr,
                         static_cast<HolonomicState&>(state), faults);
  }
  bool Tick(const TickContext& c) const final { return RunTick(*this, c); }
  void Act(const TickEvents& tick, const BudgetClock& clock, BudgetClockState& cs, DesignState& state, Vec& command,
           DesignReport& report) const final {
    auto& s = static_cast<HolonomicState&>(state);
    const bool replanned = cycle_.Plan(tick, s, clock, cs);
    const Vec* measurement = tick.monitor->fresh ? &tick.monitor->newest : nullptr;
    static_cast<const Derived*>(this)->Control(tick.t, measurement, s, command);
    s.drift_time_s = tick.t;
    cycle_.Report(tick, estimation_, replanned, s, report);
    static_cast<const Derived*>(this)->FillValues(s, report.errors, report);
  }

  /// No named values unless the derived design has some.
  void FillValues(const HolonomicState&, const ErrorNorms&, DesignReport&) const {}

 protected:
  /// Throws std::invalid_argument ("supervisor: ...") when config.Validate() is not empty.
  HolonomicDesign(const HolonomicDesignConfig& config, DesignInfo info)
      : config_(Checked(config)),
        policy_(config.PolicyConfig()),
        estimation_(config),
        cycle_(config.trajectory, UsesResetMap(config.dwell.condition), config.min_dwell_clock),
        info_(std::move(info)) {}

  static const HolonomicDesignConfig& Checked(const HolonomicDesignConfig& config) {
    CheckHolonomicDesignConfig(config);
    return config;
  }

  HolonomicDesignConfig config_;
  DwellPolicy policy_;
  HolonomicEstimation estimation_;
  HolonomicCycle cycle_;
  DesignInfo info_;
};

/// Chapter 3: observer (3-5)-(3-6) in F, predictor (3-7) outside, controller
/// (3-10) on x̂, switching trajectory (3-24); budgets on V_σ (thm3.1, rem3.1).
/// Reports V1 = ½‖ê‖² (3-13) and V2 = ½‖ẽ‖² (3-14).
class Chapter3Design final : public HolonomicDesign<Chapter3Design> {
 public:
  explicit Chapter3Design(const HolonomicDesignConfig& config);
  void Control(double t, const Vec* measurement, HolonomicState& s, Vec& command) const;
  void FillValues(const HolonomicState& s, const ErrorNorms& errors, DesignReport& report) const;

 private:
  control::HolonomicTrackingController controller_;
};

/// Chapter 4: controller (4-17) whose input x_p is the measurement in F and x̂
/// outside; observer (4-18)-(4-19) with the auxiliary trajectory (4-20)
/// (thm4.1, rem4.1, rem4.2), or the reset map x̂ ← x on entry with (4-21)
/// (thm4.1-reset, rem4.2-reset); budgets on ‖e‖. Reports V_etilde = ½‖ẽ‖² (4-9).
class Chapter4Design final : public HolonomicDesign<Chapter4Design> {
 public:
  explicit Chapter4Design(const HolonomicDesignConfig& config);
  void Control(double t, const Vec* measurement, HolonomicState& s, Vec& command) const;
  void FillValues(const HolonomicState& s, const ErrorNorms& errors, DesignReport& report) const;

 private:
  control::GeneralizedTrackingController controller_;
};

// ---- per-tick members, inline so that a design's Estimate and Act compile into one call each ----

inline void HolonomicEstimation::Estimate(double t, const Vec& held_command, const Vec* odometry, const Vec* measurement,
                                   HolonomicState& s, DesignFaults& faults) const {
  // x̂ over the last period with the command held (3-5)/(3-7)/(4-18); the
  // first RK4 stage reuses f(x̂, t) if the controller evaluated it at this x̂, t.
  if (t > s.estimate.time_s) {
    const bool drift_current = s.have_drift && s.drift_time_s == s.estimate.time_s;
    const estimation::EstimatorStatus status = estimator_.PropagateWith(
        s.estimate, t - s.estimate.time_s, held_command, odometry, drift_current ? &s.drift : nullptr);
    faults.rejected_odometry += status.odometry_rejected ? 1 : 0;
    faults.invalid_ticks += status.invalid_input ? 1 : 0;
  }
  s.have_drift = false;
  // This tick's measurement: observer correction (3-6)/(4-19) or reset map (§4.3).
  faults.invalid_ticks += estimator_.CorrectWith(s.estimate, t, measurement).invalid_input ? 1 : 0;
  s.sample = trajectory_->Evaluate(t, s.schedule, s.x_sigma, s.x_sigma_dot);
  if (measurement != nullptr) s.last_measured_errors = EstimatedErrors(s, measurement);
}

inline ErrorNorms HolonomicEstimation::EstimatedErrors(const HolonomicState& s, const Vec* measurement) const {
  ErrorNorms errors;
  errors.e_hat = Distance(s.estimate.x_hat, s.x_sigma);  // (3-3), (4-2)
  if (measurement != nullptr) {
    errors.e_tilde = s.estimate.e_tilde_norm;  // (3-4), (4-3), before this tick's correction
    errors.e = Distance(*measurement, s.x_sigma);  // (4-1)
  } else {
    errors.e_tilde = s.last_measured_errors.e_tilde;
    errors.e = errors.e_hat;
  }
  return errors;
}

inline bool HolonomicCycle::Plan(const TickEvents& tick, HolonomicState& s, const BudgetClock& clock,
                          BudgetClockState& cs) const {
  bool replanned = tick.monitor->entered && OnEntry(tick.t, tick.monitor->newest, s, clock, cs);
  replanned = Update(tick, s, clock, cs) || replanned;
  // x_σ, ẋ_σ again only if the schedule changed this tick.
  if (replanned) s.sample = trajectory_->Evaluate(tick.t, s.schedule, s.x_sigma, s.x_sigma_dot);
  s.phase = s.sample.phase;
  return replanned;
}

inline void HolonomicCycle::Report(const TickEvents& tick, const HolonomicEstimation& estimation, bool replanned,
                            HolonomicState& s, DesignReport& report) const {
  const bool fresh = tick.monitor->fresh;
  // The errors of Estimate unless x_σ was evaluated again.
  report.errors = fresh && !replanned ? s.last_measured_errors
                                      : estimation.EstimatedErrors(s, fresh ? &tick.monitor->newest : nullptr);
  report.phase = s.phase;
  const bool in_excursion = s.schedule.mode == planning::ScheduleMode::kExcursion ||
                            s.schedule.mode == planning::ScheduleMode::kResetExcursion;
  // The maximum dwell counts from the excursion's start until the return
  // partition has reached the cushion with feedback.
  report.excursion_under_way = in_excursion && !(tick.feedback && s.phase == planning::SwitchingPhase::kAtCushion);
  report.x_hat_source = &s.estimate.x_hat;
  report.x_sigma_source = &s.x_sigma;
  report.x_sigma_dot_source = &s.x_sigma_dot;
}

inline bool HolonomicCycle::Update(const TickEvents& tick, HolonomicState& s, const BudgetClock& clock,
                                   BudgetClockState& cs) const {
  using planning::SwitchingPhase;
  if (reset_map_) return false;  // the reset design's cycle is driven by entries alone
  const double t = tick.t;
  const SwitchingPhase phase = s.sample.phase;
  const FeedbackMonitorState& monitor = *tick.monitor;
  if (s.inside_pending && tick.feedback && (phase == SwitchingPhase::kAtCushion || phase == SwitchingPhase::kIdle)) {
    // The return partition has reached x_ε: the inside phase begins, for what
    // is left of Δt_a counted from the physical entry (or all of it).
    const double elapsed = min_dwell_clock_ == MinDwellClock::kPhysicalEntry ? t - monitor.last_entry_s : 0.0;
    if (trajectory_->BeginInside(t, std::max(0.0, cs.min_dwell_s - elapsed), s.schedule) ==
        planning::ScheduleStatus::kOk) {
      s.inside_pending = false;
      return true;
    }
    return false;
  }
  if (phase == SwitchingPhase::kAwaitingExit && tick.feedback && monitor.fresh) {
    // Leave once the threshold holds (2-34); otherwise stay at x_int longer (Remark 3.3).
    const ErrorNorms& errors = s.last_measured_errors;
    const DwellPolicy& policy = clock.policy();
    return policy.ThresholdValue(errors) <= policy.Threshold() && BeginExcursion(t, errors, 0.0, s, clock, cs);
  }
  if (!tick.feedback && (phase == SwitchingPhase::kInside || phase == SwitchingPhase::kAwaitingExit)) {
    // Feedback lost before the planner left: the excursion began at the last measurement.
    s.inside_pending = false;
    return BeginExcursion(t, s.last_measured_errors, t - monitor.last_measurement_s, s, clock, cs);
  }
  return false;
}

inline void Chapter3Design::Control(double t, const Vec*, HolonomicState& s, Vec& command) const {
  // f evaluated once: it is f(x̂, t), so the next tick's RK4 starts from it.
  const bool observer_on = s.estimate.mode == estimation::FeedbackMode::kAvailable;
  config_.model->Evaluate(s.estimate.x_hat, t, s.drift);
  controller_.ComputeWithDrift(s.drift, s.estimate.x_hat, s.x_sigma, s.x_sigma_dot,
                               observer_on ? &s.estimate.v_r : nullptr, command);  // (3-10)
  s.have_drift = true;
}

inline void Chapter3Design::FillValues(const HolonomicState&, const ErrorNorms& errors, DesignReport& report) const {
  report.design_values[0] = 0.5 * errors.e_hat * errors.e_hat;      // V1 = ½‖e1‖² (3-13)
  report.design_values[1] = 0.5 * errors.e_tilde * errors.e_tilde;  // V2 = ½‖e2‖² (3-14)
}

inline void Chapter4Design::Control(double t, const Vec* measurement, HolonomicState& s, Vec& command) const {
  // x_p of (4-17): the measurement in F, x̂ outside; f evaluated once, and when
  // it is f(x̂, t) (after x̂ ← x, x̂ and the measurement are equal) the next
  // tick's RK4 starts from it.
  const Vec& x_p = measurement != nullptr ? *measurement : s.estimate.x_hat;
  config_.model->Evaluate(x_p, t, s.drift);
  controller_.ComputeWithDrift(s.drift, x_p, s.x_sigma, s.x_sigma_dot, command);  // (4-17)
  s.have_drift = &x_p == &s.estimate.x_hat || s.estimate.reset_applied;
}

inline void Chapter4Design::FillValues(const HolonomicState&, const ErrorNorms& errors, DesignReport& report) const {
  report.design_values[0] = 0.5 * errors.e_tilde * errors.e_tilde;  // V_ẽ = ½‖ẽ‖² (4-9)
}

/// The design of the config's condition: Chapter3Design or Chapter4Design.
/// Throws std::invalid_argument when the config is invalid.
DesignPtr MakeHolonomicDesign(const HolonomicDesignConfig& config);

}  // namespace dwell::supervisor
