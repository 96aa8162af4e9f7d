#pragma once
/// The activation functions σ of the relay's single-layer neural network,
/// (5-23)-(5-25): σ(x) = [tanh(A x + b); 1] ∈ R^{L+1}, L hidden neurons with
/// fixed input weights A ∈ R^{L×n} and biases b ∈ R^L, and a bias unit (the
/// constant 1, last entry) so that Ŵᵀσ can represent a constant drift. Only
/// the output weights W (and their estimate Ŵ, network.hpp) are learned; A and
/// b are drawn once, at construction, from a seed (a random-feature network,
/// the reading of "tanh basis" in §5.5, which gives neither A nor b).
///
/// Drawing: a Boost.Random mt19937_64 (the same sequence on every platform)
/// seeded with `seed`, then A(0,0), A(0,1), ..., A(0,n−1), A(1,0), ... (row by
/// row), then b(0), ..., b(L−1), each from
/// boost::random::uniform_real_distribution on [−scale, scale): A's entries on
/// [−input_scale, input_scale), b's on [−bias_scale, bias_scale). The seeded
/// streams of the simulator (sim/random.hpp) sit above this layer, so the
/// generator is taken from Boost.Random directly; a scenario passes its own
/// derived seed. Choose input_scale ≈ 1/(typical |x|) so that A x stays in
/// tanh's unsaturated range over the region the agent flies.
///
/// Bounds used by the relay's budgets (5-40): since |tanh'| <= 1,
/// ‖σ(x) − σ(y)‖ <= ‖A‖₂ ‖x − y‖ (Lipschitz constant ‖A‖₂, the bias unit is
/// constant) and ‖σ(x)‖ < √(L+1) (L entries of modulus < 1 and the 1).
///
/// Evaluate is allocation-free (fixed-capacity storage, L <= kMaxNeurons,
/// n <= kMaxStateDim). Not for: a learned hidden layer (A and b are fixed),
/// or other activation functions.

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "dwell/math/vector.hpp"

namespace dwell::learning {

/// Largest number of hidden neurons L.
inline constexpr int kMaxNeurons = 32;
/// Largest basis size L + 1 (the bias unit included).
inline constexpr int kMaxBasisSize = kMaxNeurons + 1;

/// σ(x) ∈ R^{L+1}, fixed capacity.
using BasisVec = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxBasisSize, 1>;
/// A ∈ R^{L×n}, fixed capacity.
using InputWeights = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, kMaxNeurons, kMaxStateDim>;
/// b ∈ R^L, fixed capacity.
using BiasVec = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxNeurons, 1>;

/// How to draw A and b (see the header's paragraph).
struct TanhBasisConfig {
  int input_dim = 3;          ///< n, 1..kMaxStateDim
  int neurons = 16;           ///< L, 1..kMaxNeurons
  std::uint64_t seed = 1;     ///< mt19937_64 seed
  double input_scale = 1.0;   ///< A_ij ~ U[−input_scale, input_scale), > 0 and finite
  double bias_scale = 1.0;    ///< b_i ~ U[−bias_scale, bias_scale), >= 0 and finite
};

/// σ(x) = [tanh(A x + b); 1]; (5-23), (5-24).
class TanhBasis {
 public:
  /// Draws A and b from `config`.
  /// @throws dwell::InvalidParameter naming input_dim, neurons, input_scale or bias_scale.
  explicit TanhBasis(const TanhBasisConfig& config);
  /// Given A (L×n) and b (L), e.g. from a file or a test.
  /// @throws dwell::InvalidParameter naming "input_weights" or "biases".
  TanhBasis(const Eigen::MatrixXd& input_weights, const Eigen::VectorXd& biases);

  /// n.
  int input_dim() const { return static_cast<int>(A_.cols()); }
  /// L (hidden neurons, the bias unit excluded).
  int neurons() const { return static_cast<int>(A_.rows()); }
  /// L + 1, the length of σ(x) and the row count of W.
  int size() const { return neurons() + 1; }

  /// out = σ(x) (dim L+1): out_i = tanh(b_i + Σ_j A_ij x_j) (j ascending) for
  /// i < L, out_L = 1. x has input_dim() entries. Allocation-free, no checks.
  void Evaluate(const Vec& x, BasisVec& out) const;

  /// ‖A‖₂ (largest singular value): a Lipschitz constant of σ (Lip σ of c1, c2 in (5-40)).
  double lipschitz_constant() const { return lipschitz_; }
  /// √(L+1) >= sup_x ‖σ(x)‖ (c3 of (5-40)).
  double sup_norm_bound() const { return sup_norm_; }

  const InputWeights& input_weights() const { return A_; }
  const BiasVec& biases() const { return b_; }
  std::string Describe() const;

 private:
  void Finish();
  InputWeights A_;
  BiasVec b_;
  double lipschitz_ = 0.0;
  double sup_norm_ = 0.0;
  std::uint64_t seed_ = 0;
  bool drawn_ = false;
  double input_scale_ = 0.0, bias_scale_ = 0.0;
};

}  // namespace dwell::learning
