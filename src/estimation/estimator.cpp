#include "dwell/estimation/estimator.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "dwell/estimation/update_laws.hpp"
#include "dwell/math/validate.hpp"

namespace dwell::estimation {
namespace {

constexpr std::string_view kWhere = "estimator";

std::shared_ptr<const models::Drift> RequireModel(std::shared_ptr<const models::Drift> model) {
  if (!model) detail::Fail(kWhere, "model", "null", "a drift model");
  detail::RequireDimension(kWhere, "model.dim", model->dim());  // before IdentityInput checks it under its own name
  return model;
}

}  // namespace

std::string_view ToString(FeedbackMode mode) {
  switch (mode) {
    case FeedbackMode::kAvailable: return "a";
    case FeedbackMode::kDenied: return "u";
  }
  return "unknown";
}

std::string_view ToString(CorrectionMode mode) {
  switch (mode) {
    case CorrectionMode::kObserver: return "observer";
    case CorrectionMode::kResetMap: return "reset";
  }
  return "unknown";
}

bool ParseCorrectionMode(std::string_view text, CorrectionMode* mode) {
  if (text == "observer") {
    *mode = CorrectionMode::kObserver;
    return true;
  }
  if (text == "reset") {
    *mode = CorrectionMode::kResetMap;
    return true;
  }
  return false;
}

bool EstimatorConfig::IsValid(std::string* error) const {
  if (correction != CorrectionMode::kObserver && correction != CorrectionMode::kResetMap) {
    if (error) *error = fmt::format("{}: correction = {} is invalid; expected observer or reset", kWhere,
                                    static_cast<int>(correction));
    return false;
  }
  if (substeps < 1) {
    if (error) *error = fmt::format("{}: substeps = {} is invalid; expected >= 1", kWhere, substeps);
    return false;
  }
  return true;
}

EstimatorStatus& EstimatorStatus::operator|=(const EstimatorStatus& other) {
  invalid_input = invalid_input || other.invalid_input;
  measurement_rejected = measurement_rejected || other.measurement_rejected;
  odometry_rejected = odometry_rejected || other.odometry_rejected;
  time_gap = time_gap || other.time_gap;
  return *this;
}

Estimator::Estimator(std::shared_ptr<const models::Drift> model, EstimatorConfig config,
                     std::optional<RobustifyingTerm> robustifying_term)
    : Estimator(models::Dynamics(RequireModel(std::move(model))), config, std::move(robustifying_term)) {}

Estimator::Estimator(models::Dynamics dynamics, EstimatorConfig config, std::optional<RobustifyingTerm> robustifying_term,
                     std::optional<math::ComponentBox> predictor_projection)
    : dynamics_(std::move(dynamics)),
      model_(dynamics_.drift_ptr()),
      config_(config),
      robustifying_term_(std::move(robustifying_term)),
      predictor_projection_(std::move(predictor_projection)),
      dim_(0),
      input_dim_(dynamics_.input_dim()),
      holonomic_(dynamics_.holonomic()) {
  dim_ = model_->dim();
  detail::RequireDimension(kWhere, "model.dim", dim_);
  if (std::string error; !config_.IsValid(&error)) {
    throw InvalidParameter(config_.substeps < 1 ? "substeps" : "correction", error);
  }
  if (config_.correction == CorrectionMode::kObserver && !robustifying_term_)
    detail::Fail(kWhere, "robustifying_term", "none", "a robustifying term for correction = observer");
  if (robustifying_term_ && robustifying_term_->dim() != dim_)
    detail::Fail(kWhere, "robustifying_term.dim", fmt::format("{}", robustifying_term_->dim()),
                 fmt::format("{} (the model's dimension)", dim_));
  if (predictor_projection_) {
    const auto& components = predictor_projection_->components();
    const int largest = *std::max_element(components.begin(), components.end());
    if (largest >= dim_)
      detail::Fail(kWhere, "predictor_projection", fmt::format("a box on component {}", largest),
                   fmt::format("components in [0, {}) (the model's dimension)", dim_));
  }
  if (config_.correction == CorrectionMode::kObserver) {
    const double c = model_->LipschitzConstant();
    const double k_min = robustifying_term_->min_gain_eigenvalue();
    if (!(k_min > c))
      detail::Fail(kWhere, "robustifying_term.gain", fmt::format("min eigenvalue {}", k_min),
                   fmt::format("> the model's Lipschitz constant c = {}, so that the observer converges at "
                               "k - c > 0 ((3-19), (4-9))",
                               c));
  }
}

EstimatorState Estimator::MakeState(double t0_s, const Vec& x_hat0) const {
  detail::RequireFinite(kWhere, "t0", t0_s);
  if (x_hat0.rows() != dim_)
    detail::Fail(kWhere, "x_hat0", fmt::format("a vector of dimension {}", x_hat0.rows()),
                 fmt::format("dimension {}", dim_));
  if (!x_hat0.allFinite()) detail::Fail(kWhere, "x_hat0", "a vector with a non-finite entry", "finite entries");
  EstimatorState state;
  state.time_s = t0_s;
  state.x_hat = x_hat0;
  state.v_r = Vec::Zero(dim_);
  state.e_tilde = Vec::Zero(dim_);
  return state;
}

EstimatorStatus Estimator::Correct(EstimatorState& state, double t_s, const std::optional<Vec>& measured_state) const {
  return CorrectWith(state, t_s, measured_state ? &*measured_state : nullptr);
}

EstimatorStatus Estimator::CorrectWith(EstimatorState& state, double t_s, const Vec* measured_state) const {
  EstimatorStatus status;
  if (!std::isfinite(t_s) || state.x_hat.rows() != dim_) {
    status.invalid_input = true;
    return status;
  }
  if (std::abs(t_s - state.time_s) > 1e-9 * std::max(1.0, std::abs(t_s))) status.time_gap = true;
  state.time_s = t_s;

  const FeedbackMode previous = state.mode;
  const bool measured = measured_state != nullptr && Usable(*measured_state);
  if (measured_state != nullptr && !measured) status.measurement_rejected = true;
  state.reset_applied = false;

  if (measured) {
    state.mode = FeedbackMode::kAvailable;
    const Vec& x = *measured_state;
    state.e_tilde.resize(dim_);
    double squared = 0.0;
    ForEachEntry(dim_, [&](Eigen::Index i) {
      state.e_tilde[i] = x[i] - state.x_hat[i];  // (3-4)/(4-3): ẽ = x − x̂
      squared += state.e_tilde[i] * state.e_tilde[i];
    });
    state.e_tilde_norm = std::sqrt(squared);
    state.last_measurement_time_s = t_s;
    if (config_.correction == CorrectionMode::kResetMap) {
      ApplyResetMap(x, state.x_hat);  // §4.3: x̂ ← x
      ZeroEntries(dim_, state.v_r);
      state.reset_applied = true;
    } else {
      robustifying_term_->Compute(state.e_tilde, state.v_r);  // (3-6)/(4-19) or footnote 1, ch. 3
    }
  } else {
    state.mode = FeedbackMode::kDenied;
    ZeroEntries(dim_, state.v_r);
  }
  state.entered_feedback = state.mode == FeedbackMode::kAvailable && previous == FeedbackMode::kDenied;
  state.left_feedback = state.mode == FeedbackMode::kDenied && previous == FeedbackMode::kAvailable;
  return status;
}

EstimatorStatus Estimator::Propagate(EstimatorState& state, double dt_s, const Vec& command,
                                     const std::optional<Vec>& odometry_velocity) const {
  return PropagateWith(state, dt_s, command, odometry_velocity ? &*odometry_velocity : nullptr, nullptr);
}

EstimatorStatus Estimator::PropagateWith(EstimatorState& state, double dt_s, const Vec& command,
                                         const Vec* odometry_velocity, const Vec* drift_at_start) const {
  EstimatorStatus status;
  if (!(std::isfinite(dt_s) && dt_s > 0.0) || !UsableCommand(command) || state.x_hat.rows() != dim_) {
    status.invalid_input = true;
    return status;
  }
  const bool observing = state.mode == FeedbackMode::kAvailable && config_.correction == CorrectionMode::kObserver;
  if (predictor_projection_ && !observing) {
    const bool odometry = odometry_velocity != nullptr && Usable(*odometry_velocity);
    if (odometry_velocity != nullptr && !odometry) status.odometry_rejected = true;
    if (odometry) {
      PredictorUpdateWithOdometry(dt_s, *odometry_velocity, state.x_hat);  // §3.7: x̂' = ẋ measured
    } else {
      // (2-8) p = u: x̂' = proj(f(x̂, t) + B(x̂) v)
      PropagateProjected(dynamics_, *predictor_projection_, state.time_s, dt_s, command, config_.substeps,
                         state.x_hat, drift_at_start);
    }
    state.time_s += dt_s;
    return status;
  }
  if (!holonomic_) {
    const bool odometry = !observing && odometry_velocity != nullptr && Usable(*odometry_velocity);
    if (!observing && odometry_velocity != nullptr && !odometry) status.odometry_rejected = true;
    if (odometry) {
      PredictorUpdateWithOdometry(dt_s, *odometry_velocity, state.x_hat);  // §3.7: x̂' = ẋ measured
    } else {
      // (2-7) p = a: x̂' = f(x̂, t) + (B(x̂) v + v_r); (2-8)/(5-49) p = u: x̂' = f(x̂, t) + B(x̂) v
      PropagateThroughDynamics(dynamics_, state.time_s, dt_s, command, observing ? &state.v_r : nullptr,
                               config_.substeps, state.x_hat, drift_at_start);
    }
    state.time_s += dt_s;
    return status;
  }
  if (observing) {
    Vec input(dim_);  // (3-5)/(4-18) p = a: x̂' = f(x̂, t) + v + v_r
    ForEachEntry(dim_, [&](Eigen::Index i) { input[i] = command[i] + state.v_r[i]; });
    PropagateThroughModel(*model_, state.time_s, dt_s, input, config_.substeps, state.x_hat, drift_at_start);
  } else {
    const bool odometry = odometry_velocity != nullptr && Usable(*odometry_velocity);
    if (odometry_velocity != nullptr && !odometry) status.odometry_rejected = true;
    if (odometry) {
      PredictorUpdateWithOdometry(dt_s, *odometry_velocity, state.x_hat);  // §3.7: x̂' = v_measured
    } else {
      // (3-7)/(4-18) p = u: x̂' = f(x̂, t) + v (PredictorUpdate, with the caller's f(x̂, t) if given)
      PropagateThroughModel(*model_, state.time_s, dt_s, command, config_.substeps, state.x_hat, drift_at_start);
    }
  }
  state.time_s += dt_s;
  return status;
}

EstimatorStatus Estimator::Step(EstimatorState& state, double t_s, double dt_s,
                                const std::optional<Vec>& measured_state,
                                const std::optional<Vec>& odometry_velocity, const Vec& command) const {
  // Check the tick's own inputs before touching the state, so a refused tick changes nothing.
  if (!(std::isfinite(dt_s) && dt_s > 0.0) || !UsableCommand(command) || !std::isfinite(t_s)) {
    EstimatorStatus status;
    status.invalid_input = true;
    return status;
  }
  EstimatorStatus status = Correct(state, t_s, measured_state);
  if (!status.ok()) return status;
  status |= Propagate(state, dt_s, command, odometry_velocity);
  return status;
}

}  // namespace dwell::estimation
