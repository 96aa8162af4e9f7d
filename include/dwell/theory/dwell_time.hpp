#pragma once
/// Dwell-time conditions of the dissertation, as pure functions.
///
/// Every stabilising condition in chapters 2-5 says how long an agent must stay
/// where it has state feedback (a minimum dwell, from an exponentially decaying
/// Lyapunov-like bound) and how long it may stay without (a maximum dwell, from
/// a bound that grows). This header holds one function per theorem or remark,
/// named after it and citing its equation, plus the two general shapes most of
/// them share. Nothing here simulates: these are the formulas a supervisor
/// evaluates online at each entry and exit, and a designer evaluates offline.
///
/// Conventions (docs/FIDELITY.md gives the reading of the text behind each):
/// - times are in seconds, rates in 1/s, Lyapunov values in the units of V;
/// - quadratic Lyapunov functions are V = ½‖·‖² unless a function says otherwise;
/// - invalid inputs throw std::invalid_argument with a one-line message naming
///   the condition, the parameter, its value and the rule it breaks;
/// - a maximum dwell may be +infinity (no growth: nothing limits the excursion).

#include <limits>
#include <string>

namespace dwell::theory {

inline constexpr double kUnbounded = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------
// General shapes
// ---------------------------------------------------------------------------

/// Least t with V0 e^{-rate t} <= threshold: -(1/rate) ln(min(threshold/V0, 1)).
/// The shape of (2-35), (3-16) and (4-10). rate > 0, threshold > 0, V0 >= 0.
double MinDwellExponentialDecay(double rate, double threshold, double start_value);

/// Largest t with (V0 + drift/rate) e^{rate t} - drift/rate <= bound, i.e. the
/// time a bound obeying V' <= rate V + drift needs to climb from V0 to `bound`:
/// (1/rate) ln((bound + drift/rate)/(V0 + drift/rate)). The shape of (2-36),
/// (3-17), (5-15) and (5-18); at rate = 0 it is the L'Hôpital limit
/// (bound - V0)/drift of Remark 5.1, and it is continuous in rate down to 0.
/// rate >= 0, drift >= 0, 0 <= V0 <= bound. +infinity when nothing grows.
double MaxDwellAffineGrowth(double rate, double drift, double bound, double start_value);

/// The bound itself: (V0 + drift/rate) e^{rate t} - drift/rate, with its rate -> 0
/// limit V0 + drift t. (2-40), (3-22), (5-17), (5-19). Used to propagate the
/// worst case while feedback is denied.
double AffineGrowthBound(double rate, double drift, double start_value, double elapsed_s);

// ---------------------------------------------------------------------------
// Chapter 2: unicycle with a landmark in the camera's field of view
// ---------------------------------------------------------------------------

/// Rates of Theorem 2.1 from the gains: λ_s = 2 min(k1, k2, k3) (2-39),
/// λ_u = 2c + 1 (2-38), ε = ½ d̄² (2-38).
///
/// The text does not define c. Reading (docs/FIDELITY.md): with the predictor
/// (2-8) and proj the identity, V̇2 = e2ᵀ(S(q)v − S(q̂)v + d) and
/// ‖S(q)v − S(q̂)v‖ = |v1| ‖(cos θ − cos θ̂, sin θ − sin θ̂)‖ <= |v1| |θ − θ̂|
/// <= |v1| ‖e2‖, so with e2ᵀd <= ½‖e2‖² + ½d̄², V̇2 <= (2c + 1) V2 + ½ d̄² holds
/// for c = sup |v1| over the loss: c = v_max under a speed limit (a constant
/// only then). d̄ is the Euclidean bound ‖d(t)‖ <= d̄ of (2-5); it also makes
/// the sgn term of (2-28) dominate d per component, so V̇2 <= −2k3 V2 in view.
struct Thm21Rates {
  double lambda_s;
  double lambda_u;
  double epsilon;
};
/// k1, k2 > 0 of (2-20)-(2-24), k3 > 0 of (2-28), c >= 0, d̄ >= 0.
Thm21Rates Thm21RatesFromGains(double k1, double k2, double k3, double c, double d_bar);

/// Minimum visibility dwell; Theorem 2.1, (2-35):
/// −(1/λ_s) ln(min(V_T/V_σ(t_a), 1)); 0 when V_σ(t_a) <= V_T.
double Thm21MinVisibilityDwell(double lambda_s, double V_T, double V_at_entry);

/// Maximum loss-of-visibility dwell; Theorem 2.1, (2-36):
/// (1/λ_u) ln((V_M + ε/λ_u)/(V_σ(t_u) + ε/λ_u)); 0 when V_σ(t_u) = V_M.
double Thm21MaxLossOfVisibilityDwell(double lambda_u, double epsilon, double V_M, double V_at_exit);

/// Worst-case V_σ while the landmark is lost, `elapsed_s` = t − t_u after a
/// loss at V_σ(t_u); Theorem 2.1, (2-40), second line:
/// (V_σ(t_u) + ε/λ_u) e^{λ_u (t − t_u)} − ε/λ_u, the solution of V̇ = λ_u V + ε
/// of (2-39). The text writes it V_σ(t_u) e^{λ_u τ} − (ε/λ_u)(1 − e^{λ_u τ}),
/// the same expression (its second term is >= 0: the sign is right). It
/// reaches V_M exactly at the maximum dwell (2-36).
double Thm21WorstCaseBound(double lambda_u, double epsilon, double V_at_exit, double elapsed_s);

// ---------------------------------------------------------------------------
// Chapter 3: holonomic agent, observer in F, predictor outside
// ---------------------------------------------------------------------------

/// Rates of Theorem 3.1: λ_s = 2 min(k1, k2 - c) (3-20), λ_u = 2c + 1 (3-19),
/// and the growth constant ½ d̄² of (3-19). k1, k2 are the minimum eigenvalues
/// of the gain matrices; c is the Lipschitz constant of f; k2 > c.
struct Thm31Rates {
  double lambda_s;
  double lambda_u;
  double drift;  ///< ½ d̄², the constant term of (3-19)
};
Thm31Rates Thm31RatesFromGains(double k1, double k2, double c, double d_bar);

/// Minimum feedback-availability dwell; Theorem 3.1, (3-16).
double Thm31MinFeedbackDwell(double lambda_s, double V_T, double V_at_entry);

/// Maximum loss-of-feedback dwell; Theorem 3.1, (3-17).
double Thm31MaxLossOfFeedbackDwell(double lambda_u, double d_bar, double V_M, double V_at_exit);

/// Maximum loss-of-feedback dwell for a single integrator (f = 0), where the
/// estimation error grows linearly; Remark 3.1:
/// (sqrt(‖e2‖² - 2(V - V_M)) - ‖e2‖)/d̄, with V = V_σ(z(t_u)), ‖e2‖ = ‖e2(t_u)‖.
double Rem31MaxLossOfFeedbackDwell(double d_bar, double V_M, double V_at_exit, double e2_norm_at_exit);

// ---------------------------------------------------------------------------
// Chapter 4: the generalised framework (three error systems e, ê, ẽ)
// ---------------------------------------------------------------------------

/// The constants of Assumption 4.1, (4-7)-(4-9), with V_ẽ = ½‖ẽ‖².
struct Thm41Rates {
  double lambda_s;       ///< decay of ‖e‖ in F and of ‖ê‖ outside, (4-7), (4-8)
  double lambda_etilde;  ///< decay of ‖ẽ‖ in F, (4-9)
  double lambda_u;       ///< growth of V_ẽ outside F, (4-9)
  double delta;          ///< constant term of (4-9)
};
/// Rates of the §4.5 design example, (4-17)-(4-19): λ_s = k, λ_ẽ = k_ẽ - c,
/// λ_u = c + ½, δ = ½ d̄² (minimum eigenvalues k, k_ẽ; Lipschitz constant c).
Thm41Rates Sec45RatesFromGains(double k, double k_etilde, double c, double d_bar);

/// Minimum feedback-availability dwell; Theorem 4.1, (4-10).
double Thm41MinFeedbackDwell(double lambda_s, double lambda_etilde, double ehat_T, double e_norm_at_entry,
                             double etilde_norm_at_entry);

/// State at the exit t_u from which Theorem 4.1's maximum dwell is computed.
struct Thm41ExitState {
  double e_M;                  ///< desired bound on ‖e‖
  double ehat_norm_at_exit;    ///< ‖ê(t_u)‖
  double etilde_norm_at_exit;  ///< ‖ẽ(t_u)‖
};

/// Worst-case ‖e(t_u + τ)‖ while feedback is denied: ‖ê(t_u)‖ e^{-λ_s τ} plus
/// the bound (4-15) on ‖ẽ‖ (with V_ẽ = ½‖ẽ‖², see FIDELITY.md); (4-14)-(4-15).
double Thm41ErrorBound(const Thm41Rates& rates, const Thm41ExitState& exit, double elapsed_s);

/// Maximum loss-of-feedback dwell; Theorem 4.1, (4-11): ln(X_min) with X_min the
/// least root >= 1 of the inequality in the proof, i.e. the first τ at which
/// Thm41ErrorBound reaches e_M. Solved in τ = ln X by TOMS 748 on the bracket
/// [Remark 4.1, reset-map form], which provably contains the first root.
double Thm41MaxLossOfFeedbackDwell(const Thm41Rates& rates, const Thm41ExitState& exit);

/// Conservative closed form of (4-11) that bounds ‖ê‖ by ‖ê(t_u)‖; Remark 4.1.
double Rem41MaxLossOfFeedbackDwell(double lambda_u, double delta, const Thm41ExitState& exit);

/// Single-integrator maximum dwell, linear growth of ‖ẽ‖; Remark 4.2:
/// (e_M - ‖ê(t_u)‖ - ‖ẽ(t_u)‖)/d̄.
double Rem42MaxLossOfFeedbackDwell(double d_bar, const Thm41ExitState& exit);

/// Maximum dwell with reset maps x̂ <- x on entry (ê(t_u) = 0); Theorem 4.1,
/// reset-map form at the end of "Utilizing Reset Maps" (§4.3). The minimum
/// dwell with reset maps is 0.
double Thm41ResetMapMaxLossOfFeedbackDwell(double lambda_u, double delta, double e_M,
                                           double etilde_norm_at_exit);

// ---------------------------------------------------------------------------
// Chapter 5: relay agent and explorers
// ---------------------------------------------------------------------------

/// Relay agent's maximum loss-of-feedback dwell after a reset (V_r̃ = 0 at t_u);
/// Theorem 5.1, (5-15). V_bound is V_r̃,T (or V_r̃,I, V_r̃,M for the two legs).
double Thm51RelayMaxLossOfFeedbackDwell(double lambda_r_u, double delta_r_u, double V_bound);

/// Explorer's maximum time between state updates; Theorem 5.2, (5-18).
double Thm52ExplorerMaxTimeBetweenUpdates(double lambda_e_u, double delta_e_u, double V_eM, double V_rI);

/// (5-18) without drift (λ_e^u = 0), the L'Hôpital limit; Remark 5.1:
/// (V_ẽ,M - V_r̃,I)/δ_e^u.
double Rem51ExplorerMaxTimeBetweenUpdates(double delta_e_u, double V_eM, double V_rI);

/// The value V_ê(ê_e(t_e,j^a)) approaches over the explorer's update cycles;
/// Theorem 5.3's proof, with the sign corrected:
///   (V_ẽ,M − V_r̃,I)/(1 − e^{−λ_e^a Δt_e^u}),
/// the fixed point of V ← V e^{−λ_e^a Δt} + V_ẽ,M − V_r̃,I (the change of (5-21)
/// over a cycle). The text prints (V_r̃,I − V_ẽ,M)/(1 − e^{−λΔt}), which is
/// negative (V_r̃,I < V_ẽ,M), see FIDELITY.md. λ_e^a > 0, Δt_e^u > 0,
/// 0 <= V_r̃,I <= V_ẽ,M.
double Thm53LimitOfEstimatedTrackingValue(double lambda_e_a, double dt_e_u, double V_eM, double V_rI);

/// Least explorer convergence rate λ_e^a for which ‖e_e‖ is ultimately bounded
/// by e_e,M; Theorem 5.4, (5-22). V_hat_bound = V_ê(e_e,M - ẽ_e,M). Requires
/// V_hat_bound > V_ẽ,M - V_r̃,I (see FIDELITY.md for the sign in the text).
double Thm54MinExplorerGain(double dt_e_u, double V_hat_bound, double V_rI, double V_eM);

/// Theorem 5.4's gain rule (5-22) as a check of a design's λ_e^a: empty when
/// λ_e^a >= Thm54MinExplorerGain(...), else one line naming lambda_e_a, its
/// value, the least value and the equation. Invalid inputs throw as
/// Thm54MinExplorerGain does (a V_hat_bound at or below V_ẽ,M − V_r̃,I is no
/// e_e,M any gain can keep).
std::string CheckThm54GainRule(double lambda_e_a, double dt_e_u, double V_hat_bound, double V_rI, double V_eM);

/// The least e_e,M that (5-22) admits at a given λ_e^a when every Lyapunov
/// function is the norm (V_ê = ‖ê_e‖, V_ẽ = ‖ẽ_e‖ (§5.4.2), V_r̃ = ‖ẽ_r‖ (5-37)):
/// (5-22) holds iff e_e,M − ẽ_e,M >= (ẽ_e,M − ẽ_r,I)/(1 − e^{−λ_e^a Δt_e^u}),
/// Theorem 5.3's limit, so e_e,M >= ẽ_e,M + Thm53LimitOfEstimatedTrackingValue.
/// §5.5 (λ_e^a = 0.18, Δt_e^u = 30 s, ẽ_e,M = 0.4, ẽ_r,I = 0.2): 0.601 m; the
/// text gives no e_e,M.
double Thm54LeastTrackingBound(double lambda_e_a, double dt_e_u, double etilde_eM, double etilde_rI);

}  // namespace dwell::theory
