// Golden outputs of every built-in scenario (seeds 1 and 2): the whole
// cycles.csv, the metrics of summary.json and the first and last 2 s of
// timeseries.csv (and for the chapter 5 relay the whole relay_excursions.csv),
// compared with tests/golden/data/ cell for cell, as text.
// They catch any change of behaviour, on purpose or not: a refactor must keep
// them. Outputs may gain columns and metrics (a new signal is not a change of
// the old ones), never lose or change one.
//
// Regenerating them (scripts/regenerate_goldens.sh) is legitimate only for a
// documented behaviour change, named in the commit and in docs/FIDELITY.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dwell/scenario/scenario.hpp"
#include "dwell/sim/run_output.hpp"

namespace dwell {
namespace {

namespace fs = std::filesystem;

constexpr double kWindowS = 2.0;  ///< seconds of timeseries.csv kept at each end

struct GoldenFiles {
  std::string cycles, metrics, head, tail;
  std::string relay;  ///< relay_excursions.csv; empty for the designs without a relay report
};

/// The four golden texts of one run, made exactly as `dwell run` writes them.
GoldenFiles MakeGolden(const std::string& scenario_name, int seed) {
  const scenario::Scenario s = scenario::LoadScenario(scenario_name, {"seed=" + std::to_string(seed)});
  const sim::SimulationResult result = scenario::RunScenario(s);
  GoldenFiles g;
  g.cycles = sim::CyclesToCsv(result.cycles);
  g.metrics = sim::MetricsToJson(result.metrics).dump(2) + "\n";
  if (result.relay) g.relay = sim::RelayReportToCsv(*result.relay);
  std::istringstream csv(sim::TableToCsv(result.series));
  std::string header, line;
  std::getline(csv, header);
  g.head = g.tail = header + "\n";
  const double end_s = s.simulation.duration_s;
  while (std::getline(csv, line)) {
    const double t = std::stod(line.substr(0, line.find(',')));
    if (t <= kWindowS + 1e-9) g.head += line + "\n";
    if (t >= end_s - kWindowS - 1e-9) g.tail += line + "\n";
  }
  return g;
}

fs::path GoldenDir(const std::string& scenario_name, int seed) {
  return fs::path(DWELL_GOLDEN_DIR) / (scenario_name + "-seed" + std::to_string(seed));
}

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    ADD_FAILURE() << "missing golden file " << path << " (scripts/regenerate_goldens.sh makes it)";
    return {};
  }
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void WriteText(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  ASSERT_TRUE(out.good()) << "cannot write " << path;
}

std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  return cells;
}

/// A CSV file may gain columns, never lose one or change a cell of one: fails
/// at the first cell that differs, naming the file, the line and the column.
void ExpectSameColumns(const std::string& expected, const std::string& actual, const fs::path& file) {
  std::istringstream a(expected), b(actual);
  std::string la, lb;
  ASSERT_TRUE(std::getline(a, la) && std::getline(b, lb)) << file.string() << ": no header";
  const std::vector<std::string> golden_columns = SplitCells(la), now_columns = SplitCells(lb);
  std::vector<std::size_t> where;
  for (const std::string& column : golden_columns) {
    const auto it = std::find(now_columns.begin(), now_columns.end(), column);
    ASSERT_NE(it, now_columns.end()) << file.string() << ": column " << column << " is gone";
    where.push_back(static_cast<std::size_t>(it - now_columns.begin()));
  }
  for (int line = 2;; ++line) {
    const bool more_a = static_cast<bool>(std::getline(a, la));
    const bool more_b = static_cast<bool>(std::getline(b, lb));
    if (!more_a && !more_b) return;
    ASSERT_TRUE(more_a && more_b) << file.string() << ":" << line << ": " << (more_a ? "rows missing" : "extra rows");
    const std::vector<std::string> golden = SplitCells(la), now = SplitCells(lb);
    ASSERT_EQ(golden.size(), golden_columns.size()) << file.string() << ":" << line;
    ASSERT_EQ(now.size(), now_columns.size()) << file.string() << ":" << line;
    for (std::size_t c = 0; c < golden.size(); ++c) {
      ASSERT_EQ(golden[c], now[where[c]]) << file.string() << ":" << line << " column " << golden_columns[c];
    }
  }
}

/// summary.json may gain metrics, never lose or change one.
void ExpectMetricsKept(const std::string& expected, const std::string& actual, const fs::path& file) {
  const auto golden = nlohmann::json::parse(expected);
  const auto now = nlohmann::json::parse(actual);
  for (const auto& [key, value] : golden.items()) {
    ASSERT_TRUE(now.contains(key)) << file.string() << ": metric " << key << " is gone";
    EXPECT_EQ(now.at(key).dump(), value.dump()) << file.string() << ": metric " << key;
  }
}

class Golden : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(Golden, FreshRunMatchesTheCommittedOutputs) {
  const auto& [name, seed] = GetParam();
  const GoldenFiles now = MakeGolden(name, seed);
  const fs::path dir = GoldenDir(name, seed);
  if (const char* regenerate = std::getenv("DWELL_REGENERATE_GOLDENS"); regenerate && std::string(regenerate) == "1") {
    WriteText(dir / "cycles.csv", now.cycles);
    WriteText(dir / "metrics.json", now.metrics);
    WriteText(dir / "timeseries_head.csv", now.head);
    WriteText(dir / "timeseries_tail.csv", now.tail);
    if (!now.relay.empty()) WriteText(dir / "relay_excursions.csv", now.relay);
    GTEST_SKIP() << "regenerated " << dir;
  }
  ExpectSameColumns(ReadText(dir / "cycles.csv"), now.cycles, dir / "cycles.csv");
  ExpectMetricsKept(ReadText(dir / "metrics.json"), now.metrics, dir / "metrics.json");
  ExpectSameColumns(ReadText(dir / "timeseries_head.csv"), now.head, dir / "timeseries_head.csv");
  ExpectSameColumns(ReadText(dir / "timeseries_tail.csv"), now.tail, dir / "timeseries_tail.csv");
  if (!now.relay.empty() || fs::exists(dir / "relay_excursions.csv")) {
    ExpectSameColumns(ReadText(dir / "relay_excursions.csv"), now.relay, dir / "relay_excursions.csv");
  }
}

std::vector<std::tuple<std::string, int>> EveryBuiltinAndSeed() {
  std::vector<std::tuple<std::string, int>> cases;
  for (const auto& b : scenario::BuiltinScenarios()) {
    for (int seed : {1, 2}) cases.emplace_back(std::string(b.name), seed);
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Builtins, Golden, ::testing::ValuesIn(EveryBuiltinAndSeed()),
                         [](const ::testing::TestParamInfo<std::tuple<std::string, int>>& case_info) {
                           std::string name =
                               std::get<0>(case_info.param) + "_seed" + std::to_string(std::get<1>(case_info.param));
                           for (char& c : name) c = (c == '-' || c == '.') ? '_' : c;
                           return name;
                         });

TEST(Golden, EveryBuiltinHasGoldens) {
  for (const auto& b : scenario::BuiltinScenarios()) {
    for (int seed : {1, 2}) EXPECT_TRUE(fs::exists(GoldenDir(std::string(b.name), seed) / "cycles.csv")) << b.name;
  }
}

}  // namespace
}  // namespace dwell
