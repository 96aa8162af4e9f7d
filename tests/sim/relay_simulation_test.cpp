// §5.5's relay through the simulator's closed loop, loaded from the built-in scenarios
// ch5-relay-learning (true drift in the span of the basis) and ch5-relay-learning-out-of-span:
// sim::Simulate with a RelayObserver, which reads the design's learning state at every tick to
// report the true weight error per excursion (sim/relay_report.hpp). Checks here: the observer
// does not change the run; with the printed rates (which presume a learned network) the bounds
// hold once their premise does, and outside the span that premise cannot hold. The online rates
// over 16 seeds per variant, the negative control and the seeding are in
// tests/scenario/chapter5_scenario_test.cpp.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cstdint>
#include <string>
#include <vector>

#include "dwell/learning/basis.hpp"
#include "dwell/scenario/scenario.hpp"
#include "dwell/sim/relay_observer.hpp"
#include "dwell/sim/simulation.hpp"
#include "dwell/theory/relay_budget.hpp"

namespace dwell::sim {
namespace {

using supervisor::RelayDesignConfig;

scenario::Scenario Load(bool out_of_span, std::vector<std::string> overrides) {
  return scenario::LoadScenario(out_of_span ? "ch5-relay-learning-out-of-span" : "ch5-relay-learning", overrides);
}

std::vector<RelayExcursionReport> Complete(const RelayReport& report) {
  std::vector<RelayExcursionReport> out;
  for (const RelayExcursionReport& e : report.excursions) {
    if (e.back()) out.push_back(e);
  }
  return out;
}

/// Theorem 5.1's guarantees on one excursion, as the simulator measures them.
void ExpectSafe(const RelayExcursionReport& e, const RelayDesignConfig& c) {
  SCOPED_TRACE(::testing::Message() << "excursion at t_u = " << e.exit_s << " s");
  ASSERT_GE(e.target_s, 0.0) << "the target was not reached before the return";
  EXPECT_LE(e.target_s - e.exit_s, e.budgets.to_target_s + 1e-9) << "the target reached after its budget";
  EXPECT_LE(e.etilde_at_target, c.etilde_I);
  EXPECT_LE(e.peak_etilde, c.etilde_M);
  EXPECT_LE(e.back_s - e.exit_s, e.budgets.in_F_by_s) << "returned late";
}

/// δ_r^u of (5-46) with the true weight error (the largest over the excursion) in place of its bound.
double DeltaWithTrueWeightError(const RelayExcursionReport& e, const RelayDesignConfig& c) {
  const learning::TanhBasis basis(c.basis);
  return e.max_weight_error * (basis.lipschitz_constant() * e.ehat_at_exit + basis.sup_norm_bound()) + c.eps_bar +
         c.d_bar_r;
}

TEST(RelaySimulation, TheObserverDoesNotChangeTheRun) {
  const scenario::Scenario s = Load(true, {"duration_s=40", "output.record_every=1", "seed=7"});
  supervisor::Supervisor plain = scenario::MakeSupervisor(s), observed = scenario::MakeSupervisor(s);
  const SimulationResult a = Simulate(s.simulation, *s.plant, *s.region, plain, s.x0, s.x_hat0);
  RelayObserver observer(observed, s.relay->true_weights, *s.region);
  const SimulationResult b = Simulate(s.simulation, *s.plant, *s.region, observed, s.x0, s.x_hat0, &observer);
  EXPECT_EQ(a.series.values, b.series.values);
  EXPECT_EQ(a.metrics.cycles, b.metrics.cycles);
  EXPECT_GE(observer.report().excursions.size(), 1u);
  EXPECT_EQ(observer.report().run_end_s, 40.0);
  // The report's exits are the cycle analysis' excursion starts.
  ASSERT_GE(a.cycles.size(), 1u);
  EXPECT_EQ(observer.report().excursions.front().exit_s, a.cycles.front().excursion_start_s);
}

TEST(RelaySimulation, TheObserverRefusesAnotherDesignAndWrongWeights) {
  const scenario::Scenario s = Load(false, {});
  const scenario::Scenario other = scenario::LoadScenario("ch4-reset");
  const supervisor::Supervisor relay = scenario::MakeSupervisor(s), chapter4 = scenario::MakeSupervisor(other);
  EXPECT_THROW(RelayObserver(chapter4, s.relay->true_weights, *s.region), std::invalid_argument);
  EXPECT_THROW(RelayObserver(relay, Eigen::MatrixXd::Zero(2, 3), *s.region), std::invalid_argument);
}

// The printed pair (λ_r^u, δ_r^u) ≈ (0.0310, 0.0257) is a valid bound in (5-40)/(5-46) only if
// c1 = ‖W‖ Lip σ <= λ_r^u and ‖W̃(t_u)‖ (c2 ‖ê_r(t_u)‖ + c3) + ε̄ + d̄_r <= δ_r^u: a network that has
// learned a small drift. So: W in the span, ‖W‖ Lip σ = 0.8 λ_r^u, Ŵ(0) = W, and the premise is
// checked with the true W̃ at every excursion before its bounds are.
TEST(RelaySimulation, PrintedRatesKeepTheBoundsOnceTheNetworkHasLearned) {
  const theory::RelayRates printed = theory::PrintedRelayRates();
  const double lip = learning::TanhBasis(Load(false, {}).relay->design.basis).lipschitz_constant();
  const double norm = 0.8 * printed.lambda_r_u / lip;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    const scenario::Scenario s =
        Load(false, {"dwell.relay_rates=printed", fmt::format("plant.weight_norm={:.17g}", norm),
                     "learning.initial_weights=truth", "duration_s=90", fmt::format("seed={}", seed)});
    const RelayDesignConfig& c = s.relay->design;
    ASSERT_LE(s.relay->true_weights.norm() * lip, printed.lambda_r_u);  // c1 <= λ_r^u
    const SimulationResult r = scenario::RunScenario(s);
    ASSERT_TRUE(r.relay.has_value());
    const auto xs = Complete(*r.relay);
    EXPECT_GE(xs.size(), 3u);
    for (const RelayExcursionReport& e : xs) {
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
  const scenario::Scenario s =
      Load(true, {"dwell.relay_rates=printed", "learning.initial_weights=truth", "duration_s=90"});
  const SimulationResult r = scenario::RunScenario(s);
  ASSERT_TRUE(r.relay.has_value());
  const auto xs = Complete(*r.relay);
  ASSERT_GE(xs.size(), 2u);
  EXPECT_GT(DeltaWithTrueWeightError(xs.back(), s.relay->design), theory::PrintedRelayRates().delta_r_u);
}

}  // namespace
}  // namespace dwell::sim
