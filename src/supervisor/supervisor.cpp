#include "dwell/supervisor/supervisor.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace dwell::supervisor {
namespace {

using planning::SwitchingPhase;

estimation::EstimatorConfig MakeEstimatorConfig(const SupervisorConfig& c) {
  estimation::EstimatorConfig e;
  e.correction = UsesResetMap(c.dwell.condition) ? estimation::CorrectionMode::kResetMap
                                                 : estimation::CorrectionMode::kObserver;
  e.substeps = c.estimator_substeps;
  return e;
}

std::optional<estimation::RobustifyingTerm> MakeRobustifyingTerm(const SupervisorConfig& c) {
  if (UsesResetMap(c.dwell.condition) || !c.model) return std::nullopt;
  const int n = c.model->dim();
  if (c.observer_form == estimation::RobustifyingForm::kHighGain) {
    return estimation::RobustifyingTerm::HighGain(n, c.dwell.observer_gain, c.observer_d_bar, c.observer_epsilon);
  }
  return estimation::RobustifyingTerm::SlidingMode(n, c.dwell.observer_gain, c.observer_d_bar);
}

const SupervisorConfig& Checked(const SupervisorConfig& c) {
  if (auto error = c.Validate(); !error.empty()) throw std::invalid_argument("supervisor: " + error);
  return c;
}

}  // namespace

std::string ToString(Mode mode) { return mode == Mode::kFeedback ? "a" : "u"; }

std::string SupervisorConfig::Validate() const {
  if (!model) return "model is missing";
  if (!trajectory) return "trajectory is missing";
  if (trajectory->dim() != model->dim()) {
    return fmt::format("trajectory dimension {} differs from the model's {}", trajectory->dim(), model->dim());
  }
  if (auto e = dwell.Validate(); !e.empty()) return "dwell." + e;
  if (!(feedback_timeout_s > 0.0) || !std::isfinite(feedback_timeout_s)) {
    return fmt::format("feedback_timeout_s = {}; expected > 0", feedback_timeout_s);
  }
  if (!(observer_d_bar >= 0.0)) return fmt::format("observer_d_bar = {}; expected >= 0", observer_d_bar);
  if (!(observer_epsilon > 0.0)) return fmt::format("observer_epsilon = {}; expected > 0", observer_epsilon);
  if (!(controller_epsilon > 0.0)) return fmt::format("controller_epsilon = {}; expected > 0", controller_epsilon);
  if (estimator_substeps < 1) return fmt::format("estimator_substeps = {}; expected >= 1", estimator_substeps);
  return {};
}

Supervisor::Supervisor(SupervisorConfig config)
    : config_(Checked(config)),
      policy_(config_.dwell),
      dim_(config_.model->dim()),
      chapter3_(BoundsLyapunovValue(config_.dwell.condition)),
      reset_design_(UsesResetMap(config_.dwell.condition)),
      estimator_(config_.model, MakeEstimatorConfig(config_), MakeRobustifyingTerm(config_)) {
  if (chapter3_) {
    controller3_.emplace(config_.model, config_.dwell.tracking_gain);  // (3-10)
  } else {
    controller4_.emplace(config_.model, config_.dwell.tracking_gain, config_.dwell.d_bar,
                         config_.controller_epsilon);  // (4-17)
  }
  schedule_ = config_.trajectory->MakeSchedule();
  status_.upper_bound = policy_.UpperBound();
  status_.threshold = policy_.Threshold();
  y_ = Vec::Zero(dim_);
  drift_ = Vec::Zero(dim_);
  odometry_prev_ = Vec::Zero(dim_);
  odometry_prev_.reset();
}

void Supervisor::Reset(double t0, const Vec& x_hat0) {
  estimate_ = estimator_.MakeState(t0, x_hat0);
  schedule_ = config_.trajectory->MakeSchedule();
  status_ = Status{};
  status_.mode = Mode::kDenied;  // the first measurement is the first entry t_1^a (Assumption 3.2)
  status_.upper_bound = policy_.UpperBound();
  status_.threshold = policy_.Threshold();
  status_.x_hat = x_hat0;
  status_.x_sigma = Vec::Zero(dim_);
  status_.x_sigma_dot = Vec::Zero(dim_);
  status_.command = Vec::Zero(dim_);
  started_ = true;
  have_measurement_ = false;
  inside_pending_ = false;
  excursion_start_s_ = t0;
  have_drift_ = false;
  odometry_prev_.reset();
}

ErrorNorms Supervisor::EstimatedErrors(bool fresh) const {
  ErrorNorms errors;
  errors.e_hat = Distance(estimate_.x_hat, status_.x_sigma);  // (3-3), (4-2)
  if (fresh) {
    errors.e_tilde = estimate_.e_tilde_norm;  // (3-4), (4-3), before this tick's correction
    errors.e = Distance(y_, status_.x_sigma);  // (4-1)
  } else {
    errors.e_tilde = last_measured_errors_.e_tilde;
    errors.e = errors.e_hat;
  }
  return errors;
}

bool Supervisor::OnEntry(double t, const Vec& y) {
  status_.entered = true;
  status_.last_entry_s = t;
  if (reset_design_) {
    // A re-entry while the excursion is still outbound (a graze of the boundary
    // just after leaving) resets x̂ (the estimator did) but keeps the plan: its
    // budget, counted from the earlier reset, is the more conservative one.
    if (status_.phase == SwitchingPhase::kU0 || status_.phase == SwitchingPhase::kU1) return false;
    // §4.3: x̂ <- x (done by the estimator) and x_σ restarts at x(t_a); e = ê = ẽ = 0.
    const ErrorNorms zero{};
    const double budget = policy_.MaxDwell(zero);
    if (config_.trajectory->BeginReset(t, y, budget, schedule_) == planning::ScheduleStatus::kOk) {
      status_.min_dwell_s = 0.0;
      status_.max_dwell_s = budget;
      exit_errors_ = zero;
      excursion_start_s_ = t;
      status_.excursion_start_s = t;
      status_.excursion_began = true;
      ++status_.cycle;
      return true;
    }
    return false;
  }
  // Observer design: Δt_a from this entry; the inside phase waits for the return
  // partition to reach x_ε with feedback (UpdatePlanner), so an outbound graze
  // changes nothing and a later real entry computes Δt_a again. Ignoring the
  // graze instead would strand an agent that comes back during u0/u1 and stays.
  status_.min_dwell_s = policy_.MinDwell(last_measured_errors_);  // (3-16) / (4-10)
  inside_pending_ = true;
  return false;
}

bool Supervisor::BeginExcursion(double t, const ErrorNorms& errors, double already_elapsed_s) {
  const double budget = policy_.MaxDwell(errors) - already_elapsed_s;  // (3-17) / (4-11) / ...
  if (config_.trajectory->BeginExcursion(t, std::max(budget, 1e-6), schedule_) != planning::ScheduleStatus::kOk) {
    return false;
  }
  status_.max_dwell_s = budget;
  exit_errors_ = errors;
  excursion_start_s_ = t - already_elapsed_s;
  status_.excursion_start_s = excursion_start_s_;
  status_.excursion_began = true;
  ++status_.cycle;
  return true;
}

bool Supervisor::UpdatePlanner(double t, SwitchingPhase phase, bool feedback, bool fresh) {
  if (reset_design_) return false;  // the reset design's cycle is driven by entries alone
  if (inside_pending_ && feedback && (phase == SwitchingPhase::kAtCushion || phase == SwitchingPhase::kIdle)) {
    // The return partition has reached x_ε: the inside phase begins, for what
    // is left of Δt_a counted from the physical entry (or all of it).
    const double elapsed = config_.min_dwell_clock == MinDwellClock::kPhysicalEntry ? t - status_.last_entry_s : 0.0;
    if (config_.trajectory->BeginInside(t, std::max(0.0, status_.min_dwell_s - elapsed), schedule_) ==
        planning::ScheduleStatus::kOk) {
      inside_pending_ = false;
      return true;
    }
    return false;
  }
  if (phase == SwitchingPhase::kAwaitingExit && feedback && fresh) {
    // Leave once the threshold holds (2-34); otherwise stay at x_int longer (Remark 3.3).
    // EstimatedErrors(true) as Step computed it this tick (x_σ has not changed since).
    const ErrorNorms& errors = last_measured_errors_;
    const double value = chapter3_ ? errors.LyapunovValue() : errors.e_hat;
    return value <= policy_.Threshold() && BeginExcursion(t, errors, 0.0);
  }
  if (!feedback && (phase == SwitchingPhase::kInside || phase == SwitchingPhase::kAwaitingExit)) {
    // Feedback lost before the planner left: the excursion began at the last measurement.
    inside_pending_ = false;
    return BeginExcursion(t, last_measured_errors_, t - last_measurement_s_);
  }
  return false;
}

const Status& Supervisor::Step(double t, const Measurement* measurement, const Vec* odometry, Vec& command) {
  if (!started_) Reset(t, Vec::Zero(dim_));
  status_.entered = status_.exited = status_.excursion_began = false;

  // 1. x̂ over the last period with the command held (3-5)/(3-7)/(4-18); the
  //    first RK4 stage reuses f(x̂, t) if the controller evaluated it at this x̂, t.
  if (t > estimate_.time_s) {
    const bool drift_current = have_drift_ && drift_time_s_ == estimate_.time_s;
    estimator_.PropagateWith(estimate_, t - estimate_.time_s, status_.command,
                             odometry_prev_ ? &*odometry_prev_ : nullptr, drift_current ? &drift_ : nullptr);
  }
  have_drift_ = false;

  // 2. This tick's measurement: observer correction or reset map.
  const bool fresh = measurement != nullptr && measurement->state.size() == dim_ && AllFiniteEntries(measurement->state);
  if (fresh) {
    CopyVec(measurement->state, y_);
    have_measurement_ = true;
    last_measurement_s_ = measurement->time_s;
  }
  estimator_.CorrectWith(estimate_, t, fresh ? &y_ : nullptr);
  planning::SwitchingSample sample = config_.trajectory->Evaluate(t, schedule_, status_.x_sigma, status_.x_sigma_dot);
  if (fresh) last_measured_errors_ = EstimatedErrors(true);

  // 3. Mode: feedback while the newest measurement is recent enough.
  const bool feedback = have_measurement_ && t - last_measurement_s_ <= config_.feedback_timeout_s;
  const Mode previous = status_.mode;
  status_.mode = feedback ? Mode::kFeedback : Mode::kDenied;
  bool replanned = feedback && previous == Mode::kDenied && OnEntry(t, y_);
  if (!feedback && previous == Mode::kFeedback) {
    status_.exited = true;
    status_.last_exit_s = last_measurement_s_;
  }

  // 4. Planner; x_σ, ẋ_σ again only if the schedule changed this tick.
  replanned = UpdatePlanner(t, sample.phase, feedback, fresh) || replanned;
  if (replanned) sample = config_.trajectory->Evaluate(t, schedule_, status_.x_sigma, status_.x_sigma_dot);
  status_.phase = sample.phase;

  // 5. Controller, with f evaluated once: when it is f(x̂, t), the next tick's RK4 starts from it.
  if (chapter3_) {
    const bool observer_on = estimate_.mode == estimation::FeedbackMode::kAvailable;
    config_.model->Evaluate(estimate_.x_hat, t, drift_);
    controller3_->ComputeWithDrift(drift_, estimate_.x_hat, status_.x_sigma, status_.x_sigma_dot,
                                   observer_on ? &estimate_.v_r : nullptr, command);  // (3-10)
    have_drift_ = true;
  } else {
    const Vec& x_p = fresh ? y_ : estimate_.x_hat;
    config_.model->Evaluate(x_p, t, drift_);
    controller4_->ComputeWithDrift(drift_, x_p, status_.x_sigma, status_.x_sigma_dot, command);  // (4-17)
    have_drift_ = &x_p == &estimate_.x_hat || estimate_.reset_applied;  // after x̂ ← x, x̂ and y_ are equal
  }
  drift_time_s_ = t;
  if (odometry != nullptr && odometry->size() == dim_) {
    if (!odometry_prev_) odometry_prev_.emplace();
    CopyVec(*odometry, *odometry_prev_);
  } else {
    odometry_prev_.reset();
  }

  // 6. Status (the errors of step 2 unless x_σ was evaluated again).
  status_.errors = fresh && !replanned ? last_measured_errors_ : EstimatedErrors(fresh);
  status_.bounded_value = policy_.BoundedValue(status_.errors);
  const bool in_excursion = schedule_.mode == planning::ScheduleMode::kExcursion ||
                            schedule_.mode == planning::ScheduleMode::kResetExcursion;
  if (in_excursion && !(feedback && status_.phase == SwitchingPhase::kAtCushion)) {
    const double elapsed = t - excursion_start_s_;
    status_.budget_left_s = status_.max_dwell_s - elapsed;
    status_.worst_case_bound = feedback ? status_.bounded_value : policy_.WorstCaseBound(exit_errors_, elapsed);
  } else {
    status_.budget_left_s = std::max(0.0, status_.min_dwell_s - (t - status_.last_entry_s));
    status_.worst_case_bound = status_.bounded_value;
  }
  CopyVec(estimate_.x_hat, status_.x_hat);
  CopyVec(command, status_.command);  // also the command held over the next period
  return status_;
}

}  // namespace dwell::supervisor
