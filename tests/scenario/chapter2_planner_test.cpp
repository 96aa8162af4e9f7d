// Chapter 2's online planner (`planner.hold_before_loss`,
// `planner.on_budget_exhausted`; supervisor/designs/unicycle_design.hpp),
// through the scenario loader and the unicycle loop: the defaults are the
// text; holding the path before a predicted loss brings V_σ(t_u) under V_T
// (2-34) at every loss where the text's first loss starts above it; turning
// toward the landmark once Δt_u (2-36) has run out regains it, is counted,
// and the regain is still late; bad values are one line; a step with either
// on never allocates.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "dwell/error.hpp"
#include "dwell/planning/switching_trajectory.hpp"
#include "dwell/scenario/scenario.hpp"
#include "dwell/supervisor/designs/unicycle_design.hpp"

// Allocation counting (tests/support: malloc & co. and operator new/delete)
#include "../support/allocation_counter.hpp"

namespace dwell::scenario {
namespace {

using supervisor::BudgetExhaustedAction;

std::string Builtin(const std::string& name) {
  for (const auto& b : BuiltinScenarios()) {
    if (b.name == name) return std::string(b.text);
  }
  ADD_FAILURE() << "no built-in " << name;
  return {};
}

Scenario Certified(std::vector<std::string> overrides, std::uint64_t seed = 1) {
  overrides.push_back("seed=" + std::to_string(seed));
  return ParseScenario(Builtin("ch2-certified"), "ch2-certified.yaml", overrides);
}

std::size_t Column(const sim::Table& table, const std::string& name) {
  const auto it = std::find(table.columns.begin(), table.columns.end(), name);
  EXPECT_NE(it, table.columns.end()) << "no column " << name;
  return static_cast<std::size_t>(it - table.columns.begin());
}

TEST(Chapter2Planner, TheDefaultsAreTheText) {
  for (const char* name : {"ch2-sim", "ch2-certified"}) {
    SCOPED_TRACE(name);
    const Scenario s = LoadScenario(name);
    const supervisor::UnicyclePlannerConfig& p = s.unicycle->design.planner;
    EXPECT_FALSE(p.hold_before_loss);
    EXPECT_EQ(p.on_budget_exhausted, BudgetExhaustedAction::kContinue);
    EXPECT_TRUE(p.predicted_losses_s.empty());  // the plan is read only to hold
    EXPECT_EQ(s.metadata.at("planner").at("hold_before_loss"), false);
    EXPECT_EQ(s.metadata.at("planner").at("on_budget_exhausted"), "continue");
  }
  // The golden outputs (golden_test) are the defaults' byte-identity check; here, nothing is paused or turned.
  const sim::SimulationResult r = RunScenario(Certified({"duration_s=5"}));
  EXPECT_EQ(r.design_counters_name, "planner_events");
  EXPECT_EQ(r.DesignCounter("holds"), 0.0);
  EXPECT_EQ(r.DesignCounter("budget_exhausted_turns"), 0.0);
  EXPECT_EQ(r.DesignCounter("held_s"), 0.0);
}

TEST(Chapter2Planner, TheLoaderGivesThePlannerThePredictedLossesTheLandmarkAndTheTurnLimit) {
  const Scenario s = Certified({"planner.hold_before_loss=true", "planner.on_budget_exhausted=face_landmark"});
  const supervisor::UnicyclePlannerConfig& p = s.unicycle->design.planner;
  EXPECT_TRUE(p.hold_before_loss);
  EXPECT_EQ(p.on_budget_exhausted, BudgetExhaustedAction::kFaceLandmark);
  // ch2-certified's nominal path loses the landmark four times (dwell run --check-only: 1.598, 11.729, 21.633, 31.960 s).
  ASSERT_EQ(p.predicted_losses_s.size(), 4u);
  EXPECT_NEAR(p.predicted_losses_s[0], 1.598, 1e-3);
  EXPECT_NEAR(p.predicted_losses_s[3], 31.960, 1e-3);
  EXPECT_EQ(p.landmark_x_m, 14.0);
  EXPECT_EQ(p.landmark_y_m, -0.3);
  EXPECT_EQ(p.max_angular_radps, s.unicycle->base.max_angular_radps);
}

// GIVEN ch2-certified with V_T = 1e-5, whose first loss starts with V_σ(t_u)
// ≈ 2e-5 > V_T (2-34) under the text, WHEN the path is held before each
// predicted loss THEN V_σ(t_u) <= V_T at every loss, still no loss is late.
TEST(Chapter2Planner, GivenALossThatStartsAboveVT_WhenHeldBeforeIt_ThenEveryLossStartsUnderVT) {
  constexpr double kVT = 1e-5;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE(seed);
    const sim::SimulationResult text = RunScenario(Certified({"dwell.V_T=1e-5"}, seed));
    ASSERT_FALSE(text.divergence.diverged);
    ASSERT_GE(text.metrics.threshold_violations, 1);  // the case: the text's first loss is above V_T
    ASSERT_GT(text.cycles.at(0).value_at_exit, kVT);

    const sim::SimulationResult held = RunScenario(Certified({"dwell.V_T=1e-5", "planner.hold_before_loss=true"}, seed));
    ASSERT_FALSE(held.divergence.diverged);
    ASSERT_TRUE(held.DesignCounter("holds").has_value());
    EXPECT_GE(*held.DesignCounter("holds"), 1.0);
    EXPECT_GT(*held.DesignCounter("held_s"), 0.0);
    EXPECT_EQ(held.metrics.cycles, 4);
    EXPECT_EQ(held.metrics.threshold_violations, 0);
    EXPECT_EQ(held.metrics.late_reentries, 0);
    for (const sim::Cycle& c : held.cycles) {
      ASSERT_GE(c.exit_s, 0.0);
      EXPECT_LE(c.value_at_exit, kVT) << "loss at " << c.exit_s << " s";  // the true V_σ(t_u) (2-32)
    }
    // The pause re-times the path: the first loss comes later than under the text.
    EXPECT_GT(held.cycles.at(0).exit_s, text.cycles.at(0).exit_s);
  }
}

// GIVEN the negative control (a 0.9 rad camera: every loss outlasts Δt_u)
// WHEN on_budget_exhausted = face_landmark THEN each exhausted loss is met by
// a turn in place (v1 = 0) that regains the landmark, the turns are counted,
// and those regains are still counted late.
TEST(Chapter2Planner, GivenLossesOverBudget_WhenFacingTheLandmark_ThenItIsRegainedCountedAndStillLate) {
  const std::vector<std::string> narrow = {"region.viewing_angle_rad=0.9", "output.record_every=1"};
  const sim::SimulationResult text = RunScenario(Certified(narrow));
  ASSERT_EQ(text.metrics.late_reentries, 4);
  EXPECT_EQ(text.DesignCounter("budget_exhausted_turns"), 0.0);

  std::vector<std::string> face = narrow;
  face.push_back("planner.on_budget_exhausted=face_landmark");
  const sim::SimulationResult r = RunScenario(Certified(face));
  ASSERT_FALSE(r.divergence.diverged);
  ASSERT_TRUE(r.DesignCounter("turn_s").has_value());
  EXPECT_EQ(r.DesignCounter("budget_exhausted_turns"), 4.0);
  EXPECT_GT(*r.DesignCounter("turn_s"), 0.0);
  EXPECT_GE(r.metrics.late_reentries, 4);  // never hidden
  int late_regained = 0;
  for (const sim::Cycle& c : r.cycles) {
    EXPECT_GE(c.entry_s, 0.0) << "cycle " << c.index << " never regained the landmark";
    if (c.late) ++late_regained;
  }
  EXPECT_EQ(late_regained, r.metrics.late_reentries);
  // While turning (phase at_cushion: the budget is used up) the base stands (v1 = 0) and turns.
  const std::size_t phase = Column(r.series, "phase"), v1 = Column(r.series, "v_0"), v2 = Column(r.series, "v_1");
  const std::size_t columns = r.series.columns.size();
  int turning_rows = 0;
  for (std::size_t row = 0; row < r.series.rows(); ++row) {
    const double* x = &r.series.values[row * columns];
    if (x[phase] != static_cast<double>(planning::SwitchingPhase::kAtCushion)) continue;
    ++turning_rows;
    EXPECT_EQ(x[v1], 0.0);
    EXPECT_LE(std::abs(x[v2]), 3.141592653589793 + 1e-12);  // saturated at the base's ω_max
  }
  EXPECT_GT(turning_rows, 0);
}

/// The one-line message of loading ch2-certified with `overrides`, or "(loaded)".
std::string ErrorWith(const std::vector<std::string>& overrides) {
  try {
    ParseScenario(Builtin("ch2-certified"), "ch2.yaml", overrides);
  } catch (const InvalidParameter& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    return what;
  }
  return "(loaded)";
}

TEST(Chapter2Planner, BadValuesAreOneLineNamingTheKeyAndTheValue) {
  const std::string hold = ErrorWith({"planner.hold_before_loss=maybe"});
  EXPECT_NE(hold.find("planner.hold_before_loss"), std::string::npos) << hold;
  EXPECT_NE(hold.find("maybe"), std::string::npos) << hold;
  const std::string action = ErrorWith({"planner.on_budget_exhausted=spin"});
  EXPECT_NE(action.find("planner.on_budget_exhausted"), std::string::npos) << action;
  EXPECT_NE(action.find("spin"), std::string::npos) << action;
  EXPECT_NE(action.find("face_landmark"), std::string::npos) << action;  // the expected values
}

// A supervisor with both on, stepped through holds (the landmark seen before
// each predicted loss) and turns (lost past Δt_u): no step allocates.
TEST(Chapter2Planner, StepsWithThePlannerOnNeverAllocate) {
  if (!::kAllocationCountingAvailable) GTEST_SKIP() << "allocation counting unavailable here";
  const Scenario s = Certified({"planner.hold_before_loss=true", "planner.on_budget_exhausted=face_landmark",
                                "dwell.V_T=1e-9"});
  supervisor::Supervisor sup = MakeSupervisor(s);
  sup.Reset(0.0, s.x_hat0);
  supervisor::Measurement m;
  m.state = s.x0;
  Vec v(2);
  constexpr double kDt = 1e-3;
  sup.Step(0.0, &m, nullptr, v);
  long allocations = 0;
  {
    dwell::testing::AllocationCounter counter;
    for (int k = 1; k <= 12000; ++k) {
      const double t = k * kDt;
      m.time_s = t;
      const bool seen = t < 6.0 || t > 10.0;  // lost for 4 s: past Δt_u, the turn begins
      sup.Step(t, seen ? &m : nullptr, nullptr, v);
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  const auto& state = static_cast<const supervisor::UnicycleState&>(*sup.state().design);
  EXPECT_GE(state.planner_counts.holds, 1);  // V_T = 1e-9 is never met: held at the first predicted loss
  EXPECT_EQ(state.planner_counts.budget_exhausted_turns, 1);
}

}  // namespace
}  // namespace dwell::scenario
