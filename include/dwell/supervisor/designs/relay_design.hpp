#pragma once
/// Chapter 5's relay agent (§5.4.1) as a supervisor::Design: a holonomic agent
/// ẋ_r = f_r(x_r) + v_r + d_r (5-2) with an unknown drift that a single-layer
/// network Ŵᵀσ(x) learns by integral concurrent learning (learning/), flying
/// excursions from F to a target point and back within the budgets of
/// Theorem 5.1, which grow as the network learns.
///
/// Per tick (the supervisor calls Estimate, then Act):
///   Estimate: the predictor (5-28) x̂' = Ŵᵀσ(x̂) + v over the last period with
///             Ŵ and v held (Boost.Odeint RK4); then the learner
///             (learning/learner.hpp) over the same period from the last
///             tick's sample (σ(x_r), e_r, "measured in F", the control held
///             into it): the stack records it, Ŵ follows (5-29); the bound on
///             ‖W̃‖ (theory/relay_budget.hpp) over the period; then, with a
///             measurement y in F, ẽ_r = y − x̂ before the reset and the reset
///             φ_r: x̂_r ← x_r (§5.3), at every measured tick.
///   Act:      the cycle on the switching trajectory (planning/
///             switching_trajectory.hpp, the chapter 4 auxiliary trajectory
///             with the target as its path): inside F the trajectory runs
///             x_ε → x_int and holds there; the relay leaves once ‖e_r‖ <=
///             exit_threshold and the budgets allow an excursion of at least
///             min_excursion_s; the excursion's duration Δt is the largest with
///             Δt <= the budget to be back in F and (p₀ + p₁) Δt <= the budget
///             to reach the target (the target is reached at the start of u2),
///             capped by max_excursion_s; then the controller (5-27), i.e.
///             (4-17) with f := Ŵᵀσ(x_p), d̄ := ε̄ + d̄_r, ε := ϵ, x_p = y in F and
///             x̂ outside.
///
/// Budgets at each exit t_u (RelayRatesMode): `online` (the default) takes
/// (5-46) from the learning state: ‖W̃(t_u)‖ <= W̄ before T and the bound of
/// (5-43)/(5-45) with Γ after, c1 = (‖Ŵ(t_u)‖_F + ‖W̃(t_u)‖) Lip σ, c2 = Lip σ,
/// c3 = √(L+1); `printed` uses the constant pair that reproduces the text's
/// 6.97 s and 17.56 s. The clock's budget is the one to be back in F (the
/// excursion is under way until the first measurement after the exit), its
/// worst case (5-17) on ‖ẽ_r‖.
///
/// There is no threshold (the policy's and the status's is 0: Theorem 5.1 has
/// none; the exit rule on ‖e_r‖ above is the cycle's, exit_threshold). ẽ_r,I,
/// the bound on ‖ẽ_r‖ when the target is reached, is named by the condition's
/// reset_bound_name ("etilde_r_I": the explorer's reset error at contact), the
/// run metadata's bound_names.reset and reset_bound (DesignInfo::reset_bound).
///
/// Design values (DesignInfo::value_names): W_hat_norm (‖Ŵ‖_F), lambda_min (of
/// Σ Y_l Y_lᵀ), excited (1 once t >= T), weight_error_bound (‖W̃‖'s bound),
/// budget_to_target_s and budget_in_F_s (those of the excursion under way;
/// in F, those an exit now would get), lambda_r_u, delta_r_u (5-46).
///
/// Not for the explorers, nor for (5-50)'s relay-to-explorer trajectory (the
/// target here is a path point, not an estimate of another agent). Estimate
/// and Act never allocate and never throw.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>

#include "dwell/control/generalized_tracking.hpp"
#include "dwell/learning/learner.hpp"
#include "dwell/planning/switching_trajectory.hpp"
#include "dwell/supervisor/design.hpp"
#include "dwell/supervisor/dwell_policy.hpp"
#include "dwell/theory/relay_budget.hpp"

namespace dwell::supervisor {

/// Where the rates of (5-13) come from.
enum class RelayRatesMode {
  kOnline,   ///< (5-46) at every exit from the learning state
  kPrinted,  ///< the constant pair of the text's 6.97 s / 17.56 s (theory::PrintedRelayRates)
};
std::string_view ToString(RelayRatesMode mode);  ///< "online" | "printed"

struct RelayDesignConfig {
  std::shared_ptr<const planning::SwitchingTrajectory> trajectory;  ///< F, the target path, x_int, x_ε
  learning::TanhBasisConfig basis;    ///< σ (5-23)-(5-25)
  learning::NetworkGains gains;       ///< Γ, W̄, k_CL of (5-29)
  learning::HistoryStackConfig stack; ///< N, Δt, λ̲
  Eigen::MatrixXd initial_weights;    ///< Ŵ(0), (L+1)×n; empty: 0
  Mat k_r;                            ///< k_r of (5-27), n×n SPD (§5.5: 0.8 I3)
  double epsilon = 0.01;              ///< ϵ ∈ (0, 1] of (5-27)
  double eps_bar = 0.0;               ///< ε̄, bound on the approximation error ‖ε(x)‖ (5-23), >= 0
  double d_bar_r = 0.01;              ///< d̄_r, bound on ‖d_r‖ (Assumption 5.1), >= 0
  double etilde_I = 0.2;              ///< ẽ_r,I: ‖ẽ_r‖ bound when the target is reached (not a threshold)
  double etilde_M = 0.6;              ///< ẽ_r,M: ‖ẽ_r‖ bound until back in F
  RelayRatesMode rates = RelayRatesMode::kOnline;
  double printed_to_target_s = 6.97;  ///< the text's budgets (§5.5), for kPrinted
  double printed_in_F_by_s = 17.56;
  /// Assumption 5.7 as stated (‖W̃‖ <= W̄, factor 1) or the safe 2W̄ (factor 2,
  /// when only the projection's ‖Ŵ‖ <= W̄ and ‖W‖ <= W̄ are known).
  double weight_error_factor = 1.0;
  /// If set, (5-46) uses this ‖W̃‖ instead of the bound: rates "as if learned"
  /// (a negative control; the guarantee is lost).
  std::optional<double> assumed_weight_error;
  double exit_threshold = 0.1;        ///< leave F once ‖e_r‖ <= this (m), > 0
  double min_inside_s = 2.0;          ///< the inside phase x_ε → x_int lasts at least this (> 0)
  double min_excursion_s = 4.0;       ///< leave only for an excursion at least this long (> 0)
  double max_excursion_s = 20.0;      ///< excursions last at most this (>= min_excursion_s)
  int predictor_substeps = 1;         ///< RK4 steps per tick for (5-28)

  /// Empty when valid, else one line naming the field, its value and the rule.
  std::string Validate() const;
};

/// The per-tick values of the relay design.
struct RelayState final : DesignState {
  double time_s = 0.0;
  Vec x_hat;                         ///< x̂_r (5-28)
  Vec x_sigma, x_sigma_dot;          ///< x_aux, ẋ_aux
  planning::SwitchingSchedule schedule;
  planning::SwitchingSample sample;
  learning::LearnerState learner;    ///< Ŵ and the history stack
  learning::BasisVec sigma;          ///< scratch: σ at the controller's input
  Vec f_hat;                         ///< scratch: Ŵᵀσ(x_p)
  // The last tick's learning sample, consumed by the next Estimate.
  bool have_sample = false;
  double sample_time_s = 0.0;
  Vec sample_x, sample_e_r, sample_control;
  bool sample_measured = false;
  double sample_gradient = 0.0;      ///< ‖e_r‖ ‖σ(x_r)‖ at the sample (0 outside F)
  Vec command;                       ///< the command of the last Act (held into the next tick)
  // The bound on ‖W̃‖.
  double lyapunov_root = 0.0;        ///< u = √V_W̃ (valid once excited)
  double disturbance_excitation = 0.0;  ///< E, recomputed at every stack change
  double max_tick_s = 0.0;
  // Errors.
  bool measured_this_tick = false;
  double etilde_measured = 0.0;      ///< ‖y − x̂⁻‖ before the reset
  theory::ErrorNorms last_measured_errors;
  // Cycle.
  bool excursion = false;            ///< an excursion began and the relay is not back in F yet
  bool in_excursion_plan = false;    ///< the schedule is an excursion (until the next inside phase)
  theory::RelayRates exit_rates;
  theory::RelayBudgets exit_budgets;
  theory::RelayRates now_rates;
  theory::RelayBudgets now_budgets;
  std::unique_ptr<DesignState> Clone() const override { return std::make_unique<RelayState>(*this); }
};

class RelayDesign final : public Design {
 public:
  enum Value : int {
    kWHatNorm, kLambdaMin, kExcited, kWeightErrorBound, kBudgetToTarget, kBudgetInF, kLambdaRU, kDeltaRU, kValueCount
  };

  /// Throws std::invalid_argument ("supervisor: " + the reason) when config.Validate() is not empty.
  explicit RelayDesign(const RelayDesignConfig& config);

  int dim() const override { return learner_.network().state_dim(); }
  int input_dim() const override { return dim(); }  // v_r ∈ Rⁿ (5-2)
  const DesignInfo& info() const override { return info_; }
  const DwellPolicy& policy() const override { return policy_; }
  const RelayDesignConfig& config() const { return config_; }
  const learning::Learner& learner() const { return learner_; }
  const control::GeneralizedTrackingController& controller() const { return controller_; }
  const theory::RelayWeightErrorBound& weight_error_bound() const { return bound_; }
  /// The printed mode's rates (theory::PrintedRelayRates of the config's budgets).
  const theory::RelayRates& printed_rates() const { return printed_; }
  /// ẽ_r,I (m): the bound on ‖ẽ_r‖ when the target is reached, the budget to the target's (5-15)
  /// bound (config etilde_I; the condition's reset_bound_name). Not a threshold: Threshold() is 0.
  double TargetErrorBound() const { return config_.etilde_I; }

  std::unique_ptr<DesignState> MakeState() const override;
  void Reset(double t0, const Vec& x_hat0, DesignState& state) const override;
  void Estimate(double t, const Vec& held_command, const Vec* odometry, const estimation::Measurement* measurement,
                DesignState& state, DesignFaults& faults) const override;
  void Act(const TickEvents& tick, const BudgetClock& clock, BudgetClockState& clock_state, DesignState& state,
           Vec& command, DesignReport& report) const override;

  /// ‖W̃‖'s bound in `s` ((5-45) with Γ; W̄ before T; times weight_error_factor; or the assumed value).
  double WeightErrorBound(const RelayState& s) const;
  /// The rates (5-46) an exit now with ‖ê_r‖ = ehat_norm would get.
  theory::RelayRates RatesAtExit(const RelayState& s, double ehat_norm) const;

 private:
  void PredictOver(RelayState& s, double dt, const Vec& v) const;
  double DisturbanceExcitation(const RelayState& s) const;

  RelayDesignConfig config_;
  DwellPolicy policy_;
  learning::Learner learner_;
  control::GeneralizedTrackingController controller_;
  theory::RelayWeightErrorBound bound_;
  theory::RelayRates printed_;
  DesignInfo info_;
};

/// Throws std::invalid_argument when the config is invalid.
DesignPtr MakeRelayDesign(const RelayDesignConfig& config);

}  // namespace dwell::supervisor
