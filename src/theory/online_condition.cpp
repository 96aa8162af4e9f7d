#include "dwell/theory/online_condition.hpp"

#include <array>

#include "dwell/theory/relay_budget.hpp"

namespace dwell::theory {
namespace {

// ---- rates from gains ----------------------------------------------------------

Thm41Rates Chapter3Rates(const OnlineGains& g) {
  const Thm31Rates r = Thm31RatesFromGains(g.tracking_gain, g.observer_gain, g.lipschitz, g.d_bar);  // (3-19), (3-20)
  return {r.lambda_s, r.lambda_s, r.lambda_u, r.drift};
}

Thm41Rates Chapter4Rates(const OnlineGains& g) {
  // §4.5 rates; with reset maps only λ_u and δ are used (λ_s, λ_ẽ kept positive placeholders).
  const double k = g.tracking_gain > 0.0 ? g.tracking_gain : 1.0;
  const double k_etilde = g.observer_gain > g.lipschitz ? g.observer_gain : g.lipschitz + 1.0;
  return Sec45RatesFromGains(k, k_etilde, g.lipschitz, g.d_bar);
}

/// Theorem 2.1 (2-38), (2-39): λ_s, λ_s, λ_u, ε in the four rates, as chapter 3 stores them.
Thm41Rates Chapter2Rates(const OnlineGains& g) {
  const Thm21Rates r =
      Thm21RatesFromGains(g.tracking_gain, g.second_tracking_gain, g.observer_gain, g.lipschitz, g.d_bar);
  return {r.lambda_s, r.lambda_s, r.lambda_u, r.epsilon};
}

/// Theorem 5.2's λ_e^u and δ_e^u of (5-14) in lambda_u and delta (the others unused).
Thm41Rates ExplorerRates(const OnlineGains& g) { return {0.0, 0.0, g.lipschitz, g.d_bar}; }
/// Remark 5.1: λ_e^u = 0 (the heading is measured, Assumption 5.8), δ_e^u = d̄_e.
Thm41Rates ExplorerRatesWithoutDrift(const OnlineGains& g) { return {0.0, 0.0, 0.0, g.d_bar}; }

/// Theorem 5.1's rates are per exit (ErrorNorms::relay_lambda_u, relay_delta_u): none from gains.
Thm41Rates NoFixedRates(const OnlineGains&) { return {}; }

// ---- minimum dwell -------------------------------------------------------------

double Chapter3MinDwell(const OnlineConstants& k, const ErrorNorms& at_entry) {
  return Thm31MinFeedbackDwell(k.rates.lambda_s, k.threshold, at_entry.LyapunovValue());  // (3-16)
}
double Chapter4MinDwell(const OnlineConstants& k, const ErrorNorms& at_entry) {
  return Thm41MinFeedbackDwell(k.rates.lambda_s, k.rates.lambda_etilde, k.threshold, at_entry.e,
                               at_entry.e_tilde);  // (4-10)
}
double Chapter2MinDwell(const OnlineConstants& k, const ErrorNorms& at_entry) {
  return Thm21MinVisibilityDwell(k.rates.lambda_s, k.threshold, at_entry.DesignLyapunovValue());  // (2-35)
}
double NoMinDwell(const OnlineConstants&, const ErrorNorms&) { return 0.0; }  // reset maps: Δt_a >= 0 (§4.3)

// ---- maximum dwell -------------------------------------------------------------

double Thm31MaxDwell(const OnlineConstants& k, const ErrorNorms& x) {
  const double V = x.LyapunovValue();
  if (V >= k.upper_bound) return 0.0;
  return Thm31MaxLossOfFeedbackDwell(k.rates.lambda_u, k.d_bar, k.upper_bound, V);  // (3-17)
}
double Rem31MaxDwell(const OnlineConstants& k, const ErrorNorms& x) {
  const double V = x.LyapunovValue();
  if (V >= k.upper_bound) return 0.0;
  return Rem31MaxLossOfFeedbackDwell(k.d_bar, k.upper_bound, V, x.e_tilde);  // Remark 3.1
}

double Thm21MaxDwell(const OnlineConstants& k, const ErrorNorms& x) {
  const double V = x.DesignLyapunovValue();
  if (V >= k.upper_bound) return 0.0;
  return Thm21MaxLossOfVisibilityDwell(k.rates.lambda_u, k.rates.delta, k.upper_bound, V);  // (2-36)
}

RelayRates RelayRatesOf(const ErrorNorms& x) { return {x.relay_lambda_u, x.relay_delta_u}; }
double Thm51MaxDwell(const OnlineConstants& k, const ErrorNorms& x) {
  return RelayMaxDwell(RelayRatesOf(x), k.upper_bound, x.e_tilde);  // (5-15) to ẽ_r,M; 0 if ‖ẽ_r(t_u)‖ >= ẽ_r,M
}

/// (5-18) from the actual reset error ‖ẽ_e(t_a)‖ in place of V_r̃,I (V = ‖·‖, §5.4.2); 0 once it
/// reaches ẽ_e,M, and for a non-finite error (never served). Remark 5.1 is its λ_e^u = 0 case
/// (MaxDwellAffineGrowth is continuous there).
double ExplorerMaxDwell(const OnlineConstants& k, const ErrorNorms& x) {
  const double V = x.e_tilde;
  if (!(V >= 0.0) || !(V < k.upper_bound)) return 0.0;
  return MaxDwellAffineGrowth(k.rates.lambda_u, k.rates.delta, k.upper_bound, V);  // (5-18), Remark 5.1
}

/// The exit state of (4-11); ‖ê(t_u)‖ = 0 after a reset (x_σ restarts at x(t_a)).
Thm41ExitState ExitState(const OnlineConstants& k, const ErrorNorms& x, bool reset) {
  return {k.upper_bound, reset ? 0.0 : x.e_hat, x.e_tilde};
}
bool ExitBreaksBound(const Thm41ExitState& exit) { return exit.ehat_norm_at_exit + exit.etilde_norm_at_exit >= exit.e_M; }

double Thm41MaxDwell(const OnlineConstants& k, const ErrorNorms& x) {
  const Thm41ExitState exit = ExitState(k, x, false);
  return ExitBreaksBound(exit) ? 0.0 : Thm41MaxLossOfFeedbackDwell(k.rates, exit);  // (4-11)
}
double Rem41MaxDwell(const OnlineConstants& k, const ErrorNorms& x) {
  const Thm41ExitState exit = ExitState(k, x, false);
  return ExitBreaksBound(exit) ? 0.0 : Rem41MaxLossOfFeedbackDwell(k.rates.lambda_u, k.rates.delta, exit);  // Remark 4.1
}
double Rem42MaxDwell(const OnlineConstants& k, const ErrorNorms& x) {
  const Thm41ExitState exit = ExitState(k, x, false);
  return ExitBreaksBound(exit) ? 0.0 : Rem42MaxLossOfFeedbackDwell(k.d_bar, exit);  // Remark 4.2
}
double Thm41ResetMaxDwell(const OnlineConstants& k, const ErrorNorms& x) {
  const Thm41ExitState exit = ExitState(k, x, true);
  return ExitBreaksBound(exit) ? 0.0
                               : Thm41ResetMapMaxLossOfFeedbackDwell(k.rates.lambda_u, k.rates.delta, k.upper_bound,
                                                                     x.e_tilde);  // reset-map form (§4.3)
}
double Rem42ResetMaxDwell(const OnlineConstants& k, const ErrorNorms& x) {
  const Thm41ExitState exit = ExitState(k, x, true);
  return ExitBreaksBound(exit) ? 0.0 : Rem42MaxLossOfFeedbackDwell(k.d_bar, exit);  // Remark 4.2 with reset
}

// ---- worst-case bound while outside F -------------------------------------------

double Thm31WorstCase(const OnlineConstants& k, const ErrorNorms& x, double tau) {
  return AffineGrowthBound(k.rates.lambda_u, k.rates.delta, x.LyapunovValue(), tau);  // (3-22)
}
double Rem31WorstCase(const OnlineConstants& k, const ErrorNorms& x, double tau) {
  // Remark 3.1: V <= ½ d̄² τ² + d̄ ‖e2(t_u)‖ τ + V(t_u).
  return 0.5 * k.d_bar * k.d_bar * tau * tau + k.d_bar * x.e_tilde * tau + x.LyapunovValue();
}
double Thm21WorstCase(const OnlineConstants& k, const ErrorNorms& x, double tau) {
  return Thm21WorstCaseBound(k.rates.lambda_u, k.rates.delta, x.DesignLyapunovValue(), tau);  // (2-40)
}
double Thm41WorstCase(const OnlineConstants& k, const ErrorNorms& x, double tau) {
  return Thm41ErrorBound(k.rates, {k.upper_bound, x.e_hat, x.e_tilde}, tau);  // (4-14)-(4-15)
}
double Thm41ResetWorstCase(const OnlineConstants& k, const ErrorNorms& x, double tau) {
  return Thm41ErrorBound(k.rates, {k.upper_bound, 0.0, x.e_tilde}, tau);
}
double Rem42WorstCase(const OnlineConstants& k, const ErrorNorms& x, double tau) {
  // Remark 4.2's second inequality, the one its maximum dwell solves: ‖ê(t_u)‖ + ‖ẽ(t_u)‖ + d̄ τ.
  return x.e_hat + x.e_tilde + k.d_bar * tau;
}
double Rem42ResetWorstCase(const OnlineConstants& k, const ErrorNorms& x, double tau) { return x.e_tilde + k.d_bar * tau; }

double Thm51WorstCase(const OnlineConstants&, const ErrorNorms& x, double tau) {
  return RelayWorstCase(RelayRatesOf(x), x.e_tilde, tau);  // (5-17)
}

double ExplorerWorstCase(const OnlineConstants& k, const ErrorNorms& x, double tau) {
  if (!(x.e_tilde >= 0.0) || !(tau >= 0.0)) return kUnbounded;  // never throws: nothing is bounded then
  return AffineGrowthBound(k.rates.lambda_u, k.rates.delta, x.e_tilde, tau);  // (5-19); Remark 5.1 at λ_e^u = 0
}

constexpr BoundedQuantity kV = BoundedQuantity::kLyapunovValue;
constexpr BoundedQuantity kE = BoundedQuantity::kTrackingError;
constexpr BoundedQuantity kV2 = BoundedQuantity::kDesignLyapunovValue;

constexpr std::array<OnlineForm, 11> kForms{{
    {DwellCondition::kThm31, kV, ThresholdQuantity::kLyapunovValue, "V_sigma", "V_M", "V_T", "", false, "chapter3",
     Chapter3Rates, Chapter3MinDwell, Thm31MaxDwell, Thm31WorstCase},
    {DwellCondition::kRem31, kV, ThresholdQuantity::kLyapunovValue, "V_sigma", "V_M", "V_T", "", false, "chapter3",
     Chapter3Rates, Chapter3MinDwell, Rem31MaxDwell, Rem31WorstCase},
    {DwellCondition::kThm41, kE, ThresholdQuantity::kEstimatedTrackingError, "|e|", "e_M", "ehat_T", "", false,
     "chapter4-observer", Chapter4Rates, Chapter4MinDwell, Thm41MaxDwell, Thm41WorstCase},
    {DwellCondition::kRem41, kE, ThresholdQuantity::kEstimatedTrackingError, "|e|", "e_M", "ehat_T", "", false,
     "chapter4-observer", Chapter4Rates, Chapter4MinDwell, Rem41MaxDwell, Thm41WorstCase},
    {DwellCondition::kRem42, kE, ThresholdQuantity::kEstimatedTrackingError, "|e|", "e_M", "ehat_T", "", false,
     "chapter4-observer", Chapter4Rates, Chapter4MinDwell, Rem42MaxDwell, Rem42WorstCase},
    {DwellCondition::kThm41Reset, kE, ThresholdQuantity::kNone, "|e|", "e_M", "", "", true, "chapter4-reset",
     Chapter4Rates, NoMinDwell, Thm41ResetMaxDwell, Thm41ResetWorstCase},
    {DwellCondition::kRem42Reset, kE, ThresholdQuantity::kNone, "|e|", "e_M", "", "", true, "chapter4-reset",
     Chapter4Rates, NoMinDwell, Rem42ResetMaxDwell, Rem42ResetWorstCase},
    {DwellCondition::kThm21, kV2, ThresholdQuantity::kDesignLyapunovValue, "V_sigma", "V_M", "V_T", "", false, "chapter2",
     Chapter2Rates, Chapter2MinDwell, Thm21MaxDwell, Thm21WorstCase},
    {DwellCondition::kThm51, BoundedQuantity::kEstimationError, ThresholdQuantity::kNone, "|e_tilde_r|", "e_M", "",
     "etilde_r_I", true, "chapter5-relay", NoFixedRates, NoMinDwell, Thm51MaxDwell, Thm51WorstCase},
    {DwellCondition::kThm52, BoundedQuantity::kEstimationError, ThresholdQuantity::kNone, "|e_tilde_e|", "e_M", "",
     "etilde_r_I", true, "chapter5-explorer", ExplorerRates, NoMinDwell, ExplorerMaxDwell, ExplorerWorstCase},
    {DwellCondition::kRem51, BoundedQuantity::kEstimationError, ThresholdQuantity::kNone, "|e_tilde_e|", "e_M", "",
     "etilde_r_I", true, "chapter5-explorer", ExplorerRatesWithoutDrift, NoMinDwell, ExplorerMaxDwell, ExplorerWorstCase},
}};

constexpr bool FormsInIdOrder() {
  for (std::size_t i = 0; i < kForms.size(); ++i) {
    if (static_cast<std::size_t>(kForms[i].id) != i) return false;
  }
  return true;
}
static_assert(FormsInIdOrder(), "kForms[i] must be the form of DwellCondition i");

}  // namespace

const OnlineForm& OnlineFormOf(DwellCondition id) { return kForms[static_cast<std::size_t>(id)]; }

}  // namespace dwell::theory
