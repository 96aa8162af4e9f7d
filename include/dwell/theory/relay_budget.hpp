#pragma once
/// The relay agent's online budgets of Theorem 5.1 (§5.4.1): at every exit t_u
/// from F, the rates of (5-46),
///
///   λ_r^u = c1,    δ_r^u = ‖W̃(t_u)‖ (c2 ‖ê_r(t_u)‖ + c3) + ε̄ + d̄_r,       (5-46)
///
/// and (5-15) with V_r̃ = ‖ẽ_r‖ (5-37) for the two legs of an excursion: the
/// time to reach the target (bound ẽ_r,I) and the time to be back in F (bound
/// ẽ_r,M). The constants come from (5-40), which the text leaves unnamed:
/// with ẽ̇_r = Wᵀ(σ(x_r) − σ(x̂_r)) + W̃ᵀσ(x̂_r) + ε + d_r (5-32),
///   c1 = ‖W‖ Lip σ  (‖W‖ <= ‖Ŵ(t_u)‖ + ‖W̃(t_u)‖: W is constant),
///   c2 = Lip σ      (‖σ(x̂_r)‖ <= ‖σ(x_aux)‖ + Lip σ ‖ê_r‖),
///   c3 = sup ‖σ‖ <= √(L+1) (L tanh units and the bias unit).
///
/// ‖W̃‖ is W̄ before T (Assumption 5.7, as the text states; 2W̄ is the safe
/// option when only ‖Ŵ‖ <= W̄ is known) and after T the bound of (5-43)/(5-45)
/// with the factor Γ kept: u = √V_W̃, V_W̃ = ½ tr(W̃ᵀΓ⁻¹W̃) (5-38), obeys
///   u̇ <= −k_CL λ_min λ_min(Γ) u + ½ √(2 λ_max(Γ)) (k_CL E + ‖e_r‖ ‖σ(x_r)‖ [in F]),
/// where E >= ‖Σ Y_l (∫(ε + d_r) dτ)ᵀ‖ (the c4 of (5-41) without its W̃) and
/// the last term is the gradient part of (5-29) in F; V_W̃ then decays at
/// 2 k_CL λ_min λ_min(Γ) (u at half that) and ‖W̃‖_F <= √(2 λ_max(Γ)) u.
/// RelayWeightErrorBound propagates u exactly over a tick with its inputs held.
///
/// `printed` rates: the constant pair (λ_r^u, δ_r^u) that makes (5-15) give the
/// text's 6.97 s (to the target, ẽ_r,I = 0.2) and 17.56 s (back in F,
/// ẽ_r,M = 0.6) with V = ‖ẽ_r‖; PrintedRelayRates solves for it (Boost.Math
/// TOMS 748), λ_r^u ≈ 0.0310 1/s, δ_r^u ≈ 0.0257 m/s.
///
/// Pure functions; allocation-free, and those a supervisor calls per tick
/// (RelayDeltaU, RelayMaxDwell, RelayWeightErrorBound::Step) never throw.
/// Not for the explorers (Theorems 5.2-5.4).

namespace dwell::theory {

/// The constants of (5-40).
struct RelayConstants {
  double c1 = 0.0;  ///< λ_r^u = ‖W‖ Lip σ
  double c2 = 0.0;  ///< Lip σ
  double c3 = 0.0;  ///< sup ‖σ‖
};

/// λ_r^u and δ_r^u of (5-13)/(5-46).
struct RelayRates {
  double lambda_r_u = 0.0;
  double delta_r_u = 0.0;
};

/// The two budgets of one excursion, (5-15) with V_r̃,I and V_r̃,M.
struct RelayBudgets {
  double to_target_s = 0.0;  ///< ‖ẽ_r‖ <= ẽ_r,I until then
  double in_F_by_s = 0.0;    ///< ‖ẽ_r‖ <= ẽ_r,M until then
};

/// (5-40) from ‖W‖'s bound, Lip σ and sup ‖σ‖.
RelayConstants RelayConstantsOf(double weight_norm_bound, double basis_lipschitz, double basis_sup_norm);

/// δ_r^u of (5-46) = ‖W̃(t_u)‖ (c2 ‖ê_r(t_u)‖ + c3) + ε̄ + d̄_r; λ_r^u = c1.
RelayRates RelayRatesAtExit(const RelayConstants& c, double weight_error_bound, double ehat_norm_at_exit,
                            double eps_bar, double d_bar_r);

/// (5-15) generalised to V_r̃(t_u) = ‖ẽ_r(t_u)‖ >= 0 (0 after the reset):
/// (1/λ) ln((V_T + δ/λ)/(V0 + δ/λ)), its λ → 0 limit (V_T − V0)/δ; 0 when
/// V0 >= V_T or an input is not finite or negative; +∞ when λ = δ = 0.
double RelayMaxDwell(const RelayRates& rates, double V_bound, double V_at_exit);
/// Both legs of an excursion.
RelayBudgets RelayBudgetsAtExit(const RelayRates& rates, double etilde_I, double etilde_M, double V_at_exit);
/// The worst case of ‖ẽ_r‖ `elapsed_s` after the exit: (5-17).
double RelayWorstCase(const RelayRates& rates, double V_at_exit, double elapsed_s);

/// The constant rates that reproduce two printed budgets (s) for the bounds
/// V_I < V_M with V = ‖ẽ_r‖: t_I = (1/λ) ln(1 + λ V_I/δ), t_M likewise. With
/// r = λ/δ, t_I/t_M = ln(1 + r V_I)/ln(1 + r V_M) runs from V_I/V_M (r → 0) to
/// 1 (r → ∞), so a pair exists iff V_I/V_M < t_I/t_M < 1; r is its root, then
/// λ = ln(1 + r V_I)/t_I and δ = λ/r. Throws dwell::InvalidParameter otherwise.
RelayRates PrintedRelayRates(double to_target_s = 6.97, double in_F_by_s = 17.56, double etilde_I = 0.2,
                             double etilde_M = 0.6);

/// The bound on ‖W̃‖_F of (5-43)/(5-45) with Γ kept (see the header).
struct RelayWeightErrorBound {
  double weight_bound = 0.0;  ///< W̄ (Assumption 5.7)
  double gamma_min = 1.0;     ///< λ_min(Γ)
  double gamma_max = 1.0;     ///< λ_max(Γ)
  double k_cl = 0.0;          ///< k_CL

  /// u = √V_W̃ at T: V_W̃ <= ½ W̄² / λ_min(Γ) (5-43).
  double InitialLyapunovRoot() const;
  /// ‖W̃‖_F <= min(W̄, √(2 λ_max(Γ)) u) (5-45) with Γ.
  double WeightErrorBound(double u) const;
  /// u over dt_s with λ_min of the stack, E and the in-F gradient term
  /// g = ‖e_r‖ ‖σ(x_r)‖ (0 outside F) held: u' = −a u + b,
  /// a = k_CL λ_min λ_min(Γ), b = ½ √(2 λ_max(Γ)) (k_CL E + g), solved exactly.
  /// Returns u unchanged for dt_s <= 0 or non-finite inputs.
  double Step(double u, double stack_lambda_min, double disturbance_excitation, double gradient_term,
              double dt_s) const;
};

}  // namespace dwell::theory
