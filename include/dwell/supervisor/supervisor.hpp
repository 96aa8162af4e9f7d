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
/// Designs (chosen by the dwell condition):
/// - chapter 3 (thm3.1, rem3.1): observer (3-5)-(3-6) in F, predictor (3-7)
///   outside, controller (3-10) on the estimate, switching trajectory (3-24);
///   budget on V_σ = ½‖e1‖² + ½‖e2‖².
/// - chapter 4 with an observer (thm4.1, rem4.1, rem4.2): (4-17) whose input
///   x_p is the measurement in F and x̂ outside, observer (4-18)-(4-19),
///   auxiliary trajectory (4-20); budget on ‖e‖.
/// - chapter 4 with reset maps (thm4.1-reset, rem4.2-reset): x̂ ← x on entry
///   (§4.3), auxiliary trajectory (4-21) restarted from x(t_a), no minimum dwell.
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
/// Step() never allocates and never throws; configuration errors are thrown
/// once, by the constructor.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "dwell/control/generalized_tracking.hpp"
#include "dwell/control/holonomic_tracking.hpp"
#include "dwell/estimation/estimator.hpp"
#include "dwell/math/vector.hpp"
#include "dwell/models/drift.hpp"
#include "dwell/planning/switching_trajectory.hpp"
#include "dwell/supervisor/dwell_policy.hpp"

namespace dwell::supervisor {

enum class Mode : std::uint8_t { kFeedback = 0 /* p = a */, kDenied = 1 /* p = u */ };
std::string ToString(Mode mode);  ///< "a" | "u"

/// A measurement of the full state, time-stamped by the sensor.
struct Measurement {
  double time_s = 0.0;
  Vec state;
};

/// When the minimum dwell's clock starts (docs/FIDELITY.md).
enum class MinDwellClock { kPhysicalEntry, kEndOfReturn };

struct SupervisorConfig {
  std::shared_ptr<const models::Drift> model;  ///< the agent's model f of (3-1)
  std::shared_ptr<const planning::SwitchingTrajectory> trajectory;
  DwellPolicyConfig dwell;
  estimation::RobustifyingForm observer_form = estimation::RobustifyingForm::kSlidingMode;
  double observer_d_bar = 0.0;   ///< d̄ of the sgn / high-gain term: per-component bound on d
  double observer_epsilon = 0.1; ///< ε of the high-gain term (footnote 1, ch. 3)
  double controller_epsilon = 0.02;  ///< ε of (4-17); its d̄ is dwell.d_bar
  int estimator_substeps = 1;    ///< RK4 steps per tick for x̂
  double feedback_timeout_s = 0.0;  ///< mode a while the newest measurement is at most this old (> 0)
  MinDwellClock min_dwell_clock = MinDwellClock::kPhysicalEntry;
  /// Empty when valid, else a one-line reason naming the field.
  std::string Validate() const;
};

/// Snapshot after a Step(). Owned by the supervisor; valid until the next Step().
struct Status {
  Mode mode = Mode::kFeedback;
  planning::SwitchingPhase phase = planning::SwitchingPhase::kIdle;
  int cycle = 0;                  ///< number of excursions begun
  bool entered = false;           ///< feedback regained this tick (t_a)
  bool exited = false;            ///< feedback lost this tick (detected; t_u = last measurement)
  bool excursion_began = false;   ///< the planner began an excursion this tick
  double last_entry_s = 0.0;      ///< t_a of the current / last inside spell
  double last_exit_s = 0.0;       ///< t_u of the current / last denied spell
  double excursion_start_s = 0.0; ///< when the budget clock of the current / last excursion started
  double min_dwell_s = 0.0;       ///< Δt_a of the current cycle
  double max_dwell_s = 0.0;       ///< Δt_u of the current / last excursion
  /// Maximum dwell left while an excursion is under way (from its start until the
  /// return partition has reached the cushion; < 0: late), else minimum dwell left.
  double budget_left_s = 0.0;
  double bounded_value = 0.0;     ///< V_σ or ‖e‖ as estimated (in F, from the measurement)
  double worst_case_bound = 0.0;  ///< outside: bound propagated from the excursion start; in F: bounded_value
  double upper_bound = 0.0;       ///< V_M or e_M
  double threshold = 0.0;         ///< V_T or ê_T
  ErrorNorms errors;              ///< estimated norms (ẽ, e known only in F)
  Vec x_hat, x_sigma, x_sigma_dot, command;
};

class Supervisor {
 public:
  /// Throws std::invalid_argument when config.Validate() is not empty.
  explicit Supervisor(SupervisorConfig config);

  /// Starts at t0 with estimate x_hat0, inside F (Assumption 3.2): the first
  /// inside phase begins at t0 from the cushion.
  void Reset(double t0, const Vec& x_hat0);

  /// One control tick at time t (non-decreasing). `measurement`: the state
  /// measurement that arrived this tick, or null; `odometry`: measured
  /// velocity ẋ (dim n) or null. Writes the command v into `command` and
  /// returns the status. Never throws, never allocates.
  const Status& Step(double t, const Measurement* measurement, const Vec* odometry, Vec& command);

  const Status& status() const { return status_; }
  const SupervisorConfig& config() const { return config_; }
  const DwellPolicy& policy() const { return policy_; }
  int dim() const { return dim_; }

 private:
  // Each returns true when it changed the trajectory's schedule.
  bool OnEntry(double t, const Vec& y);
  bool BeginExcursion(double t, const ErrorNorms& errors, double already_elapsed_s);
  bool UpdatePlanner(double t, planning::SwitchingPhase phase, bool feedback, bool fresh);
  ErrorNorms EstimatedErrors(bool fresh) const;

  SupervisorConfig config_;
  DwellPolicy policy_;
  int dim_;
  bool chapter3_;
  bool reset_design_;
  estimation::Estimator estimator_;
  std::optional<control::HolonomicTrackingController> controller3_;
  std::optional<control::GeneralizedTrackingController> controller4_;

  // Context (Drake-style: everything that changes from tick to tick).
  estimation::EstimatorState estimate_;
  planning::SwitchingSchedule schedule_;
  Status status_;
  bool started_ = false;
  bool have_measurement_ = false;
  double last_measurement_s_ = 0.0;
  bool inside_pending_ = false;   ///< entry seen; inside phase waits for the return partition to end
  ErrorNorms last_measured_errors_;  ///< at the newest measured tick
  ErrorNorms exit_errors_;        ///< when the current excursion began
  double excursion_start_s_ = 0.0;
  Vec y_;                         ///< newest measurement
  std::optional<Vec> odometry_prev_;
  // The command held over the last period is status_.command.
  Vec drift_;                     ///< f at the controller's input, last evaluated at drift_time_s_
  double drift_time_s_ = 0.0;
  bool have_drift_ = false;       ///< drift_ = f(x̂, drift_time_s_) for the current x̂
};

}  // namespace dwell::supervisor
