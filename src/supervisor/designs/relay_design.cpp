#include "dwell/supervisor/designs/relay_design.hpp"

// odeint's Eigen adaptors need the odeint core declared first.
#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "dwell/math/odeint_algebra.hpp"
#include "dwell/models/drift.hpp"
#include "dwell/supervisor/designs/design_state.hpp"

namespace dwell::supervisor {
namespace {

using planning::ScheduleStatus;
using planning::SwitchingPhase;
namespace odeint = boost::numeric::odeint;

const RelayDesignConfig& Checked(const RelayDesignConfig& config) {
  if (auto error = config.Validate(); !error.empty()) throw std::invalid_argument("supervisor: " + error);
  return config;
}

learning::Network MakeNetwork(const RelayDesignConfig& c) {
  return learning::Network(learning::TanhBasis(c.basis), c.gains);
}

DwellPolicyConfig RelayPolicyConfig(const RelayDesignConfig& c) {
  DwellPolicyConfig p;
  p.condition = DwellCondition::kThm51;
  p.d_bar = c.d_bar_r;
  p.e_M = c.etilde_M;  // ẽ_r,M: the bound on V_r̃ = ‖ẽ_r‖ until back in F
  // No threshold (ehat_T stays 0): Theorem 5.1 has no exit threshold. ẽ_r,I, the bound on ‖ẽ_r‖ when the
  // target is reached ((5-15) with V_r̃,T := V_r̃,I), is RelayDesign::TargetErrorBound, the value of the
  // condition's reset_bound_name (DesignInfo::reset_bound).
  return p;
}

/// A value the budgets can take: finite, else 1e150 (the budgets are then 0).
double Finite(double x) { return std::isfinite(x) ? x : 1e150; }

}  // namespace

std::string_view ToString(RelayRatesMode mode) { return mode == RelayRatesMode::kPrinted ? "printed" : "online"; }

std::string RelayDesignConfig::Validate() const {
  const auto positive = [](const char* name, double v) -> std::string {
    return v > 0.0 && std::isfinite(v) ? "" : fmt::format("{} = {}; expected > 0", name, v);
  };
  const auto non_negative = [](const char* name, double v) -> std::string {
    return v >= 0.0 && std::isfinite(v) ? "" : fmt::format("{} = {}; expected >= 0", name, v);
  };
  if (!trajectory) return "trajectory is missing";
  if (trajectory->dim() != basis.input_dim) {
    return fmt::format("trajectory dimension {} differs from basis.input_dim {}", trajectory->dim(), basis.input_dim);
  }
  for (auto e : {positive("epsilon", epsilon), non_negative("eps_bar", eps_bar), non_negative("d_bar_r", d_bar_r),
                 positive("etilde_I", etilde_I), positive("etilde_M", etilde_M),
                 positive("exit_threshold", exit_threshold), positive("min_inside_s", min_inside_s),
                 positive("min_excursion_s", min_excursion_s), positive("max_excursion_s", max_excursion_s)}) {
    if (!e.empty()) return e;
  }
  if (epsilon > 1.0) return fmt::format("epsilon = {}; expected in (0, 1] (5-27)", epsilon);
  if (!(etilde_I < etilde_M)) return fmt::format("etilde_I = {}; expected < etilde_M = {}", etilde_I, etilde_M);
  if (max_excursion_s < min_excursion_s) {
    return fmt::format("max_excursion_s = {}; expected >= min_excursion_s = {}", max_excursion_s, min_excursion_s);
  }
  if (!(weight_error_factor >= 1.0) || !std::isfinite(weight_error_factor)) {
    return fmt::format("weight_error_factor = {}; expected >= 1 (1: W_bar as stated, 2: the safe 2 W_bar)",
                       weight_error_factor);
  }
  if (assumed_weight_error && !(*assumed_weight_error >= 0.0 && std::isfinite(*assumed_weight_error))) {
    return fmt::format("assumed_weight_error = {}; expected >= 0", *assumed_weight_error);
  }
  if (predictor_substeps < 1) return fmt::format("predictor_substeps = {}; expected >= 1", predictor_substeps);
  if (k_r.rows() != basis.input_dim || k_r.cols() != basis.input_dim) {
    return fmt::format("k_r is {}x{}; expected {}x{}", k_r.rows(), k_r.cols(), basis.input_dim, basis.input_dim);
  }
  const auto& w = trajectory->options().partition_weights;
  if (!(w[0] + w[1] > 0.0)) return "planner.weights: p0 + p1 must be > 0 (the leg to the target)";
  return {};
}

RelayDesign::RelayDesign(const RelayDesignConfig& config)
    : config_(Checked(config)),
      policy_(RelayPolicyConfig(config)),
      learner_(MakeNetwork(config), config.stack),
      // (5-27) = (4-17) with d̄ := ε̄ + d̄_r, ε := ϵ; f := Ŵᵀσ(x_p) is given per tick (ComputeWithDrift).
      controller_(std::make_shared<const models::ZeroDrift>(config.basis.input_dim), config.k_r,
                  config.eps_bar + config.d_bar_r, config.epsilon),
      bound_{config.gains.weight_bound, learner_.network().learning_rate_min(), learner_.network().learning_rate_max(),
             config.gains.concurrent_learning_gain},
      printed_(theory::PrintedRelayRates(config.printed_to_target_s, config.printed_in_F_by_s, config.etilde_I,
                                         config.etilde_M)),
      info_{"chapter5-relay",
            "reset map x_hat <- x in F (Section 5.3), predictor (5-28), controller (5-27), learning (5-29) with an "
            "ICL history stack; budgets (5-15) with (5-46), " + std::string(ToString(config.rates)) + " rates",
            {"W_hat_norm", "lambda_min", "excited", "weight_error_bound", "budget_to_target_s", "budget_in_F_s",
             "lambda_r_u", "delta_r_u"},
            "",
            config.etilde_I} {
  info_.record_values = true;  // ‖Ŵ‖, λ_min and the budgets over time (Figs 5-5..5-7)
  if (config_.initial_weights.size() > 0) (void)learner_.MakeState(config_.initial_weights);  // checks its shape
}

std::unique_ptr<DesignState> RelayDesign::MakeState() const { return MakeStateOf<RelayState>(*this); }

void RelayDesign::Reset(double t0, const Vec& x_hat0, DesignState& state) const {
  auto& s = static_cast<RelayState&>(state);
  const int n = dim();
  s.time_s = t0;
  s.x_hat = x_hat0;
  s.x_sigma = Vec::Zero(n);
  s.x_sigma_dot = Vec::Zero(n);
  s.schedule = config_.trajectory->MakeSchedule();
  s.sample = {};
  s.learner = config_.initial_weights.size() > 0 ? learner_.MakeState(config_.initial_weights) : learner_.MakeState();
  s.sigma.setZero(learner_.network().basis_size());
  s.f_hat = Vec::Zero(n);
  s.have_sample = false;
  s.sample_time_s = t0;
  s.sample_x = Vec::Zero(n);
  s.sample_e_r = Vec::Zero(n);
  s.sample_control = Vec::Zero(n);
  s.sample_measured = false;
  s.sample_gradient = 0.0;
  s.command = Vec::Zero(n);
  s.lyapunov_root = bound_.InitialLyapunovRoot();
  s.disturbance_excitation = 0.0;
  s.max_tick_s = 0.0;
  s.measured_this_tick = false;
  s.etilde_measured = 0.0;
  s.last_measured_errors = {};
  s.excursion = false;
  s.in_excursion_plan = false;
  s.exit_rates = s.now_rates = {};
  s.exit_budgets = s.now_budgets = {};
  // Assumption 5.3: the relay starts in F; the first inside phase starts at t0 from x_ε.
  (void)config_.trajectory->BeginInside(t0, config_.min_inside_s, s.schedule);
  s.sample = config_.trajectory->Evaluate(t0, s.schedule, s.x_sigma, s.x_sigma_dot);
}

void RelayDesign::PredictOver(RelayState& s, double dt, const Vec& v) const {
  // (5-28): x̂' = Ŵᵀσ(x̂) + v with Ŵ and v held over the period.
  using Stepper = odeint::runge_kutta4_classic<Vec, double, Vec, double, math::VecLoopAlgebra>;
  const learning::Network& net = learner_.network();
  const learning::WeightMat& W_hat = s.learner.network.W_hat;
  learning::BasisVec sigma;
  auto system = [&](const Vec& x, Vec& dxdt, double) {
    net.basis().Evaluate(x, sigma);
    learning::Network::Estimate(W_hat, sigma, dxdt);
    ForEachEntry(x.size(), [&](Eigen::Index i) { dxdt[i] += v[i]; });
  };
  Stepper stepper;
  const int steps = config_.predictor_substeps;
  const double h = dt / steps;
  for (int k = 0; k < steps; ++k) stepper.do_step(system, s.x_hat, static_cast<double>(k) * h, h);
}

double RelayDesign::DisturbanceExcitation(const RelayState& s) const {
  // E >= ‖Σ Y_l (∫(ε + d_r) dτ)ᵀ‖ <= (ε̄ + d̄_r) Σ ‖Y_l‖ |window_l|, |window_l| <= Δt + the longest tick.
  double sum = 0.0;
  for (int l = 0; l < s.learner.stack.count; ++l) sum += s.learner.stack.Y[static_cast<std::size_t>(l)].norm();
  return (config_.eps_bar + config_.d_bar_r) * (config_.stack.window_s + s.max_tick_s) * sum;
}

double RelayDesign::WeightErrorBound(const RelayState& s) const {
  if (config_.assumed_weight_error) return *config_.assumed_weight_error;
  const double W_bar = config_.weight_error_factor * config_.gains.weight_bound;
  if (!s.learner.stack.excited) return W_bar;  // t < T: Assumption 5.7 (5-45)
  return std::min(W_bar, config_.weight_error_factor * bound_.WeightErrorBound(s.lyapunov_root));  // (5-45) with Γ
}

theory::RelayRates RelayDesign::RatesAtExit(const RelayState& s, double ehat_norm) const {
  if (config_.rates == RelayRatesMode::kPrinted) return printed_;
  const learning::TanhBasis& basis = learner_.network().basis();
  const double w_tilde = WeightErrorBound(s);
  // ‖W‖ <= ‖Ŵ(t_u)‖ + ‖W̃(t_u)‖ (W is constant), so c1 holds over the excursion.
  const theory::RelayConstants c = theory::RelayConstantsOf(s.learner.network.W_hat.norm() + w_tilde,
                                                            basis.lipschitz_constant(), basis.sup_norm_bound());
  return theory::RelayRatesAtExit(c, w_tilde, Finite(ehat_norm), config_.eps_bar, config_.d_bar_r);  // (5-46)
}

void RelayDesign::Estimate(double t, const Vec& held_command, const Vec*, const estimation::Measurement* measured,
                           DesignState& state, DesignFaults& faults) const {
  auto& s = static_cast<RelayState&>(state);
  const double dt = t - s.time_s;
  if (!std::isfinite(t) || !AllFiniteEntries(held_command)) {
    ++faults.invalid_ticks;
  } else if (dt > 0.0) {
    s.max_tick_s = std::max(s.max_tick_s, dt);
    PredictOver(s, dt, held_command);  // (5-28), Ŵ(t_prev) held
    if (s.have_sample) {
      // The learner over [t_prev, t] from the sample of t_prev: the stack records it, then (5-29).
      const learning::LearningStatus ls = learner_.Step(s.learner, s.sample_time_s, dt, s.sample_x,
                                                        s.sample_measured, s.sample_e_r, s.sample_control);
      if (!ls.accepted) ++faults.invalid_ticks;
      if (ls.stack_event == learning::StackEvent::kAdded || ls.stack_event == learning::StackEvent::kReplaced) {
        s.disturbance_excitation = DisturbanceExcitation(s);
      }
      // The bound on ‖W̃‖ over the same period (from T on).
      if (s.learner.stack.excited) {
        s.lyapunov_root = bound_.Step(s.lyapunov_root, s.learner.stack.lambda_min, s.disturbance_excitation,
                                      s.sample_gradient, dt);
      }
    }
    s.time_s = t;
  }
  CopyVec(held_command, s.sample_control);  // the control held over [t_prev, t], for the next Record
  // This tick's measurement: ẽ_r before the reset, then φ_r: x̂_r <- x_r (§5.3).
  const Vec* measurement = measured != nullptr ? &measured->state : nullptr;  // the whole state (required_measurement)
  s.measured_this_tick = measurement != nullptr && AllFiniteEntries(*measurement);
  if (measurement != nullptr && !s.measured_this_tick) ++faults.invalid_ticks;
  if (s.measured_this_tick) {
    s.etilde_measured = Distance(*measurement, s.x_hat);  // (5-8)
    CopyVec(*measurement, s.x_hat);
  }
}

void RelayDesign::Act(const TickEvents& tick, const BudgetClock& clock, BudgetClockState& cs, DesignState& state,
                      Vec& command, DesignReport& report) const {
  auto& s = static_cast<RelayState&>(state);
  const double t = tick.t;
  const FeedbackMonitorState& monitor = *tick.monitor;
  const planning::SwitchingTrajectory& trajectory = *config_.trajectory;
  const bool fresh = monitor.fresh && s.measured_this_tick;

  s.sample = trajectory.Evaluate(t, s.schedule, s.x_sigma, s.x_sigma_dot);
  const auto errors_now = [&]() {
    theory::ErrorNorms e;
    e.e_hat = Distance(s.x_hat, s.x_sigma);  // (5-7)
    e.e_tilde = fresh ? s.etilde_measured : s.last_measured_errors.e_tilde;  // (5-8)
    e.e = fresh ? Distance(monitor.newest, s.x_sigma) : e.e_hat;  // (5-6)
    return e;
  };
  theory::ErrorNorms errors = errors_now();

  // Back in F after an excursion: the excursion's budget is over (Theorem 5.1's leg to F).
  if (monitor.entered && s.excursion) s.excursion = false;

  // The budgets an exit now would get: (5-46), (5-15) for ẽ_r,I and ẽ_r,M (x̂_r = x_r after the reset).
  s.now_rates = RatesAtExit(s, errors.e_hat);
  s.now_budgets = theory::RelayBudgetsAtExit(s.now_rates, TargetErrorBound(), config_.etilde_M, 0.0);

  bool replanned = false;
  const SwitchingPhase phase = s.sample.phase;
  const auto& w = trajectory.options().partition_weights;
  const double to_target_share = w[0] + w[1];
  const auto begin_excursion = [&](double t_u, const theory::RelayRates& rates, const theory::RelayBudgets& b,
                                   const theory::ErrorNorms& at_exit) {
    const double duration =
        std::min({b.in_F_by_s, b.to_target_s / to_target_share, config_.max_excursion_s});
    if (trajectory.BeginExcursion(t, std::max(duration, 1e-6), s.schedule) != ScheduleStatus::kOk) return false;
    theory::ErrorNorms exit = at_exit;
    exit.relay_lambda_u = rates.lambda_r_u;
    exit.relay_delta_u = rates.delta_r_u;
    clock.StartExcursion(t_u, b.in_F_by_s, exit, cs);  // the clock counts the leg back into F
    s.exit_rates = rates;
    s.exit_budgets = b;
    s.excursion = true;
    s.in_excursion_plan = true;
    return true;
  };

  if (tick.feedback && !s.excursion &&
      (phase == SwitchingPhase::kAtCushion || phase == SwitchingPhase::kIdle)) {
    // The return has reached x_ε with feedback: the next inside phase (learning in F).
    if (trajectory.BeginInside(t, config_.min_inside_s, s.schedule) == ScheduleStatus::kOk) {
      s.in_excursion_plan = false;
      replanned = true;
    }
  } else if (phase == SwitchingPhase::kAwaitingExit && tick.feedback && fresh) {
    // Leave once ‖e_r‖ <= the threshold and the budgets allow an excursion worth flying.
    const double duration = std::min({s.now_budgets.in_F_by_s, s.now_budgets.to_target_s / to_target_share,
                                      config_.max_excursion_s});
    if (errors.e <= config_.exit_threshold && duration >= config_.min_excursion_s) {
      replanned = begin_excursion(t, s.now_rates, s.now_budgets, errors);
    }
  } else if (!tick.feedback && !s.excursion && !s.in_excursion_plan &&
             (phase == SwitchingPhase::kInside || phase == SwitchingPhase::kAwaitingExit)) {
    // Feedback lost before the planner left: the excursion began at the last measurement.
    const theory::ErrorNorms& at = s.last_measured_errors;
    const theory::RelayRates rates = RatesAtExit(s, at.e_hat);
    replanned = begin_excursion(monitor.last_measurement_s, rates,
                                theory::RelayBudgetsAtExit(rates, TargetErrorBound(), config_.etilde_M, 0.0), at);
  }
  if (replanned) {
    s.sample = trajectory.Evaluate(t, s.schedule, s.x_sigma, s.x_sigma_dot);
    errors = errors_now();
  }
  if (fresh) s.last_measured_errors = errors;

  // The controller (5-27): (4-17) with f := Ŵᵀσ(x_p), x_p = x_r in F, x̂_r outside.
  const Vec& x_p = fresh ? monitor.newest : s.x_hat;
  learner_.network().basis().Evaluate(x_p, s.sigma);
  learning::Network::Estimate(s.learner.network.W_hat, s.sigma, s.f_hat);
  controller_.ComputeWithDrift(s.f_hat, x_p, s.x_sigma, s.x_sigma_dot, command);
  CopyVec(command, s.command);

  // The learning sample of this tick (consumed by the next Estimate).
  s.have_sample = true;
  s.sample_time_s = t;
  s.sample_measured = fresh;
  if (fresh) {
    CopyVec(monitor.newest, s.sample_x);
    ForEachEntry(dim(), [&](Eigen::Index i) { s.sample_e_r[i] = monitor.newest[i] - s.x_sigma[i]; });  // (5-6)
    s.sample_gradient = errors.e * s.sigma.norm();  // ‖e_r‖ ‖σ(x_r)‖, σ(x_p) = σ(x_r) in F
  } else {
    s.sample_gradient = 0.0;
  }

  report.phase = s.sample.phase;
  report.excursion_under_way = s.excursion;
  report.errors = errors;
  report.x_hat_source = &s.x_hat;
  report.x_sigma_source = &s.x_sigma;
  report.x_sigma_dot_source = &s.x_sigma_dot;
  const bool show_exit = s.excursion;
  const theory::RelayRates& rates = show_exit ? s.exit_rates : s.now_rates;
  const theory::RelayBudgets& budgets = show_exit ? s.exit_budgets : s.now_budgets;
  auto& v = report.design_values;
  v[kWHatNorm] = s.learner.network.W_hat.norm();
  v[kLambdaMin] = s.learner.stack.lambda_min;
  v[kExcited] = s.learner.stack.excited ? 1.0 : 0.0;
  v[kWeightErrorBound] = WeightErrorBound(s);
  v[kBudgetToTarget] = budgets.to_target_s;
  v[kBudgetInF] = budgets.in_F_by_s;
  v[kLambdaRU] = rates.lambda_r_u;
  v[kDeltaRU] = rates.delta_r_u;
}

DesignPtr MakeRelayDesign(const RelayDesignConfig& config) { return std::make_shared<const RelayDesign>(config); }

}  // namespace dwell::supervisor
