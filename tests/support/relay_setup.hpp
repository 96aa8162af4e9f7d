#pragma once
// The §5.5 relay for the design's own tests (declarations; definitions in relay_setup.cpp, compiled
// once per test). The built-in scenarios ch5-relay-learning and ch5-relay-learning-out-of-span
// (scenarios/, src/scenario/chapter5_scenario.cpp) are this setup with its true drifts, and the
// simulator's runs of it load them (tests/scenario/chapter5_scenario_test.cpp checks that the two
// agree, field by field and for W).
//
// Given by §5.5: F a disc of radius 0.6 m at the origin in (x, y) of x_r = (x, y, θ), the
// target a point on the explorer's path (the circle of radius 1.8 m), d̄_r = 0.01, k_r = 0.8 I3,
// ϵ = 0.01, W̄ = 2.0, k_CL = 0.7, a tanh basis, ẽ_r,I = 0.2, ẽ_r,M = 0.6.
//
// Not given, chosen here so that the online budgets of (5-46) grow within a few minutes
// (docs/FIDELITY.md, "Chapter 5: the relay", has the reasoning and the numbers):
//  - basis: L = 2 tanh units (σ ∈ R³ with the bias unit), input_scale 4, bias_scale 0.2,
//    seed 2 (Lip σ = ‖A‖₂ ≈ 4.99, c3 = √3). The relay moves in the plane at a constant
//    heading, so its motion excites at most three directions of σ in tanh's near-linear range:
//    with L = 8 λ_min(Σ Y Yᵀ) stayed below 1e-7 and T was never reached.
//  - Γ = 0.05 I3: small, because in F the gradient law of (5-29) turns tracking-error energy
//    into weight error (‖W̃‖ up to √(λ_max(Γ)) ‖e_r‖ on re-entry; with Γ = 5 a return at
//    ‖e_r‖ ≈ 0.7 gave ‖W̃‖ ≈ 1.1).
//  - history stack: N = 20 windows of Δt = 1 s, λ̲ = 0.1 (λ_min reaches ≈ 11).
//  - the excitation in F: the path turns at ω = 0.3 rad/s and x_int = 0.8 x_b, so while it
//    waits for its budgets the relay circles inside F on a radius of 0.48 m.
//  - min_excursion_s = 2 s (leave as soon as the budgets allow 2 s), min_inside_s = 3 s.
//
// The true drifts (the scenarios' `plant` section):
//  - in the span: f = Wᵀσ(x) with σ the design's own basis and W = TrueWeights(L + 1, norm),
//    ‖W‖_F = kTrueWeightNorm = 0.015 unless a test asks otherwise, so ε̄ = 0;
//  - outside it: the same plus 0.01 [sin(3y), sin(3x), 0], with ε̄ = 0.01√2 (the ideal W of
//    (5-23) is taken to be W, the residual is bounded by ε̄).

#include <Eigen/Core>

#include "dwell/supervisor/designs/relay_design.hpp"

namespace dwell::testing {

inline constexpr double kRelayFRadius = 0.6;
inline constexpr double kOutOfSpanAmplitude = 0.01;
inline constexpr double kTrueWeightNorm = 0.015;
inline constexpr double kRelayControlPeriodS = 0.01;  // 100 Hz, the sensor too
inline constexpr double kRelayFeedbackTimeoutS = 0.015;

/// A fixed (L+1)×3 matrix scaled to Frobenius norm `norm`.
Eigen::MatrixXd TrueWeights(int basis_size, double norm = kTrueWeightNorm);
supervisor::RelayDesignConfig RelayConfig(bool out_of_span);
}  // namespace dwell::testing
