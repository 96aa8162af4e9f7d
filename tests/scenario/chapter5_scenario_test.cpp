// Chapter 5's relay scenarios (design: chapter5-relay): the built-ins load with
// §5.5's values and the test setup's choices (tests/support/relay_setup.hpp);
// bad input is one line naming the file, the line, the key, the value and the
// rule; a run goes through sim::Simulate with the relay's per-excursion report,
// seeded; over 16 seeds per variant Theorem 5.1's bounds hold with online
// rates, and a negative control finds violations.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../support/relay_setup.hpp"
#include "dwell/error.hpp"
#include "dwell/learning/basis.hpp"
#include "dwell/scenario/scenario.hpp"
#include "dwell/sim/run_output.hpp"
#include "dwell/theory/relay_budget.hpp"

namespace dwell::scenario {
namespace {

constexpr const char* kInSpan = "ch5-relay-learning";
constexpr const char* kOutOfSpan = "ch5-relay-learning-out-of-span";

std::string Builtin(const std::string& name) {
  for (const auto& b : BuiltinScenarios()) {
    if (b.name == name) return std::string(b.text);
  }
  ADD_FAILURE() << "no built-in " << name;
  return {};
}

/// The one-line message of loading ch5-relay-learning with `overrides`, or "(loaded)".
std::string ErrorWith(const std::vector<std::string>& overrides) {
  try {
    ParseScenario(Builtin(kInSpan), "ch5.yaml", overrides);
  } catch (const InvalidParameter& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    return what;
  }
  return "(loaded)";
}

TEST(Chapter5Scenario, TheBuiltinsReadSection55AndTheTestSetup) {
  for (const bool out_of_span : {false, true}) {
    SCOPED_TRACE(out_of_span ? kOutOfSpan : kInSpan);
    const Scenario s = LoadScenario(out_of_span ? kOutOfSpan : kInSpan);
    EXPECT_EQ(s.design, "chapter5-relay");
    ASSERT_TRUE(s.relay.has_value());
    EXPECT_FALSE(s.unicycle.has_value());
    EXPECT_EQ(s.dim, 3);
    EXPECT_EQ(s.model, nullptr);  // the relay's model is its network
    ASSERT_NE(s.plant, nullptr);
    EXPECT_EQ(s.relay->variant, out_of_span ? "out_of_span" : "in_span");
    // The test setup's design, field by field (relay_setup.cpp keeps it for the design's own tests).
    const supervisor::RelayDesignConfig expected = testing::RelayConfig(out_of_span);
    const supervisor::RelayDesignConfig& c = s.relay->design;
    EXPECT_EQ(c.basis.neurons, expected.basis.neurons);
    EXPECT_EQ(c.basis.seed, expected.basis.seed);
    EXPECT_EQ(c.basis.input_scale, expected.basis.input_scale);
    EXPECT_EQ(c.basis.bias_scale, expected.basis.bias_scale);
    EXPECT_EQ(c.gains.learning_rate, expected.gains.learning_rate);
    EXPECT_EQ(c.gains.weight_bound, 2.0);                 // W̄ (§5.5)
    EXPECT_EQ(c.gains.concurrent_learning_gain, 0.7);     // k_CL (§5.5)
    EXPECT_EQ(c.stack.capacity, expected.stack.capacity);
    EXPECT_EQ(c.stack.window_s, expected.stack.window_s);
    EXPECT_EQ(c.stack.excitation_threshold, expected.stack.excitation_threshold);
    EXPECT_EQ(c.k_r, expected.k_r);                       // 0.8 I3 (§5.5)
    EXPECT_EQ(c.epsilon, 0.01);
    EXPECT_EQ(c.d_bar_r, 0.01);                           // auto: the disturbance's bound
    EXPECT_EQ(c.eps_bar, expected.eps_bar);               // auto: 0, or 0.01 √2 outside the span
    EXPECT_EQ(c.etilde_I, 0.2);
    EXPECT_EQ(c.etilde_M, 0.6);
    EXPECT_EQ(c.rates, supervisor::RelayRatesMode::kOnline);
    EXPECT_EQ(c.min_inside_s, expected.min_inside_s);
    EXPECT_EQ(c.min_excursion_s, expected.min_excursion_s);
    EXPECT_EQ(c.max_excursion_s, expected.max_excursion_s);
    EXPECT_EQ(c.exit_threshold, expected.exit_threshold);
    EXPECT_EQ(c.trajectory->options().cushion_depth_m, 0.6);  // auto: ẽ_r,M
    EXPECT_EQ(c.trajectory->options().partition_weights, expected.trajectory->options().partition_weights);
    EXPECT_EQ(c.trajectory->options().intermediate_scale, 0.8);
    EXPECT_EQ(s.relay->feedback_timeout_s, testing::kRelayFeedbackTimeoutS);
    EXPECT_EQ(s.simulation.control_period_s, testing::kRelayControlPeriodS);
    EXPECT_EQ(s.relay->true_weights, testing::TrueWeights(c.basis.neurons + 1));
    // f = Wᵀσ(x) (+ the residual) at a point, as the simulator evaluates it.
    const learning::TanhBasis basis(c.basis);
    Vec x(3), f(3);
    x << 0.3, -0.2, 0.1;
    learning::BasisVec sigma;
    basis.Evaluate(x, sigma);
    s.plant->Evaluate(x, 0.0, f);
    const Eigen::Vector3d expected_f =
        s.relay->true_weights.transpose() * Eigen::VectorXd(sigma) +
        (out_of_span ? Eigen::Vector3d(0.01 * std::sin(3.0 * x[1]), 0.01 * std::sin(3.0 * x[0]), 0.0)
                     : Eigen::Vector3d::Zero());
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(f[i], expected_f[i], 1e-15);
    EXPECT_TRUE(s.region->Contains(s.x0));
    EXPECT_EQ(s.metadata.at("design"), "chapter5-relay");
    EXPECT_EQ(s.metadata.at("condition"), "thm5.1");
    EXPECT_EQ(s.metadata.at("region").at("geometry").at("radius"), 0.6);
    EXPECT_EQ(s.metadata.at("path").at("geometry").at("radius"), 1.8);
    EXPECT_EQ(s.metadata.at("plant").at("variant"), out_of_span ? "out_of_span" : "in_span");
    EXPECT_EQ(s.metadata.at("learning").at("stack_size"), 20);
    EXPECT_EQ(MakeSupervisor(s).design().info().name, "chapter5-relay");
  }
}

// GIVEN networks larger than a state (L + 1 > 6 rows of Γ, up to kMaxNeurons),
// with Γ as a number and as a diagonal THEN they load with Γ of L + 1 rows
// (Γ was read into a matrix of at most 6 × 6: found by fuzz/scenario_fuzz).
TEST(Chapter5Scenario, ANetworkLargerThanAStateReadsItsWholeLearningRate) {
  for (const int neurons : {5, 6, 8, learning::kMaxNeurons}) {
    SCOPED_TRACE(neurons);
    const std::string L = "learning.neurons=" + std::to_string(neurons);
    const Scenario s = LoadScenario(kInSpan, {L, "learning.stack_size=40"});
    const Eigen::MatrixXd& gamma = s.relay->design.gains.learning_rate;
    ASSERT_EQ(gamma.rows(), neurons + 1);
    EXPECT_EQ(gamma, 0.05 * Eigen::MatrixXd::Identity(neurons + 1, neurons + 1));
    std::string diagonal = "learning.gamma=[";
    for (int i = 0; i <= neurons; ++i) diagonal += (i ? ", " : "") + std::to_string(i + 1);
    const Scenario d = LoadScenario(kInSpan, {L, "learning.stack_size=40", diagonal + "]"});
    EXPECT_EQ(d.relay->design.gains.learning_rate(neurons, neurons), neurons + 1.0);
  }
}

TEST(Chapter5Scenario, TheDesignFollowsTheConditionAndRefusesAMismatch) {
  // Without `design:` the condition thm5.1 infers it.
  std::string text = Builtin(kInSpan);
  const auto at = text.find("design: chapter5-relay\n");
  ASSERT_NE(at, std::string::npos);
  text.erase(at, std::string("design: chapter5-relay\n").size());
  EXPECT_EQ(ParseScenario(text, "ch5.yaml").design, "chapter5-relay");
  EXPECT_NE(ErrorWith({"dwell.condition=thm4.1"}).find("dwell.condition = thm4.1; expected one of: thm5.1"),
            std::string::npos)
      << ErrorWith({"dwell.condition=thm4.1"});
  // A holonomic design reads its own sections: the file is refused, in one line.
  EXPECT_NE(ErrorWith({"design=chapter4-reset"}), "(loaded)");
}

TEST(Chapter5Scenario, BadInputIsOneLineNamingTheKeyTheValueAndTheRule) {
  struct Case {
    std::vector<std::string> overrides;
    std::vector<std::string> expected;  // substrings
  };
  const std::vector<Case> cases = {
      // The list: N, Δt, L, W̄ zero / negative / non-finite; Γ not positive definite; λ̲ out of reach.
      {{"learning.stack_size=0"}, {"ch5.yaml:", "learning.stack_size = 0", ">= 1"}},
      {{"learning.stack_size=-3"}, {"learning.stack_size = -3", ">= 1"}},
      {{"learning.stack_size=.inf"}, {"learning.stack_size", "finite"}},
      {{"learning.stack_size=2"}, {"learning.stack_size = 2", "3..1024", "L + 1 = 3"}},
      {{"learning.window_s=0"}, {"learning.window_s = 0", "> 0"}},
      {{"learning.window_s=-1"}, {"learning.window_s = -1", "> 0"}},
      {{"learning.window_s=.nan"}, {"learning.window_s", "finite"}},
      {{"learning.neurons=0"}, {"learning.neurons = 0", ">= 1"}},
      {{"learning.neurons=-2"}, {"learning.neurons = -2", ">= 1"}},
      {{"learning.neurons=.inf"}, {"learning.neurons", "finite"}},
      {{"learning.neurons=33", "learning.stack_size=40"}, {"learning.neurons = 33", "1..32"}},
      {{"learning.weight_bound=0"}, {"learning.weight_bound = 0", "> 0"}},
      {{"learning.weight_bound=-2"}, {"learning.weight_bound = -2", "> 0"}},
      {{"learning.weight_bound=.inf"}, {"learning.weight_bound", "finite"}},
      {{"learning.gamma=0"}, {"learning.gamma", "positive definite"}},
      {{"learning.gamma=[0.05, -0.05, 0.05]"}, {"learning.gamma", "-0.05", "positive definite"}},
      {{"learning.gamma=[[0.05, 0.01, 0], [0.01, 0.05, 0], [0, 0, 0.05]]"}, {"learning.gamma", "not diagonal"}},
      {{"learning.gamma=[0.05, 0.05]"}, {"learning.gamma", "3 numbers"}},
      {{"learning.excitation_threshold=20"}, {"learning.excitation_threshold = 20", "< stack_size · window_s² = 20"}},
      {{"learning.excitation_threshold=0"}, {"learning.excitation_threshold = 0", "> 0"}},
      {{"learning.k_cl=-0.7"}, {"learning.k_cl = -0.7", ">= 0"}},
      {{"learning.initial_weights=truth", "learning.initial_weights_scale=1000"},
       {"learning.initial_weights_scale = 1000", "learning.weight_bound = 2"}},
      {{"learning.initial_weights=random"}, {"learning.initial_weights", "zero", "truth"}},
      {{"learning.typo=1"}, {"unknown key learning.typo"}},
      {{"controller.k_r=[[0.8, 0.1, 0], [0, 0.8, 0], [0, 0, 0.8]]"}, {"controller.k_r = [[0.8, 0.1, 0], [0, 0.8, 0], [0, 0, 0.8]]", "symmetric positive definite"}},
      {{"controller.k_r=-0.8"}, {"controller.k_r = [[-0.8, 0, 0]", "symmetric positive definite"}},
      {{"controller.epsilon=2"}, {"controller.epsilon = 2", "in (0, 1]"}},
      {{"dwell.etilde_I=0.7"}, {"dwell.etilde_I = 0.7", "< dwell.etilde_M = 0.6"}},
      {{"dwell.relay_rates=fast"}, {"dwell.relay_rates", "online", "printed"}},
      {{"dwell.relay_rates=printed", "dwell.printed_to_target_s=1"}, {"dwell.printed_to_target_s"}},
      {{"dwell.weight_error_factor=0.5"}, {"dwell.weight_error_factor = 0.5", ">= 1"}},
      {{"dwell.assumed_weight_error=-1"}, {"dwell.assumed_weight_error = -1", ">= 0"}},
      {{"plant.variant=nonlinear"}, {"plant.variant", "in_span", "out_of_span"}},
      {{"plant.weight_norm=0"}, {"plant.weight_norm = 0", "> 0"}},
      {{"planner.cushion_depth=0.9"}, {"planner.cushion_depth = 0.9", "largest cushion 0.6"}},
      {{"planner.max_excursion_s=1"}, {"max_excursion_s = 1", "min_excursion_s = 2"}},
      {{"odometry.enabled=true"}, {"odometry.enabled", "expected false for design chapter5-relay"}},
      {{"state_dim=2"}, {"state_dim = 2; expected 3"}},
      {{"initial.x=[1, 0, 0]"}, {"initial.x", "outside the feedback region"}},
  };
  for (const Case& c : cases) {
    const std::string message = ErrorWith(c.overrides);
    SCOPED_TRACE(c.overrides.front());
    EXPECT_NE(message, "(loaded)");
    for (const std::string& part : c.expected) EXPECT_NE(message.find(part), std::string::npos) << message;
  }
}

TEST(Chapter5Scenario, AutoBoundsFollowTheVariantAndTheDisturbance) {
  const Scenario s = ParseScenario(Builtin(kOutOfSpan), "ch5.yaml",
                                   {"plant.residual_amplitude=0.02", "disturbance.bound=0.03"});
  EXPECT_DOUBLE_EQ(s.relay->design.eps_bar, 0.02 * std::sqrt(2.0));  // ‖a [sin, sin, 0]‖ <= a√2
  EXPECT_EQ(s.relay->design.d_bar_r, 0.03);
  const Scenario given = ParseScenario(Builtin(kInSpan), "ch5.yaml", {"dwell.eps_bar=0.005", "dwell.d_bar_r=0.02"});
  EXPECT_EQ(given.relay->design.eps_bar, 0.005);
  EXPECT_EQ(given.relay->design.d_bar_r, 0.02);
  EXPECT_FALSE(given.relay->design.assumed_weight_error.has_value());
  const Scenario assumed = ParseScenario(Builtin(kInSpan), "ch5.yaml", {"dwell.assumed_weight_error=0"});
  ASSERT_TRUE(assumed.relay->design.assumed_weight_error.has_value());
  EXPECT_EQ(*assumed.relay->design.assumed_weight_error, 0.0);
  const Scenario wrong = ParseScenario(Builtin(kInSpan), "ch5.yaml",
                                       {"learning.initial_weights=truth", "learning.initial_weights_scale=-10"});
  EXPECT_EQ(wrong.relay->design.initial_weights, -10.0 * wrong.relay->true_weights);
}

/// One seed's run of a built-in with `overrides`.
sim::SimulationResult RunBuiltin(const char* name, std::uint64_t seed, std::vector<std::string> overrides = {}) {
  overrides.push_back("seed=" + std::to_string(seed));
  sim::SimulationResult r = RunScenario(ParseScenario(Builtin(name), std::string(name) + ".yaml", overrides));
  EXPECT_FALSE(r.divergence.diverged) << r.divergence.Message();
  return r;
}

TEST(Chapter5Scenario, ARunGoesThroughTheSimulatorWithTheRelayReportAndIsSeeded) {
  const std::vector<std::string> shorter = {"duration_s=40"};
  const sim::SimulationResult a = RunBuiltin(kOutOfSpan, 7, shorter), b = RunBuiltin(kOutOfSpan, 7, shorter),
                              other = RunBuiltin(kOutOfSpan, 8, shorter);
  EXPECT_EQ(a.metrics.ticks, 4001);
  EXPECT_EQ(a.metrics.upper_bound, 0.6);  // ẽ_r,M bounds V_r̃ = ‖ẽ_r‖ (5-37)
  EXPECT_EQ(a.series.values, b.series.values);
  EXPECT_NE(a.series.values, other.series.values);
  ASSERT_TRUE(a.relay.has_value());
  ASSERT_TRUE(b.relay.has_value());
  ASSERT_FALSE(a.relay->excursions.empty());
  ASSERT_EQ(a.relay->excursions.size(), b.relay->excursions.size());
  for (std::size_t i = 0; i < a.relay->excursions.size(); ++i) {
    EXPECT_EQ(a.relay->excursions[i].exit_s, b.relay->excursions[i].exit_s);
    EXPECT_EQ(a.relay->excursions[i].max_weight_error, b.relay->excursions[i].max_weight_error);
    EXPECT_EQ(a.relay->excursions[i].budgets.in_F_by_s, b.relay->excursions[i].budgets.in_F_by_s);
  }
  EXPECT_EQ(a.relay->etilde_I, 0.2);
  EXPECT_EQ(a.relay->etilde_M, 0.6);
  EXPECT_EQ(a.relay->run_end_s, 40.0);
  // Other designs have no relay report.
  EXPECT_FALSE(RunScenario(LoadScenario("ch4-reset", {"duration_s=5"})).relay.has_value());
}

TEST(Chapter5Scenario, TheRunDirectoryKeepsTheExcursionsAndSummarisesThem) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("dwell-ch5-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const Scenario s = ParseScenario(Builtin(kInSpan), "ch5.yaml", {"duration_s=50"});
  const sim::SimulationResult r = RunScenario(s);
  ASSERT_TRUE(r.relay.has_value());
  sim::WriteRunDirectory(dir, r, s.metadata, s.yaml);
  std::ifstream csv_in(dir / "relay_excursions.csv");
  ASSERT_TRUE(csv_in);
  std::stringstream csv;
  csv << csv_in.rdbuf();
  EXPECT_EQ(csv.str(), sim::RelayReportToCsv(*r.relay));
  EXPECT_EQ(csv.str().rfind("excursion,exit_s,lambda_r_u,delta_r_u,budget_to_target_s,budget_in_F_s,", 0), 0u);
  std::size_t rows = 0;
  for (char ch : csv.str()) rows += ch == '\n' ? 1 : 0;
  EXPECT_EQ(rows, r.relay->excursions.size() + 1);
  std::ifstream json_in(dir / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(json_in);
  EXPECT_EQ(summary.at("files").at("relay_excursions"), "relay_excursions.csv");
  const nlohmann::json& relay = summary.at("relay");
  EXPECT_EQ(relay.at("excursions"), static_cast<int>(r.relay->excursions.size()));
  EXPECT_EQ(relay.at("violations"), 0);
  EXPECT_EQ(relay.at("first_exit").at("budget_in_F_s"), r.relay->excursions.front().budgets.in_F_by_s);
  EXPECT_EQ(relay.at("last_exit").at("weight_error_bound"), r.relay->excursions.back().weight_error_bound);
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
  }
  fs::remove_all(dir);
}

/// Seeds per variant of the Monte-Carlo test below: 16, or DWELL_RELAY_SEEDS (a positive integer;
/// tests/scenario/CMakeLists.txt registers the 1000-seed run).
std::uint64_t RelaySeeds() {
  const char* text = std::getenv("DWELL_RELAY_SEEDS");
  if (text == nullptr) return 16;
  char* end = nullptr;
  const unsigned long long seeds = std::strtoull(text, &end, 10);
  if (*text == '\0' || *end != '\0' || seeds == 0 || seeds > 1000000) {
    ADD_FAILURE() << "DWELL_RELAY_SEEDS=" << text << ": expected an integer in 1..1000000";
    return 0;
  }
  return seeds;
}

// GIVEN either built-in with online rates WHEN seeds 1..16 (1..1000: DWELL_RELAY_SEEDS) THEN
// ‖ẽ_r‖ <= ẽ_r,I when the target is reached and <= ẽ_r,M until back in F, no return late, and the
// true ‖W̃‖ within the design's bound.
TEST(Chapter5Scenario, GivenEitherVariantWithOnlineRatesThenTheorem51HoldsOnEveryExcursion) {
  const std::uint64_t seeds = RelaySeeds();
  long excursions = 0;
  double worst_target = 0.0, worst_peak = 0.0, worst_return = 0.0;  // each against its bound
  for (const char* name : {kInSpan, kOutOfSpan}) {
    for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
      SCOPED_TRACE(::testing::Message() << name << " seed " << seed);
      const sim::SimulationResult r = RunBuiltin(name, seed);
      ASSERT_TRUE(r.relay.has_value());
      const sim::RelayReport& report = *r.relay;
      ASSERT_GE(report.excursions.size(), 5u);
      excursions += static_cast<long>(report.excursions.size());
      EXPECT_TRUE(report.excited);
      EXPECT_EQ(report.Violations(), 0);
      for (const sim::RelayExcursionReport& e : report.excursions) {
        SCOPED_TRACE(::testing::Message() << "excursion at t_u = " << e.exit_s << " s");
        if (e.back()) {
          ASSERT_GE(e.target_s, 0.0) << "back in F without reaching the target";
          EXPECT_LE(e.etilde_at_target, report.etilde_I);
          EXPECT_LE(e.back_s - e.exit_s, e.budgets.in_F_by_s) << "returned late";
          worst_target = std::max(worst_target, e.etilde_at_target / report.etilde_I);
          worst_return = std::max(worst_return, (e.back_s - e.exit_s) / e.budgets.in_F_by_s);
        }
        EXPECT_LE(e.peak_etilde, report.etilde_M);
        worst_peak = std::max(worst_peak, e.peak_etilde / report.etilde_M);
        EXPECT_LE(e.max_weight_error, e.weight_error_bound) << "the bound on |W_tilde| (5-45)";
      }
      // The budgets grow as the bound on ‖W̃‖ shrinks: the first exit waits for min_excursion_s, each later
      // one gets at least about as long, the last one much longer.
      const std::vector<sim::RelayExcursionReport>& xs = report.excursions;
      EXPECT_GE(xs.front().budgets.in_F_by_s, 2.0);  // planner.min_excursion_s
      for (std::size_t i = 1; i < xs.size(); ++i) {
        EXPECT_GE(xs[i].budgets.in_F_by_s, xs[i - 1].budgets.in_F_by_s - 0.05) << "excursion " << i + 1;
      }
      EXPECT_GT(xs.back().budgets.in_F_by_s, 1.2 * xs.front().budgets.in_F_by_s);
      EXPECT_LT(xs.back().weight_error_bound, xs.front().weight_error_bound);
      EXPECT_EQ(r.metrics.violations(), 0);
    }
  }
  std::cout << "[ relay    ] " << 2 * seeds << " runs, " << excursions << " excursions checked; worst |e_tilde| at "
            << "the target / e_tilde_I " << worst_target << ", worst peak / e_tilde_M " << worst_peak
            << ", worst time out / budget " << worst_return << "\n";
}

// With `dwell.relay_rates: printed` every exit gets the text's budgets (§5.5).
TEST(Chapter5Scenario, PrintedRatesGiveTheTextsBudgets) {
  const sim::SimulationResult r = RunBuiltin(kInSpan, 1, {"dwell.relay_rates=printed", "duration_s=60"});
  ASSERT_TRUE(r.relay.has_value());
  ASSERT_GE(r.relay->excursions.size(), 2u);
  const theory::RelayRates printed = theory::PrintedRelayRates();
  for (const sim::RelayExcursionReport& e : r.relay->excursions) {
    EXPECT_NEAR(e.budgets.to_target_s, 6.97, 1e-9);
    EXPECT_NEAR(e.budgets.in_F_by_s, 17.56, 1e-9);
    EXPECT_EQ(e.rates.lambda_r_u, printed.lambda_r_u);
    EXPECT_EQ(e.rates.delta_r_u, printed.delta_r_u);
  }
  EXPECT_NEAR(printed.lambda_r_u, 0.0310, 5e-5);
  EXPECT_NEAR(printed.delta_r_u, 0.0257, 5e-5);
}

// Negative control: no concurrent learning (k_CL = 0, Γ tiny), a wrong Ŵ(0) = −10 W and (5-46) with
// ‖W̃‖ = 0 (rates as if learned): the bounds are violated.
TEST(Chapter5Scenario, NegativeControlWithoutLearningAndRatesAsIfLearnedFindsViolations) {
  const std::vector<std::string> control = {"learning.k_cl=0", "learning.gamma=1e-6", "learning.initial_weights=truth",
                                            "learning.initial_weights_scale=-10", "dwell.assumed_weight_error=0",
                                            "duration_s=60"};
  int violations = 0, excursions = 0;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const sim::SimulationResult r = RunBuiltin(kInSpan, seed, control);
    ASSERT_TRUE(r.relay.has_value());
    excursions += static_cast<int>(r.relay->excursions.size());
    violations += r.relay->Violations();
  }
  EXPECT_GT(excursions, 0);
  EXPECT_GT(violations, 0);
}

}  // namespace
}  // namespace dwell::scenario
