#pragma once
/// The chapter 5 relay's per-excursion report (§5.5, issue "a relay that
/// learns its own drift"): at every exit t_u from F the budgets the design
/// computed, its bound on ‖W̃‖ and λ_min of the history stack, beside what
/// only the simulator knows, the true weight error ‖W − Ŵ‖_F and the true
/// ‖ẽ_r‖ = ‖x_r − x̂_r‖, and the actual times to the target and back in F.
/// sim::RelayObserver (relay_observer.hpp) fills it from the closed loop;
/// the run directory keeps it as relay_excursions.csv and summary.json's
/// "relay" object (run_output.hpp).
///
/// Plain data and its text forms; not for the explorers (Theorems 5.2-5.4).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dwell/theory/relay_budget.hpp"

namespace dwell::sim {

/// One excursion of the relay, as the simulator sees it.
struct RelayExcursionReport {
  int index = 0;                         ///< 1, 2, ... (the supervisor's cycle)
  double exit_s = 0.0;                   ///< t_u
  theory::RelayRates rates;              ///< λ_r^u, δ_r^u of (5-46) at t_u, as the design computed them
  theory::RelayBudgets budgets;          ///< (5-15) at t_u: to the target (ẽ_r,I), back in F (ẽ_r,M)
  double weight_error_bound = 0.0;       ///< the design's bound on ‖W̃(t_u)‖ ((5-45) with Γ, W̄ before T)
  double weight_error_at_exit = 0.0;     ///< the true ‖W − Ŵ(t_u)‖_F (simulator only)
  double max_weight_error = 0.0;         ///< the true ‖W − Ŵ‖_F, largest from t_u until back in F
  double lambda_min = 0.0;               ///< λ_min(Σ Y_l Y_lᵀ) at t_u
  bool excited = false;                  ///< t_u >= T (λ_min has reached λ̲)
  double ehat_at_exit = 0.0;             ///< ‖x̂_r − x_aux‖ at t_u
  double target_s = -1.0;                ///< the first tick of u2 (the target reached); -1: never
  double etilde_at_target = -1.0;        ///< the true ‖x_r − x̂_r‖ then; -1: never reached
  double peak_etilde = 0.0;              ///< the true ‖x_r − x̂_r‖, largest from t_u until back in F
  double back_s = -1.0;                  ///< the first tick with x_r in F after it left F; -1: not (yet) back

  bool back() const { return back_s >= 0.0; }
  /// Reached the target later than its budget, or with ‖ẽ_r‖ > ẽ_r,I (never reaching it while back counts too).
  bool TargetViolated(double etilde_I) const;
  /// ‖ẽ_r‖ > ẽ_r,M somewhere before back in F.
  bool BoundViolated(double etilde_M) const { return peak_etilde > etilde_M; }
  /// Back in F after its budget (or, at the end of the run, out longer than it).
  bool Late(double run_end_s) const;
};

/// Every excursion of one run and the relay's bounds.
struct RelayReport {
  double etilde_I = 0.0;                 ///< ẽ_r,I
  double etilde_M = 0.0;                 ///< ẽ_r,M
  double run_end_s = 0.0;                ///< the last tick's time
  bool excited = false;                  ///< T was reached in the run
  double excitation_time_s = -1.0;       ///< T (-1: never)
  double final_lambda_min = 0.0;         ///< λ_min at the end
  double final_weight_error = 0.0;       ///< the true ‖W − Ŵ‖_F at the end
  double final_weight_error_bound = 0.0; ///< the design's bound at the end
  std::vector<RelayExcursionReport> excursions;

  int TargetViolations() const;
  int BoundViolations() const;
  int LateReturns() const;
  int Violations() const { return TargetViolations() + BoundViolations() + LateReturns(); }
};

/// relay_excursions.csv: one row per excursion, numbers with 12 significant digits.
std::string RelayReportToCsv(const RelayReport& report);
/// summary.json's "relay": counts, violations, T, and the first and last exit's budgets and weight errors.
nlohmann::json RelayReportToJson(const RelayReport& report);

}  // namespace dwell::sim
