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

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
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

// GIVEN an excursion whose budget started with the value under the threshold
// (the planner left at tick 10) and whose t_u (1.3 s) reads it above (a
// sampled-data bump while feedback still held), and one that started above it
// and was below again at t_u WHEN analysed THEN the threshold (2-34) is judged
// where each budget (3-17) starts: the first is no violation but counted as an
// exit above the threshold, the second is a violation.
TEST(CycleAnalysis, GivenTheValueAboveTheThresholdAtTuOnly_ThenItIsCountedButNoViolation) {
  Script s;
  s.last_tick = 80;
  s.plans = {{10, {1.0, 3.0, 0.5}}, {50, {5.0, 2.0, 0.5}}};
  s.crossings = {{1.35, false}, {3.5, true}, {5.25, false}, {6.5, true}};
  s.losses = {{15, 1.3}, {53, 5.2}};
  s.errors = [](std::int64_t k) {
    TrueErrors e;
    e.value_at_exit = (k >= 12 && k <= 14) || k == 50 ? 0.3 : 0.1;  // threshold 0.2
    e.bounded = 0.5;
    return e;
  };
  const CycleReport r = Play(ObserverFacts(), s);
  ASSERT_EQ(r.cycles.size(), 2u);
  EXPECT_EQ(r.cycles[0].value_at_start, 0.1);
  EXPECT_EQ(r.cycles[0].value_at_exit, 0.3);
  EXPECT_FALSE(r.cycles[0].threshold_violated);
  EXPECT_EQ(r.cycles[1].value_at_start, 0.3);
  EXPECT_EQ(r.cycles[1].value_at_exit, 0.1);
  EXPECT_TRUE(r.cycles[1].threshold_violated);
  EXPECT_EQ(r.metrics.threshold_violations, 1);
  EXPECT_EQ(r.metrics.exits_above_threshold, 1);
  EXPECT_EQ(r.metrics.violations(), 1);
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

// ---- The law: the ring gives what a pass over every tick gives ----------------

/// The analysis as it was defined before the ring: every tick's values kept,
/// each cycle's window [start − lag, next start − lag) scanned at the end. The
/// oracle of the law below.
struct KeptTick {
  double value_at_exit, bounded;
  bool outside, on_path;
};

std::vector<Cycle> EveryTickCycles(const DesignFacts& facts, double T, const std::vector<PlannedExcursion>& plans,
                                   const std::vector<double>& losses, const std::vector<Crossing>& crossings,
                                   const std::vector<KeptTick>& kept, Metrics& m) {
  const auto ticks = static_cast<std::int64_t>(kept.size()) - 1;
  const double simulated_s = static_cast<double>(ticks) * T;
  const auto tick_of = [&](double time_s) {
    return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::ceil(time_s / T - 1e-9)), 0, ticks);
  };
  struct Spell {
    double exit_s, entry_s;
  };
  std::vector<Spell> spells;
  for (const Crossing& c : crossings) {
    if (!c.entering) {
      spells.push_back({c.time_s, -1.0});
    } else if (!spells.empty() && spells.back().entry_s < 0.0) {
      spells.back().entry_s = c.time_s;
    }
  }
  const double lag = facts.feedback_timeout_s + T;
  std::vector<Cycle> cycles;
  for (std::size_t i = 0; i < plans.size(); ++i) {
    Cycle c;
    c.index = static_cast<int>(i);
    c.excursion_start_s = plans[i].start_s;
    c.planned_max_dwell_s = plans[i].max_dwell_s;
    const double window_begin = plans[i].start_s - lag;
    const double window_end = i + 1 < plans.size() ? plans[i + 1].start_s - lag : simulated_s + 1.0;
    const Spell* best = nullptr;
    for (const Spell& spell : spells) {
      if (spell.exit_s < window_begin || spell.exit_s >= window_end) continue;
      const double length = (spell.entry_s < 0.0 ? simulated_s : spell.entry_s) - spell.exit_s;
      const double best_length = best ? (best->entry_s < 0.0 ? simulated_s : best->entry_s) - best->exit_s : -1.0;
      if (length > best_length) best = &spell;
    }
    c.value_at_start = kept[static_cast<std::size_t>(tick_of(plans[i].start_s))].value_at_exit;
    const auto t_u = std::find_if(losses.begin(), losses.end(), [&](double t) { return t >= window_begin && t < window_end; });
    if (t_u != losses.end()) {
      c.exit_s = *t_u;
      c.value_at_exit = kept[static_cast<std::size_t>(tick_of(*t_u))].value_at_exit;
      c.threshold_violated = c.value_at_start > facts.threshold * (1.0 + 1e-9);
    }
    if (best != nullptr) c.entry_s = best->entry_s;
    const std::int64_t k0 = tick_of(std::max(0.0, window_begin));
    const std::int64_t k1 = i + 1 < plans.size() ? tick_of(window_end) : ticks + 1;
    for (std::int64_t k = k0; k < k1; ++k) {
      const KeptTick& tick = kept[static_cast<std::size_t>(k)];
      if (tick.on_path) c.time_on_path_s += T;
      if (!tick.outside) continue;
      c.peak_outside = std::max(c.peak_outside, tick.bounded);
      if (tick.bounded > facts.upper_bound) {
        ++m.bound_violation_ticks;
        c.bound_violated = true;
      }
    }
    cycles.push_back(c);
  }
  return cycles;
}

// GIVEN random runs of 2 000 ticks (20 times the ring of 64 the analysis
// keeps at T = 0.1 s), with plans, losses of feedback, crossings and per-tick
// values as a supervisor and plant give them (plans in order, each starting
// within a feedback timeout before the tick it is made; t_u a tick time one
// timeout back) THEN every cycle's exit, entry, value at exit, time on path,
// peak outside and violations, and the violation ticks, are those of a pass
// over every tick, bit for bit.
TEST(CycleAnalysis, GivenLongRandomRuns_ThenTheRingGivesWhatAPassOverEveryTickGives) {
  const DesignFacts facts = ObserverFacts();  // timeout 0.05 s: the ring keeps max(5 s, 8 lags) = 52 -> 64 ticks
  ASSERT_EQ(CycleAnalysis::RetainedTicks(kT, facts.feedback_timeout_s, 2001), 64u);
  std::mt19937_64 rng(20261218);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int checked_cycles = 0, with_exit = 0, violated = 0;
  for (int run = 0; run < 200; ++run) {
    const std::int64_t last_tick = 2000;
    CycleAnalysis analysis(facts, kT, last_tick + 1);
    std::vector<PlannedExcursion> plans;
    std::vector<double> losses;
    std::vector<Crossing> crossings;
    std::vector<KeptTick> kept;
    bool inside = true;
    double last_plan_s = -1.0, last_loss_s = -1.0;
    const double plan_rate = 0.005 + 0.1 * unit(rng), loss_rate = 0.02 + 0.2 * unit(rng);
    for (std::int64_t k = 0; k <= last_tick; ++k) {
      const double t = static_cast<double>(k) * kT;
      if (unit(rng) < plan_rate) {
        // Starts within the feedback timeout and a tick before now, after the last one's.
        const double start = std::max(last_plan_s, t - (facts.feedback_timeout_s + kT) * unit(rng));
        const PlannedExcursion plan{start, 0.5 + 3.0 * unit(rng), 0.5 * unit(rng)};
        plans.push_back(plan);
        analysis.AddPlan(plan);
        last_plan_s = start;
      }
      if (k > 0 && unit(rng) < loss_rate && t - kT > last_loss_s) {
        const double t_u = t - kT;  // the tick before: its measurement was the last
        losses.push_back(t_u);
        analysis.AddFeedbackLoss(t_u);
        last_loss_s = t_u;
      }
      TrueErrors e;
      e.e = unit(rng), e.e_hat = unit(rng), e.e_tilde = unit(rng), e.z = unit(rng), e.V = unit(rng);
      e.value_at_exit = 0.4 * unit(rng);
      e.bounded = 1.2 * unit(rng);  // above the bound 1 now and then
      const bool on_path = unit(rng) < 0.3;
      analysis.AddTick(e, !inside, on_path);
      kept.push_back({e.value_at_exit, e.bounded, !inside, on_path});
      if (k == last_tick) break;
      CrossingList step;
      while (unit(rng) < 0.08 && step.size < 3) {
        const Crossing c{t + kT * (0.1 + 0.3 * static_cast<double>(step.size) + 0.2 * unit(rng)), !inside};
        step.push(c);
        crossings.push_back(c);
        inside = c.entering;
      }
      analysis.AddCrossings(step);
    }
    const CycleReport r = analysis.Finish();
    Metrics oracle_metrics;
    const std::vector<Cycle> oracle = EveryTickCycles(facts, kT, plans, losses, crossings, kept, oracle_metrics);
    ASSERT_EQ(r.cycles.size(), oracle.size()) << "run " << run;
    EXPECT_EQ(r.metrics.bound_violation_ticks, oracle_metrics.bound_violation_ticks) << "run " << run;
    for (std::size_t i = 0; i < oracle.size(); ++i) {
      const Cycle &a = r.cycles[i], &b = oracle[i];
      SCOPED_TRACE(::testing::Message() << "run " << run << " cycle " << i);
      EXPECT_EQ(a.excursion_start_s, b.excursion_start_s);
      EXPECT_EQ(a.exit_s, b.exit_s);
      EXPECT_EQ(a.entry_s, b.entry_s);
      EXPECT_EQ(a.value_at_start, b.value_at_start);
      EXPECT_EQ(a.value_at_exit, b.value_at_exit);
      EXPECT_EQ(a.threshold_violated, b.threshold_violated);
      EXPECT_EQ(a.time_on_path_s, b.time_on_path_s);
      EXPECT_EQ(a.peak_outside, b.peak_outside);
      EXPECT_EQ(a.bound_violated, b.bound_violated);
      ++checked_cycles;
      with_exit += a.exit_s >= 0.0 ? 1 : 0;
      violated += a.bound_violated ? 1 : 0;
    }
  }
  // The runs tested something: many cycles, most with an exit, some violated.
  EXPECT_GT(checked_cycles, 2000);
  EXPECT_GT(with_exit, checked_cycles / 2);
  EXPECT_GT(violated, 100);
}

// GIVEN a plan whose window begins before the ticks the analysis still keeps
// (a design that plans out of order, or long after the start) THEN it says so
// instead of counting the window's ticks wrong.
TEST(CycleAnalysis, GivenAPlanOlderThanTheKeptTicks_ThenItIsALogicErrorNamingBothTimes) {
  CycleAnalysis analysis(ObserverFacts(), kT, 1000);
  for (int k = 0; k < 200; ++k) analysis.AddTick(TrueErrors{}, false, false);
  try {
    analysis.AddPlan({1.0, 2.0, 0.5});  // at t = 20 s, 19 s back: beyond the 6.4 s kept
    ADD_FAILURE() << "expected std::logic_error";
  } catch (const std::logic_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("began at 1 s"), std::string::npos) << what;
    EXPECT_NE(what.find("t = 20 s"), std::string::npos) << what;
  }
  EXPECT_THROW(analysis.AddFeedbackLoss(2.0), std::logic_error);
}

}  // namespace
}  // namespace dwell::sim
