// The sampled-data closed loop (simulation.hpp) on the built-in scenarios,
// written GIVEN / WHEN / THEN:
//  - within the dwell-time hypotheses (the disturbance the design assumes),
//    over several seeds, no promise of the theorems is broken: the bound holds
//    outside F, every exit meets the threshold, every re-entry comes before the
//    planned maximum dwell runs out, and every planned maximum dwell is > 0;
//  - breaking the hypothesis on purpose (a disturbance larger than assumed)
//    produces violations, and they are detected and counted consistently;
//  - a scenario and a seed determine the run bit for bit (series, CSV text);
//  - the minimum dwell: the planner never leaves before it, and with §3.7's
//    x_int = 0.7 x_b the agent physically stays in F for it (with x_int = x_b
//    it often drifts out a little early; see the MinimumDwell section);
//  - decimating the record keeps every k-th row and changes no metric;
//  - SimulationConfig::Validate names the field at fault;
//  - a run whose state, estimate or command stops being finite stops at that
//    tick and says so (Divergence); one too large for memory is refused
//    before anything is reserved (CheckRunSize).
//
// Durations are shortened by overrides to keep the suite fast (a few seconds
// in all): ch3-sim (1 kHz, ~2.2 s excursions) runs 10 s for three cycles,
// ch4-* (100 Hz, 16-18 s excursions) run 60 s for three or four.

#include "dwell/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "dwell/error.hpp"
#include "dwell/scenario/scenario.hpp"
#include "dwell/sim/run_output.hpp"

namespace dwell::sim {
namespace {

/// Slack for comparing event times that the simulator computes by the same
/// arithmetic as the test (sums of a few doubles of size <= 100 s).
constexpr double kTimeSlack = 1e-9;

using scenario::LoadScenario;

/// Index of column `name`; std::nullopt, and a failure naming the column, if
/// the table has none (callers ASSERT the result before indexing with it).
std::optional<std::size_t> Column(const Table& table, const std::string& name) {
  const auto it = std::find(table.columns.begin(), table.columns.end(), name);
  if (it == table.columns.end()) {
    ADD_FAILURE() << "no column " << name;
    return std::nullopt;
  }
  return static_cast<std::size_t>(it - table.columns.begin());
}

double At(const Table& table, std::size_t row, std::size_t column) {
  return table.values[row * table.columns.size() + column];
}

struct Case {
  std::string scenario;
  std::string duration;
  std::vector<std::string> extra;  ///< further overrides
  std::string label;
};

std::ostream& operator<<(std::ostream& os, const Case& c) { return os << c.label; }

// ---------------------------------------------------------------------------
// Within the hypotheses

class WithinHypotheses : public ::testing::TestWithParam<Case> {};

TEST_P(WithinHypotheses, GivenTheAssumedDisturbance_WhenRunOverSeveralSeeds_ThenNoPromiseIsBroken) {
  const Case& c = GetParam();
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(::testing::Message() << c.label << ", seed " << seed);
    // GIVEN the built-in scenario with its designed disturbance.
    std::vector<std::string> overrides = {"duration_s=" + c.duration, "seed=" + std::to_string(seed)};
    overrides.insert(overrides.end(), c.extra.begin(), c.extra.end());
    const scenario::Scenario s = LoadScenario(c.scenario, overrides);
    const bool reset_design = supervisor::UsesResetMap(s.supervisor.dwell.condition);

    // WHEN it runs.
    const SimulationResult r = scenario::RunScenario(s);
    const Metrics& m = r.metrics;

    // THEN no violation of (2-33)/(2-34)/Δt_u is counted ...
    EXPECT_EQ(m.violations(), 0);
    EXPECT_EQ(m.bound_violation_ticks, 0);
    EXPECT_EQ(m.bound_violation_cycles, 0);
    EXPECT_EQ(m.threshold_violations, 0);
    EXPECT_EQ(m.late_reentries, 0);
    EXPECT_FALSE(m.crossing_overflow);
    // ... over a run long enough to hold several completed excursions ...
    EXPECT_GE(m.cycles, 2);
    ASSERT_FALSE(r.cycles.empty());
    // ... and each cycle shows it directly:
    for (std::size_t i = 0; i < r.cycles.size(); ++i) {
      const Cycle& cycle = r.cycles[i];
      SCOPED_TRACE(::testing::Message() << "cycle " << i);
      EXPECT_GT(cycle.planned_max_dwell_s, 0.0);
      EXPECT_TRUE(std::isfinite(cycle.planned_max_dwell_s));
      const double deadline = cycle.excursion_start_s + cycle.planned_max_dwell_s;
      if (cycle.entry_s >= 0.0) {
        EXPECT_LE(cycle.entry_s, deadline + kTimeSlack);  // back in F before Δt_u ran out
        EXPECT_GT(cycle.entry_s, cycle.exit_s);
      } else {
        EXPECT_LE(m.simulated_s, deadline + kTimeSlack);  // still out, but the run ended first
      }
      EXPECT_LE(cycle.peak_outside, m.upper_bound);
      if (!reset_design) {
        // (2-34)/(3-16)/(4-10): the threshold held when the agent left. (With
        // reset maps there is no threshold: Δt_a >= 0, §4.3.)
        // (The minimum dwell itself is checked by the MinimumDwell tests below.)
        EXPECT_LE(cycle.value_at_exit, m.threshold * (1.0 + 1e-9));
      } else {
        EXPECT_EQ(cycle.planned_min_dwell_s, 0.0);
      }
      EXPECT_FALSE(cycle.late);
      EXPECT_FALSE(cycle.threshold_violated);
      EXPECT_FALSE(cycle.bound_violated);
    }
    // The bound, re-checked on the recorded series (every tick recorded):
    // outside F the true bounded value (V_σ or ‖e‖) never exceeds V_M / e_M.
    ASSERT_EQ(s.simulation.record_every, 1);
    const Table& t = r.series;
    const auto inside = Column(t, "inside"), bounded = Column(t, "bounded"), e = Column(t, "e");
    ASSERT_TRUE(inside && bounded && e);
    ASSERT_EQ(t.rows(), static_cast<std::size_t>(m.ticks));
    double peak_e = 0.0, peak_bounded_outside = 0.0;
    for (std::size_t row = 0; row < t.rows(); ++row) {
      peak_e = std::max(peak_e, At(t, row, *e));
      if (At(t, row, *inside) == 0.0) peak_bounded_outside = std::max(peak_bounded_outside, At(t, row, *bounded));
    }
    EXPECT_LE(peak_bounded_outside, m.upper_bound);
    EXPECT_EQ(peak_bounded_outside, m.peak_bounded_value);  // the metric is the series' maximum
    EXPECT_EQ(peak_e, m.peak_e);
  }
}

INSTANTIATE_TEST_SUITE_P(
    BuiltinScenarios, WithinHypotheses,
    ::testing::Values(Case{"ch3-sim", "10", {}, "ch3_sim"}, Case{"ch4-reset", "60", {}, "ch4_reset"},
                      Case{"ch4-observer", "60", {}, "ch4_observer"},
                      // A persistent disturbance at the assumed bound (redrawn every 20 s,
                      // so it pushes one way through a whole excursion) is still within
                      // Remark 4.2's hypothesis ‖d‖ <= d̄.
                      Case{"ch4-reset", "60", {"disturbance.period_s=20"}, "ch4_reset_persistent"}),
    [](const ::testing::TestParamInfo<Case>& param) { return param.param.label; });

// ---------------------------------------------------------------------------
// The minimum dwell (3-16) / (4-10)
//
// With x_int = x_b (§3.5, the default of ch3-sim and ch4-observer) the inside
// phase of x_σ ends ON ∂F, so the tracking error often carries the agent out
// of F a few tens of ms before Δt_a has elapsed; the supervisor then begins
// the excursion at the last measurement. The threshold still held at every
// such exit (checked above), which is the promise Δt_a exists for, but the
// physical inside time is shorter than planned. §3.7's safety measure
// x_int = 0.7 x_b keeps the agent inside: then the minimum dwell is served.

/// Row of the first tick at which `column` equals `value`, from `from` on.
std::size_t FirstRow(const Table& t, std::size_t column, double value, std::size_t from) {
  for (std::size_t row = from; row < t.rows(); ++row) {
    if (At(t, row, column) == value) return row;
  }
  return t.rows();
}

TEST(MinimumDwell, GivenTheObserverDesigns_ThenThePlannerNeverLeavesBeforeTheMinimumDwellOfItsOwnAccord) {
  // From the series: at the tick an excursion begins (the cycle counter
  // steps), either feedback was already lost (mode u: the agent had left F,
  // and the excursion is dated back to the last measurement), or at least
  // Δt_a has passed since the supervisor saw the entry (mode u -> a). With
  // the hold point inside F (the default) the agent never leaves first; with
  // the text's x_b on ∂F (planner.hold_point=boundary) it does.
  for (const char* hold_point : {"inside", "boundary"}) {
    int planner_started = 0, agent_left_first = 0;
    for (const char* name : {"ch3-sim", "ch4-observer"}) {
      for (std::uint64_t seed : {1u, 2u}) {
        SCOPED_TRACE(::testing::Message() << name << ", seed " << seed << ", hold point " << hold_point);
        const scenario::Scenario s =
            LoadScenario(name, {std::string("duration_s=") + (std::string(name) == "ch3-sim" ? "10" : "60"),
                                "seed=" + std::to_string(seed), std::string("planner.hold_point=") + hold_point});
        const SimulationResult r = scenario::RunScenario(s);
        const Table& t = r.series;
        const auto mode_column = Column(t, "mode"), cycle_column = Column(t, "cycle"), time_column = Column(t, "t");
        ASSERT_TRUE(mode_column && cycle_column && time_column);
        const std::size_t mode = *mode_column, cycle = *cycle_column, time = *time_column;
        ASSERT_GE(r.cycles.size(), 2u);
        for (std::size_t i = 0; i < r.cycles.size(); ++i) {
          SCOPED_TRACE(::testing::Message() << "cycle " << i);
          const std::size_t begin = FirstRow(t, cycle, static_cast<double>(i + 1), 0);
          ASSERT_LT(begin, t.rows());
          if (At(t, begin, mode) == 1.0) {  // left F first: the excursion follows the agent
            ++agent_left_first;
            continue;
          }
          ++planner_started;
          std::size_t entry = begin;  // last tick before `begin` with mode u -> a
          while (entry > 0 && !(At(t, entry, mode) == 0.0 && At(t, entry - 1, mode) == 1.0)) --entry;
          EXPECT_GE(At(t, begin, time) + kTimeSlack, At(t, entry, time) + r.cycles[i].planned_min_dwell_s);
        }
      }
    }
    // Both kinds of start occur in the boundary runs, so both branches were exercised.
    EXPECT_GT(planner_started, 0);
    if (std::string(hold_point) == "inside") {
      EXPECT_EQ(agent_left_first, 0);
    } else {
      EXPECT_GT(agent_left_first, 0);
    }
  }
}

TEST(MinimumDwell, GivenTheSection37IntermediatePoint_ThenTheAgentStaysInFForTheMinimumDwell) {
  // GIVEN x_int = 0.7 x_b (§3.7) WHEN the agent runs THEN every excursion
  // begins, and the agent leaves F, no earlier than Δt_a after the physical
  // entry that preceded it (the supervisor sees the entry at the next sensor
  // tick, never before it).
  for (const char* name : {"ch3-sim", "ch4-observer"}) {
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      SCOPED_TRACE(::testing::Message() << name << ", seed " << seed);
      const scenario::Scenario s =
          LoadScenario(name, {std::string("duration_s=") + (std::string(name) == "ch3-sim" ? "10" : "60"),
                              "seed=" + std::to_string(seed), "planner.intermediate_scale=0.7"});
      const SimulationResult r = scenario::RunScenario(s);
      EXPECT_EQ(r.metrics.violations(), 0);
      ASSERT_GE(r.cycles.size(), 3u);
      for (std::size_t i = 1; i < r.cycles.size(); ++i) {
        SCOPED_TRACE(::testing::Message() << "cycle " << i);
        const Cycle& c = r.cycles[i];
        ASSERT_GE(r.cycles[i - 1].entry_s, 0.0);
        const double served = r.cycles[i - 1].entry_s + c.planned_min_dwell_s;
        EXPECT_GE(c.excursion_start_s + kTimeSlack, served);
        if (c.exit_s >= 0.0) {
          EXPECT_GE(c.exit_s + kTimeSlack, served);
        }
      }
    }
  }
}

// ---------------------------------------------------------------------------
// Breaking the hypothesis on purpose

/// Counts recomputed from the cycles and the series must agree with the metrics.
void ExpectViolationBookkeepingConsistent(const SimulationResult& r) {
  const Metrics& m = r.metrics;
  int late = 0, threshold = 0, bound = 0;
  for (const Cycle& c : r.cycles) {
    late += c.late ? 1 : 0;
    threshold += c.threshold_violated ? 1 : 0;
    bound += c.bound_violated ? 1 : 0;
    EXPECT_EQ(c.bound_violated, c.peak_outside > m.upper_bound);
    if (c.entry_s >= 0.0) {
      EXPECT_EQ(c.late, c.entry_s > c.excursion_start_s + c.planned_max_dwell_s + 1e-9);
    }
  }
  EXPECT_EQ(m.late_reentries, late);
  EXPECT_EQ(m.threshold_violations, threshold);
  EXPECT_EQ(m.bound_violation_cycles, bound);
  EXPECT_EQ(m.violations(), late + threshold + bound);
  // Every tick outside F with the true value above the bound is counted once.
  const Table& t = r.series;
  const auto inside = Column(t, "inside"), bounded = Column(t, "bounded");
  ASSERT_TRUE(inside && bounded);
  int ticks_over = 0;
  for (std::size_t row = 0; row < t.rows(); ++row) {
    if (At(t, row, *inside) == 0.0 && At(t, row, *bounded) > m.upper_bound) ++ticks_over;
  }
  EXPECT_EQ(m.bound_violation_ticks, ticks_over);
}

TEST(BreakingTheHypothesis, GivenCh4ResetWithThreeTimesTheAssumedPersistentDisturbance_ThenViolationsAreCounted) {
  // GIVEN ch4-reset designed for ‖d‖ <= 0.05 but driven by 3× that, held for
  // 20 s at a time so it pushes one way through an excursion. (scale = 3
  // alone, redrawn every 10 ms tick, does NOT break the bound reliably: the
  // zero-mean draws average out, a random walk ~ 3 d̄ sqrt(τ T) ≪ d̄ τ.)
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(seed);
    const scenario::Scenario s =
        LoadScenario("ch4-reset", {"duration_s=60", "seed=" + std::to_string(seed), "disturbance.scale=3",
                                   "disturbance.period_s=20"});
    // WHEN it runs
    const SimulationResult r = scenario::RunScenario(s);
    // THEN the broken promise shows up as violations, and the books balance.
    EXPECT_GT(r.metrics.violations(), 0);
    EXPECT_GT(r.metrics.bound_violation_ticks, 0);
    EXPECT_GT(r.metrics.peak_over_bound, 1.0);
    ExpectViolationBookkeepingConsistent(r);
  }
}

TEST(BreakingTheHypothesis, GivenCh3SimWithFiveTimesTheAssumedDisturbance_ThenViolationsAreCounted) {
  // GIVEN ch3-sim (d_i ~ U[0, 0.06], a bias the observer's d̄ sgn term is sized
  // for) with every draw scaled by 5: the observer no longer dominates d and
  // the predictor's error outgrows (3-22). Scale 2 still passes, 3 breaks
  // only the threshold, 4-5 break the bound in every seed tried (1-4).
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(seed);
    const scenario::Scenario s =
        LoadScenario("ch3-sim", {"duration_s=10", "seed=" + std::to_string(seed), "disturbance.scale=5"});
    const SimulationResult r = scenario::RunScenario(s);
    EXPECT_GT(r.metrics.violations(), 0);
    EXPECT_GT(r.metrics.bound_violation_ticks, 0);
    EXPECT_GT(r.metrics.peak_over_bound, 1.0);
    ExpectViolationBookkeepingConsistent(r);
  }
}

// ---------------------------------------------------------------------------
// Determinism

void ExpectSameCycles(const std::vector<Cycle>& a, const std::vector<Cycle>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].excursion_start_s, b[i].excursion_start_s);
    EXPECT_EQ(a[i].planned_max_dwell_s, b[i].planned_max_dwell_s);
    EXPECT_EQ(a[i].planned_min_dwell_s, b[i].planned_min_dwell_s);
    EXPECT_EQ(a[i].exit_s, b[i].exit_s);
    EXPECT_EQ(a[i].entry_s, b[i].entry_s);
    EXPECT_EQ(a[i].value_at_exit, b[i].value_at_exit);
    EXPECT_EQ(a[i].peak_outside, b[i].peak_outside);
    EXPECT_EQ(a[i].time_on_path_s, b[i].time_on_path_s);
  }
}

TEST(Determinism, GivenTheSameScenarioAndSeed_WhenRunTwice_ThenTheRunsAreIdentical) {
  for (const char* name : {"ch3-sim", "ch4-reset"}) {
    SCOPED_TRACE(name);
    const std::vector<std::string> overrides = {"duration_s=6", "seed=7"};
    const SimulationResult a = scenario::RunScenario(LoadScenario(name, overrides));
    const SimulationResult b = scenario::RunScenario(LoadScenario(name, overrides));
    EXPECT_EQ(a.series.columns, b.series.columns);
    ASSERT_EQ(a.series.values.size(), b.series.values.size());
    EXPECT_TRUE(a.series.values == b.series.values);  // exact ==, every value of every row
    EXPECT_EQ(TableToCsv(a.series), TableToCsv(b.series));
    EXPECT_EQ(CyclesToCsv(a.cycles), CyclesToCsv(b.cycles));
    EXPECT_EQ(MetricsToJson(a.metrics), MetricsToJson(b.metrics));
    ExpectSameCycles(a.cycles, b.cycles);

    // A different seed gives a different run (so the comparison above can fail).
    const SimulationResult c = scenario::RunScenario(LoadScenario(name, {"duration_s=6", "seed=8"}));
    EXPECT_FALSE(a.series.values == c.series.values);
  }
}

TEST(Determinism, GivenOneSupervisor_WhenItRunsTwoSimulations_ThenTheSecondEqualsTheFirst) {
  // Simulate() resets the supervisor: no state leaks from one run into the next.
  const scenario::Scenario s = LoadScenario("ch3-sim", {"duration_s=6", "seed=3"});
  supervisor::Supervisor sup(s.supervisor);
  const SimulationResult a = Simulate(s.simulation, *s.plant, *s.region, sup, s.x0, s.x_hat0);
  const SimulationResult b = Simulate(s.simulation, *s.plant, *s.region, sup, s.x0, s.x_hat0);
  EXPECT_TRUE(a.series.values == b.series.values);
  EXPECT_EQ(MetricsToJson(a.metrics), MetricsToJson(b.metrics));
}

// ---------------------------------------------------------------------------
// Decimation

TEST(Decimation, GivenRecordEveryK_ThenEveryKthRowIsKeptAndTheMetricsAreUnchanged) {
  const SimulationResult full = scenario::RunScenario(LoadScenario("ch3-sim", {"duration_s=5", "seed=4"}));
  for (int k : {7, 50}) {
    SCOPED_TRACE(k);
    const SimulationResult thin = scenario::RunScenario(
        LoadScenario("ch3-sim", {"duration_s=5", "seed=4", "output.record_every=" + std::to_string(k)}));
    ASSERT_EQ(full.series.columns, thin.series.columns);
    const std::size_t ticks = full.series.rows();
    ASSERT_EQ(ticks, static_cast<std::size_t>(full.metrics.ticks));
    const auto uk = static_cast<std::size_t>(k);
    ASSERT_EQ(thin.series.rows(), (ticks + uk - 1) / uk);  // rows 0, k, 2k, ... <= ticks - 1
    const std::size_t width = full.series.columns.size();
    for (std::size_t r = 0; r < thin.series.rows(); ++r) {
      for (std::size_t c = 0; c < width; ++c) {
        ASSERT_EQ(At(thin.series, r, c), At(full.series, r * uk, c)) << "row " << r << ", column " << c;
      }
    }
    // The metrics come from every tick, never from the record.
    EXPECT_EQ(MetricsToJson(thin.metrics), MetricsToJson(full.metrics));
    ExpectSameCycles(thin.cycles, full.cycles);
  }
}

// ---------------------------------------------------------------------------
// Validation

SimulationConfig ValidConfig() {
  SimulationConfig c;
  c.duration_s = 1.0;
  c.control_period_s = 0.01;
  c.sensor.period_s = 0.01;
  c.disturbance.period_s = 0.01;
  return c;
}

TEST(SimulationConfigValidate, NamesTheFieldAtFault) {
  const auto expect_error = [](const SimulationConfig& c, const std::string& field) {
    const std::string error = c.Validate();
    EXPECT_NE(error.find(field), std::string::npos) << "'" << error << "' should name " << field;
    EXPECT_EQ(error.find('\n'), std::string::npos);
  };
  EXPECT_EQ(ValidConfig().Validate(), "");
  SimulationConfig c = ValidConfig();
  c.sensor.period_s = 0.03;  // three control periods: fine
  c.disturbance.period_s = 5.0;
  EXPECT_EQ(c.Validate(), "");

  c = ValidConfig();
  c.sensor.period_s = 0.015;  // 1.5 control periods
  expect_error(c, "sensor.period_s");
  c.sensor.period_s = 0.005;  // half a control period
  expect_error(c, "sensor.period_s");
  c = ValidConfig();
  c.sensor.period_s = 0.0;
  expect_error(c, "sensor.period_s");
  c = ValidConfig();
  c.sensor.noise_std = -1.0;
  expect_error(c, "sensor.noise_std");
  c = ValidConfig();
  c.sensor.dropout_probability = 1.0;
  expect_error(c, "sensor.dropout_probability");
  c = ValidConfig();
  c.disturbance.period_s = 0.025;
  expect_error(c, "disturbance.period_s");
  c = ValidConfig();
  c.duration_s = 0.0;
  expect_error(c, "duration_s");
  c.duration_s = std::numeric_limits<double>::quiet_NaN();
  expect_error(c, "duration_s");
  c = ValidConfig();
  c.control_period_s = -0.01;
  expect_error(c, "control_period_s");
  c = ValidConfig();
  c.record_every = 0;
  expect_error(c, "record_every");
  c = ValidConfig();
  c.odometry.noise_std = -0.1;
  expect_error(c, "odometry.noise_std");
}

TEST(SimulateArguments, RejectsInvalidConfigurationStartOutsideFAndDimensionMismatch) {
  const scenario::Scenario s = LoadScenario("ch4-reset", {"duration_s=1"});
  supervisor::Supervisor sup(s.supervisor);
  SimulationConfig bad = s.simulation;
  bad.sensor.period_s = 1.5 * bad.control_period_s;
  EXPECT_THROW(Simulate(bad, *s.plant, *s.region, sup, s.x0, s.x_hat0), std::invalid_argument);
  Vec outside = s.x0;
  outside[0] = 5.0;  // Assumption 3.2: x(0) ∈ F
  EXPECT_THROW(Simulate(s.simulation, *s.plant, *s.region, sup, outside, s.x_hat0), std::invalid_argument);
  const Vec short_x0 = s.x0.head(2);
  EXPECT_THROW(Simulate(s.simulation, *s.plant, *s.region, sup, short_x0, s.x_hat0), std::invalid_argument);
  EXPECT_THROW(Simulate(s.simulation, *s.plant, *s.region, sup, s.x0, short_x0), std::invalid_argument);
  EXPECT_NO_THROW(Simulate(s.simulation, *s.plant, *s.region, sup, s.x0, s.x_hat0));
}

// ---------------------------------------------------------------------------
// Divergence and size

/// ch4-reset with a true plant ẋ = 20 x + v + d the agent does not know
/// (its model is ẋ = v + d): x grows as e^{20 t} away from F and overflows
/// after about 36 s.
const std::vector<std::string> kUnstablePlant = {"duration_s=60", "plant.drift=linear",
                                                 "plant.A=[[20,0,0],[0,20,0],[0,0,20]]", "model.drift=zero"};

TEST(Divergence, GivenAnUnstablePlant_ThenTheRunStopsAtTheFirstNonFiniteTickAndSaysWhich) {
  // GIVEN a true state that overflows mid-run; WHEN it runs
  const scenario::Scenario s = LoadScenario("ch4-reset", kUnstablePlant);
  const SimulationResult r = scenario::RunScenario(s);
  // THEN it stops at the first tick where x is not finite, keeps that tick, and every earlier tick is finite.
  ASSERT_TRUE(r.divergence.diverged);
  EXPECT_EQ(r.divergence.signal, "x");
  EXPECT_GT(r.divergence.tick, 1000);
  EXPECT_LT(r.divergence.tick, 6000);
  EXPECT_DOUBLE_EQ(r.divergence.time_s, static_cast<double>(r.divergence.tick) * s.simulation.control_period_s);
  EXPECT_EQ(r.metrics.ticks, r.divergence.tick + 1);
  const std::string message = r.divergence.Message();
  EXPECT_NE(message.find("diverged at t = "), std::string::npos) << message;
  EXPECT_NE(message.find("x is not finite"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos);
  const Table& t = r.series;
  ASSERT_EQ(t.rows(), static_cast<std::size_t>(r.divergence.tick + 1));
  const std::size_t last = t.rows() - 1;
  EXPECT_DOUBLE_EQ(At(t, last, 0), r.divergence.time_s);
  bool finite_last = true;
  for (std::size_t c = 0; c < t.columns.size(); ++c) {
    const std::string& name = t.columns[c];
    if (!(name.starts_with("x_") || name.starts_with("v_"))) continue;  // x_*, x_hat_*, x_sigma_*, v_*
    for (std::size_t row = 0; row < last; ++row) ASSERT_TRUE(std::isfinite(At(t, row, c))) << name << " row " << row;
    if (name.size() == 3) finite_last = finite_last && std::isfinite(At(t, last, c));  // x_0, x_1, x_2
  }
  EXPECT_FALSE(finite_last) << "the last row should show x not finite";
}

TEST(Divergence, GivenTheIssuesHugeDisturbanceBound_ThenTheFirstCommandIsNotFiniteAndTheRunStopsThere) {
  // Before: 30 s of NaN rows with peak |e| 0 and 0 violations, reported as a success.
  const scenario::Scenario s = LoadScenario("ch4-reset", {"duration_s=30", "disturbance.bound=1e300"});
  const SimulationResult r = scenario::RunScenario(s);
  ASSERT_TRUE(r.divergence.diverged);
  EXPECT_EQ(r.divergence.signal, "v");
  EXPECT_EQ(r.divergence.tick, 0);
  EXPECT_EQ(r.series.rows(), 1u);
}

TEST(Divergence, GivenDecimation_ThenTheTickWhereItStoppedIsStillTheLastRow) {
  std::vector<std::string> overrides = kUnstablePlant;
  overrides.push_back("output.record_every=7");
  const SimulationResult r = scenario::RunScenario(LoadScenario("ch4-reset", overrides));
  ASSERT_TRUE(r.divergence.diverged);
  ASSERT_NE(r.divergence.tick % 7, 0) << "pick a record_every the stopping tick is not a multiple of";
  EXPECT_DOUBLE_EQ(r.series.values[(r.series.rows() - 1) * r.series.columns.size()], r.divergence.time_s);
  EXPECT_EQ(r.series.rows(), static_cast<std::size_t>(r.divergence.tick / 7 + 2));
}

TEST(Divergence, GivenTheBuiltinScenarios_ThenNoRunDiverges) {
  for (const auto& b : scenario::BuiltinScenarios()) {
    const scenario::Scenario s = LoadScenario(std::string(b.name), {"duration_s=5"});
    const SimulationResult r = scenario::RunScenario(s);
    EXPECT_FALSE(r.divergence.diverged) << b.name << ": " << r.divergence.Message();
    EXPECT_EQ(r.divergence.Message(), "");
  }
}

TEST(RunSize, GivenTooManyTicks_ThenValidateNamesDurationAndTheLimit) {
  SimulationConfig c = ValidConfig();
  for (double duration : {1e308, 1e9}) {
    c.duration_s = duration;
    const std::string error = c.Validate();
    EXPECT_NE(error.find("duration_s"), std::string::npos) << error;
    EXPECT_NE(error.find("at most 1e+09 ticks"), std::string::npos) << error;
  }
  c = ValidConfig();
  c.control_period_s = c.sensor.period_s = c.disturbance.period_s = 1e-300;
  EXPECT_NE(c.Validate().find("ticks"), std::string::npos) << c.Validate();
}

TEST(RunSize, GivenARunWhoseRowsOrTicksDoNotFitInMemory_ThenCheckRunSizeNamesTheKeyToChange) {
  SimulationConfig c = ValidConfig();  // 100 Hz
  c.duration_s = 100.0;
  EXPECT_EQ(CheckRunSize(c, 3), "");
  c.duration_s = 2e6;  // 2e8 ticks: 2e8 rows do not fit
  const std::string rows = CheckRunSize(c, 3);
  EXPECT_TRUE(rows.starts_with("output.record_every = 1")) << rows;
  EXPECT_NE(rows.find("at most 4 GiB"), std::string::npos) << rows;
  EXPECT_NE(rows.find("set output.record_every >= "), std::string::npos) << rows;
  c.record_every = std::numeric_limits<int>::max();  // as a sweep sample: no rows
  EXPECT_EQ(CheckRunSize(c, 3), "");
  // The cycle analysis does not grow with the run (before: 18 bytes a tick, 18 GB here).
  c.duration_s = 1e7;  // 1e9 ticks, the most a run may have
  EXPECT_EQ(CheckRunSize(c, 3), "");
}

TEST(RunSize, GivenARunTooLarge_ThenSimulateThrowsInvalidParameterBeforeReserving) {
  scenario::Scenario s = LoadScenario("ch4-reset", {"duration_s=1"});
  supervisor::Supervisor sup(s.supervisor);
  SimulationConfig big = s.simulation;
  big.duration_s = 5e6;  // 5e8 ticks
  try {
    (void)Simulate(big, *s.plant, *s.region, sup, s.x0, s.x_hat0);
    ADD_FAILURE() << "expected InvalidParameter";
  } catch (const InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("GiB"), std::string::npos) << e.what();
  }
}

TEST(Cancellation, GivenACancelFlagThatStaysFalse_ThenTheRunIsByteIdenticalToOneWithoutIt) {
  for (const char* name : {"ch3-sim", "ch4-reset", "ch2-certified"}) {
    SCOPED_TRACE(name);
    const scenario::Scenario plain = LoadScenario(name, {"duration_s=30", "seed=5"});
    scenario::Scenario polled = plain;
    const std::atomic<bool> never{false};
    polled.simulation.cancel = &never;
    const SimulationResult a = scenario::RunScenario(plain);
    const SimulationResult b = scenario::RunScenario(polled);
    ASSERT_GT(a.metrics.ticks, 2 * kCancelPollTicks);  // the flag was polled several times
    EXPECT_EQ(TableToCsv(a.series), TableToCsv(b.series));
    EXPECT_EQ(CyclesToCsv(a.cycles), CyclesToCsv(b.cycles));
    EXPECT_EQ(MetricsToJson(a.metrics), MetricsToJson(b.metrics));
  }
}

TEST(Cancellation, GivenASetFlag_ThenBothLoopsThrowCancelledAtTickZero) {
  const std::atomic<bool> set{true};
  for (const char* name : {"ch3-sim", "ch2-certified"}) {  // the holonomic and the unicycle loop
    SCOPED_TRACE(name);
    scenario::Scenario s = LoadScenario(name, {"duration_s=4"});
    s.simulation.cancel = &set;
    try {
      (void)scenario::RunScenario(s);
      ADD_FAILURE() << "expected Cancelled";
    } catch (const Cancelled& e) {
      EXPECT_EQ(std::string(e.what()), "simulation: cancelled at t = 0.000000 s");
    }
  }
}

TEST(Cancellation, GivenALongRun_WhenAnotherThreadSetsTheFlag_ThenTheRunStopsAtATickBoundarySoonAfter) {
  // 1e4 s at 1 kHz is 1e7 ticks, far more than this test waits for.
  scenario::Scenario s = LoadScenario("ch3-sim", {"duration_s=10000", "output.record_every=100000"});
  std::atomic<bool> cancel{false};
  s.simulation.cancel = &cancel;
  std::thread setter([&cancel] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    cancel.store(true);
  });
  const auto start = std::chrono::steady_clock::now();
  bool cancelled = false;
  try {
    (void)scenario::RunScenario(s);
  } catch (const Cancelled&) {
    cancelled = true;
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  setter.join();
  EXPECT_TRUE(cancelled);
  EXPECT_LT(wall_s, 5.0);
}

}  // namespace
}  // namespace dwell::sim
