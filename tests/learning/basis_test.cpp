// The tanh basis (5-23)-(5-25): against an independent computation, its draw
// (seeded, documented ranges, reproducible), its Lipschitz constant ‖A‖₂ on
// random pairs (and that the bound is nearly attained), and sup‖σ‖ < √(L+1).
#include "dwell/learning/basis.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/uniform_real_distribution.hpp>
#include <cmath>

#include "dwell/learning/network.hpp"

namespace dwell::learning {
namespace {

Vec RandomPoint(boost::random::mt19937_64& rng, int n, double scale) {
  boost::random::uniform_real_distribution<double> u(-scale, scale);
  Vec x(n);
  for (int j = 0; j < n; ++j) x[j] = u(rng);
  return x;
}

TEST(TanhBasis, MatchesAnIndependentComputation) {
  const TanhBasis basis({.input_dim = 3, .neurons = 32, .seed = 7, .input_scale = 1.5, .bias_scale = 0.5});
  ASSERT_EQ(basis.size(), 33);
  const Eigen::MatrixXd A = basis.input_weights();
  const Eigen::VectorXd b = basis.biases();
  boost::random::mt19937_64 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec x = RandomPoint(rng, 3, 2.0);
    BasisVec sigma;
    basis.Evaluate(x, sigma);
    const Eigen::VectorXd expected = (A * Eigen::VectorXd(x) + b).array().tanh().matrix();
    ASSERT_EQ(sigma.size(), 33);
    for (int i = 0; i < 32; ++i) EXPECT_NEAR(sigma[i], expected[i], 1e-15) << "neuron " << i;
    EXPECT_EQ(sigma[32], 1.0);  // the bias unit
  }
}

TEST(TanhBasis, DrawIsSeededReproducibleAndInItsRanges) {
  const TanhBasisConfig config{.input_dim = 3, .neurons = 16, .seed = 42, .input_scale = 2.0, .bias_scale = 0.25};
  const TanhBasis a(config), b(config);
  EXPECT_EQ(Eigen::MatrixXd(a.input_weights()), Eigen::MatrixXd(b.input_weights()));
  EXPECT_EQ(Eigen::VectorXd(a.biases()), Eigen::VectorXd(b.biases()));
  // The documented order: mt19937_64(seed), A row by row, then b, each uniform.
  boost::random::mt19937_64 rng(42);
  boost::random::uniform_real_distribution<double> ua(-2.0, 2.0), ub(-0.25, 0.25);
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_EQ(a.input_weights()(i, j), ua(rng));
  for (int i = 0; i < 16; ++i) EXPECT_EQ(a.biases()[i], ub(rng));
  EXPECT_LE(a.input_weights().cwiseAbs().maxCoeff(), 2.0);
  EXPECT_LE(a.biases().cwiseAbs().maxCoeff(), 0.25);
  TanhBasisConfig other = config;
  other.seed = 43;
  EXPECT_NE(Eigen::MatrixXd(TanhBasis(other).input_weights()), Eigen::MatrixXd(a.input_weights()));
}

TEST(TanhBasis, LipschitzConstantIsTheSpectralNormAndBoundsRandomPairs) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const TanhBasis basis({.input_dim = 3, .neurons = 24, .seed = seed, .input_scale = 1.0, .bias_scale = 1.0});
    const Eigen::MatrixXd A = basis.input_weights();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(A.transpose() * A);
    EXPECT_NEAR(basis.lipschitz_constant(), std::sqrt(eig.eigenvalues().maxCoeff()), 1e-12);
    boost::random::mt19937_64 rng(100 + seed);
    double worst_ratio = 0.0;
    for (int trial = 0; trial < 2000; ++trial) {
      const Vec x = RandomPoint(rng, 3, 3.0);
      const Vec y = trial % 2 == 0 ? Vec(x + RandomPoint(rng, 3, 1e-3)) : RandomPoint(rng, 3, 3.0);
      BasisVec sx, sy;
      basis.Evaluate(x, sx);
      basis.Evaluate(y, sy);
      const double ratio = (sx - sy).norm() / (x - y).norm();
      EXPECT_LE(ratio, basis.lipschitz_constant() * (1 + 1e-12));
      worst_ratio = std::max(worst_ratio, ratio);
    }
    EXPECT_GT(worst_ratio, 0.2 * basis.lipschitz_constant());  // the pairs probe the bound
  }
  // With b = 0, near x = 0 along A's top right singular vector, σ's slope is ‖A‖₂: the bound is tight.
  Eigen::MatrixXd A(2, 2);
  A << 2.0, 0.0, 0.0, 0.5;
  const TanhBasis basis(A, Eigen::VectorXd::Zero(2));
  EXPECT_DOUBLE_EQ(basis.lipschitz_constant(), 2.0);
  Vec x = Vec::Zero(2), y = Vec::Zero(2);
  y[0] = 1e-6;
  BasisVec sx, sy;
  basis.Evaluate(x, sx);
  basis.Evaluate(y, sy);
  EXPECT_NEAR((sx - sy).norm() / 1e-6, 2.0, 1e-9);
}

TEST(TanhBasis, NormIsBelowRootOfSize) {
  const TanhBasis basis({.input_dim = 2, .neurons = 8, .seed = 3, .input_scale = 5.0, .bias_scale = 5.0});
  EXPECT_DOUBLE_EQ(basis.sup_norm_bound(), 3.0);
  boost::random::mt19937_64 rng(9);
  double largest = 0.0;
  for (int trial = 0; trial < 1000; ++trial) {
    BasisVec s;
    basis.Evaluate(RandomPoint(rng, 2, 100.0), s);
    EXPECT_LE(s.norm(), basis.sup_norm_bound());
    largest = std::max(largest, s.norm());
  }
  EXPECT_GT(largest, 2.9);  // saturated neurons approach the bound
}

TEST(Network, EstimateIsWTransposeSigma) {
  const TanhBasis basis({.input_dim = 3, .neurons = 10, .seed = 5});
  const Network network(basis, {});
  Eigen::MatrixXd W(11, 3);
  for (int i = 0; i < 11; ++i)
    for (int j = 0; j < 3; ++j) W(i, j) = 0.05 * (i - 2 * j);
  const NetworkState state = network.MakeState(W);
  Vec x(3);
  x << 0.3, -0.2, 0.9;
  Vec f;
  network.Estimate(state, x, f);
  BasisVec sigma;
  basis.Evaluate(x, sigma);
  const Eigen::VectorXd expected = W.transpose() * Eigen::VectorXd(sigma);
  ASSERT_EQ(f.size(), 3);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(f[j], expected[j], 1e-15);
  // Γ = I by default; I_n ⊗ Γ has (L+1) n entries.
  EXPECT_EQ(network.projection_gamma().size(), 33);
  EXPECT_EQ(network.learning_rate_min(), 1.0);
}

}  // namespace
}  // namespace dwell::learning
