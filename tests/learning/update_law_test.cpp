// Law tests of (5-29) on the closed loop (5-26)-(5-27) with W in the span of
// the basis and ε = d = 0 (learning_test_support.hpp):
//  - each case's rate is the printed formula (inside the ball: no projection);
//  - case 2 (outside F, before T) holds Ŵ bit for bit;
//  - once λ_min >= λ̲, outside F (case 4, stack frozen), V = ½tr(W̃ᵀΓ⁻¹W̃) about
//    the stack's solution W* = A⁻¹B decays at no less than 2 k_CL λ_min λ_min(Γ),
//    ‖W̃‖_F <= √(2 λ_max(Γ) V) + ‖W* − W‖_F, and W* is W up to the quadrature;
//  - in F after T (case 3) Ŵ converges to W;
//  - ‖Ŵ‖_F <= W̄ + margin at every tick when the true W lies outside the ball
//    (and the bound is reached, so the check can fail), by the projected flow
//    when the ticks resolve it, by the guard when they do not.
#include "dwell/learning/update_law.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <cmath>

#include "dwell/learning/learner.hpp"
#include "learning_test_support.hpp"

namespace dwell::learning {
namespace {

using testing::Loop;
using testing::Plant;
using testing::RandomWeights;
using testing::WeightLyapunov;

constexpr int kNeurons = 8, kDim = 3;

TanhBasis MakeBasis() {
  return TanhBasis({.input_dim = kDim, .neurons = kNeurons, .seed = 3, .input_scale = 3.0, .bias_scale = 1.0});
}

NetworkGains Gains(double gamma_scale = 1.0, double weight_bound = 2.0, int substeps = 1) {
  NetworkGains g;
  g.learning_rate = Eigen::MatrixXd::Zero(kNeurons + 1, kNeurons + 1);
  for (int i = 0; i <= kNeurons; ++i) g.learning_rate(i, i) = gamma_scale * (3.0 + i % 3);  // λ(Γ) in [3, 5] × scale
  g.weight_bound = weight_bound;
  g.concurrent_learning_gain = 0.7;
  g.projection_margin = 0.01;
  g.substeps = substeps;
  return g;
}

const HistoryStackConfig kStack{.capacity = 20, .window_s = 0.5, .excitation_threshold = 0.02};

TEST(UpdateLaw, EachCaseIsThePrintedFormula) {
  const Network network(MakeBasis(), Gains());
  const Eigen::MatrixXd W0 = RandomWeights(kNeurons + 1, kDim, 0.5, 1);
  const NetworkState state = network.MakeState(W0);
  BasisVec sigma;
  Vec x(kDim), e(kDim);
  x << 0.1, -0.3, 0.2;
  e << 0.05, 0.02, -0.04;
  network.basis().Evaluate(x, sigma);
  const Eigen::MatrixXd M = RandomWeights(kNeurons + 1, kNeurons + 1, 1.0, 2);
  const GramMat A = M * M.transpose();
  const WeightMat B = RandomWeights(kNeurons + 1, kDim, 1.0, 3);
  const Eigen::MatrixXd Gamma = Gains().learning_rate;
  const Eigen::VectorXd s = sigma;
  const Eigen::MatrixXd gradient = Gamma * s * Eigen::VectorXd(e).transpose();
  const Eigen::MatrixXd concurrent = 0.7 * Gamma * (Eigen::MatrixXd(B) - Eigen::MatrixXd(A) * W0);
  const Eigen::MatrixXd expected[] = {gradient, Eigen::MatrixXd::Zero(kNeurons + 1, kDim), gradient + concurrent,
                                      concurrent};
  const UpdateCase cases[] = {UpdateCase::kGradient, UpdateCase::kFrozen, UpdateCase::kGradientConcurrent,
                              UpdateCase::kConcurrent};
  for (int c = 0; c < 4; ++c) {
    WeightMat rate;
    ASSERT_TRUE(WeightRate(network, cases[c], state.W_hat, sigma, e, A, B, rate));
    EXPECT_LT((Eigen::MatrixXd(rate) - expected[c]).cwiseAbs().maxCoeff(), 1e-13) << ToString(cases[c]);
  }
  EXPECT_EQ(SelectUpdateCase(true, false), UpdateCase::kGradient);
  EXPECT_EQ(SelectUpdateCase(false, false), UpdateCase::kFrozen);
  EXPECT_EQ(SelectUpdateCase(true, true), UpdateCase::kGradientConcurrent);
  EXPECT_EQ(SelectUpdateCase(false, true), UpdateCase::kConcurrent);
}

TEST(UpdateLaw, OutsideFBeforeTTheWeightsAreHeld) {
  const TanhBasis basis = MakeBasis();
  const Learner learner(Network(basis, Gains()), kStack);
  const Plant plant(learner.network().basis(), RandomWeights(kNeurons + 1, kDim, 1.0, 7));
  Loop loop(learner, plant);
  for (int k = 0; k < 100; ++k) loop.Tick(true);  // learn a little (case 1), not yet excited
  ASSERT_FALSE(loop.state.stack.excited);
  const WeightMat held = loop.state.network.W_hat;
  ASSERT_GT(held.norm(), 0.0);
  for (int k = 0; k < 300; ++k) {
    const LearningStatus st = loop.Tick(false);
    ASSERT_EQ(st.update_case, UpdateCase::kFrozen);
    ASSERT_EQ(Eigen::MatrixXd(loop.state.network.W_hat), Eigen::MatrixXd(held));
  }
}

TEST(UpdateLaw, AfterTOutsideFTheErrorDecaysAtNoLessThanTheStatedRate) {
  const Learner learner(Network(MakeBasis(), Gains()), kStack);
  const Eigen::MatrixXd W = RandomWeights(kNeurons + 1, kDim, 1.0, 11);
  const Plant plant(learner.network().basis(), W);
  Loop loop(learner, plant);
  bool seen_before = false;
  for (int k = 0; k < 6000 && !(loop.state.stack.excited && loop.state.stack.count == kStack.capacity); ++k) {
    const LearningStatus st = loop.Tick(true);
    ASSERT_TRUE(st.accepted);
    if (!loop.state.stack.excited) {
      ASSERT_EQ(st.update_case, UpdateCase::kGradient);
      seen_before = true;
    }
  }
  ASSERT_TRUE(seen_before);
  ASSERT_TRUE(loop.state.stack.excited) << "lambda_min " << loop.state.stack.lambda_min;
  const double lambda = loop.state.stack.lambda_min;
  ASSERT_GE(lambda, kStack.excitation_threshold);
  const Network& net = learner.network();
  const double rate = WeightLyapunovRate(net, lambda);
  EXPECT_DOUBLE_EQ(rate, 2.0 * 0.7 * lambda * 3.0);
  EXPECT_GT(rate, 0.08);  // fast enough for the 20 s below to show it
  const Eigen::MatrixXd A = loop.state.stack.A, B = loop.state.stack.B;
  const Eigen::MatrixXd W_star = A.ldlt().solve(B);
  const double quadrature_error = (W_star - W).norm();
  EXPECT_LT(quadrature_error, 2e-3) << "the stack's solution is W up to the trapezoid rule";
  const double V0 = WeightLyapunov(net, W_star, loop.state.network.W_hat);
  ASSERT_GT(V0, 1e-4);  // something left to learn
  const double t0 = loop.t;
  const int ticks = static_cast<int>(std::ceil(10.0 / rate / loop.dt));  // long enough for V to fall by e^-10
  ASSERT_LT(ticks, 30000) << "rate " << rate;
  for (int k = 0; k < ticks; ++k) {
    const LearningStatus st = loop.Tick(false);
    ASSERT_EQ(st.update_case, UpdateCase::kConcurrent);
    ASSERT_EQ(st.stack_event, StackEvent::kFrozen);
    const double elapsed = loop.t - t0;
    const double bound = V0 * std::exp(-rate * elapsed);
    const double V = WeightLyapunov(net, W_star, loop.state.network.W_hat);
    ASSERT_LE(V, bound * (1 + 1e-9) + 1e-18) << "t - T_exit = " << elapsed;
    const double W_tilde = (W - Eigen::MatrixXd(loop.state.network.W_hat)).norm();
    ASSERT_LE(W_tilde, std::sqrt(2.0 * net.learning_rate_max() * bound) + quadrature_error + 1e-12);
  }
  EXPECT_LT((W - Eigen::MatrixXd(loop.state.network.W_hat)).norm(), 0.01 * std::sqrt(V0) + 2 * quadrature_error);
}

TEST(UpdateLaw, InFAfterTTheWeightsConverge) {
  const Learner learner(Network(MakeBasis(), Gains()), kStack);
  const Eigen::MatrixXd W = RandomWeights(kNeurons + 1, kDim, 1.0, 13);
  const Plant plant(learner.network().basis(), W);
  Loop loop(learner, plant);
  const double initial = W.norm();
  bool seen_after = false;
  for (int k = 0; k < 12000; ++k) {
    const LearningStatus st = loop.Tick(true);
    if (loop.state.stack.excited) {
      ASSERT_EQ(st.update_case, UpdateCase::kGradientConcurrent);
      seen_after = true;
    }
  }
  ASSERT_TRUE(seen_after);
  EXPECT_LT((W - Eigen::MatrixXd(loop.state.network.W_hat)).norm(), 0.02 * initial);
}

TEST(UpdateLaw, ProjectionKeepsTheWeightsInTheBallAtEveryTick) {
  const double W_bar = 1.0;
  const Learner learner(Network(MakeBasis(), Gains(1.0, W_bar, 20)), kStack);
  const Plant plant(learner.network().basis(), RandomWeights(kNeurons + 1, kDim, 4.0, 17));  // ‖W‖ = 4 > W̄
  Loop loop(learner, plant);
  double largest = 0.0;
  for (int k = 0; k < 6000; ++k) {
    loop.Tick(k % 700 < 500);  // in and out of F
    const double norm = loop.state.network.W_hat.norm();
    ASSERT_LE(norm, W_bar + 0.01 + 1e-9) << "tick " << k;
    largest = std::max(largest, norm);
  }
  EXPECT_GT(largest, W_bar);  // the flow pushed outwards: the projection acted
  // The flow itself kept Ŵ in Π_δ: the guard corrected at most RK4's tangential drift.
  EXPECT_LT(loop.state.network.largest_clamped_overshoot, 1e-4);
}

TEST(UpdateLaw, ATickTooLongForTheGainsIsClampedOntoTheLayer) {
  const double W_bar = 1.0;
  const Learner learner(Network(MakeBasis(), Gains(10.0, W_bar, 1)), kStack);
  const Plant plant(learner.network().basis(), RandomWeights(kNeurons + 1, kDim, 4.0, 17));
  Loop loop(learner, plant);
  for (int k = 0; k < 2000; ++k) {
    loop.Tick(true);
    ASSERT_LE(loop.state.network.W_hat.norm(), (W_bar + 0.01) * (1 + 1e-12)) << "tick " << k;
  }
  EXPECT_GT(loop.state.network.projection_clamps, 0);
  EXPECT_GT(loop.state.network.largest_clamped_overshoot, 1e-3);
}

}  // namespace
}  // namespace dwell::learning
