#include "dwell/theory/dwell_time.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "dwell/math/roots.hpp"
#include "dwell/math/validate.hpp"

namespace dwell::theory {
namespace {

using detail::RequireAtMost;
using detail::RequireFinite;
using detail::RequireLess;
using detail::RequireNonNegative;
using detail::RequirePositive;

constexpr std::string_view kGeneralDecay = "minimum dwell (exponential decay)";
constexpr std::string_view kGeneralGrowth = "maximum dwell (affine growth)";

double MinDwellUnchecked(double rate, double threshold, double start_value) {
  if (start_value <= threshold) return 0.0;  // already below the threshold: no dwell needed
  return std::log(start_value / threshold) / rate;
}

double MaxDwellUnchecked(double rate, double drift, double bound, double start_value) {
  const double rise = bound - start_value;
  const double denominator = rate * start_value + drift;  // rate (V0 + drift/rate)
  if (rise == 0.0) return 0.0;
  if (denominator == 0.0) return kUnbounded;  // V0 = 0 and no drift: nothing grows
  const double x = rate * rise / denominator;
  // (1/rate) ln(1 + rate (bound - V0)/(rate V0 + drift)); log1p keeps it exact as rate -> 0.
  return rate == 0.0 ? rise / drift : std::log1p(x) / rate;
}

void CheckExitState(std::string_view where, const Thm41ExitState& exit) {
  RequirePositive(where, "e_M", exit.e_M);
  RequireNonNegative(where, "ehat_exit", exit.ehat_norm_at_exit);
  RequireNonNegative(where, "etilde_exit", exit.etilde_norm_at_exit);
  RequireAtMost(where, "ehat_exit + etilde_exit", exit.ehat_norm_at_exit + exit.etilde_norm_at_exit,
                "e_M", exit.e_M);
}

void CheckRates41(std::string_view where, double lambda_u, double delta) {
  RequirePositive(where, "lambda_u", lambda_u);
  RequireNonNegative(where, "delta", delta);
}

/// With V_ẽ = ½‖ẽ‖², (4-9) gives ‖ẽ(τ)‖² <= (‖ẽ(t_u)‖² + κ) e^{2 λ_u τ} - κ, κ = δ/λ_u (FIDELITY.md, (4-15)).
double Kappa41(double lambda_u, double delta) { return delta / lambda_u; }

/// τ at which ‖ẽ‖² reaches `squared_budget`, from (4-15): (1/(2λ_u)) ln((budget + κ)/(‖ẽ‖² + κ)).
double TimeForEtildeToReach(double lambda_u, double delta, double etilde_norm, double squared_budget) {
  return MaxDwellUnchecked(2.0 * lambda_u, 2.0 * lambda_u * Kappa41(lambda_u, delta), squared_budget,
                           etilde_norm * etilde_norm);
}

/// ‖ê(t_u)‖ e^{-λ_s τ} + sqrt(‖ẽ(t_u)‖² e^{2λ_u τ} + κ (e^{2λ_u τ} − 1)): (4-14) plus (4-15) with
/// V_ẽ = ½‖ẽ‖²; expm1 keeps the κ term exact when κ ≫ e_M².
double ErrorBound41(const Thm41Rates& rates, const Thm41ExitState& exit, double tau) {
  const double growth = 2.0 * rates.lambda_u * tau;
  const double etilde_sq = exit.etilde_norm_at_exit * exit.etilde_norm_at_exit;
  const double etilde_bound_sq = etilde_sq * std::exp(growth) + Kappa41(rates.lambda_u, rates.delta) * std::expm1(growth);
  return exit.ehat_norm_at_exit * std::exp(-rates.lambda_s * tau) + std::sqrt(etilde_bound_sq);
}

}  // namespace

double MinDwellExponentialDecay(double rate, double threshold, double start_value) {
  RequirePositive(kGeneralDecay, "rate", rate);
  RequirePositive(kGeneralDecay, "threshold", threshold);
  RequireNonNegative(kGeneralDecay, "start_value", start_value);
  return MinDwellUnchecked(rate, threshold, start_value);
}

double MaxDwellAffineGrowth(double rate, double drift, double bound, double start_value) {
  RequireNonNegative(kGeneralGrowth, "rate", rate);
  RequireNonNegative(kGeneralGrowth, "drift", drift);
  RequirePositive(kGeneralGrowth, "bound", bound);
  RequireNonNegative(kGeneralGrowth, "start_value", start_value);
  RequireAtMost(kGeneralGrowth, "start_value", start_value, "bound", bound);
  return MaxDwellUnchecked(rate, drift, bound, start_value);
}

double AffineGrowthBound(double rate, double drift, double start_value, double elapsed_s) {
  constexpr std::string_view where = "affine growth bound (2-40)";
  RequireNonNegative(where, "rate", rate);
  RequireNonNegative(where, "drift", drift);
  RequireNonNegative(where, "start_value", start_value);
  RequireNonNegative(where, "elapsed_s", elapsed_s);
  // (V0 + drift/rate) e^{rate t} - drift/rate = V0 e^{rate t} + drift (e^{rate t} - 1)/rate.
  const double growth = rate == 0.0 ? elapsed_s : std::expm1(rate * elapsed_s) / rate;
  return start_value * std::exp(rate * elapsed_s) + drift * growth;
}

// ---- Chapter 2 --------------------------------------------------------------

Thm21Rates Thm21RatesFromGains(double k1, double k2, double k3, double c, double d_bar) {
  constexpr std::string_view where = "Theorem 2.1 rates (2-38), (2-39)";
  RequirePositive(where, "k1", k1);
  RequirePositive(where, "k2", k2);
  RequirePositive(where, "k3", k3);
  RequireNonNegative(where, "c", c);
  RequireNonNegative(where, "d_bar", d_bar);
  const Thm21Rates rates{2.0 * std::min({k1, k2, k3}),  // (2-39)
                         2.0 * c + 1.0,                 // (2-38)
                         0.5 * d_bar * d_bar};          // (2-38)
  if (!std::isfinite(rates.lambda_s)) {
    // Finite gains, an infinite rate (k1 = k2 = k3 = 1e308): named by the gain that sets the min.
    const double least = std::min({k1, k2, k3});
    const char* name = least == k1 ? "k1" : least == k2 ? "k2" : "k3";
    detail::Fail(where, name, least,
                 fmt::format("k1, k2, k3 <= {:.6g}, so that lambda_s = 2 min(k1, k2, k3) (2-39) is finite "
                             "(k1 = {}, k2 = {}, k3 = {} give lambda_s = inf)",
                             std::numeric_limits<double>::max() / 2.0, k1, k2, k3));
  }
  return rates;
}

double Thm21MinVisibilityDwell(double lambda_s, double V_T, double V_at_entry) {
  constexpr std::string_view where = "Theorem 2.1 (2-35)";
  RequirePositive(where, "lambda_s", lambda_s);
  RequirePositive(where, "V_T", V_T);
  RequireNonNegative(where, "V_entry", V_at_entry);
  return MinDwellUnchecked(lambda_s, V_T, V_at_entry);  // (2-35)
}

double Thm21MaxLossOfVisibilityDwell(double lambda_u, double epsilon, double V_M, double V_at_exit) {
  constexpr std::string_view where = "Theorem 2.1 (2-36)";
  RequirePositive(where, "lambda_u", lambda_u);
  RequireNonNegative(where, "epsilon", epsilon);
  RequirePositive(where, "V_M", V_M);
  RequireNonNegative(where, "V_exit", V_at_exit);
  RequireAtMost(where, "V_exit", V_at_exit, "V_M", V_M);
  return MaxDwellUnchecked(lambda_u, epsilon, V_M, V_at_exit);  // (2-36)
}

double Thm21WorstCaseBound(double lambda_u, double epsilon, double V_at_exit, double elapsed_s) {
  constexpr std::string_view where = "Theorem 2.1 (2-40)";
  RequirePositive(where, "lambda_u", lambda_u);
  RequireNonNegative(where, "epsilon", epsilon);
  RequireNonNegative(where, "V_exit", V_at_exit);
  RequireNonNegative(where, "elapsed_s", elapsed_s);
  // (2-40): (V(t_u) + ε/λ_u) e^{λ_u τ} − ε/λ_u = V(t_u) e^{λ_u τ} + ε (e^{λ_u τ} − 1)/λ_u.
  return AffineGrowthBound(lambda_u, epsilon, V_at_exit, elapsed_s);
}

// ---- Chapter 3 --------------------------------------------------------------

Thm31Rates Thm31RatesFromGains(double k1, double k2, double c, double d_bar) {
  constexpr std::string_view where = "Theorem 3.1 rates (3-19), (3-20)";
  RequirePositive(where, "k1", k1);
  RequireNonNegative(where, "c", c);
  RequireFinite(where, "k2", k2);
  if (!(k2 > c)) detail::Fail(where, "k2", k2, fmt::format("> c = {}", c));
  RequireNonNegative(where, "d_bar", d_bar);
  const Thm31Rates rates{2.0 * std::min(k1, k2 - c),  // (3-20)
                         2.0 * c + 1.0,               // (3-19)
                         0.5 * d_bar * d_bar};        // (3-19)
  if (!std::isfinite(rates.lambda_s)) {
    // Finite gains, an infinite rate (k1 = k2 = 1e308): named by the gain that sets the min.
    const bool k1_sets = k1 <= k2 - c;
    detail::Fail(where, k1_sets ? "k1" : "k2", k1_sets ? k1 : k2,
                 fmt::format("k1 and k2 - c <= {:.6g}, so that lambda_s = 2 min(k1, k2 - c) (3-20) is finite "
                             "(k1 = {}, k2 = {}, c = {} give lambda_s = inf)",
                             std::numeric_limits<double>::max() / 2.0, k1, k2, c));
  }
  return rates;
}

double Thm31MinFeedbackDwell(double lambda_s, double V_T, double V_at_entry) {
  constexpr std::string_view where = "Theorem 3.1 (3-16)";
  RequirePositive(where, "lambda_s", lambda_s);
  RequirePositive(where, "V_T", V_T);
  RequireNonNegative(where, "V_entry", V_at_entry);
  return MinDwellUnchecked(lambda_s, V_T, V_at_entry);  // (3-16)
}

double Thm31MaxLossOfFeedbackDwell(double lambda_u, double d_bar, double V_M, double V_at_exit) {
  constexpr std::string_view where = "Theorem 3.1 (3-17)";
  RequirePositive(where, "lambda_u", lambda_u);
  RequireNonNegative(where, "d_bar", d_bar);
  RequirePositive(where, "V_M", V_M);
  RequireNonNegative(where, "V_exit", V_at_exit);
  RequireAtMost(where, "V_exit", V_at_exit, "V_M", V_M);
  return MaxDwellUnchecked(lambda_u, 0.5 * d_bar * d_bar, V_M, V_at_exit);  // (3-17)
}

double Rem31MaxLossOfFeedbackDwell(double d_bar, double V_M, double V_at_exit, double e2_norm_at_exit) {
  constexpr std::string_view where = "Remark 3.1";
  RequireNonNegative(where, "d_bar", d_bar);
  RequirePositive(where, "V_M", V_M);
  RequireNonNegative(where, "V_exit", V_at_exit);
  RequireAtMost(where, "V_exit", V_at_exit, "V_M", V_M);
  RequireNonNegative(where, "e2_exit", e2_norm_at_exit);
  if (d_bar == 0.0) return V_at_exit == V_M ? 0.0 : kUnbounded;
  // Positive root of ½ d̄² τ² + d̄ ‖e2‖ τ + V - V_M = 0 (Remark 3.1), written as
  // 2 (V_M - V)/(d̄ (sqrt(‖e2‖² + 2(V_M - V)) + ‖e2‖)) to avoid cancellation.
  const double headroom = 2.0 * (V_M - V_at_exit);
  if (headroom == 0.0) return 0.0;
  return headroom / (d_bar * (std::sqrt(e2_norm_at_exit * e2_norm_at_exit + headroom) + e2_norm_at_exit));
}

// ---- Chapter 4 --------------------------------------------------------------

Thm41Rates Sec45RatesFromGains(double k, double k_etilde, double c, double d_bar) {
  constexpr std::string_view where = "Section 4.5 rates";
  RequirePositive(where, "k", k);
  RequireNonNegative(where, "c", c);
  RequireFinite(where, "k_etilde", k_etilde);
  if (!(k_etilde > c)) detail::Fail(where, "k_etilde", k_etilde, fmt::format("> c = {}", c));
  RequireNonNegative(where, "d_bar", d_bar);
  return {k, k_etilde - c, c + 0.5, 0.5 * d_bar * d_bar};  // §4.5, after (4-19)
}

double Thm41MinFeedbackDwell(double lambda_s, double lambda_etilde, double ehat_T, double e_norm_at_entry,
                             double etilde_norm_at_entry) {
  constexpr std::string_view where = "Theorem 4.1 (4-10)";
  RequirePositive(where, "lambda_s", lambda_s);
  RequirePositive(where, "lambda_etilde", lambda_etilde);
  RequirePositive(where, "ehat_T", ehat_T);
  RequireNonNegative(where, "e_entry", e_norm_at_entry);
  RequireNonNegative(where, "etilde_entry", etilde_norm_at_entry);
  return MinDwellUnchecked(std::min(lambda_s, lambda_etilde), ehat_T,
                           e_norm_at_entry + etilde_norm_at_entry);  // (4-10)
}

double Thm41ErrorBound(const Thm41Rates& rates, const Thm41ExitState& exit, double elapsed_s) {
  constexpr std::string_view where = "Theorem 4.1 error bound (4-14)-(4-15)";
  RequireNonNegative(where, "lambda_s", rates.lambda_s);
  CheckRates41(where, rates.lambda_u, rates.delta);
  RequireNonNegative(where, "ehat_exit", exit.ehat_norm_at_exit);
  RequireNonNegative(where, "etilde_exit", exit.etilde_norm_at_exit);
  RequireNonNegative(where, "elapsed_s", elapsed_s);
  return ErrorBound41(rates, exit, elapsed_s);
}

double Rem41MaxLossOfFeedbackDwell(double lambda_u, double delta, const Thm41ExitState& exit) {
  constexpr std::string_view where = "Remark 4.1";
  CheckRates41(where, lambda_u, delta);
  CheckExitState(where, exit);
  const double headroom = exit.e_M - exit.ehat_norm_at_exit;
  return TimeForEtildeToReach(lambda_u, delta, exit.etilde_norm_at_exit, headroom * headroom);  // Remark 4.1
}

double Thm41ResetMapMaxLossOfFeedbackDwell(double lambda_u, double delta, double e_M, double etilde_norm_at_exit) {
  constexpr std::string_view where = "Theorem 4.1, reset-map form (4.3)";
  CheckRates41(where, lambda_u, delta);
  CheckExitState(where, {e_M, 0.0, etilde_norm_at_exit});
  return TimeForEtildeToReach(lambda_u, delta, etilde_norm_at_exit, e_M * e_M);  // §4.3, reset maps
}

double Thm41MaxLossOfFeedbackDwell(const Thm41Rates& rates, const Thm41ExitState& exit) {
  constexpr std::string_view where = "Theorem 4.1 (4-11)";
  RequirePositive(where, "lambda_s", rates.lambda_s);
  CheckRates41(where, rates.lambda_u, rates.delta);
  CheckExitState(where, exit);
  const double a = exit.ehat_norm_at_exit;
  const double b = exit.etilde_norm_at_exit;
  // The proof's inequality in τ = ln X: the bound ‖ê‖ + ‖ẽ‖ of (4-14)-(4-15)
  // stays <= e_M. Its first crossing is the first fixed point of
  // φ(τ) = time for the ẽ-bound to reach (e_M − a e^{-λ_s τ})², an increasing
  // map (the headroom left by ê only grows): from τ₀ = 0 the iterates increase
  // and never pass the first crossing. φ(0) is Remark 4.1's closed form; the
  // reset-map form (a = 0) is an upper bound. docs/FIDELITY.md gives the proof.
  const auto headroom_sq = [&](double tau) {
    const double slack = exit.e_M - a * std::exp(-rates.lambda_s * tau);
    return slack * slack;
  };
  const auto phi = [&](double tau) { return TimeForEtildeToReach(rates.lambda_u, rates.delta, b, headroom_sq(tau)); };
  double lower = phi(0.0);
  const double upper = TimeForEtildeToReach(rates.lambda_u, rates.delta, b, exit.e_M * exit.e_M);
  if (a == 0.0 || !(lower < upper)) return upper;  // the closed forms coincide
  // Past τ_c, where a e^{-λ_s τ} <= e_M/2, the squared inequality is concave in τ
  // and has one root: TOMS 748 finds it. Before τ_c (only when a > e_M/2,
  // outside the theorem's e_M >= 2 ê_T) iterate φ until the region is reached
  // or the iterates stop moving; a converged iterate is the first crossing to
  // rounding, from below (a conservative dwell).
  const double concave_from = a > 0.5 * exit.e_M ? std::log(2.0 * a / exit.e_M) / rates.lambda_s : 0.0;
  for (int i = 0; i < 400 && lower < concave_from; ++i) {
    const double next = phi(lower);
    if (!(next > lower)) return lower;
    lower = next;
  }
  if (lower < concave_from) return lower;
  const auto slack = [&](double tau) { return exit.e_M - ErrorBound41(rates, exit, tau); };
  if (!(slack(lower) > 0.0)) return lower;  // at the crossing to rounding
  if (!(slack(upper) < 0.0)) return upper;  // ê has decayed below one ulp of e_M by then
  return math::FindRootBracketed(slack, lower, upper).lower;  // (4-11): Δt_u <= ln X_min = τ_min
}

double Rem42MaxLossOfFeedbackDwell(double d_bar, const Thm41ExitState& exit) {
  constexpr std::string_view where = "Remark 4.2";
  RequireNonNegative(where, "d_bar", d_bar);
  CheckExitState(where, exit);
  const double headroom = exit.e_M - exit.ehat_norm_at_exit - exit.etilde_norm_at_exit;
  if (d_bar == 0.0) return headroom == 0.0 ? 0.0 : kUnbounded;
  return headroom / d_bar;  // Remark 4.2
}

// ---- Chapter 5 --------------------------------------------------------------

double Thm51RelayMaxLossOfFeedbackDwell(double lambda_r_u, double delta_r_u, double V_bound) {
  constexpr std::string_view where = "Theorem 5.1 (5-15)";
  RequireNonNegative(where, "lambda_r_u", lambda_r_u);
  RequireNonNegative(where, "delta_r_u", delta_r_u);
  RequirePositive(where, "V_bound", V_bound);
  return MaxDwellUnchecked(lambda_r_u, delta_r_u, V_bound, 0.0);  // (5-15): reset gives V_r̃(t_u) = 0
}

double Thm52ExplorerMaxTimeBetweenUpdates(double lambda_e_u, double delta_e_u, double V_eM, double V_rI) {
  constexpr std::string_view where = "Theorem 5.2 (5-18)";
  RequireNonNegative(where, "lambda_e_u", lambda_e_u);
  RequireNonNegative(where, "delta_e_u", delta_e_u);
  RequirePositive(where, "V_eM", V_eM);
  RequireNonNegative(where, "V_rI", V_rI);
  RequireAtMost(where, "V_rI", V_rI, "V_eM", V_eM);
  return MaxDwellUnchecked(lambda_e_u, delta_e_u, V_eM, V_rI);  // (5-18)
}

double Rem51ExplorerMaxTimeBetweenUpdates(double delta_e_u, double V_eM, double V_rI) {
  constexpr std::string_view where = "Remark 5.1";
  RequireNonNegative(where, "delta_e_u", delta_e_u);
  RequirePositive(where, "V_eM", V_eM);
  RequireNonNegative(where, "V_rI", V_rI);
  RequireAtMost(where, "V_rI", V_rI, "V_eM", V_eM);
  return MaxDwellUnchecked(0.0, delta_e_u, V_eM, V_rI);  // Remark 5.1: (V_eM - V_rI)/δ_e^u
}

double Thm53LimitOfEstimatedTrackingValue(double lambda_e_a, double dt_e_u, double V_eM, double V_rI) {
  constexpr std::string_view where = "Theorem 5.3";
  RequirePositive(where, "lambda_e_a", lambda_e_a);
  RequirePositive(where, "dt_e_u", dt_e_u);
  RequirePositive(where, "V_eM", V_eM);
  RequireNonNegative(where, "V_rI", V_rI);
  RequireAtMost(where, "V_rI", V_rI, "V_eM", V_eM);
  // Fixed point of V <- V e^{-λΔt} + V_eM - V_rI: (V_eM - V_rI)/(1 - e^{-λΔt}); -expm1 keeps small λΔt exact.
  return (V_eM - V_rI) / -std::expm1(-lambda_e_a * dt_e_u);
}

double Thm54MinExplorerGain(double dt_e_u, double V_hat_bound, double V_rI, double V_eM) {
  constexpr std::string_view where = "Theorem 5.4 (5-22)";
  RequirePositive(where, "dt_e_u", dt_e_u);
  RequirePositive(where, "V_eM", V_eM);
  RequireNonNegative(where, "V_rI", V_rI);
  RequireAtMost(where, "V_rI", V_rI, "V_eM", V_eM);
  RequireFinite(where, "V_hat_bound", V_hat_bound);
  if (!(V_hat_bound > V_eM - V_rI)) {
    detail::Fail(where, "V_hat_bound", V_hat_bound, fmt::format("> V_eM - V_rI = {}", V_eM - V_rI));
  }
  // (5-22): λ_e^a >= -(1/Δt) ln((W + V_rI - V_eM)/W) = -(1/Δt) ln(1 - (V_eM - V_rI)/W).
  return -std::log1p(-(V_eM - V_rI) / V_hat_bound) / dt_e_u;
}

std::string CheckThm54GainRule(double lambda_e_a, double dt_e_u, double V_hat_bound, double V_rI, double V_eM) {
  constexpr std::string_view where = "Theorem 5.4 (5-22)";
  RequireFinite(where, "lambda_e_a", lambda_e_a);
  const double least = Thm54MinExplorerGain(dt_e_u, V_hat_bound, V_rI, V_eM);
  if (lambda_e_a >= least) return {};
  return fmt::format("{}: lambda_e_a = {} is too small; expected >= {} = -(1/{}) ln(({} + {} - {})/{})", where,
                     lambda_e_a, least, dt_e_u, V_hat_bound, V_rI, V_eM, V_hat_bound);
}

double Thm54LeastTrackingBound(double lambda_e_a, double dt_e_u, double etilde_eM, double etilde_rI) {
  // (5-22) with V = ||.||: e_e,M - e_tilde_e,M >= Theorem 5.3's limit.
  return etilde_eM + Thm53LimitOfEstimatedTrackingValue(lambda_e_a, dt_e_u, etilde_eM, etilde_rI);
}

}  // namespace dwell::theory
