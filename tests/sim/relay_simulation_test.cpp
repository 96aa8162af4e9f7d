// §5.5's relay through the simulator's closed loop (tests/support/relay_setup.hpp for the setup,
// the two true drifts and FlyRelay, which is sim::Simulate's loop reading the design's learning
// state): repeated excursions from F to a point of the explorer's path and back, learning across
// cycles. Checks, per seed and excursion: ‖ẽ_r‖ <= ẽ_r,I when the target is reached (the first
// tick of u2), ‖ẽ_r‖ <= ẽ_r,M until back in F, no return late. With online rates the budgets grow
// as the bound on ‖W̃‖ shrinks, and the bound holds; with the printed rates (which presume a
// learned network) the bounds hold once their premise does; a negative control (k_CL = 0, a wrong
// Ŵ(0), rates as if learned) finds violations; a seed's run is bit-identical when repeated.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "../support/relay_setup.hpp"
#include "dwell/learning/basis.hpp"
#include "dwell/sim/simulation.hpp"
#include "dwell/supervisor/supervisor.hpp"

namespace dwell::sim {
namespace {

using supervisor::RelayDesignConfig;
using supervisor::RelayRatesMode;
using testing::RelayExcursion;

SimulationResult Simulated(const RelayDesignConfig& c, const models::Drift& drift, std::uint64_t seed,
                           double duration_s) {
  supervisor::Supervisor sup(supervisor::MakeRelayDesign(c), testing::kRelayFeedbackTimeoutS);
  const Vec x0 = Vec::Zero(3);
  SimulationResult r = Simulate(testing::RelaySimulationConfig(c, seed, duration_s), drift, c.trajectory->region(),
                                sup, x0, x0);
  EXPECT_FALSE(r.divergence.diverged) << r.divergence.Message();
  return r;
}

std::vector<RelayExcursion> Complete(const std::vector<RelayExcursion>& xs) {
  std::vector<RelayExcursion> out;
  for (const RelayExcursion& e : xs) {
    if (e.back_s >= 0.0) out.push_back(e);
  }
  return out;
}

/// Theorem 5.1's guarantees on one excursion, as the simulator measures them.
void ExpectSafe(const RelayExcursion& e, const RelayDesignConfig& c) {
  SCOPED_TRACE(::testing::Message() << "excursion at t_u = " << e.exit_s << " s");
  ASSERT_GE(e.target_s, 0.0) << "the target was not reached before the return";
  EXPECT_LE(e.target_s - e.exit_s, e.budgets.to_target_s + 1e-9) << "the target reached after its budget";
  EXPECT_LE(e.etilde_at_target, c.etilde_I);
  EXPECT_LE(e.peak_etilde, c.etilde_M);
  EXPECT_LE(e.back_s - e.exit_s, e.budgets.in_F_by_s) << "returned late";
}

int Violations(const std::vector<RelayExcursion>& xs, const RelayDesignConfig& c) {
  int v = 0;
  for (const RelayExcursion& e : xs) {
    v += e.etilde_at_target > c.etilde_I ? 1 : 0;
    v += e.peak_etilde > c.etilde_M ? 1 : 0;
    v += e.back_s < 0.0 || e.back_s - e.exit_s > e.budgets.in_F_by_s ? 1 : 0;
  }
  return v;
}

/// δ_r^u of (5-46) with the true weight error (the largest over the excursion) in place of its bound.
double DeltaWithTrueWeightError(const RelayExcursion& e, const RelayDesignConfig& c) {
  const learning::TanhBasis basis(c.basis);
  return e.max_weight_error * (basis.lipschitz_constant() * e.ehat_at_exit + basis.sup_norm_bound()) + c.eps_bar +
         c.d_bar_r;
}

TEST(RelaySimulation, FlyRelayIsTheSimulatorsLoop) {
  const RelayDesignConfig c = testing::RelayConfig(true);
  const Eigen::MatrixXd W = testing::TrueWeights(c.basis.neurons + 1);
  const auto drift = testing::TrueDrift(c, W, true);
  const SimulationResult sim = Simulated(c, *drift, 7, 40.0);
  const testing::RelayFlight flight = testing::FlyRelay(c, *drift, W, 7, 40.0);
  const auto& cols = sim.series.columns;
  const auto x0 = static_cast<std::size_t>(std::find(cols.begin(), cols.end(), "x_0") - cols.begin());
  ASSERT_EQ(flight.x.size(), 3 * sim.series.rows());
  for (std::size_t row = 0; row < sim.series.rows(); ++row) {
    for (std::size_t i = 0; i < 3; ++i) {
      ASSERT_EQ(flight.x[3 * row + i], sim.series.values[row * cols.size() + x0 + i]) << "row " << row;
    }
  }
  EXPECT_GE(flight.excursions.size(), 1u);
}

// The printed pair (λ_r^u, δ_r^u) ≈ (0.0310, 0.0257) is a valid bound in (5-40)/(5-46) only if
// c1 = ‖W‖ Lip σ <= λ_r^u and ‖W̃(t_u)‖ (c2 ‖ê_r(t_u)‖ + c3) + ε̄ + d̄_r <= δ_r^u: a network that has
// learned a small drift. So: W in the span, ‖W‖ Lip σ = 0.8 λ_r^u, Ŵ(0) = W, and the premise is
// checked with the true W̃ at every excursion before its bounds are.
TEST(RelaySimulation, PrintedRatesKeepTheBoundsOnceTheNetworkHasLearned) {
  RelayDesignConfig c = testing::RelayConfig(false);
  c.rates = RelayRatesMode::kPrinted;
  const learning::TanhBasis basis(c.basis);
  const theory::RelayRates printed = theory::PrintedRelayRates();
  const Eigen::MatrixXd W =
      testing::TrueWeights(c.basis.neurons + 1, 0.8 * printed.lambda_r_u / basis.lipschitz_constant());
  ASSERT_LE(W.norm() * basis.lipschitz_constant(), printed.lambda_r_u);  // c1 <= λ_r^u
  c.initial_weights = W;
  const auto drift = testing::TrueDrift(c, W, false);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    const auto xs = Complete(testing::FlyRelay(c, *drift, W, seed, 90.0).excursions);
    EXPECT_GE(xs.size(), 3u);
    for (const RelayExcursion& e : xs) {
      EXPECT_NEAR(e.budgets.to_target_s, 6.97, 1e-9);  // the text's budgets (§5.5)
      EXPECT_NEAR(e.budgets.in_F_by_s, 17.56, 1e-9);
      ASSERT_LE(DeltaWithTrueWeightError(e, c), printed.delta_r_u) << "the printed rates' premise";
      ExpectSafe(e, c);
    }
  }
}

// Outside the span ε̄ + d̄_r = 0.0241 leaves 0.0016 of the printed δ_r^u for ‖W̃‖ (c2 ‖ê_r‖ + c3):
// ‖W̃‖ <= 0.0009, while ICL converges to the least-squares fit over F, ≈ 0.014 away from the W of
// (5-23). The printed rates are then no bound this setup can certify (docs/FIDELITY.md).
TEST(RelaySimulation, PrintedRatesHaveNoValidPremiseOutsideTheSpan) {
  RelayDesignConfig c = testing::RelayConfig(true);
  c.rates = RelayRatesMode::kPrinted;
  const Eigen::MatrixXd W = testing::TrueWeights(c.basis.neurons + 1);
  c.initial_weights = W;
  const auto drift = testing::TrueDrift(c, W, true);
  const auto xs = Complete(testing::FlyRelay(c, *drift, W, 1, 90.0).excursions);
  ASSERT_GE(xs.size(), 2u);
  EXPECT_GT(DeltaWithTrueWeightError(xs.back(), c), theory::PrintedRelayRates().delta_r_u);
}

// Online rates: before T the worst case ‖W̃‖ <= W̄ gives budgets of ~0.1 s and the relay circles
// in F; after T the bound of (5-43)/(5-45) shrinks, the relay leaves as soon as the budget to be
// back in F reaches min_excursion_s, and each later exit gets a budget at least as long.
TEST(RelaySimulation, OnlineBudgetsGrowAsTheWeightErrorBoundShrinks) {
  for (const bool out_of_span : {false, true}) {
    const RelayDesignConfig c = testing::RelayConfig(out_of_span);
    const Eigen::MatrixXd W = testing::TrueWeights(c.basis.neurons + 1);
    const auto drift = testing::TrueDrift(c, W, out_of_span);
    for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
      SCOPED_TRACE(::testing::Message() << (out_of_span ? "outside the span" : "in the span") << ", seed " << seed);
      const auto xs = Complete(testing::FlyRelay(c, *drift, W, seed, 120.0).excursions);
      ASSERT_GE(xs.size(), 5u);
      std::printf("%s seed %llu: budget to be back in F per excursion:", out_of_span ? "outside" : "in span",
                  static_cast<unsigned long long>(seed));
      for (const RelayExcursion& e : xs) std::printf(" %.2f", e.budgets.in_F_by_s);
      std::printf(" s; bound on |W_tilde| %.3f -> %.3f\n", xs.front().weight_error_bound,
                  xs.back().weight_error_bound);
      EXPECT_GE(xs.front().budgets.in_F_by_s, c.min_excursion_s);
      for (std::size_t i = 0; i < xs.size(); ++i) {
        ExpectSafe(xs[i], c);
        EXPECT_LE(xs[i].max_weight_error, xs[i].weight_error_bound) << "the bound on |W_tilde| (5-45)";
        if (i > 0) {
          EXPECT_GE(xs[i].budgets.in_F_by_s, xs[i - 1].budgets.in_F_by_s - 0.05);
        }
      }
      EXPECT_GT(xs.back().budgets.in_F_by_s, 1.2 * xs.front().budgets.in_F_by_s);
      EXPECT_LT(xs.back().weight_error_bound, xs.front().weight_error_bound);
    }
  }
}

TEST(RelaySimulation, NegativeControlWithoutLearningAndRatesAsIfLearnedFindsViolations) {
  RelayDesignConfig c = testing::RelayConfig(false);
  const Eigen::MatrixXd W = testing::TrueWeights(c.basis.neurons + 1);
  c.gains.concurrent_learning_gain = 0.0;
  c.gains.learning_rate = 1e-6 * Eigen::MatrixXd::Identity(c.basis.neurons + 1, c.basis.neurons + 1);
  c.initial_weights = -10.0 * W;  // wrong: ‖W̃(0)‖ = 11 ‖W‖
  c.assumed_weight_error = 0.0;   // (5-46) as if learned
  const auto drift = testing::TrueDrift(c, W, false);
  int violations = 0, excursions = 0;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const auto xs = testing::FlyRelay(c, *drift, W, seed, 60.0).excursions;
    excursions += static_cast<int>(xs.size());
    violations += Violations(xs, c);
  }
  EXPECT_GT(excursions, 0);
  EXPECT_GT(violations, 0);
}

TEST(RelaySimulation, BitIdenticalPerSeed) {
  const RelayDesignConfig c = testing::RelayConfig(true);
  const auto drift = testing::TrueDrift(c, testing::TrueWeights(c.basis.neurons + 1), true);
  const SimulationResult a = Simulated(c, *drift, 7, 30.0), b = Simulated(c, *drift, 7, 30.0),
                         other = Simulated(c, *drift, 8, 30.0);
  EXPECT_EQ(a.series.values, b.series.values);
  EXPECT_NE(a.series.values, other.series.values);
}

}  // namespace
}  // namespace dwell::sim
