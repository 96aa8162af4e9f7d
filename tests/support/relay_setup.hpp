#pragma once
// The §5.5 relay for tests (declarations; definitions in relay_setup.cpp, compiled once per test):
// F a disc of radius 0.6 m at the origin in (x, y) of x_r = (x, y, θ); the target a point on the
// explorer's path, the circle of radius 1.8 m (ω = 0.05 rad/s, so the excursions fly to different
// points and excite the network in F from different directions); d̄_r = 0.01, k_r = 0.8 I3,
// ϵ = 0.01, W̄ = 2.0, k_CL = 0.7, tanh basis (L = 8, seed 5, input scale 0.8), ẽ_r,I = 0.2,
// ẽ_r,M = 0.6.
//
// The true drifts (models::Drift for the plant):
//  - in the span: f = W_trueᵀσ(x) with σ the design's own basis and W_true the fixed matrix of
//    TrueWeights() (‖W_true‖_F ≈ 0.04), so ε̄ = 0;
//  - outside it: the same plus 0.01 [sin(3y), sin(3x), 0], with ε̄ = 0.01√2 (the ideal W is
//    W_true, the residual is bounded by ε̄).

#include <Eigen/Core>
#include <memory>

#include "dwell/models/drift.hpp"
#include "dwell/supervisor/designs/relay_design.hpp"

namespace dwell::testing {

inline constexpr double kRelayFRadius = 0.6;
inline constexpr double kOutOfSpanAmplitude = 0.01;

Eigen::MatrixXd TrueWeights(int basis_size);
supervisor::RelayDesignConfig RelayConfig(bool out_of_span);
std::shared_ptr<const models::Drift> TrueDrift(const supervisor::RelayDesignConfig& config, bool out_of_span);

}  // namespace dwell::testing
