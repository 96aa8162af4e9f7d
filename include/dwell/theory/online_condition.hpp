#pragma once
/// The online form of a dwell-time condition: what a supervisor evaluates
/// while the agent runs, from the errors it estimates at each entry into F and
/// each exit from it. A condition of the registry (theory/budget.hpp) that a
/// holonomic supervisor can run carries one: the quantity it bounds (V_σ or
/// ‖e‖) and the names of its bounds, the quantity that must reach the
/// threshold before the agent leaves, whether x̂ is reset on entry, the design
/// it belongs to, the rates it derives from the gains, and its minimum dwell,
/// maximum dwell and worst-case bound as functions of those errors.
///
/// Not for offline budgets from named parameters (that is BudgetCondition's
/// compute), nor for the chapter 2 and 5 conditions, whose online forms read
/// other quantities and come with their designs.
///
/// Every function is pure, allocation-free and never throws.

#include <string_view>

#include "dwell/theory/dwell_time.hpp"

namespace dwell::theory {

/// The three error norms of chapters 3 and 4: ‖ê‖ = ‖x̂ − x_σ‖ (ch. 3: e1
/// (3-3)), ‖ẽ‖ = ‖x − x̂‖ (ch. 3: e2 (3-4)), ‖e‖ = ‖x − x_σ‖ (4-1).
struct ErrorNorms {
  double e = 0.0;       ///< ‖x − x_σ‖
  double e_hat = 0.0;   ///< ‖x̂ − x_σ‖
  double e_tilde = 0.0; ///< ‖x − x̂‖
  /// V_σ = ½‖ê‖² + ½‖ẽ‖² (3-13)-(3-15).
  double LyapunovValue() const { return 0.5 * (e_hat * e_hat + e_tilde * e_tilde); }
};

/// The id of an online condition (a compact handle; the registry holds its name).
enum class DwellCondition { kThm31, kRem31, kThm41, kRem41, kRem42, kThm41Reset, kRem42Reset };

/// What the condition bounds: V_σ (chapter 3) or ‖e‖ (chapter 4).
enum class BoundedQuantity { kLyapunovValue, kTrackingError };
/// What must reach the threshold before leaving F (2-34): V_σ, ‖ê‖, or nothing (reset maps).
enum class ThresholdQuantity { kLyapunovValue, kEstimatedTrackingError, kNone };

/// The gains and model constants the rates come from.
struct OnlineGains {
  double tracking_gain = 0.0;  ///< k1 (3-10) or k (4-17)
  double observer_gain = 0.0;  ///< k2 (3-6) or k_ẽ (4-19); unused with reset maps
  double lipschitz = 0.0;      ///< c of the model's drift (3-19), (4-9)
  double d_bar = 0.0;          ///< Euclidean bound on ‖d‖
};

/// What the online functions read: the rates, d̄ and the two bounds.
/// Chapter 3 stores λ_s, λ_s, λ_u and ½d̄² in the four rates (lambda_s,
/// lambda_etilde, lambda_u, delta).
struct OnlineConstants {
  Thm41Rates rates{};
  double d_bar = 0.0;
  double upper_bound = 0.0;  ///< V_M or e_M
  double threshold = 0.0;    ///< V_T or ê_T (0 with reset maps)
};

struct OnlineForm {
  DwellCondition id;
  BoundedQuantity bounded;
  ThresholdQuantity threshold_quantity;
  std::string_view bounded_symbol;    ///< "V_sigma" | "|e|"
  std::string_view upper_bound_name;  ///< "V_M" | "e_M"
  std::string_view threshold_name;    ///< "V_T" | "ehat_T" | "" (reset maps)
  bool reset_map;                     ///< x̂ ← x on entry (§4.3): no minimum dwell
  std::string_view design;            ///< the design this condition belongs to, e.g. "chapter3"
  /// The rates of the theorem from gains, (3-19)-(3-20) or §4.5.
  Thm41Rates (*rates)(const OnlineGains& gains);
  /// Minimum time in F from the errors at entry t_a: (3-16), (4-10); 0 with reset maps.
  double (*min_dwell)(const OnlineConstants& k, const ErrorNorms& at_entry);
  /// Maximum time outside F from the errors at exit t_u; 0 when the exit already breaks the bound.
  double (*max_dwell)(const OnlineConstants& k, const ErrorNorms& at_exit);
  /// Worst-case bounded value `elapsed_s` after an exit with errors `at_exit`.
  double (*worst_case)(const OnlineConstants& k, const ErrorNorms& at_exit, double elapsed_s);

  /// The bounded quantity of `errors` (V_σ or ‖e‖).
  double BoundedValue(const ErrorNorms& errors) const {
    return bounded == BoundedQuantity::kLyapunovValue ? errors.LyapunovValue() : errors.e;
  }
  /// The quantity compared with the threshold at exit (V_σ or ‖ê‖; 0 without a threshold).
  double ThresholdValue(const ErrorNorms& errors) const {
    switch (threshold_quantity) {
      case ThresholdQuantity::kLyapunovValue: return errors.LyapunovValue();
      case ThresholdQuantity::kEstimatedTrackingError: return errors.e_hat;
      case ThresholdQuantity::kNone: return 0.0;
    }
    return 0.0;
  }
};

/// The online forms of thm3.1, rem3.1, thm4.1, rem4.1, rem4.2, thm4.1-reset, rem4.2-reset.
const OnlineForm& OnlineFormOf(DwellCondition id);

}  // namespace dwell::theory
