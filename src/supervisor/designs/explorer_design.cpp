#include "dwell/supervisor/designs/explorer_design.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "dwell/supervisor/designs/design_state.hpp"
#include "dwell/theory/dwell_time.hpp"

namespace dwell::supervisor {
namespace {

using planning::SwitchingPhase;

const ExplorerDesignConfig& Checked(const ExplorerDesignConfig& config) {
  if (auto error = config.Validate(); !error.empty()) throw std::invalid_argument("supervisor: " + error);
  return config;
}

bool FiniteCommand(const Vec& v) { return v.size() == 2 && std::isfinite(v[0]) && std::isfinite(v[1]); }

/// sin(u)/u, 1 at u = 0 (its Taylor series below 1e-4, where the quotient loses digits).
double Sinc(double u) { return std::abs(u) < 1e-4 ? 1.0 - u * u / 6.0 : std::sin(u) / u; }

/// (5-49) over h with v held, from the heading θ measured at the period's start:
/// θ(τ) = θ + v2 τ, ṗ = v1 (cos θ(τ), sin θ(τ)), whose exact solution is
/// Δp = v1 h sinc(φ/2) (cos(θ + φ/2), sin(θ + φ/2)), φ = v2 h.
void PredictOverPeriod(double h, const Vec& v, Vec& q_hat) {
  const double turn = v[1] * h;  // φ
  const double mid = q_hat[2] + 0.5 * turn;
  const double chord = v[0] * h * Sinc(0.5 * turn);
  q_hat[0] += chord * std::cos(mid);
  q_hat[1] += chord * std::sin(mid);
  q_hat[2] += turn;
}

}  // namespace

std::string_view ToString(ExplorerResetPolicy policy) {
  return policy == ExplorerResetPolicy::kFirstTick ? "first_tick" : "every_tick";
}

DwellPolicyConfig ExplorerDesignConfig::PolicyConfig() const {
  // Remark 5.1 (λ_e^u = 0, the heading measured) or Theorem 5.2 (5-18); V_ẽ = ‖ẽ_e‖ (§5.4.2).
  DwellPolicyConfig c;
  c.condition = dwell.lambda_e_u > 0.0 ? DwellCondition::kThm52 : DwellCondition::kRem51;
  c.lipschitz = dwell.lambda_e_u;  // λ_e^u of (5-14)
  c.d_bar = dwell.d_bar_e;         // δ_e^u = d̄_e (§5.4.2)
  c.e_M = dwell.etilde_e_M;        // ẽ_e,M
  // No threshold (ehat_T stays 0): the explorer has no exit, its deadline comes from the reset error
  // bound. ẽ_r,I is read from dwell.etilde_r_I (ExplorerDesign::WorstCaseResetError), the value of
  // the condition's reset_bound_name.
  return c;
}

std::string ExplorerDesignConfig::Validate() const {
  if (!path) return "path is missing";
  const planning::PlanarEmbedding& e = path->options().embedding;
  if (e.dim != 3 || e.x_component != 0 || e.y_component != 1 || e.heading_component != 2) {
    return fmt::format(
        "path: embedding dim {}, x {}, y {}, heading {}; expected the pose (x, y, theta): dim 3, x 0, y 1, heading 2 "
        "(5-48)",
        e.dim, e.x_component, e.y_component, e.heading_component);
  }
  if (std::string error; !controller.IsValid(&error)) return "controller: " + error;
  const ExplorerBoundsConfig& b = dwell;
  const auto non_negative = [](const char* name, double v) -> std::string {
    return v >= 0.0 && std::isfinite(v) ? "" : fmt::format("dwell.{} = {}; expected >= 0", name, v);
  };
  for (auto error : {non_negative("d_bar_e", b.d_bar_e), non_negative("lambda_e_u", b.lambda_e_u),
                     non_negative("etilde_r_I", b.etilde_r_I), non_negative("initial_etilde", b.initial_etilde),
                     non_negative("e_e_M", b.e_e_M)}) {
    if (!error.empty()) return error;
  }
  if (!(b.etilde_e_M > 0.0) || !std::isfinite(b.etilde_e_M)) {
    return fmt::format("dwell.etilde_e_M = {}; expected > 0", b.etilde_e_M);
  }
  if (!(b.etilde_r_I < b.etilde_e_M)) {
    return fmt::format("dwell.etilde_r_I = {}; expected < etilde_e_M = {} (the reset error must leave room, "
                       "Theorem 5.2)",
                       b.etilde_r_I, b.etilde_e_M);
  }
  if (!(b.initial_etilde < b.etilde_e_M)) {
    return fmt::format("dwell.initial_etilde = {}; expected < etilde_e_M = {}", b.initial_etilde, b.etilde_e_M);
  }
  if (b.e_e_M != 0.0 && !(b.e_e_M > b.etilde_e_M)) {
    return fmt::format("dwell.e_e_M = {}; expected 0 (not checked) or > etilde_e_M = {} (Theorem 5.4)", b.e_e_M,
                       b.etilde_e_M);
  }
  return {};
}

double ExplorerDesign::MaxTimeBetweenUpdates(double reset_error_bound_m) const {
  ErrorNorms at_update;
  at_update.e_tilde = reset_error_bound_m;
  return policy_.MaxDwell(at_update);  // Remark 5.1 / (5-18) from ‖ẽ_e(t_e,j^a)‖; 0 at or above ẽ_e,M
}

ExplorerDesign::ExplorerDesign(const ExplorerDesignConfig& config)
    : config_(Checked(config)),
      policy_(config.PolicyConfig()),
      controller_(config.controller),
      info_{"chapter5-explorer",
            "unicycle (5-47) on the reference vehicle (5-48), cascaded tracking law (Panteley et al. 1998), "
            "predictor (5-49) with the heading measured, reset x_hat_xy <- x_hat_r,xy + (x_e - x_r)_xy at contact; "
            "deadline Remark 5.1 / (5-18) from the reset error",
            {"etilde_e_bound", "reset_error_bound", "deadline_s", "since_update_s", "updates", "theta_e", "x_e",
             "y_e"},
            "update_events",
            config.dwell.etilde_r_I} {
  // Theorem 5.4's gain rule (5-22) with V = ‖·‖, when e_e,M is given: λ_e^a of the controller on
  // the circle and the worst-case Δt_e^u (the reset error at ẽ_r,I) must admit e_e,M.
  const ExplorerBoundsConfig& b = config_.dwell;
  if (b.e_e_M > 0.0) {
    const double lambda = ConvergenceRate();
    const double dt = MaxTimeBetweenUpdates(WorstCaseResetError());
    const double gap = b.etilde_e_M - b.etilde_r_I;  // V_ẽ,M − V_r̃,I
    if (!(b.e_e_M - b.etilde_e_M > gap)) {
      throw std::invalid_argument(fmt::format(
          "supervisor: dwell.e_e_M = {}; expected > 2 etilde_e_M - etilde_r_I = {} (Theorem 5.4: V_e_hat(e_e,M - "
          "e_tilde_e,M) > V_e_tilde,M - V_r_tilde,I)",
          b.e_e_M, b.etilde_e_M + gap));
    }
    if (!(lambda > 0.0)) {
      throw std::invalid_argument(fmt::format(
          "supervisor: controller: lambda_e^a = {} on the path's omega = {} rad/s; expected > 0 (Theorem 5.4, (5-22))",
          lambda, config_.path->options().angular_rate_rad_s));
    }
    if (std::isfinite(dt)) {
      const double least = theory::Thm54LeastTrackingBound(lambda, dt, b.etilde_e_M, b.etilde_r_I);
      if (!theory::CheckThm54GainRule(lambda, dt, b.e_e_M - b.etilde_e_M, b.etilde_r_I, b.etilde_e_M).empty()) {
        throw std::invalid_argument(fmt::format(
            "supervisor: dwell.e_e_M = {}; expected >= {} (Theorem 5.4, (5-22) at lambda_e^a = {} 1/s and "
            "Delta t_e^u = {} s), or gains with a larger lambda_e^a",
            b.e_e_M, least, lambda, dt));
      }
    }
  }
}

std::vector<RunCounter> ExplorerDesign::RunCounters(const DesignState& state) const {
  const auto& s = static_cast<const ExplorerState&>(state);
  return {{"updates", static_cast<double>(s.updates), true, ""},
          {"worst_case_updates", static_cast<double>(s.worst_case_updates), true, ""}};
}

std::unique_ptr<DesignState> ExplorerDesign::MakeState() const { return MakeStateOf<ExplorerState>(*this); }

void ExplorerDesign::Reset(double t0, const Vec& x_hat0, DesignState& state) const {
  auto& s = static_cast<ExplorerState&>(state);
  s.x_hat = Vec::Zero(3);
  if (x_hat0.size() == 3) CopyVec(x_hat0, s.x_hat);
  s.q_d = Vec::Zero(3);
  s.q_d_dot = Vec::Zero(3);
  s.out = {};
  s.out.v = Vec::Zero(2);
  s.time_s = t0;
  s.t0_s = t0;
  s.acted = false;
  s.update_this_tick = s.reset_this_tick = s.in_contact = s.awaiting_start = s.excursion = false;
  s.control_invalid = false;
  s.last_update_s = t0;
  s.reset_error_bound = config_.dwell.initial_etilde;  // Assumption 5.3: x̂_e(t0) = x_e(t0) by default
  s.max_dwell_s = MaxTimeBetweenUpdates(s.reset_error_bound);
  s.etilde_bound = s.reset_error_bound;
  s.updates = 0;
  s.worst_case_updates = 0;
}

void ExplorerDesign::Estimate(double t, const Vec& held_command, const Vec* /*odometry: not used*/,
                              const estimation::Measurement* measurement, DesignState& state,
                              DesignFaults& faults) const {
  auto& s = static_cast<ExplorerState&>(state);
  if (s.control_invalid) {  // the last Act's controller refused its inputs
    ++faults.invalid_ticks;
    s.control_invalid = false;
  }
  // q̂ over the last period: (5-49) with the command held.
  if (t > s.time_s) {
    if (FiniteCommand(held_command)) {
      PredictOverPeriod(t - s.time_s, held_command, s.x_hat);
    } else {
      ++faults.invalid_ticks;
    }
    s.time_s = t;
  }
  // This tick's measurement: the heading always (Assumption 5.8), the planar position at a contact.
  s.update_this_tick = s.reset_this_tick = false;
  if (measurement != nullptr) {  // its heading is measured and finite (required_measurement, checked by the monitor)
    const Vec& y = measurement->state;
    s.x_hat[2] = y[2];
    const bool planar = measurement->measured.Has(0) && measurement->measured.Has(1);
    s.update_this_tick = planar && std::isfinite(y[0]) && std::isfinite(y[1]);
    if (planar && !s.update_this_tick) ++faults.invalid_ticks;  // an update without a usable position: refused
  }
  if (s.update_this_tick && (config_.reset == ExplorerResetPolicy::kEveryTick || !s.in_contact)) {
    // φ_e: x̂_e,xy ← x̂_r,xy + (x_e − x_r)_xy, as the relay sent it (Theorem 5.2).
    s.x_hat[0] = measurement->state[0];
    s.x_hat[1] = measurement->state[1];
    s.reset_this_tick = true;
    s.last_update_s = t;
    ++s.updates;
    // ‖ẽ_e(t)‖ = ‖ẽ_r(t)‖ <= the relay's bound at this contact, sent with the update.
    const std::optional<double>& bound = measurement->error_bound;
    const bool from_relay = bound.has_value() && std::isfinite(*bound) && *bound >= 0.0;
    if (bound.has_value() && !from_relay) ++faults.invalid_ticks;  // a bound that is no bound: the worst case instead
    if (!from_relay) ++s.worst_case_updates;
    s.reset_error_bound = from_relay ? *bound : WorstCaseResetError();
    s.max_dwell_s = MaxTimeBetweenUpdates(s.reset_error_bound);
  }
  // A contact (every tick reset) ended: its last update starts the budget to the next one.
  if (config_.reset == ExplorerResetPolicy::kEveryTick && s.in_contact && !s.update_this_tick) s.awaiting_start = true;
  s.in_contact = s.update_this_tick;
}

void ExplorerDesign::Act(const TickEvents& tick, const BudgetClock& clock, BudgetClockState& cs, DesignState& state,
                         Vec& command, DesignReport& report) const {
  auto& s = static_cast<ExplorerState&>(state);
  const double t = tick.t;

  // The reference vehicle (5-48) at t and the tracking law on q̂.
  config_.path->Evaluate(t, s.q_d, s.q_d_dot);
  if (controller_.Compute(s.x_hat, s.q_d, s.q_d_dot, s.out)) {
    CopyVec(s.out.v, command);
  } else {
    command.setZero(2);  // a non-finite q̂ or reference: stop; the next Estimate counts the tick
    s.control_invalid = true;
  }

  // The budget to the next update (Remark 5.1 / (5-18)), from the reset error of the last update.
  ErrorNorms at_update;
  at_update.e_tilde = s.reset_error_bound;
  at_update.e_hat = Distance(s.x_hat, s.q_d);
  at_update.e = at_update.e_hat;
  if (!s.acted && !s.reset_this_tick) {
    // The start: ‖ẽ_e(t0)‖ <= initial_etilde, the budget runs from t0.
    clock.StartExcursion(s.t0_s, s.max_dwell_s, at_update, cs);
    s.excursion = true;
  }
  s.acted = true;
  if (s.reset_this_tick) {
    clock.StartMinDwell(0.0, cs);  // reset maps: no minimum dwell (§4.3)
    if (config_.reset == ExplorerResetPolicy::kFirstTick) {
      clock.StartExcursion(t, s.max_dwell_s, at_update, cs);  // the budget runs from the update itself
      s.excursion = true;
    } else {
      s.excursion = false;  // in range: the budget starts when the contact ends
    }
  }
  if (s.awaiting_start) {
    clock.StartExcursion(s.last_update_s, s.max_dwell_s, at_update, cs);
    s.excursion = true;
    s.awaiting_start = false;
  }
  const double since_update = t - s.last_update_s;
  s.etilde_bound = s.reset_this_tick ? s.reset_error_bound : policy_.WorstCaseBound(at_update, since_update);  // (5-19)

  report.phase = s.update_this_tick ? SwitchingPhase::kInside : SwitchingPhase::kU2;
  report.excursion_under_way = s.excursion;
  report.errors = at_update;
  report.errors.e_tilde = s.etilde_bound;
  report.x_hat_source = &s.x_hat;
  report.x_sigma_source = &s.q_d;
  report.x_sigma_dot_source = &s.q_d_dot;

  auto& v = report.design_values;
  v[kEtildeBound] = s.etilde_bound;
  v[kResetErrorBound] = s.reset_error_bound;
  v[kDeadline] = s.last_update_s + s.max_dwell_s;
  v[kSinceUpdate] = since_update;
  v[kUpdates] = static_cast<double>(s.updates);
  v[kHeadingError] = s.out.theta_e;
  v[kAlongTrack] = s.out.x_e;
  v[kCrossTrack] = s.out.y_e;
}

DesignPtr MakeExplorerDesign(const ExplorerDesignConfig& config) {
  return std::make_shared<const ExplorerDesign>(config);
}

estimation::Measurement MakeExplorerHeadingMeasurement(double t, double theta_rad) {
  estimation::Measurement m;
  m.time_s = t;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  m.state = Vec::Zero(3);
  m.state << nan, nan, theta_rad;
  m.measured = estimation::ComponentMask::Of({2});
  return m;
}

estimation::Measurement MakeExplorerUpdate(double t, const Vec& relay_x_hat, double relative_x_m, double relative_y_m,
                                           double theta_rad, std::optional<double> relay_etilde_bound_m) {
  estimation::Measurement m;
  m.time_s = t;
  m.state = Vec::Zero(3);
  m.state << relay_x_hat[0] + relative_x_m, relay_x_hat[1] + relative_y_m, theta_rad;  // φ_e's argument
  m.measured = estimation::ComponentMask::All();
  m.error_bound = relay_etilde_bound_m;
  return m;
}

}  // namespace dwell::supervisor
