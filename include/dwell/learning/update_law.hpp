#pragma once
/// The weight update law (5-29) of the relay's network, over one control tick:
///
///   Ŵ' = proj(Γ σ(x_r) e_rᵀ)              p_r = a_r and t <  T   (case 1)
///   Ŵ' = 0                                p_r = u_r and t <  T   (case 2)
///   Ŵ' = proj(Γ σ(x_r) e_rᵀ + k_CL Γ G)    p_r = a_r and t >= T   (case 3)
///   Ŵ' = proj(k_CL Γ G)                    p_r = u_r and t >= T   (case 4)
///
/// with G = Σ Y_l (b_lᵀ − Y_lᵀ Ŵ) = B − A Ŵ from the history stack
/// (history_stack.hpp), e_r = x_r − x_aux the tracking error (5-6), and
/// proj the smooth projection onto ‖Ŵ‖_F <= W̄ (math/projection.hpp, KKK
/// Appendix E) with the gain I_n ⊗ Γ. p_r = a_r means measured in F at this
/// tick; t >= T means the stack's λ_min has reached λ̲ (Assumption 5.6).
///
/// Over a tick [t, t + dt] the sampled inputs σ(x_r(t)) and e_r(t) are held
/// (zero-order hold, as the estimators hold theirs, estimation/update_laws.hpp),
/// A and B are those of the stack after this tick's Record, and Ŵ follows the
/// ODE above, integrated with Boost.Odeint's classic Runge–Kutta 4
/// (`substeps` steps of dt/substeps, the gains' `substeps`) on vec(Ŵ) with an
/// entry-by-entry algebra; Ŵ depends on itself through A Ŵ and the projection.
/// Case 2 is exact (Ŵ unchanged, no integration). The projection keeps the
/// flow in Π_δ = {‖Ŵ‖_F <= W̄ + margin}; should RK4 step past it (a tick too
/// long for the gains: choose `substeps` so that ‖Ŵ'‖ dt/substeps is small
/// against the margin), Ŵ is scaled back onto ∂Π_δ and
/// NetworkState::projection_clamps counts it.
///
/// What (5-43)/(5-45) give with Γ kept (the text drops it): V = ½ tr(W̃ᵀΓ⁻¹W̃)
/// decays, with ε = d = 0 and for t >= T outside F, at least at the rate
/// 2 k_CL λ_min λ_min(Γ), and ‖W̃‖_F <= √(2 λ_max(Γ) V); see
/// WeightLyapunovRate and the law tests in tests/learning/update_law_test.cpp.
///
/// Allocation-free, never throws, no input checks beyond sizes (a mismatch
/// leaves Ŵ unchanged and returns false).

#include "dwell/learning/history_stack.hpp"
#include "dwell/learning/network.hpp"
#include "dwell/math/vector.hpp"

namespace dwell::learning {

/// Which case of (5-29) applies.
enum class UpdateCase {
  kGradient = 1,            ///< case 1: in F, before T
  kFrozen = 2,              ///< case 2: outside F, before T
  kGradientConcurrent = 3,  ///< case 3: in F, after T
  kConcurrent = 4,          ///< case 4: outside F, after T
};
const char* ToString(UpdateCase update_case);

/// (5-29)'s case for p_r (measured in F or not) and t >= T (excited).
constexpr UpdateCase SelectUpdateCase(bool measured_in_F, bool excited) {
  if (excited) return measured_in_F ? UpdateCase::kGradientConcurrent : UpdateCase::kConcurrent;
  return measured_in_F ? UpdateCase::kGradient : UpdateCase::kFrozen;
}

/// rate = Ŵ' of (5-29) at Ŵ = W_hat for `update_case` (the projection
/// included). sigma = σ(x_r) (dim L+1), e_r (dim n; unused in cases 2, 4), A, B
/// from the stack (unused in cases 1, 2). False (rate untouched) on a size mismatch.
bool WeightRate(const Network& network, UpdateCase update_case, const WeightMat& W_hat, const BasisVec& sigma,
                const Vec& e_r, const GramMat& A, const WeightMat& B, WeightMat& rate);

/// Integrates (5-29) over one tick of length dt_s (> 0) from state.W_hat, with
/// sigma, e_r, A and B held. Returns false (Ŵ unchanged) on a size mismatch or dt_s <= 0.
bool PropagateWeights(const Network& network, UpdateCase update_case, const BasisVec& sigma, const Vec& e_r,
                      const HistoryStackState& stack, double dt_s, NetworkState& state);

/// 2 k_CL λ_min λ_min(Γ): the decay rate of V = ½ tr(W̃ᵀΓ⁻¹W̃) in cases 3/4
/// ((5-41), (5-43) with Γ kept) when ε = d = 0.
double WeightLyapunovRate(const Network& network, double stack_lambda_min);

}  // namespace dwell::learning
