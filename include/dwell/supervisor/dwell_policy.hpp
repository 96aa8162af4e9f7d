#pragma once
/// The dwell-time condition a supervisor evaluates online: at each entry into
/// F the minimum time it must stay, at each exit the maximum time it may stay
/// out, and while outside the worst-case bound propagated from the exit.
///
/// One policy per condition of the theory layer that applies to a holonomic
/// agent (chapters 3 and 4), and Theorem 2.1 for chapter 2's unicycle, whose
/// V_σ (2-32) reads the design's V1 (ErrorNorms::tracking_lyapunov). The
/// error norms are the same three in both chapters: ‖ê‖ = ‖x̂ − x_σ‖ (ch. 3: e1 (3-3)), ‖ẽ‖ = ‖x − x̂‖ (ch. 3: e2
/// (3-4)), ‖e‖ = ‖x − x_σ‖ (4-1); chapter 3 conditions read V_σ = ½‖ê‖² +
/// ½‖ẽ‖² (3-13)-(3-15), chapter 4 conditions read the norms. Immutable;
/// every call is allocation-free and never throws once constructed.

#include <string>
#include <string_view>

#include "dwell/theory/budget.hpp"
#include "dwell/theory/online_condition.hpp"

namespace dwell::supervisor {

/// The online conditions, their names and properties come from the one
/// registry of conditions (theory/budget.hpp, theory/online_condition.hpp).
using theory::DwellCondition;
using theory::ErrorNorms;
/// "thm3.1", "rem3.1", "thm4.1", "rem4.1", "rem4.2", "thm4.1-reset", "rem4.2-reset", "thm2.1", "thm5.1":
/// std::invalid_argument listing the names otherwise.
DwellCondition ParseDwellCondition(const std::string& name);
std::string ToString(DwellCondition condition);
/// True for the chapter-4 reset-map conditions (x̂ <- x on entry, no minimum dwell).
bool UsesResetMap(DwellCondition condition);
/// True for the chapter-3 conditions (bounds on V_σ rather than on ‖e‖).
bool BoundsLyapunovValue(DwellCondition condition);

/// The observer gain's rule for `condition`: k2 > c (Theorem 3.1) or k_ẽ > c
/// (Section 4.5). Empty when it holds or the condition has no observer (reset
/// maps), else one line naming the gain (`name`), its value and the rule.
std::string CheckObserverGain(DwellCondition condition, double observer_gain, double lipschitz,
                              std::string_view name = "observer_gain");
/// e_M >= 2 ê_T (Section 4.3) for the chapter 4 observer conditions: empty
/// when it holds or does not apply, else one line naming e_M and the rule.
std::string CheckBoundRatio(DwellCondition condition, double e_M, double ehat_T);

/// The condition, the constants of the agent's model and disturbance, and the
/// bounds: what a design's `dwell:` section says. The gains the condition also
/// needs belong to the controller and the observer (a design's config holds
/// them there and joins them in DwellPolicyConfig).
struct DwellConditionConfig {
  DwellCondition condition = DwellCondition::kThm31;
  double lipschitz = 0.0;       ///< c of the model's drift (3-19), (4-9)
  double d_bar = 0.0;           ///< Euclidean bound on ‖d‖ used in the growth of ẽ
  // Bounds: chapter 3 on V_σ, chapter 4 on the norms.
  double V_M = 0.0, V_T = 0.0;
  double e_M = 0.0, ehat_T = 0.0;
};

/// Everything a DwellPolicy reads: the condition's config and the gains
/// (minimum eigenvalues) of the controller and the observer.
struct DwellPolicyConfig : DwellConditionConfig {
  double tracking_gain = 0.0;   ///< k1 (3-10) or k (4-17)
  double observer_gain = 0.0;   ///< k2 (3-6) or k_ẽ (4-19); unused with reset maps
  /// Theorem 2.1 only: k2 of (2-20); tracking_gain is k1 (2-21), observer_gain
  /// k3 (2-28), lipschitz c of (2-38), and the bounds V_M, V_T on V_σ (2-32).
  double second_tracking_gain = 0.0;
  /// Empty when valid, else one line naming the field, the value and the rule.
  std::string Validate() const;
};

class DwellPolicy {
 public:
  /// Throws std::invalid_argument when config.Validate() is not empty.
  explicit DwellPolicy(const DwellPolicyConfig& config);

  const DwellPolicyConfig& config() const { return config_; }

  /// Minimum time in F from the errors at entry t_a: (3-16) or (4-10); 0 with reset maps.
  double MinDwell(const ErrorNorms& at_entry) const;
  /// Maximum time outside F from the errors at exit t_u: (3-17), Remark 3.1,
  /// (4-11), Remark 4.1, Remark 4.2 or the reset-map form. 0 when the exit
  /// state already violates its bound (the agent should not leave).
  double MaxDwell(const ErrorNorms& at_exit) const;
  /// Worst-case value of the bounded quantity (V_σ in ch. 3, ‖e‖ in ch. 4)
  /// `elapsed_s` after an exit with errors `at_exit`: (3-22), Remark 3.1,
  /// (4-14)-(4-15), Remark 4.2.
  double WorstCaseBound(const ErrorNorms& at_exit, double elapsed_s) const;
  /// The quantity WorstCaseBound bounds, evaluated on actual errors.
  double BoundedValue(const ErrorNorms& errors) const { return form_->BoundedValue(errors); }
  /// The quantity that must reach the threshold before leaving F (V_σ or ‖ê‖).
  double ThresholdValue(const ErrorNorms& errors) const { return form_->ThresholdValue(errors); }
  /// The bound it must respect (V_M or e_M) and the threshold at exit (V_T or ê_T).
  double UpperBound() const { return constants_.upper_bound; }
  double Threshold() const { return constants_.threshold; }
  /// Rates used (λ_s, λ_u for ch. 3; λ_s, λ_ẽ, λ_u, δ for ch. 4), for reports.
  const theory::Thm41Rates& rates() const { return constants_.rates; }
  /// The condition's online form and its registry entry (name, theorem, equations).
  const theory::OnlineForm& form() const { return *form_; }
  const theory::BudgetCondition& condition() const { return theory::ConditionOf(config_.condition); }

 private:
  DwellPolicyConfig config_;
  const theory::OnlineForm* form_;
  theory::OnlineConstants constants_;  ///< ch. 3 stores λ_s, λ_u and ½d̄² in lambda_s, lambda_u, delta
};

}  // namespace dwell::supervisor
