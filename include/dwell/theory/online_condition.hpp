#pragma once
/// The online form of a dwell-time condition: what a supervisor evaluates
/// while the agent runs, from the errors it estimates at each entry into F and
/// each exit from it. A condition of the registry (theory/budget.hpp) that a
/// supervisor can run carries one: the quantity it bounds (V_σ or ‖e‖) and
/// the names of its bounds, the quantity that must reach the
/// threshold before the agent leaves, whether x̂ is reset on entry, the design
/// it belongs to, the rates it derives from the gains, and its minimum dwell,
/// maximum dwell and worst-case bound as functions of those errors.
///
/// Chapters 3 and 4 read the three error norms; chapter 2 (Theorem 2.1) reads
/// V_σ = V1 + ½‖e2‖² (2-32) with the design's own V1 = ½w² + ½‖z̃‖² (2-30),
/// which no norm gives, so ErrorNorms carries that value too.
///
/// Not for offline budgets from named parameters (that is BudgetCondition's
/// compute). Of chapter 5 the relay's Theorem 5.1 (its rates come with the
/// errors at exit) and the explorer's Theorem 5.2 and Remark 5.1 (the time
/// between updates from the relay, from the actual reset error) have online
/// forms here; Theorems 5.3 and 5.4 bound ‖e_e‖ and select gains and have none.
///
/// Every function is pure, allocation-free and never throws.

#include <string_view>

#include "dwell/theory/dwell_time.hpp"

namespace dwell::theory {

/// The three error norms of chapters 3 and 4: ‖ê‖ = ‖x̂ − x_σ‖ (ch. 3: e1
/// (3-3)), ‖ẽ‖ = ‖x − x̂‖ (ch. 3: e2 (3-4)), ‖e‖ = ‖x − x_σ‖ (4-1); and, for a
/// design whose tracking Lyapunov function is not ½‖ê‖², its value. Chapter 2
/// fills e_hat = ‖e1‖ = ‖q̂ − q_d‖ (2-9), e_tilde = ‖e2‖ = ‖q − q̂‖ (2-11) and
/// tracking_lyapunov = V1 (2-30).
struct ErrorNorms {
  double e = 0.0;       ///< ‖x − x_σ‖
  double e_hat = 0.0;   ///< ‖x̂ − x_σ‖
  double e_tilde = 0.0; ///< ‖x − x̂‖
  /// The design's tracking Lyapunov value V1 when it is not ½‖ê‖²: chapter 2's
  /// ½w² + ½z̃ᵀz̃ (2-30). Chapters 3 and 4 leave it 0 (their V1 is ½‖ê‖²).
  double tracking_lyapunov = 0.0;
  /// The chapter 5 relay (thm5.1) only: the rates (5-46) of this exit,
  /// λ_r^u and δ_r^u, which the relay's design derives at each exit from its
  /// learning state (theory/relay_budget.hpp). The other conditions leave them 0.
  double relay_lambda_u = 0.0;
  double relay_delta_u = 0.0;
  /// V_σ = ½‖ê‖² + ½‖ẽ‖² (3-13)-(3-15).
  double LyapunovValue() const { return 0.5 * (e_hat * e_hat + e_tilde * e_tilde); }
  /// V_σ = V1 + V2 (2-32) with the design's V1 and V2 = ½‖e2‖² (2-31), e2 = ẽ.
  double DesignLyapunovValue() const { return tracking_lyapunov + 0.5 * e_tilde * e_tilde; }
};

/// The id of an online condition (a compact handle; the registry holds its name).
/// (kThm21, kThm51, kThm52 and kRem51 come last, in the order they were added,
/// so that the ids of the others keep their values.)
enum class DwellCondition {
  kThm31, kRem31, kThm41, kRem41, kRem42, kThm41Reset, kRem42Reset, kThm21, kThm51, kThm52, kRem51
};

/// What the condition bounds: V_σ of the norms (chapter 3), ‖e‖ (chapter 4),
/// or V_σ with the design's V1 (chapter 2, ErrorNorms::DesignLyapunovValue),
/// or V_r̃ = ‖ẽ‖ (5-37) (chapter 5's relay) and V_ẽ = ‖ẽ_e‖ (§5.4.2, the explorer).
enum class BoundedQuantity { kLyapunovValue, kTrackingError, kDesignLyapunovValue, kEstimationError };
/// What must reach the threshold before leaving F (2-34): V_σ, ‖ê‖, nothing
/// (reset maps), or V_σ with the design's V1 (chapter 2).
enum class ThresholdQuantity { kLyapunovValue, kEstimatedTrackingError, kNone, kDesignLyapunovValue };

/// The gains and model constants the rates come from.
struct OnlineGains {
  double tracking_gain = 0.0;  ///< k1 (3-10), k (4-17) or k1 (2-21)
  double observer_gain = 0.0;  ///< k2 (3-6), k_ẽ (4-19) or k3 (2-28); unused with reset maps
  double lipschitz = 0.0;      ///< c of the model's drift (3-19), (4-9); chapter 2: c of (2-38), sup |v1|
  double d_bar = 0.0;          ///< Euclidean bound on ‖d‖
  double second_tracking_gain = 0.0;  ///< k2 of (2-20) (chapter 2 only)
};

/// What the online functions read: the rates, d̄ and the two bounds.
/// Chapters 3 and 2 store λ_s, λ_s, λ_u and ½d̄² (ε of (2-38)) in the four
/// rates (lambda_s, lambda_etilde, lambda_u, delta).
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
  std::string_view bounded_symbol;    ///< "V_sigma" | "|e|" (chapter 2: "V_sigma")
  std::string_view upper_bound_name;  ///< "V_M" | "e_M"
  std::string_view threshold_name;    ///< "V_T" | "ehat_T" | "" (reset maps, chapter 5: no threshold)
  /// Chapter 5 only (thm5.1, thm5.2, rem5.1): "etilde_r_I", ẽ_r,I (V_r̃,I,
  /// the offline conditions' V_rI), the bound on the relay's ‖ẽ_r‖ when it
  /// reaches its target, which is the explorer's reset error at contact
  /// (proof of Theorem 5.2). The relay's (5-15) budget to the target is taken
  /// to it; the explorer's update without the relay's bound assumes it. Its
  /// value is the design's (DesignInfo::reset_bound), not a threshold: the
  /// policy's Threshold() is 0. "" for the other conditions.
  std::string_view reset_bound_name;
  bool reset_map;                     ///< x̂ ← x on entry (§4.3): no minimum dwell
  std::string_view design;            ///< the design this condition belongs to, e.g. "chapter3"
  /// The rates of the theorem from gains, (3-19)-(3-20), §4.5 or (2-38)-(2-39).
  Thm41Rates (*rates)(const OnlineGains& gains);
  /// Minimum time in F from the errors at entry t_a: (3-16), (4-10), (2-35); 0 with reset maps.
  double (*min_dwell)(const OnlineConstants& k, const ErrorNorms& at_entry);
  /// Maximum time outside F from the errors at exit t_u; 0 when the exit already breaks the bound.
  double (*max_dwell)(const OnlineConstants& k, const ErrorNorms& at_exit);
  /// Worst-case bounded value `elapsed_s` after an exit with errors `at_exit`.
  double (*worst_case)(const OnlineConstants& k, const ErrorNorms& at_exit, double elapsed_s);

  /// The bounded quantity of `errors` (V_σ or ‖e‖).
  double BoundedValue(const ErrorNorms& errors) const {
    switch (bounded) {
      case BoundedQuantity::kLyapunovValue: return errors.LyapunovValue();
      case BoundedQuantity::kTrackingError: return errors.e;
      case BoundedQuantity::kDesignLyapunovValue: return errors.DesignLyapunovValue();
      case BoundedQuantity::kEstimationError: return errors.e_tilde;
    }
    return errors.e;
  }
  /// The quantity compared with the threshold at exit (V_σ or ‖ê‖; 0 without a threshold).
  double ThresholdValue(const ErrorNorms& errors) const {
    switch (threshold_quantity) {
      case ThresholdQuantity::kLyapunovValue: return errors.LyapunovValue();
      case ThresholdQuantity::kEstimatedTrackingError: return errors.e_hat;
      case ThresholdQuantity::kNone: return 0.0;
      case ThresholdQuantity::kDesignLyapunovValue: return errors.DesignLyapunovValue();
    }
    return 0.0;
  }
};

/// The online forms of thm3.1, rem3.1, thm4.1, rem4.1, rem4.2, thm4.1-reset, rem4.2-reset, thm2.1, thm5.1,
/// thm5.2, rem5.1.
///
/// thm5.1 (the relay, §5.4.1): bounds V_r̃ = ‖ẽ_r‖ (5-37) by e_M = ẽ_r,M;
/// x̂_r is reset in F, so there is no minimum dwell and no threshold; its
/// rates are per exit, read from ErrorNorms::relay_lambda_u, relay_delta_u
/// (the design fills them, theory/relay_budget.hpp); max_dwell is (5-15) to
/// ẽ_r,M from ‖ẽ_r(t_u)‖, worst_case is (5-17). The other bound Theorem 5.1
/// is applied with, ẽ_r,I (‖ẽ_r‖ when the target is reached, (5-15) with
/// V_r̃,T := V_r̃,I), is named reset_bound_name ("etilde_r_I"), not a threshold.
///
/// thm5.2 and rem5.1 (the explorer, §5.3.2, §5.4.2): bound V_ẽ = ‖ẽ_e‖ by
/// e_M = ẽ_e,M between the relay's updates. The "exit" is the update t_e,j^a
/// (φ_e, (5-18)'s start), at_exit.e_tilde the reset error ‖ẽ_e(t_e,j^a)‖ =
/// ‖ẽ_r(t_e,j^a)‖ <= ẽ_r,I (the relay's bound at contact: the actual value,
/// not only the worst case V_r̃,I). Rates from gains: λ_e^u = `lipschitz`,
/// δ_e^u = `d_bar` (thm5.2); λ_e^u = 0, δ_e^u = `d_bar` (rem5.1: the heading is
/// measured, Assumption 5.8). No minimum dwell and no threshold (the explorer
/// has no exit: threshold_name is empty, its deadline comes from the reset
/// error bound); max_dwell is (5-18) / Remark 5.1 with V_r̃,I replaced by
/// ‖ẽ_e(t_e,j^a)‖ (0 when it is already >= ẽ_e,M), worst_case is (5-19)
/// (V_ẽ(t_a) + δ_e^u τ at λ_e^u = 0). The worst case V_r̃,I itself, which an
/// update without the relay's bound falls back to, is named reset_bound_name
/// ("etilde_r_I").
const OnlineForm& OnlineFormOf(DwellCondition id);

}  // namespace dwell::theory
