// Bad input to the learning layer: one line naming the parameter, its value
// and the rule (dwell::InvalidParameter, which the scenario loader maps to exit 2).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "../support/test_helpers.hpp"
#include "dwell/learning/learner.hpp"

namespace dwell::learning {
namespace {

using dwell::testing::MessageOf;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void ExpectRejects(const std::pair<std::string, std::string>& got, const std::string& key, const std::string& fragment) {
  EXPECT_EQ(got.first, key) << got.second;
  EXPECT_NE(got.second.find(fragment), std::string::npos) << got.second;
  EXPECT_EQ(got.second.find('\n'), std::string::npos) << got.second;
}

TanhBasis Basis() { return TanhBasis({.input_dim = 3, .neurons = 4, .seed = 1}); }

TEST(LearningValidation, Basis) {
  ExpectRejects(MessageOf([] { TanhBasis({.input_dim = 3, .neurons = 0}); }), "neurons",
                "neurons = 0 is invalid; expected an integer in 1..32");
  ExpectRejects(MessageOf([] { TanhBasis({.input_dim = 3, .neurons = 33}); }), "neurons", "neurons = 33");
  ExpectRejects(MessageOf([] { TanhBasis({.input_dim = 0, .neurons = 4}); }), "input_dim", "input_dim = 0");
  ExpectRejects(MessageOf([] { TanhBasis({.input_dim = 3, .neurons = 4, .input_scale = -1.0}); }), "input_scale",
                "input_scale = -1 is invalid; expected > 0");
  ExpectRejects(MessageOf([] { TanhBasis({.input_dim = 3, .neurons = 4, .bias_scale = kNaN}); }), "bias_scale",
                "expected a finite number");
  ExpectRejects(MessageOf([] { TanhBasis(Eigen::MatrixXd::Ones(4, 3), Eigen::VectorXd::Ones(3)); }), "biases",
                "biases = 3 entries is invalid; expected 4");
}

TEST(LearningValidation, WeightBoundLearningRateAndGain) {
  for (const double bad : {0.0, -2.0, kInf, kNaN}) {
    NetworkGains g;
    g.weight_bound = bad;
    ExpectRejects(MessageOf([&] { Network(Basis(), g); }), "weight_bound", "neural network update law (5-29): weight_bound = ");
  }
  NetworkGains g;
  g.learning_rate = Eigen::MatrixXd::Identity(5, 5);
  g.learning_rate(2, 2) = -1.0;
  ExpectRejects(MessageOf([&] { Network(Basis(), g); }), "learning_rate", "expected positive definite (min eigenvalue -1)");
  g.learning_rate = Eigen::MatrixXd::Identity(5, 5);
  g.learning_rate(0, 1) = g.learning_rate(1, 0) = 0.5;
  ExpectRejects(MessageOf([&] { Network(Basis(), g); }), "learning_rate", "expected a diagonal matrix");
  g.learning_rate = Eigen::MatrixXd::Identity(4, 4);
  ExpectRejects(MessageOf([&] { Network(Basis(), g); }), "learning_rate",
                "learning_rate = a 4x4 matrix is invalid; expected 5x5 (L + 1, the basis size)");
  g.learning_rate = Eigen::MatrixXd::Identity(5, 5) * kNaN;
  ExpectRejects(MessageOf([&] { Network(Basis(), g); }), "learning_rate", "expected finite entries");
  NetworkGains k;
  k.concurrent_learning_gain = -0.7;
  ExpectRejects(MessageOf([&] { Network(Basis(), k); }), "concurrent_learning_gain",
                "concurrent_learning_gain = -0.7 is invalid; expected >= 0");
  NetworkGains s;
  s.substeps = 0;
  ExpectRejects(MessageOf([&] { Network(Basis(), s); }), "substeps", "substeps = 0");
  NetworkGains m;
  m.projection_margin = 0.0;
  ExpectRejects(MessageOf([&] { Network(Basis(), m); }), "projection_margin", "expected > 0");
  const Network network(Basis(), {});
  ExpectRejects(MessageOf([&] { network.MakeState(Eigen::MatrixXd::Ones(5, 3)); }), "initial_weights",
                "expected |W|_F <= weight_bound = 2");
  ExpectRejects(MessageOf([&] { network.MakeState(Eigen::MatrixXd::Zero(4, 3)); }), "initial_weights", "expected 5x3");
}

TEST(LearningValidation, HistoryStack) {
  const Network network(Basis(), {});  // L + 1 = 5
  const auto stack = [&](int capacity, double window, double threshold) {
    return MessageOf([&] { HistoryStack(network, {capacity, window, threshold}); });
  };
  ExpectRejects(stack(0, 0.5, 1e-3), "capacity", "capacity = 0 is invalid; expected an integer in 5..1024");
  ExpectRejects(stack(-3, 0.5, 1e-3), "capacity", "capacity = -3");
  ExpectRejects(stack(4, 0.5, 1e-3), "capacity", "below L + 1 = 5 its lambda_min is 0");
  for (const double bad : {0.0, -0.5, kInf, kNaN}) ExpectRejects(stack(20, bad, 1e-3), "window_s", "window_s = ");
  ExpectRejects(stack(20, 0.5, 0.0), "excitation_threshold", "expected > 0");
  ExpectRejects(stack(20, 0.5, kNaN), "excitation_threshold", "expected a finite number");
  // λ_min(Σ Y Yᵀ) < N Δt² = 20 × 0.25 = 5: a threshold at or above it is never reached.
  ExpectRejects(stack(20, 0.5, 5.0), "excitation_threshold", "expected < capacity * window_s^2 = 5");
  EXPECT_EQ(stack(20, 0.5, 4.9).second, "<no exception>");
}

TEST(LearningValidation, PerTickBadInputIsRefusedNotThrown) {
  const Learner learner(Network(Basis(), {}), {.capacity = 5, .window_s = 0.1, .excitation_threshold = 1e-3});
  LearnerState state = learner.MakeState();
  Vec x = Vec::Zero(3), e = Vec::Zero(3), v = Vec::Zero(3);
  EXPECT_FALSE(learner.Step(state, 0.0, 0.0, x, true, e, v).accepted);    // dt = 0
  EXPECT_FALSE(learner.Step(state, 0.0, kNaN, x, true, e, v).accepted);   // dt NaN
  x[1] = kNaN;
  EXPECT_FALSE(learner.Step(state, 0.0, 0.01, x, true, e, v).accepted);   // x not finite
  EXPECT_FALSE(learner.Step(state, 0.0, 0.01, Vec::Zero(2), true, e, v).accepted);  // wrong size
  EXPECT_EQ(state.stack.count, 0);
  EXPECT_FALSE(state.stack.window_open);
  EXPECT_EQ(Eigen::MatrixXd(state.network.W_hat), Eigen::MatrixXd::Zero(5, 3));
}

}  // namespace
}  // namespace dwell::learning
