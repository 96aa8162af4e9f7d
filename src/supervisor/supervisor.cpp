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
      design(other.design ? other.design->Clone() : nullptr),
      odometry_prev(other.odometry_prev),
      status(other.status) {
  // They pointed into other's design state.
  status.x_hat_source = status.x_sigma_source = status.x_sigma_dot_source = nullptr;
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
  state_.odometry_prev.reset();
  Status& status = state_.status;
  status = Status{};
  static_cast<FeedbackMonitorState&>(status) = monitor_.MakeState();  // mode u: the first measurement is t_1^a (Assumption 3.2)
  static_cast<BudgetClockState&>(status) = clock_.MakeState(t0);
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
  FeedbackMonitorState& monitor = status;  // the parts' states are Status's bases: written in place
  BudgetClockState& clock = status;
  DesignReport& report = status;
  DesignFaults& faults = status;  // counted since Reset
  clock_.BeginTick(clock);

  // 1-5. x̂ over the last period with the command held, then this tick's
  // measurement; the mode; planner, controller and the design's report.
  const bool fresh = monitor_.Accept(measurement, monitor);
  const bool feedback = design_->Tick({t, status.command, s.odometry_prev ? &*s.odometry_prev : nullptr,
                                       fresh ? measurement : nullptr, monitor_, monitor, clock_, clock, *s.design,
                                       command, report, faults});
  if (odometry != nullptr && odometry->size() == dim()) {
    if (!s.odometry_prev) s.odometry_prev.emplace();
    CopyVec(*odometry, *s.odometry_prev);
  } else {
    if (odometry != nullptr) ++faults.rejected_odometry;
    s.odometry_prev.reset();
  }

  // 6. Budget and status.
  status.bounded_value = clock_.policy().BoundedValue(report.errors);
  clock_.Update(t, feedback, report.excursion_under_way, status.bounded_value, monitor.last_entry_s, clock);
  CopyVec(*report.x_hat_source, status.x_hat);
  CopyVec(*report.x_sigma_source, status.x_sigma);
  CopyVec(*report.x_sigma_dot_source, status.x_sigma_dot);
  CopyVec(command, status.command);  // also the command held over the next period
  return status;
}

}  // namespace dwell::supervisor
