// The time-series recorder (recorder.hpp):
//  - without a prefix its columns are exactly those of every run directory's
//    timeseries.csv, and a run of a built-in scenario records them;
//  - with a prefix every agent column is prefixed and "t" is not, and without
//    the time column the agent's cells can be assembled into a world's row;
//  - a row holds the tick's true state, the status' fields and the true
//    errors in column order; decimation keeps tick 0 and every k-th tick;
//  - a bad dimension or record_every is refused naming the parameter.

#include "dwell/sim/recorder.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "dwell/scenario/scenario.hpp"
#include "../support/test_helpers.hpp"

namespace dwell::sim {
namespace {

using testing::MakeVec;

/// The columns of timeseries.csv for n = 2: those every run since the first
/// has written, then budget_kind (which budget budget_left is).
const std::vector<std::string> kSingleAgentColumns2 = {
    "t",     "x_0",    "x_1",     "x_hat_0", "x_hat_1", "x_sigma_0", "x_sigma_1", "v_0",   "v_1",
    "mode",  "inside", "phase",   "cycle",   "e",       "e_hat",     "e_tilde",   "z",     "V",
    "bounded", "bound", "budget_left", "budget_kind"};

/// A status with every recorded field distinct.
supervisor::Status MakeStatus() {
  supervisor::Status s;
  s.mode = supervisor::Mode::kDenied;
  s.phase = planning::SwitchingPhase::kU2;
  s.cycle = 7;
  s.worst_case_bound = 0.25;
  s.budget_left_s = 3.5;
  s.budget_kind = supervisor::BudgetKind::kMaxDwellLeft;
  s.x_hat = MakeVec({1.5, 2.5});
  s.x_sigma = MakeVec({3.5, 4.5});
  return s;
}

TrueErrors MakeErrors() {
  TrueErrors e;
  e.e = 0.01, e.e_hat = 0.02, e.e_tilde = 0.03, e.z = 0.04, e.V = 0.05, e.bounded = 0.06, e.value_at_exit = 0.07;
  return e;
}

TEST(Recorder, GivenNoPrefix_ThenTheColumnsAreThoseOfTimeseriesCsv) {
  const Recorder recorder(2);
  EXPECT_EQ(recorder.columns(), kSingleAgentColumns2);
  EXPECT_EQ(recorder.agent_width(), kSingleAgentColumns2.size() - 1);
}

TEST(Recorder, GivenABuiltInScenario_WhenSimulated_ThenTheSeriesHasTheRecordersColumns) {
  const scenario::Scenario s = scenario::LoadScenario("ch4-reset", {"duration_s=1"});
  const SimulationResult result = scenario::RunScenario(s);
  const int n = s.plant->dim();
  EXPECT_EQ(result.series.columns, Recorder(n).columns());
  ASSERT_EQ(n, 3);
  const std::vector<std::string> columns3 = {
      "t",    "x_0",   "x_1",     "x_2",   "x_hat_0", "x_hat_1", "x_hat_2", "x_sigma_0", "x_sigma_1", "x_sigma_2",
      "v_0",  "v_1",   "v_2",     "mode",  "inside",  "phase",   "cycle",   "e",         "e_hat",     "e_tilde",
      "z",    "V",     "bounded", "bound", "budget_left", "budget_kind"};
  EXPECT_EQ(result.series.columns, columns3);
  EXPECT_EQ(result.series.rows(), static_cast<std::size_t>(result.metrics.ticks));
}

TEST(Recorder, GivenAPrefix_ThenEveryAgentColumnIsPrefixedAndTimeIsNot) {
  Recorder::Options options;
  options.prefix = "relay.";
  const Recorder relay(2, options);
  ASSERT_EQ(relay.columns().size(), kSingleAgentColumns2.size());
  EXPECT_EQ(relay.columns()[0], "t");
  for (std::size_t i = 1; i < kSingleAgentColumns2.size(); ++i) {
    EXPECT_EQ(relay.columns()[i], "relay." + kSingleAgentColumns2[i]);
  }
  EXPECT_EQ(relay.columns()[1], "relay.x_0");
  options.prefix = "e1.";
  options.time_column = false;
  const Recorder explorer(2, options);
  ASSERT_EQ(explorer.columns().size(), kSingleAgentColumns2.size() - 1);
  EXPECT_EQ(explorer.columns()[0], "e1.x_0");
  EXPECT_EQ(explorer.columns()[2], "e1.x_hat_0");
  EXPECT_EQ(explorer.columns().back(), "e1.budget_kind");
}

TEST(Recorder, GivenATick_WhenRecorded_ThenTheRowHoldsItsValuesInColumnOrder) {
  Recorder recorder(2);
  const Vec x = MakeVec({0.5, 0.75}), v = MakeVec({-1.0, -2.0});
  const supervisor::Status s = MakeStatus();
  const TrueErrors errors = MakeErrors();
  recorder.Record(1.25, AgentTick{x, v, false, s, errors});
  const Table& table = recorder.table();
  ASSERT_EQ(table.rows(), 1u);
  const std::vector<double> expected = {1.25, 0.5,  0.75, 1.5,  2.5,  3.5,  4.5,  -1.0, -2.0, 1.0,  0.0,
                                        static_cast<double>(planning::SwitchingPhase::kU2),
                                        7.0,  0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.25, 3.5, 1.0};
  EXPECT_EQ(table.values, expected);
}

TEST(Recorder, GivenTwoAgents_WhenTheirCellsShareARow_ThenTheRowIsTheirConcatenation) {
  Recorder::Options options;
  options.time_column = false;
  options.prefix = "relay.";
  const Recorder relay(2, options);
  options.prefix = "e1.";
  const Recorder explorer(2, options);
  const Vec x = MakeVec({0.5, 0.75}), v = MakeVec({-1.0, -2.0});
  const supervisor::Status s = MakeStatus();
  const TrueErrors errors = MakeErrors();
  const AgentTick tick{x, v, true, s, errors};

  std::vector<double> row(1 + relay.agent_width() + explorer.agent_width());
  row[0] = 2.0;
  double* end = explorer.WriteRow(tick, relay.WriteRow(tick, row.data() + 1));
  EXPECT_EQ(end, row.data() + row.size());

  Recorder single(2);
  single.Record(2.0, tick);
  std::vector<double> twice = single.table().values;
  twice.insert(twice.end(), single.table().values.begin() + 1, single.table().values.end());
  EXPECT_EQ(row, twice);
}

TEST(Recorder, GivenRecordEvery3_WhenSevenTicksAreRecorded_ThenTicks0_3_6AreKept) {
  Recorder::Options options;
  options.record_every = 3;
  Recorder recorder(2, options);
  recorder.Reserve(6);
  const Vec x = MakeVec({0.0, 0.0}), v = MakeVec({0.0, 0.0});
  const supervisor::Status s = MakeStatus();
  const TrueErrors errors = MakeErrors();
  for (int k = 0; k <= 6; ++k) recorder.Record(0.1 * k, AgentTick{x, v, true, s, errors});
  const Table table = recorder.TakeTable();
  ASSERT_EQ(table.rows(), 3u);
  const std::size_t width = table.columns.size();
  EXPECT_EQ(table.values[0], 0.0);
  EXPECT_EQ(table.values[width], 0.1 * 3);
  EXPECT_EQ(table.values[2 * width], 0.1 * 6);
}

/// A sink that keeps what it was given.
struct KeepingSink : RowSink {
  std::vector<std::string> columns;
  std::vector<double> values;
  std::vector<std::size_t> blocks;  ///< rows per Rows() call
  int begun = 0, finished = 0;
  void Begin(const std::vector<std::string>& c) override {
    columns = c;
    ++begun;
  }
  void Rows(const double* v, std::size_t rows, std::size_t n) override {
    values.insert(values.end(), v, v + rows * n);
    blocks.push_back(rows);
  }
  void Finish() override { ++finished; }
};

// GIVEN a sink WHEN 10 001 ticks are recorded THEN it gets the columns once,
// the rows of a recorder without one in blocks of kSinkBlockRows, Finish once
// at TakeTable; the recorder keeps one block at most and returns no rows.
TEST(Recorder, GivenASink_ThenItGetsTheSameRowsInBlocksAndTheRecorderKeepsOneBlockAtMost) {
  const Vec x = MakeVec({0.5, -0.5}), v = MakeVec({1.0, 2.0});
  supervisor::Status s = MakeStatus();
  TrueErrors errors = MakeErrors();
  KeepingSink sink;
  Recorder::Options with;
  with.sink = &sink;
  Recorder streamed(2, with), kept(2);
  streamed.Reserve(10000);
  ASSERT_EQ(sink.begun, 1);
  EXPECT_TRUE(streamed.streams());
  EXPECT_FALSE(kept.streams());
  std::size_t most_kept = 0;
  for (int k = 0; k <= 10000; ++k) {
    errors.e = 0.001 * k;  // every row differs
    const AgentTick tick{x, v, k % 3 == 0, s, errors};
    streamed.Record(0.01 * k, tick);
    kept.Record(0.01 * k, tick);
    most_kept = std::max(most_kept, streamed.table().rows());
  }
  EXPECT_LT(most_kept, Recorder::kSinkBlockRows);
  const Table none = streamed.TakeTable();
  const Table all = kept.TakeTable();
  EXPECT_EQ(sink.finished, 1);
  EXPECT_EQ(none.columns, all.columns);
  EXPECT_EQ(none.rows(), 0u);
  EXPECT_EQ(sink.columns, all.columns);
  EXPECT_EQ(sink.values, all.values);
  EXPECT_EQ(sink.blocks, (std::vector<std::size_t>{4096, 4096, 1809}));
}

TEST(Recorder, GivenABadDimensionOrDecimation_ThenItIsRefusedNamingTheParameter) {
  EXPECT_EQ(testing::MessageOf([] { Recorder(0); }).first, "dim");
  EXPECT_EQ(testing::MessageOf([] { Recorder(kMaxStateDim + 1); }).first, "dim");
  Recorder::Options options;
  options.record_every = 0;
  const auto [key, message] = testing::MessageOf([&] { Recorder(2, options); });
  EXPECT_EQ(key, "record_every");
  EXPECT_NE(message.find("record_every = 0; expected >= 1"), std::string::npos) << message;
}

}  // namespace
}  // namespace dwell::sim
