// `dwell run` of a chapter 2 scenario: the visibility plan of the nominal path
// printed before the simulation and written to summary.json
// ("visibility_plan"), and `--check-only`, which stops after it (exit code 0
// when every predicted loss is within Theorem 2.1's worst-case budget (2-36),
// 5 when one is over, 2 for a holonomic scenario), end to end through the
// real binary.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "../support/run_binary.hpp"

namespace {

namespace fs = std::filesystem;

using Result = dwell::testing::BinaryResult;

fs::path ScratchRoot() { return fs::temp_directory_path() / ("dwell-check-cli-" + std::to_string(::getpid())); }

fs::path ScratchDir(const std::string& name) {
  const fs::path dir = ScratchRoot() / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir;
}

/// Removes this process's scratch directories after the last test (before: one left in /tmp per test run).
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

Result RunBinary(const std::vector<std::string>& args) { return dwell::testing::RunBinary(DWELL_BINARY, args); }

std::size_t Count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

// GIVEN ch2-certified with V_M = 50 (a worst-case budget (2-36) of 3.5 s
// against its four nominal losses of about 2 s) WHEN --check-only THEN the
// table lists the five visible and four lost intervals, each loss "ok", exit
// code 0, and nothing is created (no simulation, no run directory).
TEST(DwellRunCheckOnly, EveryLossWithinBudgetExitsZeroAndWritesNothing) {
  const fs::path dir = ScratchDir("within");
  const Result r = RunBinary({"run", "ch2-certified", "--check-only", "--set", "dwell.V_M=50", "-o", dir.string()});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(r.out.find("visibility of the landmark along q_d(t) over [0, 40] s"), 0u) << r.out;
  EXPECT_EQ(Count(r.out, "\n  visible "), 5u) << r.out;
  EXPECT_EQ(Count(r.out, "\n  lost "), 4u) << r.out;
  EXPECT_EQ(Count(r.out, "  ok\n"), 4u) << r.out;
  EXPECT_EQ(Count(r.out, "  over\n"), 0u) << r.out;
  EXPECT_NE(r.out.find("every predicted loss within budget (4 of 4)"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_EQ(r.out.find("cycles completed"), std::string::npos);  // it did not simulate
}

// GIVEN ch2-certified's camera narrowed to 0.9 rad (every loss about 3.1 s
// against its 1.74 s) WHEN --check-only THEN every loss reads "over" and the
// exit code is 5; -q prints nothing and keeps the code.
TEST(DwellRunCheckOnly, ALossOverBudgetExitsWithCode5) {
  const std::vector<std::string> args = {"run", "ch2-certified", "--check-only", "--set", "region.viewing_angle_rad=0.9"};
  const Result r = RunBinary(args);
  EXPECT_EQ(r.code, 5) << r.out << r.err;
  EXPECT_EQ(Count(r.out, "  over\n"), 4u) << r.out;
  EXPECT_NE(r.out.find("4 of 4 predicted losses over budget"), std::string::npos) << r.out;
  std::vector<std::string> quiet = args;
  quiet.push_back("-q");
  const Result q = RunBinary(quiet);
  EXPECT_EQ(q.code, 5);
  EXPECT_EQ(q.out, "");
}

// GIVEN a holonomic scenario WHEN --check-only THEN one line naming the flag and why, exit code 2.
TEST(DwellRunCheckOnly, AHolonomicScenarioIsRefusedOnOneLine) {
  const Result r = RunBinary({"run", "ch3-sim", "--check-only"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err,
            "dwell: error: --check-only: ch3-sim is a chapter3 scenario; the check at load applies to chapter 2 "
            "scenarios (design chapter2), the holonomic designs plan their excursions online\n");
}

// GIVEN a chapter 2 run WHEN simulated THEN the table comes before the run's
// summary and summary.json holds it as "visibility_plan", the same intervals.
TEST(DwellRunCheckOnly, ARunPrintsThePlanFirstAndWritesItToTheSummary) {
  const fs::path dir = ScratchDir("run");
  const Result r = RunBinary({"run", "ch2-certified", "--duration", "5", "--no-report", "-o", dir.string()});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto table = r.out.find("visibility of the landmark"), summary = r.out.find("ch2-certified (seed 1");
  ASSERT_NE(table, std::string::npos) << r.out;
  ASSERT_NE(summary, std::string::npos) << r.out;
  EXPECT_LT(table, summary);
  const auto plan = nlohmann::json::parse(Slurp(dir / "summary.json")).at("visibility_plan");
  EXPECT_EQ(plan.at("condition"), "thm2.1");
  EXPECT_EQ(plan.at("V_T"), 0.005);
  EXPECT_EQ(plan.at("losses"), 1);  // [0, 5] s: seen, lost from 1.6 s to 3.6 s, seen
  ASSERT_EQ(plan.at("intervals").size(), 3u);
  const auto& loss = plan.at("intervals").at(1);
  EXPECT_EQ(loss.at("kind"), "lost");
  EXPECT_NEAR(loss.at("length_s").get<double>(), 2.0, 0.1);
  EXPECT_EQ(loss.at("budget_s"), plan.at("max_loss_s"));
  EXPECT_EQ(loss.at("within_budget"), loss.at("length_s").get<double>() <= plan.at("max_loss_s").get<double>());
  EXPECT_EQ(plan.at("within_budget"), plan.at("losses_over_budget") == 0);
  EXPECT_EQ(plan.at("intervals").at(2).at("to_end"), true);
}

TEST(DwellRunCheckOnly, HelpDocumentsTheFlagAndItsExitCodes) {
  const Result r = RunBinary({"run", "--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--check-only"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("5 when one is over"), std::string::npos) << r.out;
}

// The online planner's keys (planner.hold_before_loss, planner.on_budget_exhausted):
// a bad value is a usage error, exit 2, one line on stderr naming the key and the value, before anything runs.
TEST(DwellRunPlanner, BadPlannerValuesExitTwoWithOneLine) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"planner.hold_before_loss=maybe", "planner.hold_before_loss = maybe; expected true or false"},
      {"planner.on_budget_exhausted=spin", "planner.on_budget_exhausted = spin; expected one of: continue, face_landmark"},
  };
  for (const auto& [set, expected] : cases) {
    SCOPED_TRACE(set);
    const fs::path dir = ScratchDir("bad-planner");
    const Result r = RunBinary({"run", "ch2-certified", "--set", set, "-o", dir.string()});
    EXPECT_EQ(r.code, 2) << r.out << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(Count(r.err, "\n"), 1u) << r.err;
    EXPECT_EQ(r.err.find("dwell: error: "), 0u) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir));
  }
}

// face_landmark on the negative control (a 0.9 rad camera): summary.json counts the turns, and the late
// regain stays late in the metrics.
TEST(DwellRunPlanner, FacingTheLandmarkIsCountedInTheSummary) {
  const fs::path dir = ScratchDir("face");
  const Result r = RunBinary({"run", "ch2-certified", "--duration", "6", "--no-report", "--set",
                              "region.viewing_angle_rad=0.9", "--set", "planner.on_budget_exhausted=face_landmark",
                              "-o", dir.string()});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto summary = nlohmann::json::parse(Slurp(dir / "summary.json"));
  EXPECT_EQ(summary.at("planner_events").at("budget_exhausted_turns"), 1);
  EXPECT_GT(summary.at("planner_events").at("turn_s").get<double>(), 0.0);
  EXPECT_EQ(summary.at("metrics").at("late_reentries"), 1);
  EXPECT_NE(r.out.find("planner_events: holds 0, held_s 0.000 s, budget_exhausted_turns 1,"), std::string::npos) << r.out;
  fs::remove_all(dir);
}

}  // namespace
