// The cycle analysis (cycle_analysis.hpp) on hand-made runs at T = 0.1 s, fed
// as the simulation loop feeds it: plans when the planner begins them, one
// tick of true values per control tick (outside F as the crossings so far
// say), the supervisor's losses of feedback at the ticks it found them, the
// crossings of each step in time order. A measurement arrives at every tick
// the agent is in F; the feedback timeout is 0.05 s, so feedback is found
// lost at the first tick without one and t_u is the tick before.
//
// The main script (t in [0, 12]):
//   cycle 0: plan at 1.0 (Δt_u 3.0, Δt_a 0.5); a graze out at 1.02, back at
//            1.04 (between two measurements: no loss), the real exit at 1.33
//            (t_u = 1.3), re-entry at 3.5: on time, on the path for ticks
//            20..29;
//   cycle 1: plan at 5.0 (Δt_u 2.0, Δt_a 0.5); exit at 5.1 (t_u = 5.0) with
//            ‖ê‖ = 0.3 over the threshold 0.2, bounded value 1.5 > e_M = 1 at
//            ticks 60..62, re-entry at 7.6 > 7.0: late;
//   cycle 2: plan at 9.0 (Δt_u 1.0, Δt_a 2.0); exit at 9.2 (t_u = 9.1) after
//            1.5 s in F (< Δt_a), never back: late, not completed.
// A bounded value of 2.0 at tick 40 (inside F) is no violation.

#include "dwell/sim/cycle_analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

namespace dwell::sim {
namespace {

constexpr double kT = 0.1;

struct Script {
  std::int64_t last_tick = 0;
  std::vector<std::pair<std::int64_t, PlannedExcursion>> plans;  ///< (tick the planner began it, plan)
  std::vector<std::pair<std::int64_t, double>> losses;           ///< (tick feedback was found lost, its t_u)
  std::vector<Crossing> crossings;                               ///< in time order
  std::function<TrueErrors(std::int64_t)> errors;
  std::function<bool(std::int64_t)> on_path = [](std::int64_t) { return false; };
};

CycleReport Play(const DesignFacts& facts, const Script& script) {
  CycleAnalysis analysis(facts, kT, script.last_tick + 1);
  bool inside = true;
  std::size_t next = 0;
  for (std::int64_t k = 0; k <= script.last_tick; ++k) {
    for (const auto& [tick, plan] : script.plans) {
      if (tick == k) analysis.AddPlan(plan);
    }
    for (const auto& [tick, t_u] : script.losses) {
      if (tick == k) analysis.AddFeedbackLoss(t_u);
    }
    analysis.AddTick(script.errors(k), !inside, script.on_path(k));
    if (k == script.last_tick) break;
    CrossingList step;
    const double t1 = static_cast<double>(k + 1) * kT;
    while (next < script.crossings.size() && script.crossings[next].time_s <= t1) {
      step.push(script.crossings[next]);
      inside = script.crossings[next].entering;
      ++next;
    }
    analysis.AddCrossings(step);
  }
  return analysis.Finish();
}

DesignFacts ObserverFacts() {
  DesignFacts f;
  f.bounded = BoundedQuantity::kTrackingError;
  f.check_threshold = true;
  f.upper_bound = 1.0;
  f.threshold = 0.2;
  f.feedback_timeout_s = 0.05;
  return f;
}

Script MainScript() {
  Script s;
  s.last_tick = 120;
  s.plans = {{10, {1.0, 3.0, 0.5}}, {50, {5.0, 2.0, 0.5}}, {90, {9.0, 1.0, 2.0}}};
  s.crossings = {{1.02, false}, {1.04, true}, {1.33, false}, {3.5, true}, {5.1, false}, {7.6, true}, {9.2, false}};
  s.losses = {{14, 1.3}, {51, 5.0}, {93, 9.1}};
  s.errors = [](std::int64_t k) {
    TrueErrors e;
    e.e = k == 77 ? 3.0 : 1.0;
    e.e_hat = 0.5, e.e_tilde = 0.25, e.z = 2.0, e.V = k == 33 ? 9.0 : 1.0;
    e.value_at_exit = k >= 49 && k <= 53 ? 0.3 : 0.1;
    e.bounded = k == 40 ? 2.0 : (k >= 60 && k <= 62 ? 1.5 : 0.5);
    return e;
  };
  s.on_path = [](std::int64_t k) { return k >= 20 && k < 30; };
  return s;
}

TEST(CycleAnalysis, GivenAGrazeBeforeTheRealExit_ThenTheExitIsTheSupervisorsTuAndTheEntryThatOfTheLongSpell) {
  const CycleReport r = Play(ObserverFacts(), MainScript());
  ASSERT_EQ(r.cycles.size(), 3u);
  const Cycle& c = r.cycles[0];
  EXPECT_EQ(c.index, 0);
  EXPECT_EQ(c.excursion_start_s, 1.0);
  EXPECT_EQ(c.planned_max_dwell_s, 3.0);
  EXPECT_EQ(c.planned_min_dwell_s, 0.5);
  EXPECT_EQ(c.exit_s, 1.3);
  EXPECT_EQ(c.entry_s, 3.5);
  EXPECT_DOUBLE_EQ(c.actual_outside_s, 3.5 - 1.3);
  EXPECT_EQ(c.inside_start_s, 0.0);
  EXPECT_DOUBLE_EQ(c.actual_inside_s, 1.3);
  EXPECT_FALSE(c.late);
  EXPECT_FALSE(c.threshold_violated);
  EXPECT_FALSE(c.bound_violated);
  EXPECT_EQ(c.value_at_exit, 0.1);
  EXPECT_EQ(c.peak_outside, 0.5);
  EXPECT_NEAR(c.time_on_path_s, 1.0, 1e-12);
}

TEST(CycleAnalysis, GivenALateReentryAboveTheThresholdAndBound_ThenAllThreeAreFlaggedAndCounted) {
  const CycleReport r = Play(ObserverFacts(), MainScript());
  ASSERT_EQ(r.cycles.size(), 3u);
  const Cycle& c = r.cycles[1];
  EXPECT_EQ(c.exit_s, 5.0);
  EXPECT_EQ(c.entry_s, 7.6);
  EXPECT_EQ(c.inside_start_s, 3.5);
  EXPECT_DOUBLE_EQ(c.actual_inside_s, 5.0 - 3.5);
  EXPECT_DOUBLE_EQ(c.actual_outside_s, 7.6 - 5.0);
  EXPECT_TRUE(c.late);  // 7.6 > 5.0 + 2.0
  EXPECT_EQ(c.value_at_exit, 0.3);
  EXPECT_TRUE(c.threshold_violated);
  EXPECT_EQ(c.peak_outside, 1.5);
  EXPECT_TRUE(c.bound_violated);
  const Metrics& m = r.metrics;
  EXPECT_EQ(m.bound_violation_ticks, 3);  // ticks 60..62; tick 40 (2.0) is inside F
  EXPECT_EQ(m.bound_violation_cycles, 1);
  EXPECT_EQ(m.threshold_violations, 1);
  EXPECT_EQ(m.peak_bounded_value, 1.5);
  EXPECT_EQ(m.peak_over_bound, 1.5);
}

TEST(CycleAnalysis, GivenAnExcursionThatNeverReturns_ThenItIsLateButNotACompletedCycle) {
  const CycleReport r = Play(ObserverFacts(), MainScript());
  ASSERT_EQ(r.cycles.size(), 3u);
  const Cycle& c = r.cycles[2];
  EXPECT_EQ(c.exit_s, 9.1);
  EXPECT_EQ(c.entry_s, -1.0);
  EXPECT_EQ(c.actual_outside_s, 0.0);
  EXPECT_TRUE(c.late);  // the run (12 s) outlasts 9.0 + 1.0
  EXPECT_DOUBLE_EQ(c.actual_inside_s, 9.1 - 7.6);
  const Metrics& m = r.metrics;
  EXPECT_EQ(m.cycles, 2);
  EXPECT_EQ(m.late_reentries, 2);
  EXPECT_EQ(m.min_dwell_shortfalls, 1);  // cycle 2: 1.5 s in F < Δt_a = 2 s
  EXPECT_EQ(m.violations(), 1 + 1 + 2);
  EXPECT_DOUBLE_EQ(m.mean_max_dwell_s, (3.0 + 2.0 + 1.0) / 3.0);
  EXPECT_DOUBLE_EQ(m.mean_min_dwell_s, (0.5 + 0.5 + 2.0) / 3.0);            // Table 3-1's: cycle 0 included
  EXPECT_DOUBLE_EQ(m.mean_min_dwell_after_entry_s, (0.5 + 2.0) / 2.0);  // the entries' only
  EXPECT_DOUBLE_EQ(m.mean_outside_s, ((3.5 - 1.3) + (7.6 - 5.0)) / 2.0);
  EXPECT_DOUBLE_EQ(m.mean_inside_s, (1.3 + (5.0 - 3.5)) / 2.0);
  EXPECT_DOUBLE_EQ(m.time_outside_inside_ratio, ((3.5 - 1.3) + (7.6 - 5.0)) / (1.3 + (5.0 - 3.5)));
  EXPECT_NEAR(m.path_share_of_max_dwell, 1.0 / (3.0 + 2.0), 1e-12);

  // The same excursion in a run that ends before its deadline is not late.
  Script short_run = MainScript();
  short_run.last_tick = 95;
  const CycleReport early = Play(ObserverFacts(), short_run);
  ASSERT_EQ(early.cycles.size(), 3u);
  EXPECT_EQ(early.cycles[2].entry_s, -1.0);
  EXPECT_FALSE(early.cycles[2].late);
  EXPECT_EQ(early.metrics.late_reentries, 1);
}

// GIVEN an exit whose first spell outside F outlasts the timeout, a graze back
// into F for one measurement and the long spell after it (the supervisor
// finds feedback lost twice, the value of the threshold's quantity below the
// threshold at the first t_u and above it at the second) WHEN analysed THEN
// the exit is the first t_u, where the supervisor left, and meets the
// threshold; the re-entry is that of the long spell. (Before, the exit was the
// long spell's, after the graze, and counted above the threshold.)
TEST(CycleAnalysis, GivenAnOutboundGrazeAfterTheFeedbackWasLost_ThenTheExitIsTheFirstTuAndMeetsTheThreshold) {
  Script s;
  s.last_tick = 60;
  s.plans = {{10, {1.0, 4.0, 0.5}}};
  s.crossings = {{1.15, false}, {1.45, true}, {1.55, false}, {4.0, true}};
  s.losses = {{13, 1.1}, {17, 1.5}};  // measured at 1.1, none at 1.2, 1.3; measured at 1.5, none at 1.6, 1.7
  s.errors = [](std::int64_t k) {
    TrueErrors e;
    e.value_at_exit = k >= 15 ? 0.3 : 0.1;  // threshold 0.2
    e.bounded = 0.5;
    return e;
  };
  DesignFacts facts = ObserverFacts();
  facts.feedback_timeout_s = 0.15;
  const CycleReport r = Play(facts, s);
  ASSERT_EQ(r.cycles.size(), 1u);
  const Cycle& c = r.cycles[0];
  EXPECT_EQ(c.exit_s, 1.1);
  EXPECT_EQ(c.value_at_exit, 0.1);
  EXPECT_FALSE(c.threshold_violated);
  EXPECT_EQ(c.entry_s, 4.0);
  EXPECT_DOUBLE_EQ(c.actual_inside_s, 1.1);
  EXPECT_DOUBLE_EQ(c.actual_outside_s, 4.0 - 1.1);
  EXPECT_FALSE(c.late);
  EXPECT_EQ(r.metrics.threshold_violations, 0);
  EXPECT_EQ(r.metrics.violations(), 0);
}

// GIVEN an excursion during which the supervisor never found feedback lost
// (the agent's spells outside F all shorter than the timeout) WHEN analysed
// THEN the cycle has no exit (-1), nothing is read against the threshold, and
// the physical re-entry still decides lateness.
TEST(CycleAnalysis, GivenNoLossOfFeedback_ThenTheCycleHasNoExitAndNoThresholdCheck) {
  Script s = MainScript();
  s.losses.clear();
  const CycleReport r = Play(ObserverFacts(), s);
  ASSERT_EQ(r.cycles.size(), 3u);
  for (const Cycle& c : r.cycles) {
    EXPECT_EQ(c.exit_s, -1.0);
    EXPECT_EQ(c.actual_inside_s, 0.0);
    EXPECT_EQ(c.actual_outside_s, 0.0);
    EXPECT_FALSE(c.threshold_violated);
  }
  EXPECT_EQ(r.cycles[1].entry_s, 7.6);
  EXPECT_TRUE(r.cycles[1].late);
  EXPECT_EQ(r.metrics.threshold_violations, 0);
}

TEST(CycleAnalysis, GivenAResetDesign_ThenExitsAreNotCheckedAgainstTheThresholdAndNothingElseChanges) {
  DesignFacts reset = ObserverFacts();
  reset.check_threshold = false;
  const CycleReport checked = Play(ObserverFacts(), MainScript());
  const CycleReport unchecked = Play(reset, MainScript());
  EXPECT_EQ(checked.metrics.threshold_violations, 1);
  EXPECT_EQ(unchecked.metrics.threshold_violations, 0);
  ASSERT_EQ(unchecked.cycles.size(), checked.cycles.size());
  for (std::size_t i = 0; i < checked.cycles.size(); ++i) {
    EXPECT_FALSE(unchecked.cycles[i].threshold_violated);
    EXPECT_EQ(unchecked.cycles[i].value_at_exit, checked.cycles[i].value_at_exit);
    EXPECT_EQ(unchecked.cycles[i].late, checked.cycles[i].late);
    EXPECT_EQ(unchecked.cycles[i].bound_violated, checked.cycles[i].bound_violated);
  }
  EXPECT_EQ(unchecked.metrics.violations(), checked.metrics.violations() - 1);
}

TEST(CycleAnalysis, GivenEveryTick_ThenPeaksAndRmsComeFromAllOfThem) {
  const CycleReport r = Play(ObserverFacts(), MainScript());
  const Metrics& m = r.metrics;
  EXPECT_EQ(m.ticks, 121);
  EXPECT_EQ(m.simulated_s, 120 * kT);
  EXPECT_EQ(m.peak_e, 3.0);
  EXPECT_DOUBLE_EQ(m.rms_e, std::sqrt((120.0 + 9.0) / 121.0));
  EXPECT_EQ(m.peak_e_hat, 0.5);
  EXPECT_DOUBLE_EQ(m.rms_e_hat, 0.5);
  EXPECT_EQ(m.peak_e_tilde, 0.25);
  EXPECT_DOUBLE_EQ(m.rms_z, 2.0);
  EXPECT_EQ(m.peak_V, 9.0);
  EXPECT_EQ(m.upper_bound, 1.0);
  EXPECT_EQ(m.threshold, 0.2);
  EXPECT_FALSE(m.crossing_overflow);
}

TEST(CycleAnalysis, GivenAStepWithTooManyCrossings_ThenTheOverflowIsReported) {
  CycleAnalysis analysis(ObserverFacts(), kT, 2);
  analysis.AddTick(TrueErrors{}, false, false);
  CrossingList step;
  for (std::size_t i = 0; i <= CrossingList::kCapacity; ++i) step.push({0.001 * static_cast<double>(i), i % 2 == 1});
  ASSERT_TRUE(step.overflowed);
  analysis.AddCrossings(step);
  analysis.AddTick(TrueErrors{}, false, false);
  EXPECT_TRUE(analysis.Finish().metrics.crossing_overflow);
}

TEST(CycleAnalysis, GivenNoTicks_ThenTheReportIsEmpty) {
  const CycleReport r = CycleAnalysis(ObserverFacts(), kT, 0).Finish();
  EXPECT_TRUE(r.cycles.empty());
  EXPECT_EQ(r.metrics.ticks, 0);
  EXPECT_EQ(r.metrics.upper_bound, 1.0);
}

}  // namespace
}  // namespace dwell::sim
