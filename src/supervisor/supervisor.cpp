#include "dwell/supervisor/supervisor.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace dwell::supervisor {
namespace {

const DesignPtr& CheckedDesign(const DesignPtr& design) {
  if (!design) throw std::invalid_argument("supervisor: design is missing");
  return design;
}

double CheckedTimeout(double feedback_timeout_s) {
  if (!(feedback_timeout_s > 0.0) || !std::isfinite(feedback_timeout_s)) {
    throw std::invalid_argument(fmt::format("supervisor: feedback_timeout_s = {}; expected > 0", feedback_timeout_s));
  }
  return feedback_timeout_s;
}

const SupervisorConfig& Checked(const SupervisorConfig& c) {
  if (auto error = c.Validate(); !error.empty()) throw std::invalid_argument("supervisor: " + error);
  return c;
}

}  // namespace

std::string ToString(Mode mode) { return mode == Mode::kFeedback ? "a" : "u"; }

std::string_view ToString(BudgetKind kind) {
  return kind == BudgetKind::kMinDwellLeft ? "min_dwell_left" : "max_dwell_left";
}

std::string SupervisorConfig::Validate() const {
  if (auto e = HolonomicDesignConfig::Validate(); !e.empty()) return e;
  if (!(feedback_timeout_s > 0.0) || !std::isfinite(feedback_timeout_s)) {
    return fmt::format("feedback_timeout_s = {}; expected > 0", feedback_timeout_s);
  }
  return {};
}

SupervisorState::SupervisorState(const SupervisorState& other)
    : started(other.started),
      monitor(other.monitor),
      clock(other.clock),
      design(other.design ? other.design->Clone() : nullptr),
      odometry_prev(other.odometry_prev),
      report(other.report),
      status(other.status) {
  report.x_hat = report.x_sigma = report.x_sigma_dot = nullptr;  // they pointed into other's design state
}

SupervisorState& SupervisorState::operator=(const SupervisorState& other) {
  if (this != &other) *this = SupervisorState(other);
  return *this;
}

Supervisor::Supervisor(DesignPtr design, double feedback_timeout_s)
    : design_(CheckedDesign(design)),
      monitor_(design_->dim(), design_->required_measurement(), CheckedTimeout(feedback_timeout_s)),
      clock_(design_->policy()) {
  state_.design = design_->MakeState();
  state_.status.upper_bound = policy().UpperBound();
  state_.status.threshold = policy().Threshold();
}

Supervisor::Supervisor(SupervisorConfig config)
    : Supervisor(MakeHolonomicDesign(Checked(config)), config.feedback_timeout_s) {
  config_ = std::move(config);
}

void Supervisor::Reset(double t0, const Vec& x_hat0) {
  const int n = dim();
  design_->Reset(t0, x_hat0, *state_.design);
  state_.monitor = monitor_.MakeState();
  state_.clock = clock_.MakeState(t0);
  state_.odometry_prev.reset();
  Status& status = state_.status;
  status = Status{};
  status.mode = Mode::kDenied;  // the first measurement is the first entry t_1^a (Assumption 3.2)
  status.upper_bound = policy().UpperBound();
  status.threshold = policy().Threshold();
  status.x_hat = x_hat0;
  status.x_sigma = Vec::Zero(n);
  status.x_sigma_dot = Vec::Zero(n);
  status.command = Vec::Zero(input_dim());
  state_.started = true;
}

const Status& Supervisor::Step(double t, const Measurement* measurement, const Vec* odometry, Vec& command) {
  if (!state_.started) Reset(t, Vec::Zero(dim()));
  SupervisorState& s = state_;
  Status& status = s.status;
  clock_.BeginTick(s.clock);

  // 1-2. x̂ over the last period with the command held, then this tick's measurement.
  const bool fresh = monitor_.Accept(measurement, s.monitor);
  DesignFaults faults;
  design_->Estimate(t, status.command, s.odometry_prev ? &*s.odometry_prev : nullptr,
                    fresh ? &s.monitor.newest : nullptr, *s.design, faults);

  // 3. Mode: feedback while the newest measurement is recent enough.
  const bool feedback = monitor_.Update(t, s.monitor);

  // 4-5. Planner, controller and the design's report.
  DesignReport& report = s.report;
  design_->Act({t, feedback, &s.monitor}, clock_, s.clock, *s.design, command, report);
  if (odometry != nullptr && odometry->size() == dim()) {
    if (!s.odometry_prev) s.odometry_prev.emplace();
    CopyVec(*odometry, *s.odometry_prev);
  } else {
    if (odometry != nullptr) ++faults.rejected_odometry;
    s.odometry_prev.reset();
  }

  // 6. Budget and status.
  status.errors = report.errors;
  status.bounded_value = clock_.policy().BoundedValue(report.errors);
  clock_.Update(t, feedback, report.excursion_under_way, status.bounded_value, s.monitor.last_entry_s, s.clock);
  status.mode = s.monitor.mode;
  status.phase = report.phase;
  status.entered = s.monitor.entered;
  status.exited = s.monitor.exited;
  status.last_entry_s = s.monitor.last_entry_s;
  status.last_exit_s = s.monitor.last_exit_s;
  status.cycle = s.clock.cycle;
  status.excursion_began = s.clock.excursion_began;
  status.excursion_start_s = s.clock.excursion_start_s;
  status.min_dwell_s = s.clock.min_dwell_s;
  status.max_dwell_s = s.clock.max_dwell_s;
  status.budget_kind = s.clock.kind;
  status.budget_left_s = s.clock.budget_left_s;
  status.late = s.clock.late;
  status.worst_case_bound = s.clock.worst_case_bound;
  status.design_values = report.values;
  status.rejected_measurements = s.monitor.rejected_measurements;
  status.rejected_odometry += faults.rejected_odometry;
  status.invalid_ticks += faults.invalid_ticks;
  CopyVec(*report.x_hat, status.x_hat);
  CopyVec(*report.x_sigma, status.x_sigma);
  CopyVec(*report.x_sigma_dot, status.x_sigma_dot);
  CopyVec(command, status.command);  // also the command held over the next period
  return status;
}

}  // namespace dwell::supervisor
