#pragma once
/// The relay's drift estimate f̂_r = Ŵᵀσ(x) of (5-24): the immutable part of
/// the network (basis σ, learning rate Γ, weight bound W̄, concurrent-learning
/// gain k_CL, the projection's margin) in `Network`, the estimated weights
/// Ŵ ∈ R^{(L+1)×n} in the agent's per-tick `NetworkState` (Drake's description
/// vs. values: one Network may drive many agents, each with its own state).
///
/// Γ is diagonal, as (5-29) states; the smooth projection of the update law
/// (math/projection.hpp, KKK Appendix E) needs it diagonal too. Ŵ is stored
/// column-major, so Ŵ.data() is vec(Ŵ) and the projection acts on it with the
/// gain I_n ⊗ Γ (projection_gamma()). ‖Ŵ‖_F <= W̄ is the set Π of the
/// projection; the flow stays in Π_δ = {‖Ŵ‖_F <= W̄ + margin}.
///
/// Not for: a network with a learned hidden layer (TanhBasis fixes it), or a
/// full (non-diagonal) Γ.

#include <Eigen/Core>
#include <string>

#include "dwell/learning/basis.hpp"
#include "dwell/math/projection.hpp"
#include "dwell/math/vector.hpp"

namespace dwell::learning {

/// Ŵ ∈ R^{(L+1)×n}, fixed capacity, column-major (data() is vec(Ŵ)).
using WeightMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxBasisSize, kMaxStateDim>;

/// The gains of the update law (5-29).
struct NetworkGains {
  /// Γ, (L+1)×(L+1), positive definite and diagonal ((5-29): "a constant,
  /// positive definite diagonal gain matrix"). Empty: Γ = I.
  Eigen::MatrixXd learning_rate;
  /// W̄ of Assumption 5.7 and of the projection's ball ‖Ŵ‖_F <= W̄; > 0, finite.
  double weight_bound = 2.0;
  /// k_CL >= 0 (0 switches concurrent learning off: the law is then plain
  /// gradient adaptation, for negative controls).
  double concurrent_learning_gain = 0.7;
  /// ε > 0: how far past W̄ the projected flow may go (Π_δ, math/projection.hpp).
  double projection_margin = 0.01;
  /// Runge–Kutta 4 steps per tick for Ŵ (>= 1), as the estimators' `substeps`.
  int substeps = 1;
};

/// The agent's learned weights Ŵ (per-tick state).
struct NetworkState {
  WeightMat W_hat;
  /// Ticks after which Runge–Kutta had left Π_δ (a tick too long for the
  /// gains: the projection keeps the flow, not its discretisation, in Π_δ)
  /// and Ŵ was scaled back onto ‖Ŵ‖_F = W̄ + margin; 0 when dt resolves the law.
  long projection_clamps = 0;
  /// The largest relative overshoot ‖Ŵ‖_F / (W̄ + margin) − 1 that was clamped.
  double largest_clamped_overshoot = 0.0;
};

/// σ, Γ, W̄, k_CL and the projection set; (5-24), (5-29).
class Network {
 public:
  /// @param state_dim n, the relay's state dimension (the basis' input dimension)
  /// @throws dwell::InvalidParameter naming learning_rate, weight_bound,
  ///         concurrent_learning_gain, projection_margin or substeps.
  Network(TanhBasis basis, const NetworkGains& gains);

  const TanhBasis& basis() const { return basis_; }
  /// n.
  int state_dim() const { return basis_.input_dim(); }
  /// L + 1.
  int basis_size() const { return basis_.size(); }
  /// diag(Γ), L + 1 entries.
  const BasisVec& learning_rate_diagonal() const { return gamma_; }
  double learning_rate_min() const { return gamma_min_; }  ///< λ_min(Γ)
  double learning_rate_max() const { return gamma_max_; }  ///< λ_max(Γ)
  double weight_bound() const { return ball_.radius(); }  ///< W̄
  double concurrent_learning_gain() const { return k_cl_; }  ///< k_CL
  int substeps() const { return substeps_; }
  /// The projection's set ‖vec(Ŵ)‖ <= W̄ with its margin.
  const math::NormBall& ball() const { return ball_; }
  /// I_n ⊗ diag(Γ): Γ's diagonal repeated per column of Ŵ, (L+1)·n entries.
  const Eigen::VectorXd& projection_gamma() const { return projection_gamma_; }

  /// Ŵ = 0.
  NetworkState MakeState() const;
  /// Ŵ = initial ((L+1)×n, finite, ‖initial‖_F <= W̄).
  /// @throws dwell::InvalidParameter naming "initial_weights".
  NetworkState MakeState(const Eigen::MatrixXd& initial) const;

  /// f̂ = Ŵᵀσ(x) (5-24), dim n: f̂_j = Σ_i Ŵ_ij σ_i (i ascending). Allocation-free.
  void Estimate(const NetworkState& state, const Vec& x, Vec& f_hat) const;
  /// f̂ = Ŵᵀσ for σ already evaluated (the controller (5-27) and the predictor
  /// (5-28) share one σ per tick). Allocation-free.
  static void Estimate(const WeightMat& W_hat, const BasisVec& sigma, Vec& f_hat);

  std::string Describe() const;

 private:
  TanhBasis basis_;
  BasisVec gamma_;
  double gamma_min_ = 0.0, gamma_max_ = 0.0;
  math::NormBall ball_;
  double k_cl_;
  int substeps_;
  Eigen::VectorXd projection_gamma_;
};

}  // namespace dwell::learning
