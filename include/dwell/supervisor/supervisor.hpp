#pragma once
/// The deployable per-tick chain of DESIGN.md: measurement? → switched
/// estimator (observer | predictor | reset map) → dwell-time budget → planner
/// (switching / auxiliary trajectory) → controller → command.
///
/// A robot, a ROS node or the simulator calls Step() once per control tick
/// with what a robot has: the time, a measurement of the state if one
/// arrived, and optionally a measured velocity (odometry). The supervisor
/// never sees the true state: it knows the feedback region's geometry (to
/// plan) but learns that feedback is available only from measurements
/// arriving (mode a while the newest is at most `feedback_timeout_s` old).
///
/// A supervisor is three pieces (docs/ARCHITECTURE.md):
/// - a feedback monitor (feedback_monitor.hpp): measurements → mode a/u,
///   entry t_a, exit t_u, timeout, rejected measurements;
/// - a budget clock (budget_clock.hpp): minimum / maximum dwell left, which of
///   the two, lateness, the worst-case bound while denied;
/// - a design (design.hpp): estimator, planner and controller of one chapter.
///   The holonomic designs of chapters 3 and 4 (designs/holonomic_design.hpp)
///   are chosen by the dwell condition:
///   - chapter 3 (thm3.1, rem3.1): observer (3-5)-(3-6) in F, predictor (3-7)
///     outside, controller (3-10) on the estimate, switching trajectory (3-24);
///     budget on V_σ = ½‖e1‖² + ½‖e2‖².
///   - chapter 4 with an observer (thm4.1, rem4.1, rem4.2): (4-17) whose input
///     x_p is the measurement in F and x̂ outside, observer (4-18)-(4-19),
///     auxiliary trajectory (4-20); budget on ‖e‖.
///   - chapter 4 with reset maps (thm4.1-reset, rem4.2-reset): x̂ ← x on entry
///     (§4.3), auxiliary trajectory (4-21) restarted from x(t_a), no minimum dwell.
///
/// The cycle (docs/FIDELITY.md): entry t_a = first measurement after a
/// denied spell; the minimum dwell Δt_a (3-16)/(4-10) is computed then and
/// counted from t_a (or, optionally, from the end of the return partition);
/// the inside phase of the trajectory begins when the return partition has
/// reached the cushion; once it is over and the threshold (V_T / ê_T) holds,
/// the excursion begins with the maximum dwell Δt_u (3-17)/(4-11)/... from the
/// errors at that instant. While denied, the worst-case bound is propagated
/// from those errors and the budget left counts down.
///
/// The per-tick state is one copyable value (SupervisorState): copy it to
/// checkpoint, Restore it to go back; copying a Supervisor copies it too.
/// Step() never allocates and never throws; configuration errors are thrown
/// once, by the constructor.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "dwell/estimation/measurement.hpp"
#include "dwell/math/vector.hpp"
#include "dwell/planning/switching_trajectory.hpp"
#include "dwell/supervisor/budget_clock.hpp"
#include "dwell/supervisor/design.hpp"
#include "dwell/supervisor/designs/holonomic_design.hpp"
#include "dwell/supervisor/dwell_policy.hpp"
#include "dwell/supervisor/feedback_monitor.hpp"

namespace dwell::supervisor {

std::string ToString(Mode mode);  ///< "a" | "u"

using estimation::Measurement;

/// A holonomic design (chapters 3, 4) and the feedback timeout: what a
/// scenario gives a supervisor.
struct SupervisorConfig : HolonomicDesignConfig {
  double feedback_timeout_s = 0.0;  ///< mode a while the newest measurement is at most this old (> 0)
  /// Empty when valid, else a one-line reason naming the field.
  std::string Validate() const;
};

/// Snapshot after a Step(). Owned by the supervisor; valid until the next Step().
///
/// It is the monitor's state (mode, entered, exited, last_entry_s,
/// last_exit_s, rejected_measurements, ...), the clock's (cycle,
/// excursion_began, excursion_start_s, min_dwell_s, max_dwell_s, budget_kind,
/// budget_left_s, late, worst_case_bound), the design's report (phase,
/// errors, design_values) and the refused inputs (rejected_odometry,
/// invalid_ticks; rejected_measurements is the monitor's) as its bases, so
/// the parts write their values in place, plus what the supervisor adds.
struct Status : FeedbackMonitorState, BudgetClockState, DesignReport, DesignFaults {
  double bounded_value = 0.0;     ///< V_σ or ‖e‖ as estimated (in F, from the measurement)
  double upper_bound = 0.0;       ///< V_M or e_M
  double threshold = 0.0;         ///< V_T or ê_T
  Vec x_hat, x_sigma, x_sigma_dot, command;

  const FeedbackMonitorState& monitor() const { return *this; }
  const BudgetClockState& clock() const { return *this; }
  const DesignReport& report() const { return *this; }
};

/// Everything that changes from tick to tick (Drake's Context), as one value.
struct SupervisorState {
  SupervisorState() = default;
  SupervisorState(const SupervisorState& other);
  SupervisorState& operator=(const SupervisorState& other);
  SupervisorState(SupervisorState&&) noexcept = default;
  SupervisorState& operator=(SupervisorState&&) noexcept = default;

  bool started = false;
  std::unique_ptr<DesignState> design;  ///< deep-copied with the rest
  std::optional<Vec> odometry_prev;     ///< the odometry of the last tick, fed to the next prediction
  /// The monitor's, the clock's and the design's report (its bases) and the
  /// command held over the last period (status.command).
  Status status;
};

class Supervisor {
 public:
  /// The general form: a design and the feedback timeout (> 0, finite).
  /// Throws std::invalid_argument on a null design or a bad timeout.
  Supervisor(DesignPtr design, double feedback_timeout_s);
  /// The holonomic design of the config's condition (MakeHolonomicDesign).
  /// Throws std::invalid_argument when config.Validate() is not empty.
  explicit Supervisor(SupervisorConfig config);

  /// Starts at t0 with estimate x_hat0, inside F (Assumption 3.2): the first
  /// inside phase begins at t0 from the cushion.
  void Reset(double t0, const Vec& x_hat0);

  /// One control tick at time t (non-decreasing). `measurement`: the state
  /// measurement that arrived this tick, or null; `odometry`: measured
  /// velocity ẋ (dim n) or null. Writes the command into `command` (dim m)
  /// and returns the status. Never throws, never allocates.
  const Status& Step(double t, const Measurement* measurement, const Vec* odometry, Vec& command);

  const Status& status() const { return state_.status; }
  const Design& design() const { return *design_; }
  const DesignPtr& design_ptr() const { return design_; }
  const DwellPolicy& policy() const { return design_->policy(); }
  const FeedbackMonitor& monitor() const { return monitor_; }
  /// The holonomic configuration this supervisor was made from (empty for the general form).
  const std::optional<SupervisorConfig>& config() const { return config_; }
  int dim() const { return design_->dim(); }
  int input_dim() const { return design_->input_dim(); }

  /// The whole per-tick state: copy it to checkpoint.
  const SupervisorState& state() const { return state_; }
  /// Goes back to a state taken from this supervisor (or a copy of it).
  void Restore(const SupervisorState& state) { state_ = state; }

 private:
  DesignPtr design_;
  std::optional<SupervisorConfig> config_;
  FeedbackMonitor monitor_;
  BudgetClock clock_;
  SupervisorState state_;
};

}  // namespace dwell::supervisor
