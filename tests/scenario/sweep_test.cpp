// Monte-Carlo sweeps: a sample is a pure function of (spec, index); the
// results table is byte-identical for any thread count, for merged shards and
// after an interrupted run is resumed; the dwell-time promises hold inside
// the assumed disturbance bound and break outside it.
#include "dwell/scenario/sweep.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "dwell/error.hpp"
#include "dwell/scenario/scenario.hpp"
#include "dwell/sim/random.hpp"
#include "sweep_command.hpp"
#include "../support/test_helpers.hpp"

namespace dwell::scenario {
namespace {

namespace fs = std::filesystem;

fs::path ScratchRoot() { return fs::temp_directory_path() / ("dwell-sweep-test-" + std::to_string(::getpid())); }

fs::path Scratch(const std::string& name) {
  const fs::path dir = ScratchRoot() / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir;
}

/// Removes this process's scratch directories after the last test.
class RemoveScratch : public ::testing::Environment {
 public:
  void TearDown() override { fs::remove_all(ScratchRoot()); }
};
[[maybe_unused]] ::testing::Environment* const kRemoveScratch = ::testing::AddGlobalTestEnvironment(new RemoveScratch);

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void Spit(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// Small and fast: ch4-reset for 20 s, two grid points × 5 samples.
SweepSpec SmallSpec() {
  SweepSpec spec;
  spec.scenario = "ch4-reset";
  spec.overrides = {"duration_s=20"};
  spec.grid = {{"disturbance.scale", {"1", "2"}}};
  spec.samples_per_point = 5;
  spec.master_seed = 7;
  return spec;
}

SweepOptions Jobs(std::size_t jobs, Shard shard = {}) {
  SweepOptions o;
  o.jobs = jobs;
  o.shard = shard;
  return o;
}

// ---- the sample list ------------------------------------------------------

TEST(SweepSpec, GridAxisSplitsAtTopLevelCommasOnly) {
  const GridAxis a = ParseGridAxis("disturbance.scale=1, 2.5 ,3");
  EXPECT_EQ(a.key, "disturbance.scale");
  EXPECT_EQ(a.values, (std::vector<std::string>{"1", "2.5", "3"}));
  const GridAxis w = ParseGridAxis("planner.weights=[0,0.3,0.4,0.3],[0,0.4,0.3,0.3]");
  EXPECT_EQ(w.values, (std::vector<std::string>{"[0,0.3,0.4,0.3]", "[0,0.4,0.3,0.3]"}));
  for (const char* bad : {"disturbance.scale", "=1,2", "k=", "k=1,,2", "k=1,"}) {
    EXPECT_THROW(ParseGridAxis(bad), InvalidParameter) << bad;
  }
}

TEST(SweepSpec, ShardSyntax) {
  const Shard s = ParseShard("2/4");
  EXPECT_EQ(s.index, 1u);
  EXPECT_EQ(s.count, 4u);
  EXPECT_EQ(s.ToString(), "2/4");
  for (const char* bad : {"0/4", "5/4", "1/0", "2", "a/b", "1/2/3", "-1/2", ""}) {
    EXPECT_THROW(ParseShard(bad), InvalidParameter) << bad;
  }
}

TEST(SweepSpec, RejectsSeedOverridesAndDuplicateAxes) {
  SweepSpec spec = SmallSpec();
  spec.overrides.push_back("seed=3");
  EXPECT_THROW(ValidateSpec(spec), InvalidParameter);
  spec = SmallSpec();
  spec.grid.push_back({"disturbance.scale", {"4"}});
  EXPECT_THROW(ValidateSpec(spec), InvalidParameter);
  spec = SmallSpec();
  spec.samples_per_point = 0;
  EXPECT_THROW(ValidateSpec(spec), InvalidParameter);
  EXPECT_NO_THROW(ValidateSpec(SmallSpec()));
}

TEST(SweepSpec, IndexNamesGridPointAndReplicateLastAxisFastest) {
  SweepSpec spec;
  spec.scenario = "ch4-reset";
  spec.grid = {{"a", {"1", "2"}}, {"b", {"x", "y", "z"}}};
  spec.samples_per_point = 4;
  EXPECT_EQ(GridPointCount(spec), 6u);
  EXPECT_EQ(SampleCount(spec), 24u);
  EXPECT_EQ(GridPointOf(spec, 0), 0u);
  EXPECT_EQ(GridPointOf(spec, 7), 1u);
  EXPECT_EQ(GridValues(spec, 1), (std::vector<std::string>{"1", "y"}));
  EXPECT_EQ(GridValues(spec, 3), (std::vector<std::string>{"2", "x"}));
  const auto o = SampleOverrides(spec, 13);  // point 3, replicate 1
  EXPECT_EQ(o, (std::vector<std::string>{"a=2", "b=x", "seed=" + std::to_string(SampleSeed(spec.master_seed, 13))}));
}

TEST(SweepSpec, SampleSeedsDependOnMasterSeedAndIndexOnly) {
  // Distinct indices of one sweep get distinct seeds, and the same index
  // under another master seed gets another seed.
  std::set<std::uint64_t> seeds;
  for (std::size_t i = 0; i < 1000; ++i) seeds.insert(SampleSeed(1, i));
  EXPECT_EQ(seeds.size(), 1000u);
  for (std::size_t i = 0; i < 1000; ++i) EXPECT_NE(SampleSeed(1, i), SampleSeed(2, i)) << i;
  // Golden values of SplitMix64(SplitMix64(m ^ 0x6a09e667f3bcc909) +
  // SplitMix64(i ^ 0xbb67ae8584caa73b)) (mod 2^64), computed outside the
  // library by an independent SplitMix64 in Python's integers (Steele, Lea,
  // Flood 2014; it reproduces the reference generator's first output from
  // state 0, 0xe220a8397b1dcdaf). A change here changes every sweep's samples.
  EXPECT_EQ(SampleSeed(1, 5), 0xdc2898810165dab1ULL);
  EXPECT_EQ(SampleSeed(7, 0), 0x48defd9c984ae622ULL);
  EXPECT_EQ(SampleSeed(11, 13), 0x465d64615e2779adULL);
  EXPECT_EQ(SampleSeed(0, 0), 0x07a49af1a36027caULL);
  EXPECT_EQ(SampleSeed(18446744073709551615ULL, 18446744073709551615ULL), 0x4e730ed9520f8f5dULL);
}

// GIVEN master seeds 0..9999 and sample indices 0..999 (10^7 pairs) WHEN
// each pair is given its seed THEN no two pairs share one: (m, i) and (i, m)
// differ, SampleSeed(m, m) differs across m (a symmetric mix gave the same
// value for every m, and half of the 0..999 x 1000 pairs were duplicates).
TEST(SweepSpec, SampleSeedsOfDifferentPairsAreDifferent) {
  for (std::uint64_t m = 0; m < 100; ++m) {
    for (std::size_t i = 0; i < 100; ++i) {
      if (m != i) {
        EXPECT_NE(SampleSeed(m, i), SampleSeed(i, m)) << m << " " << i;
      }
    }
  }
  std::set<std::uint64_t> diagonal;
  for (std::uint64_t m = 0; m < 1000; ++m) diagonal.insert(SampleSeed(m, m));
  EXPECT_EQ(diagonal.size(), 1000u);
  constexpr std::uint64_t kMasters = 10'000;
  constexpr std::size_t kSamples = 1000;
  std::vector<std::uint64_t> seeds;
  seeds.reserve(kMasters * kSamples);
  for (std::uint64_t m = 0; m < kMasters; ++m) {
    for (std::size_t i = 0; i < kSamples; ++i) seeds.push_back(SampleSeed(m, i));
  }
  // The first 10^6 (master seeds 0..999) on their own, then all 10^7.
  std::vector<std::uint64_t> first(seeds.begin(), seeds.begin() + 1000 * kSamples);
  std::sort(first.begin(), first.end());
  EXPECT_EQ(std::unique(first.begin(), first.end()) - first.begin(), 1'000'000) << "duplicates among 0..999 x 1000";
  std::sort(seeds.begin(), seeds.end());
  EXPECT_EQ(std::adjacent_find(seeds.begin(), seeds.end()), seeds.end()) << "duplicates among 0..9999 x 1000";
}

TEST(SweepRow, FormatAndParseRoundTripWithQuotedGridValues) {
  SampleRow r;
  r.index = 12;
  r.seed = 18446744073709551615ULL;
  r.grid_point = 2;
  r.grid_values = {"[0,0.3,0.4,0.3]", "1"};
  r.excursions = 4;
  r.cycles = 3;
  r.violations = 1;
  r.bound_violations = 1;
  r.peak_over_bound = 1.0 / 3.0;
  r.peak_bounded_value = 0.3;
  r.upper_bound = 0.9;
  r.mean_max_dwell_s = 18;
  r.rms_e = 1e-7;
  r.peak_e = 2.5;
  r.limited_ticks = 42;
  const std::string line = FormatRow(r);
  EXPECT_EQ(line, "12,18446744073709551615,2,\"[0,0.3,0.4,0.3]\",1,4,3,1,1,0,0,0.333333333333,0.3,0.9,18,0,1e-07,2.5,42,0");
  EXPECT_EQ(ParseRow(line, 2).limited_ticks, 42);
  EXPECT_EQ(ParseRow(line, 2).excursions, 4);
  // A row as dwell wrote it before the column excursions (one field short) is not a row of this table.
  EXPECT_THROW(ParseRow("12,18446744073709551615,2,\"[0,0.3,0.4,0.3]\",1,3,1,1,0,0,0.333333333333,0.3,0.9,18,0,1e-07,2.5,42,0", 2),
               std::invalid_argument);
  EXPECT_EQ(FormatRow(ParseRow(line, 2)), line);
  EXPECT_THROW(ParseRow(line, 1), std::invalid_argument);
  EXPECT_THROW(ParseRow("12,1,2,x,1,3,1,1,0,0,0.33333333333333,0.3,0.9,18,0,1e-07,2.5", 2), std::invalid_argument);
  // A row as dwell wrote it before limited_ticks (one field short) is not a row of this table.
  EXPECT_THROW(ParseRow("12,18446744073709551615,2,\"[0,0.3,0.4,0.3]\",1,3,1,1,0,0,0.333333333333,0.3,0.9,18,0,1e-07,2.5,0", 2),
               std::invalid_argument);
  EXPECT_EQ(FormatHeader(std::vector<std::string>{"planner.weights", "disturbance.scale"}),
            "index,seed,grid_point,planner.weights,disturbance.scale,excursions,cycles,violations,bound_violations,"
            "threshold_violations,late_reentries,peak_over_bound,peak_bounded_value,upper_bound,mean_max_dwell_s,"
            "mean_min_dwell_s,rms_e,peak_e,limited_ticks,diverged");
}

TEST(SweepRow, SummariesUseTheRowsAsWritten) {
  SampleRow r;
  r.index = 3;
  r.seed = 9;
  r.grid_values = {"1"};
  r.cycles = 2;
  r.peak_over_bound = 1.0 / 3.0;
  r.mean_max_dwell_s = 2.0 / 3.0;
  r.rms_e = 0.1 + 0.2;  // 0.30000000000000004, written as 0.3
  const SampleRow rounded = RoundAsWritten(r);
  EXPECT_NE(rounded.peak_over_bound, r.peak_over_bound);  // 12 significant digits, not the double
  EXPECT_EQ(rounded.rms_e, 0.3);
  const SampleRow parsed = ParseRow(FormatRow(r), 1);
  EXPECT_EQ(FormatRow(rounded), FormatRow(parsed));
  for (const auto& column : kSampleMetricColumns) {
    std::visit([&](auto member) { EXPECT_EQ(rounded.*member, parsed.*member) << column.name; }, column.member);
  }
  // Summarize gives the same statistics for the fresh row and the row read back.
  SweepSpec spec;
  spec.scenario = "ch4-reset";
  spec.grid = {{"disturbance.scale", {"1"}}};
  spec.samples_per_point = 4;
  const PointSummary fresh = Summarize(spec, {r}).at(0), read = Summarize(spec, {parsed}).at(0);
  for (const auto& column : kPointSummaryColumns) {
    std::visit([&](auto member) { EXPECT_EQ(fresh.*member, read.*member) << column.name; }, column.member);
  }
  EXPECT_EQ(fresh.mean_peak_over_bound, parsed.peak_over_bound);
}

TEST(SweepRow, EveryColumnIsInTheHeaderOnceAndInStructOrder) {
  const std::string header = FormatHeader(std::vector<std::string>{});
  std::string names = "index,seed,grid_point";
  for (const auto& column : kSampleMetricColumns) names += std::string(",") + column.name;
  EXPECT_EQ(header, names);
  std::set<std::string> unique;
  for (const auto& column : kSampleMetricColumns) EXPECT_TRUE(unique.insert(column.name).second) << column.name;
  for (const auto& column : kPointSummaryColumns) EXPECT_TRUE(unique.insert(std::string("summary.") + column.name).second);
}

// ---- determinism ----------------------------------------------------------

// For ch3-sim (the issue's benchmark scenario) and for the learning relay, whose samples each carry
// a network, a history stack and a learner of their own (issue 13).
TEST(Sweep, ResultsAreByteIdenticalForOneAndTwoThreads) {
  for (const auto& [scenario, duration] : {std::pair<const char*, const char*>{"ch3-sim", "duration_s=5"},
                                           {"ch5-relay-learning", "duration_s=30"}}) {
    SCOPED_TRACE(scenario);
    SweepSpec spec;
    spec.scenario = scenario;
    spec.overrides = {duration};
    spec.grid = {{"disturbance.scale", {"1", "3"}}};
    spec.samples_per_point = 4;
    const fs::path one = Scratch(std::string(scenario) + "-jobs1"), two = Scratch(std::string(scenario) + "-jobs2");
    const SweepReport r1 = RunSweep(spec, one, Jobs(1));
    const SweepReport r2 = RunSweep(spec, two, Jobs(2));
    EXPECT_EQ(r1.computed, 8u);
    EXPECT_EQ(r2.computed, 8u);
    const std::string table = Slurp(one / "results.csv");
    EXPECT_EQ(table, Slurp(two / "results.csv"));
    EXPECT_EQ(Slurp(one / "summary.csv"), Slurp(two / "summary.csv"));
    EXPECT_EQ(Slurp(one / "summary.json"), Slurp(two / "summary.json"));
    const auto lines = Lines(table);
    ASSERT_EQ(lines.size(), 9u);
    EXPECT_EQ(lines[0], FormatHeader(spec));
    for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(lines[i + 1].substr(0, lines[i + 1].find(',')), std::to_string(i));
    EXPECT_EQ(table.find("wall"), std::string::npos);  // timings live in timings.csv
    EXPECT_EQ(Lines(Slurp(two / "timings.csv")).size(), 9u);
  }
}

TEST(Sweep, SampleRerunAloneEqualsItsRow) {
  const SweepSpec spec = SmallSpec();
  const fs::path dir = Scratch("rerun");
  const SweepReport report = RunSweep(spec, dir, Jobs(2));
  const auto lines = Lines(Slurp(dir / "results.csv"));
  ASSERT_EQ(lines.size(), SampleCount(spec) + 1);  // header + one row per sample
  std::vector<SampleRow> rows;
  for (std::size_t i = 0; i < SampleCount(spec); ++i) {
    rows.push_back(RunSample(spec, i));
    EXPECT_EQ(FormatRow(rows.back()), lines[i + 1]) << i;
  }
  // The summary of fresh rows equals the one written from the table (both use the rows' text).
  const auto summary = Summarize(spec, rows);
  ASSERT_EQ(summary.size(), report.summary.size());
  for (std::size_t p = 0; p < summary.size(); ++p) {
    EXPECT_EQ(summary[p].mean_peak_over_bound, report.summary[p].mean_peak_over_bound);
    EXPECT_EQ(summary[p].mean_rms_e, report.summary[p].mean_rms_e);
    EXPECT_EQ(summary[p].samples, 5u);
  }
  // ... and equals a plain `dwell run` of the same overrides (the sweep's
  // decimation of the unused time series does not touch the metrics).
  const sim::Metrics m = RunScenario(LoadScenario(spec.scenario, SampleOverrides(spec, 6))).metrics;
  const SampleRow row = RunSample(spec, 6);
  EXPECT_EQ(row.peak_over_bound, m.peak_over_bound);
  EXPECT_EQ(row.rms_e, m.rms_e);
  EXPECT_EQ(row.cycles, m.cycles);
  EXPECT_EQ(row.seed, SampleSeed(spec.master_seed, 6));
  EXPECT_THROW(RunSample(spec, SampleCount(spec)), InvalidParameter);
}

TEST(Sweep, MergedShardsEqualTheUnshardedTable) {
  const SweepSpec spec = SmallSpec();
  const fs::path whole = Scratch("whole");
  RunSweep(spec, whole, Jobs(2));
  std::vector<fs::path> shards;
  std::size_t rows = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    shards.push_back(Scratch("shard" + std::to_string(k + 1)));
    const SweepReport r = RunSweep(spec, shards.back(), Jobs(1, Shard{k, 3}));
    rows += r.total;
  }
  EXPECT_EQ(rows, SampleCount(spec));
  // Shard 2/3 holds exactly the indices i % 3 == 1.
  const auto second = Lines(Slurp(shards[1] / "results.csv"));
  ASSERT_EQ(second.size(), 4u);  // header + indices 1, 4, 7
  EXPECT_EQ(second[1].substr(0, 2), "1,");
  EXPECT_EQ(second[2].substr(0, 2), "4,");
  EXPECT_EQ(second[3].substr(0, 2), "7,");

  const fs::path merged = Scratch("merged");
  const SweepReport m = MergeSweeps({shards[2], shards[0], shards[1]}, merged);
  EXPECT_EQ(m.total, SampleCount(spec));
  EXPECT_EQ(Slurp(merged / "results.csv"), Slurp(whole / "results.csv"));
  EXPECT_EQ(Slurp(merged / "summary.csv"), Slurp(whole / "summary.csv"));
  EXPECT_EQ(Slurp(merged / "summary.json"), Slurp(whole / "summary.json"));
  // The merged directory is a finished unsharded sweep: resuming it runs nothing.
  EXPECT_EQ(RunSweep(spec, merged, Jobs(2)).computed, 0u);
  EXPECT_EQ(Slurp(merged / "results.csv"), Slurp(whole / "results.csv"));

  EXPECT_THROW(MergeSweeps({shards[0], shards[1]}, Scratch("m2")), InvalidParameter);             // 3/3 missing
  EXPECT_THROW(MergeSweeps({shards[0], shards[0], shards[1]}, Scratch("m3")), InvalidParameter);  // twice
  EXPECT_THROW(MergeSweeps({shards[0], whole}, Scratch("m4")), InvalidParameter);                 // 1/3 with 1/1
}

// ---- resume ---------------------------------------------------------------

TEST(Sweep, MergeComparesGridsAsValuesNotAsText) {
  // Shard 1/2 has one value "1,2"; shard 2/2 has the values "1" and "2": both
  // print as --grid a=1,2, yet they are different sweeps.
  const auto write_shard = [](const std::string& name, const std::string& shard, const std::string& values) {
    const fs::path dir = Scratch(name);
    fs::create_directories(dir);
    Spit(dir / "sweep.json", R"({"format": "dwell-sweep-3", "scenario": "ch4-reset", "overrides": [],
      "grid": [{"key": "a", "values": )" + values + R"(}], "samples_per_point": 1, "master_seed": 1,
      "shard": ")" + shard + R"(", "scenario_fingerprint": "0"})");
    return dir;
  };
  const fs::path one = write_shard("grid-text-1", "1/2", R"(["1,2"])");
  const fs::path two = write_shard("grid-text-2", "2/2", R"(["1", "2"])");
  SampleRow row;  // shard 1/2 finished: its one sample, index 0
  row.seed = SampleSeed(1, 0);
  row.grid_values = {"1,2"};
  Spit(one / "results.csv", FormatHeader(std::vector<std::string>{"a"}) + "\n" + FormatRow(row) + "\n");
  const auto [key, message] = dwell::testing::MessageOf([&] { MergeSweeps({one, two}, Scratch("grid-text-m")); });
  EXPECT_EQ(key, "--grid") << message;
  EXPECT_NE(message.find(R"(grid [{"key":"a","values":["1","2"]}])"), std::string::npos) << message;
}

TEST(Sweep, ResumeRecomputesExactlyTheMissingSamples) {
  const SweepSpec spec = SmallSpec();
  const fs::path reference = Scratch("reference");
  RunSweep(spec, reference, Jobs(2));
  const std::string expected = Slurp(reference / "results.csv");

  // An interrupted run: the journal lost three whole lines (samples 2, 5, 8)
  // and the line being written when it stopped (sample 9, cut mid-number).
  const fs::path dir = Scratch("resume");
  RunSweep(spec, dir, Jobs(1));
  const auto lines = Lines(Slurp(dir / "results.partial.csv"));
  std::string journal;
  std::string cut;
  for (const auto& line : lines) {
    const std::string index = line.substr(0, line.find(','));
    if (index == "2" || index == "5" || index == "8") continue;
    if (index == "9") {
      cut = line.substr(0, line.size() / 2);
      continue;
    }
    journal += line + "\n";
  }
  journal += cut;  // no newline: a truncated last line
  Spit(dir / "results.partial.csv", journal);
  fs::remove(dir / "results.csv");

  std::vector<SweepProgress> progress;
  SweepOptions options = Jobs(2);
  options.on_progress = [&](const SweepProgress& p) { progress.push_back(p); };
  const SweepReport r = RunSweep(spec, dir, options);
  EXPECT_EQ(r.resumed, 6u);
  EXPECT_EQ(r.computed, 4u);
  ASSERT_FALSE(progress.empty());
  EXPECT_EQ(progress.front().done, 6u);
  EXPECT_EQ(progress.back().done, 10u);
  EXPECT_EQ(progress.back().total, 10u);
  EXPECT_EQ(Slurp(dir / "results.csv"), expected);

  // The journal continued on a line boundary: exactly the missing samples were appended.
  const auto after = Lines(Slurp(dir / "results.partial.csv"));
  ASSERT_EQ(after.size(), 11u);
  std::set<std::string> appended;
  for (std::size_t k = 7; k < after.size(); ++k) appended.insert(after[k].substr(0, after[k].find(',')));
  EXPECT_EQ(appended, (std::set<std::string>{"2", "5", "8", "9"}));

  // A finished sweep resumed again runs nothing and rewrites the same table.
  EXPECT_EQ(RunSweep(spec, dir, Jobs(2)).computed, 0u);
  EXPECT_EQ(Slurp(dir / "results.csv"), expected);
}

TEST(Sweep, ResumingWithOtherArgumentsNamesTheDifference) {
  const SweepSpec spec = SmallSpec();
  const fs::path dir = Scratch("mismatch");
  SweepSpec one = spec;
  one.grid = {{"disturbance.scale", {"1"}}};
  one.samples_per_point = 1;
  RunSweep(one, dir, Jobs(1));
  const auto message = [&](const SweepSpec& other, Shard shard = {}) {
    return dwell::testing::MessageOf([&] { RunSweep(other, dir, Jobs(1, shard)); }).second;
  };
  const auto expect_names = [&](const SweepSpec& other, const std::string& expected, Shard shard = {}) {
    const std::string m = message(other, shard);
    EXPECT_NE(m.find(expected), std::string::npos) << "'" << m << "' should name " << expected;
  };
  SweepSpec s = one;
  s.samples_per_point = 2;
  expect_names(s, "--samples 1, this invocation has --samples 2");
  s = one;
  s.master_seed = 8;
  expect_names(s, "--seed");
  s = one;
  s.grid = {{"disturbance.scale", {"2"}}};
  expect_names(s, "--grid disturbance.scale=1");
  s = one;
  s.overrides = {"duration_s=21"};
  expect_names(s, "--set duration_s=20");
  expect_names(one, "--shard 1/1", Shard{0, 2});
  EXPECT_EQ(message(one), "<no exception>");
}

TEST(Sweep, BadScenarioOrGridValueFailsBeforeAnySampleRuns) {
  SweepSpec spec = SmallSpec();
  spec.scenario = "no-such-scenario";
  const fs::path dir = Scratch("bad");
  EXPECT_THROW(RunSweep(spec, dir, Jobs(1)), InvalidParameter);
  spec = SmallSpec();
  spec.grid = {{"disturbance.scale", {"1", "-2"}}};  // the second point is invalid
  EXPECT_THROW(RunSweep(spec, dir, Jobs(2)), InvalidParameter);
  EXPECT_FALSE(fs::exists(dir / "results.partial.csv"));
}

TEST(Sweep, ARunTooLongFailsBeforeAnythingIsWritten) {
  // Before: "vector::reserve" from a worker, after the directory was made.
  // (1e8 s at 100 Hz is 1e10 ticks, beyond the 1e9 a run may have; memory no longer limits a sample.)
  SweepSpec spec = SmallSpec();
  const fs::path dir = Scratch("too-large");
  for (const char* duration : {"duration_s=1e308", "duration_s=1e8"}) {
    spec.overrides = {duration};
    EXPECT_THROW(RunSweep(spec, dir, Jobs(1)), InvalidParameter) << duration;
    EXPECT_THROW(CheckSweep(spec), InvalidParameter) << duration;
    EXPECT_FALSE(fs::exists(dir)) << duration;
  }
  // A sample keeps no time series, so a run long for `dwell run` with record_every 1 is fine here.
  spec.overrides = {"duration_s=2e6"};
  EXPECT_NO_THROW(CheckSweep(spec));
}

TEST(SweepRow, ADivergedSampleIsCountedAndLeftOutOfTheStatistics) {
  SweepSpec spec;
  spec.scenario = "ch4-reset";
  spec.samples_per_point = 3;
  SampleRow ok, blown;
  ok.index = 0;
  ok.peak_over_bound = 0.5;
  ok.peak_e = 0.4;
  ok.rms_e = 0.1;
  ok.mean_max_dwell_s = 18.0;
  ok.violations = 0;
  blown = ok;
  blown.index = 1;
  blown.diverged = 1;
  blown.peak_over_bound = std::numeric_limits<double>::infinity();
  blown.peak_e = std::numeric_limits<double>::infinity();
  blown.violations = 3;
  const SampleRow parsed = ParseRow(FormatRow(blown), 0);  // "inf" round-trips
  EXPECT_EQ(parsed.diverged, 1);
  EXPECT_EQ(FormatRow(parsed), FormatRow(blown));
  const PointSummary p = Summarize(spec, {ok, blown}).at(0);
  EXPECT_EQ(p.samples, 2u);
  EXPECT_EQ(p.diverged_samples, 1u);
  EXPECT_EQ(p.max_peak_over_bound, 0.5);
  EXPECT_EQ(p.mean_peak_over_bound, 0.5);
  EXPECT_EQ(p.max_peak_e, 0.4);
  EXPECT_EQ(p.violations, 0);
  const PointSummary all = Summarize(spec, {blown}).at(0);
  EXPECT_EQ(all.diverged_samples, 1u);
  EXPECT_TRUE(std::isnan(all.mean_peak_over_bound));  // no sample ran to the end: no mean
}

TEST(Sweep, DivergedSamplesAreRowsOfTheTableAndCountedInTheSummary) {
  SweepSpec spec;
  spec.scenario = "ch4-reset";
  spec.overrides = {"duration_s=20"};
  spec.grid = {{"disturbance.bound", {"0.05", "1e300"}}};
  spec.samples_per_point = 2;
  const fs::path dir = Scratch("diverged");
  const SweepReport r = RunSweep(spec, dir, Jobs(2));
  ASSERT_EQ(r.summary.size(), 2u);
  EXPECT_EQ(r.summary[0].diverged_samples, 0u);
  EXPECT_EQ(r.summary[1].diverged_samples, 2u);
  EXPECT_EQ(r.summary[1].samples, 2u);
  const auto lines = Lines(Slurp(dir / "results.csv"));
  ASSERT_EQ(lines.size(), 5u);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    EXPECT_TRUE(lines[i].ends_with(i <= 2 ? ",0" : ",1")) << lines[i];
  }
  const std::string summary = Slurp(dir / "summary.json");
  EXPECT_EQ(summary.find("null"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"diverged_samples\": 2"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"dwell_version\""), std::string::npos);
}

// ---- the theorems' promises, statistically ---------------------------------

// Hypothesis: with the disturbance inside the bound the design assumes
// (scale 1) no sample breaks a dwell-time promise; three times above it
// (scale 3) violations are reported. This is the CI-sized part of the study
// in docs/VALIDATION.md (hundreds of samples; the 1000-seed study is
// scripts/validation_study.sh). The seeds are fixed (master seed 11), so the
// outcome is deterministic; the margins below say it is not an accident of
// those seeds:
//  - ch4-reset, 60 s (three to four excursions of Δt_u = 18 s each): at scale
//    1 the largest ‖e‖/e_M is 0.68 here and 0.74 over 1000 seeds of 120 s, far
//    from 1. At scale 3 the error grows three times as fast in the same
//    budget; 78 % of these samples exceed e_M (98 % at 120 s), so all 100
//    missing it is out of the question.
//  - ch3-sim, 10 s (about three excursions): at scale 1 peak V/V_M stays
//    below 0.07 and every exit meets V_T. At scale 3 the disturbance exceeds
//    the sliding-mode gain d̄ = 0.06 per component, the observer no longer
//    converges inside F, and every sample exits above V_T (2-34) — the bound
//    V_M itself is never reached (peak 0.78 V_M over 1000 seeds).
SweepReport HypothesisSweep(const std::string& scenario, const std::string& duration_s, std::size_t samples,
                            const std::vector<std::string>& overrides = {}) {
  SweepSpec spec;
  spec.scenario = scenario;
  spec.overrides = {"duration_s=" + duration_s};
  spec.overrides.insert(spec.overrides.end(), overrides.begin(), overrides.end());
  spec.grid = {{"disturbance.scale", {"1", "3"}}};
  spec.samples_per_point = samples;
  spec.master_seed = 11;
  return RunSweep(spec, Scratch("hypothesis-" + scenario + std::to_string(overrides.size())), Jobs(2));
}

TEST(SweepHypothesis, Ch4ResetViolatesOnlyAboveTheAssumedDisturbanceBound) {
  const SweepReport r = HypothesisSweep("ch4-reset", "60", 100);
  ASSERT_EQ(r.summary.size(), 2u);
  const PointSummary& inside = r.summary[0];
  const PointSummary& above = r.summary[1];
  EXPECT_EQ(inside.grid_values, std::vector<std::string>{"1"});
  EXPECT_EQ(inside.samples, 100u);
  EXPECT_EQ(inside.violations, 0);
  EXPECT_LT(inside.max_peak_over_bound, 0.8);
  EXPECT_GE(inside.cycles, 300);
  EXPECT_GT(above.samples_with_violations, 50u);
  EXPECT_GT(above.bound_violations, 0);
  EXPECT_GT(above.max_peak_over_bound, 1.0);
}

// GIVEN ch3-sim at its assumed disturbance bound and at 3 times it WHEN swept
// THEN no promise breaks at the bound; above it the sliding-mode observer
// (d̄ = 0.06 per component) cannot drive ẽ to 0, V_σ stays above V_T, and the
// agent, held strictly inside F (planner.hold_point: inside), never leaves:
// no excursion, no violation (it fails safe, without progress). With the hold
// point on ∂F (the text's x_b) the larger push moves it out before the
// threshold: every sample breaks the threshold (2-34), none the bound.
TEST(SweepHypothesis, Ch3SimViolatesOnlyAboveTheAssumedDisturbanceBound) {
  const SweepReport r = HypothesisSweep("ch3-sim", "10", 50);
  ASSERT_EQ(r.summary.size(), 2u);
  const PointSummary& inside = r.summary[0];
  const PointSummary& above = r.summary[1];
  EXPECT_EQ(inside.samples, 50u);
  EXPECT_EQ(inside.violations, 0);
  EXPECT_LT(inside.max_peak_over_bound, 0.1);
  EXPECT_GE(inside.cycles, 100);
  EXPECT_EQ(above.samples, 50u);
  EXPECT_EQ(above.cycles, 0);  // held in F: V_σ never reaches V_T
  EXPECT_EQ(above.violations, 0);
  EXPECT_EQ(above.samples_with_violations, 0u);
  // ... which is no success: every sample is counted as one that never left F.
  EXPECT_EQ(inside.no_excursion_samples, 0u);
  EXPECT_EQ(above.no_excursion_samples, 50u);

  const SweepReport b = HypothesisSweep("ch3-sim", "10", 50, {"planner.hold_point=boundary"});
  ASSERT_EQ(b.summary.size(), 2u);
  EXPECT_EQ(b.summary[0].violations, 0);
  // Every sample breaks a promise, and every broken promise is the threshold
  // (2-34): each sample exits above V_T; none reaches V_M.
  EXPECT_EQ(b.summary[1].samples_with_violations, 50u);
  EXPECT_EQ(b.summary[1].violations, b.summary[1].threshold_violations);
  EXPECT_GT(b.summary[1].threshold_violations, 0);
  EXPECT_EQ(b.summary[1].bound_violations, 0);
}

// ---- the command ----------------------------------------------------------

struct Command {
  int code;
  std::string out, err;
};

/// `dwell sweep ...` through AddSweepCommand (cli.cpp's dispatch maps what it throws to exit codes).
// ---- samples whose base limited the commands (chapter 2) ----------------------

// GIVEN ch2-certified with the base's speed limit lowered to 0.5 m/s (below
// the commands the design gives in the first swerve) and at its own 0.8 m/s
// WHEN swept THEN the limited samples have limited_ticks > 0 in results.csv,
// are counted in limited_samples (summary.csv, summary.json and the printed
// report), and are not hidden by the absence of violations; a holonomic
// scenario's rows say 0.
TEST(Sweep, SamplesWhoseBaseLimitedTheCommandsAreCountedAndNotClean) {
  SweepSpec spec;
  spec.scenario = "ch2-certified";
  spec.overrides = {"duration_s=6"};
  spec.grid = {{"plant.max_linear_mps", {"0.5", "0.8"}}};
  spec.samples_per_point = 2;
  const fs::path dir = Scratch("limited");
  const SweepReport r = RunSweep(spec, dir, Jobs(2));
  ASSERT_EQ(r.summary.size(), 2u);
  EXPECT_EQ(r.summary[0].limited_samples, 2u);
  EXPECT_GT(r.summary[0].limited_ticks, 0);
  EXPECT_EQ(r.summary[0].samples_with_violations, 0u);  // no violation: only limited_samples tells
  EXPECT_EQ(r.summary[1].limited_samples, 0u);
  EXPECT_EQ(r.summary[1].limited_ticks, 0);
  const auto lines = Lines(Slurp(dir / "results.csv"));
  ASSERT_EQ(lines.size(), 5u);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const SampleRow row = ParseRow(lines[i], 1);
    if (row.grid_point == 0) {
      EXPECT_GT(row.limited_ticks, 0) << lines[i];
      // The same count as the run's own summary.json "saturation".ticks.
      const auto result = RunScenario(LoadScenario(spec.scenario, SampleOverrides(spec, row.index)));
      ASSERT_TRUE(result.saturation.has_value());
      EXPECT_EQ(row.limited_ticks, result.saturation->ticks);
    } else {
      EXPECT_EQ(row.limited_ticks, 0) << lines[i];
    }
  }
  EXPECT_NE(Slurp(dir / "summary.json").find("\"limited_samples\": 2"), std::string::npos);
  EXPECT_NE(Lines(Slurp(dir / "summary.csv")).at(0).find(",limited_samples,limited_ticks,"), std::string::npos);
  EXPECT_EQ(RunSample(SmallSpec(), 0).limited_ticks, 0);  // ch4-reset: a plant without limits
}

// GIVEN a sweep directory whose journal dwell wrote before limited_ticks WHEN
// resumed THEN it is refused on one line naming the column, before any
// sample runs; a shard like that is refused by --merge the same way.
TEST(Sweep, AJournalWithoutLimitedTicksIsRefusedOnOneLine) {
  SweepSpec spec = SmallSpec();
  spec.samples_per_point = 1;
  const fs::path dir = Scratch("old-journal");
  RunSweep(spec, dir, Jobs(1));
  // The journal as an earlier dwell wrote it: no limited_ticks column, one sample missing.
  const auto lines = Lines(Slurp(dir / "results.partial.csv"));
  ASSERT_EQ(lines.size(), 3u);
  const auto drop = [](std::string line, std::size_t from_end) {  // removes the field `from_end` fields before the end
    std::size_t at = line.size();
    for (std::size_t k = 0; k <= from_end; ++k) at = line.rfind(',', at - 1);
    const std::size_t next = line.find(',', at + 1);
    return line.erase(at, next - at);
  };
  const std::string old_header = drop(lines[0], 1), old_row = drop(lines[1], 1);
  EXPECT_EQ(old_header.find("limited_ticks"), std::string::npos);
  EXPECT_TRUE(old_header.ends_with(",peak_e,diverged")) << old_header;
  Spit(dir / "results.partial.csv", old_header + "\n" + old_row + "\n");
  const std::string message = dwell::testing::InvalidParameterMessage([&] { RunSweep(spec, dir, Jobs(1)); }, "-o");
  EXPECT_NE(message.find("results.partial.csv: written by an earlier dwell, without the column limited_ticks"),
            std::string::npos)
      << message;
  // A finished shard of an earlier dwell: its results.csv.
  Spit(dir / "results.csv", old_header + "\n" + old_row + "\n" + drop(lines[2], 1) + "\n");
  const std::string merge = dwell::testing::InvalidParameterMessage([&] { MergeSweeps({dir}, Scratch("old-merged")); },
                                                                    "--merge");
  EXPECT_NE(merge.find("results.csv was written by an earlier dwell, without the column limited_ticks"),
            std::string::npos)
      << merge;
}

// GIVEN a sweep directory an earlier dwell wrote with the symmetric sample
// seeds SplitMix64(SplitMix64(m) ^ SplitMix64(i)) (sweep.json format
// dwell-sweep-1, rows holding those seeds) WHEN resumed or merged THEN it is
// refused on one line naming the cause, before any sample runs, and nothing
// in it changes; a journal whose rows hold the old seeds under a current
// sweep.json is refused at its first row, never resumed with other seeds.
TEST(Sweep, ADirectoryWrittenWithTheSymmetricSeedsIsRefusedOnOneLine) {
  SweepSpec spec = SmallSpec();
  spec.samples_per_point = 2;
  const fs::path dir = Scratch("old-seeds");
  RunSweep(spec, dir, Jobs(1));
  const auto old_seed = [](std::uint64_t m, std::uint64_t i) {
    return sim::SplitMix64(sim::SplitMix64(m) ^ sim::SplitMix64(i));
  };
  // The journal and results as an earlier dwell wrote them: the old seed in every row.
  std::string journal;
  const auto lines = Lines(Slurp(dir / "results.partial.csv"));
  ASSERT_EQ(lines.size(), 5u);
  journal = lines[0] + "\n";
  for (std::size_t k = 1; k + 1 < lines.size(); ++k) {  // the last sample missing: a resume would compute it
    SampleRow row = ParseRow(lines[k], 1);
    EXPECT_NE(row.seed, old_seed(spec.master_seed, row.index));
    row.seed = old_seed(spec.master_seed, row.index);
    journal += FormatRow(row) + "\n";
  }
  Spit(dir / "results.partial.csv", journal);
  std::string description = Slurp(dir / "sweep.json");
  const auto at = description.find("dwell-sweep-3");
  ASSERT_NE(at, std::string::npos);
  const std::string current = description;
  description.replace(at, std::string("dwell-sweep-3").size(), "dwell-sweep-1");
  Spit(dir / "sweep.json", description);

  const std::string message = dwell::testing::InvalidParameterMessage([&] { RunSweep(spec, dir, Jobs(1)); }, "-o");
  EXPECT_NE(message.find("sweep.json: written by an earlier dwell whose sample seeds were symmetric"), std::string::npos)
      << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_EQ(Slurp(dir / "results.partial.csv"), journal);  // nothing resumed, nothing computed
  Spit(dir / "results.csv", journal);
  const std::string merge =
      dwell::testing::InvalidParameterMessage([&] { MergeSweeps({dir}, Scratch("old-seeds-merged")); }, "--merge");
  EXPECT_NE(merge.find("written by an earlier dwell whose sample seeds were symmetric"), std::string::npos) << merge;

  // The rows alone (a sweep.json of this dwell): the first row's seed is not this sweep's.
  Spit(dir / "sweep.json", current);
  fs::remove(dir / "results.csv");
  const std::string rows = dwell::testing::InvalidParameterMessage([&] { RunSweep(spec, dir, Jobs(1)); }, "-o");
  EXPECT_NE(rows.find("results.partial.csv:2: row of sample 0 does not belong to this sweep"), std::string::npos) << rows;
  EXPECT_EQ(Slurp(dir / "results.partial.csv"), journal);
}

// GIVEN a sweep directory an earlier dwell wrote before the column excursions
// and before a cycle's exit was the supervisor's t_u (sweep.json format
// dwell-sweep-2) WHEN resumed or merged THEN it is refused on one line naming
// the cause, before any sample runs, and its journal is left as it was.
TEST(Sweep, ADirectoryWrittenBeforeTheExcursionsColumnIsRefusedOnOneLine) {
  SweepSpec spec = SmallSpec();
  spec.samples_per_point = 1;
  const fs::path dir = Scratch("old-exits");
  RunSweep(spec, dir, Jobs(1));
  std::string description = Slurp(dir / "sweep.json");
  const auto at = description.find("dwell-sweep-3");
  ASSERT_NE(at, std::string::npos);
  description.replace(at, std::string("dwell-sweep-3").size(), "dwell-sweep-2");
  Spit(dir / "sweep.json", description);
  const auto lines = Lines(Slurp(dir / "results.partial.csv"));
  ASSERT_EQ(lines.size(), 3u);
  const std::string journal = lines[0] + "\n" + lines[1] + "\n";  // the last sample missing: a resume would compute it
  Spit(dir / "results.partial.csv", journal);
  const std::string message = dwell::testing::InvalidParameterMessage([&] { RunSweep(spec, dir, Jobs(1)); }, "-o");
  EXPECT_NE(message.find("sweep.json: written by an earlier dwell whose rows have no column excursions and read the "
                         "threshold at the exit of the longest spell outside F"),
            std::string::npos)
      << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_EQ(Slurp(dir / "results.partial.csv"), journal);
  const std::string merge =
      dwell::testing::InvalidParameterMessage([&] { MergeSweeps({dir}, Scratch("old-exits-merged")); }, "--merge");
  EXPECT_NE(merge.find("written by an earlier dwell whose rows have no column excursions"), std::string::npos) << merge;
}

// GIVEN samples that end before the supervisor begins its first excursion
// (ch3-sim for 1 s: its first minimum dwell, from t = 0, is 1.6 s) and
// samples that leave F WHEN swept THEN the rows say excursions = 0 and 1 or
// more, the summary counts the first as no_excursion_samples (summary.csv,
// summary.json), though neither has a violation.
TEST(Sweep, SamplesThatNeverLeftFAreCountedApartFromCleanOnes) {
  SweepSpec spec;
  spec.scenario = "ch3-sim";
  spec.grid = {{"duration_s", {"1", "5"}}};
  spec.samples_per_point = 2;
  const fs::path dir = Scratch("no-excursion");
  const SweepReport r = RunSweep(spec, dir, Jobs(2));
  ASSERT_EQ(r.summary.size(), 2u);
  EXPECT_EQ(r.summary[0].violations, 0);
  EXPECT_EQ(r.summary[0].no_excursion_samples, 2u);
  EXPECT_EQ(r.summary[1].violations, 0);
  EXPECT_EQ(r.summary[1].no_excursion_samples, 0u);
  const auto lines = Lines(Slurp(dir / "results.csv"));
  ASSERT_EQ(lines.size(), 5u);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const SampleRow row = ParseRow(lines[i], 1);
    if (row.grid_point == 0) {
      EXPECT_EQ(row.excursions, 0) << lines[i];
      EXPECT_EQ(row.cycles, 0) << lines[i];
    } else {
      EXPECT_GE(row.excursions, 1) << lines[i];
    }
  }
  EXPECT_NE(Slurp(dir / "summary.json").find("\"no_excursion_samples\": 2"), std::string::npos);
  EXPECT_NE(Lines(Slurp(dir / "summary.csv")).at(0).find(",no_excursion_samples"), std::string::npos);
}

Command RunCommand(std::vector<std::string> args) {
  CLI::App app{"dwell", "dwell"};
  std::stringstream out, err;
  const auto run = cli::AddSweepCommand(app, out, err);
  args.insert(args.begin(), "sweep");
  std::reverse(args.begin(), args.end());
  app.parse(args);
  const int code = run();
  return {code, out.str(), err.str()};
}

TEST(SweepCommand, SweepsShardsAndMergesAndIsQuietOffATerminal) {
  const fs::path whole = Scratch("cli-whole"), s1 = Scratch("cli-s1"), s2 = Scratch("cli-s2"), merged = Scratch("cli-m");
  const std::vector<std::string> base = {"ch4-reset", "--samples", "3", "--grid", "disturbance.scale=1,2",
                                         "--duration", "10", "--seed", "5"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };
  const Command c = RunCommand(with({"-j", "2", "-o", whole.string()}));
  EXPECT_EQ(c.code, 0);
  EXPECT_NE(c.out.find("6 samples"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("results in " + whole.string()), std::string::npos) << c.out;
  EXPECT_EQ(c.err, "");  // not a terminal: no progress bar
  EXPECT_EQ(RunCommand(with({"--shard", "1/2", "-q", "-o", s1.string()})).out, s1.string() + "\n");
  EXPECT_EQ(RunCommand(with({"--shard", "2/2", "-q", "-o", s2.string()})).code, 0);
  EXPECT_EQ(RunCommand({"--merge", s1.string(), s2.string(), "-o", merged.string()}).code, 0);
  EXPECT_EQ(Slurp(merged / "results.csv"), Slurp(whole / "results.csv"));
  EXPECT_EQ(Slurp(merged / "summary.json"), Slurp(whole / "summary.json"));
  EXPECT_NE(c.out.find("  limited "), std::string::npos) << c.out;  // the column of the printed table
  EXPECT_EQ(c.out.find("commands limited by the base"), std::string::npos) << c.out;  // ch4-reset: none
  EXPECT_NE(c.out.find("  no exc. "), std::string::npos) << c.out;
  EXPECT_EQ(c.out.find("never left F"), std::string::npos) << c.out;  // every sample left F
}

// GIVEN samples that never leave F WHEN printed THEN the report says how many
// and that their 0 violations test nothing.
TEST(SweepCommand, TheReportNamesTheSamplesThatNeverLeftF) {
  const fs::path dir = Scratch("cli-no-excursion");
  const Command c = RunCommand({"ch3-sim", "--samples", "2", "--duration", "1", "-j", "2", "-o", dir.string()});
  EXPECT_EQ(c.code, 0) << c.err;
  EXPECT_NE(c.out.find("  2 of 2 samples never left F (excursions = 0 in results.csv): their 0 violations test "
                       "nothing\n"),
            std::string::npos)
      << c.out;
}

// GIVEN a chapter 2 sweep whose base limits the commands WHEN printed THEN
// the report says how many samples were limited and why they are not clean.
TEST(SweepCommand, TheReportNamesTheLimitedSamples) {
  const fs::path dir = Scratch("cli-limited");
  const Command c = RunCommand({"ch2-certified", "--samples", "2", "--duration", "6", "--set",
                                "plant.max_linear_mps=0.5", "-j", "2", "-o", dir.string()});
  EXPECT_EQ(c.code, 0) << c.err;
  EXPECT_NE(c.out.find("  2 of 2 samples had commands limited by the base (limited_ticks > 0 in results.csv): "
                       "c = v_max of (2-38) does not hold for them, their budgets are not certified\n"),
            std::string::npos)
      << c.out;
}

TEST(SweepCommand, BadArgumentsAreInvalidArgument) {
  const std::string dir = Scratch("cli-bad").string();
  const std::vector<std::vector<std::string>> bad = {
      {"ch4-reset", "--samples", "2", "--grid", "disturbance.scale", "-o", dir},
      {"ch4-reset", "--samples", "2", "--shard", "3/2", "-o", dir},
      {"ch4-reset", "--samples", "2", "--jobs", "0", "-o", dir},
      {"nope", "--samples", "2", "-o", dir},
      {"ch4-reset", "-o", dir},
      {"--merge", dir, "--samples", "2", "-o", dir},
  };
  for (const auto& args : bad) {
    EXPECT_THROW(RunCommand(args), std::invalid_argument) << args[0] << " " << args[1];
  }
}

}  // namespace
}  // namespace dwell::scenario
