// `dwell budget`: in-process through dwell::cli::Run, and end to end through
// the real binary (help text, exit codes, one-line errors on stderr and nothing
// on stdout when it fails).
//
// Hand values used throughout, for thm3.1 with k1 = 3, k2 = 3, c = 0.5,
// d_bar = 0.06, V_M = 0.2025, V_T = 1e-4 (V_entry = V_M, V_exit = V_T by default):
//   lambda_s = 2 min(3, 3 - 0.5) = 5, lambda_u = 2 * 0.5 + 1 = 2, drift = 0.5 * 0.06^2 = 0.0018
//   min inside  = ln(0.2025/1e-4)/5 = 7.6133249795406395/5 = 1.5226649959081279 s  -> "1.523 s"
//   max outside = 0.5 ln((0.2025 + 0.0009)/(1e-4 + 0.0009)) = 0.5 ln(203.4) = 2.6575872418072298 s -> "2.658 s"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "budget_command.hpp"
#include "cli.hpp"
#include "dwell/scenario/scenario.hpp"
#include "dwell/theory/budget.hpp"

#include "../support/run_binary.hpp"

namespace dwell::cli {
namespace {

constexpr double kMinInside = 1.5226649959081279;   // see the header comment
constexpr double kMaxOutside = 2.6575872418072298;  // see the header comment

const std::vector<std::string> kThm31Args = {"budget", "thm3.1", "--k1",  "3",      "--k2",  "3",   "--c", "0.5",
                                             "--d_bar", "0.06",  "--V_M", "0.2025", "--V_T", "1e-4"};

using Result = dwell::testing::BinaryResult;

Result RunCli(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = Run(args, out, err);
  return {code, out.str(), err.str()};
}

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

std::size_t LineCount(const std::string& text) { return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')); }

/// A usage error: exit 2, exactly one line on stderr starting "dwell: error: ", nothing on stdout.
void ExpectUsageError(const Result& r) {
  EXPECT_EQ(r.code, kUsage) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(LineCount(r.err), 1u) << r.err;
  EXPECT_TRUE(r.err.starts_with("dwell: error: ")) << r.err;
  EXPECT_TRUE(r.err.ends_with("\n")) << r.err;
}

/// A file in the system temp directory, unique to this process and test, removed at scope exit.
class TempFile {
 public:
  TempFile(const std::string& stem, const std::string& text) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("dwell_budget_cli_test_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name() +
             "_" + stem + ".yaml");
    std::ofstream(path_) << text;
  }
  ~TempFile() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

// Line numbers matter: tests point at them.
const char* const kThm31Yaml =
    "# thm3.1 budget for the CLI tests\n"  // 1
    "condition: thm3.1\n"                  // 2
    "k1: 3\n"                              // 3
    "k2: 3\n"                              // 4
    "c: 0.5\n"                             // 5
    "d_bar: 0.06\n"                        // 6
    "V_M: 0.2025\n"                        // 7
    "V_T: 1e-4\n";                         // 8

// ---------------------------------------------------------------------------
// In-process: dwell::cli::Run
// ---------------------------------------------------------------------------

TEST(BudgetCli, TableShowsHandComputedTimes) {
  const Result r = RunCli(kThm31Args);
  ASSERT_EQ(r.code, kOk) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_TRUE(Contains(r.out, "thm3.1")) << r.out;
  EXPECT_TRUE(Contains(r.out, "Theorem 3.1")) << r.out;
  EXPECT_TRUE(Contains(r.out, "min time inside F")) << r.out;
  EXPECT_TRUE(Contains(r.out, "1.523 s")) << r.out;  // 1.5226649959081279
  EXPECT_TRUE(Contains(r.out, "max time outside F")) << r.out;
  EXPECT_TRUE(Contains(r.out, "2.658 s")) << r.out;  // 2.6575872418072298
  EXPECT_TRUE(Contains(r.out, "[default]")) << r.out;  // V_entry, V_exit
}

TEST(BudgetCli, JsonHasTheNumbers) {
  std::vector<std::string> args = kThm31Args;
  args.push_back("--json");
  const Result r = RunCli(args);
  ASSERT_EQ(r.code, kOk) << r.err;
  EXPECT_EQ(r.err, "");
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("condition"), "thm3.1");
  EXPECT_NEAR(j.at("min_inside_s").get<double>(), kMinInside, 1e-12 * kMinInside);
  EXPECT_NEAR(j.at("max_outside_s").get<double>(), kMaxOutside, 1e-12 * kMaxOutside);
  EXPECT_EQ(j.at("max_outside_unbounded"), false);
  EXPECT_EQ(j.at("derived").at("lambda_s").get<double>(), 5.0);
  EXPECT_EQ(j.at("derived").at("lambda_u").get<double>(), 2.0);
  EXPECT_NEAR(j.at("derived").at("drift").get<double>(), 0.0018, 1e-12 * 0.0018);
  EXPECT_EQ(j.at("inputs").at("k1").get<double>(), 3.0);
  EXPECT_EQ(j.at("inputs").at("V_entry").get<double>(), 0.2025);  // defaulted to V_M
  EXPECT_EQ(j.at("inputs").at("V_exit").get<double>(), 1e-4);     // defaulted to V_T
  EXPECT_EQ(j.at("defaulted"), nlohmann::json::array({"V_entry", "V_exit"}));
}

TEST(BudgetCli, UnboundedMaxDwellIsNullInJsonAndWordedInTheTable) {
  // thm5.1 without drift: V_r stays 0 after a reset, no maximum dwell.
  const std::vector<std::string> args = {"budget", "thm5.1", "--lambda_r_u", "0.5", "--delta_r_u", "0", "--V_bound", "0.02"};
  const Result table = RunCli(args);
  ASSERT_EQ(table.code, kOk) << table.err;
  EXPECT_TRUE(Contains(table.out, "unbounded")) << table.out;
  std::vector<std::string> json_args = args;
  json_args.push_back("--json");
  const Result json = RunCli(json_args);
  ASSERT_EQ(json.code, kOk) << json.err;
  const nlohmann::json j = nlohmann::json::parse(json.out);
  EXPECT_TRUE(j.at("max_outside_s").is_null());
  EXPECT_EQ(j.at("max_outside_unbounded"), true);
}

TEST(BudgetCli, ExampleCh4ResetGives18Seconds) {
  // Section 4.6 with the reset map: e_M/d_bar = 0.9/0.05 = 18.00 s, as the dissertation reports.
  const Result r = RunCli({"budget", "--example", "ch4-reset"});
  ASSERT_EQ(r.code, kOk) << r.err;
  EXPECT_TRUE(Contains(r.out, "18.000 s")) << r.out;
}

// The quick start's first output and the scenario it names must not give two
// budgets for one vehicle: the example reads the bounds 0.9 and 0.14 as the
// built-in scenario does (bound_mapping e: V_M = 0.2025, V_T = 0.0049), and
// ch3-quadcopter-z is the other reading (V = ½b²: 0.405, 0.0098).
TEST(BudgetCli, ExampleCh3QuadcopterReadsTheBoundsAsTheScenarioDoes) {
  const dwell::scenario::Scenario s = dwell::scenario::LoadScenario("ch3-quadcopter");
  const dwell::scenario::Scenario z = dwell::scenario::LoadScenario(
      "ch3-quadcopter", {"dwell.bound_mapping=z", "planner.cushion_depth=1.0"});  // FIDELITY: its cushion does not fit
  for (const auto& [example, scenario] : {std::pair{"ch3-quadcopter", &s}, std::pair{"ch3-quadcopter-z", &z}}) {
    SCOPED_TRACE(example);
    const Result r = RunCli({"budget", "--example", example, "--json"});
    ASSERT_EQ(r.code, kOk) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("condition").get<std::string>(), "rem3.1");
    EXPECT_DOUBLE_EQ(j.at("inputs").at("V_M").get<double>(), scenario->supervisor.dwell.V_M);
    EXPECT_DOUBLE_EQ(j.at("inputs").at("V_T").get<double>(), scenario->supervisor.dwell.V_T);
  }
  // Remark 3.1 worst case, e2_exit = sqrt(2 V_T) = 0.098994949366116658:
  //   (sqrt(0.0098 + 2 (0.2025 - 0.0049)) - 0.098994949366116658)/0.035
  //   = (0.6363961030678927 - 0.098994949366116658)/0.035 = 15.354318677193602 s;
  //   Theorem 3.1: ln(0.2025/0.0049)/0.8 = 4.6518808517875161 s (the ratio V_M/V_T of the z reading).
  const nlohmann::json j = nlohmann::json::parse(RunCli({"budget", "--example", "ch3-quadcopter", "--json"}).out);
  EXPECT_NEAR(j.at("max_outside_s").get<double>(), 15.354318677193602, 1e-12 * 15.354318677193602);
  EXPECT_NEAR(j.at("min_inside_s").get<double>(), 4.6518808517875161, 1e-12 * 4.6518808517875161);
}

TEST(BudgetCli, ExampleCh5ExplorerGivesRemark51Time) {
  // 0.2/0.0067 = 29.850746268656716 s (30.0 s in the dissertation, with d_bar_e = 1/150).
  const Result r = RunCli({"budget", "--example", "ch5-explorer", "--json"});
  ASSERT_EQ(r.code, kOk) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j.at("max_outside_s").get<double>(), 29.850746268656716, 1e-12 * 29.850746268656716);
}

// Theorem 2.1, Section 2.5 gains with c = v_max = 0.7, d_bar = 0.05, V_M = 0.5, V_T = 0.005:
//   lambda_s = 2 min(0.2, 0.8, 1.2) = 0.4, lambda_u = 2.4, eps = 0.00125
//   min inside  = ln(0.5/0.005)/0.4 = 11.512925464970228 s -> "11.513 s"
//   max outside = ln((0.5 + 0.00125/2.4)/(0.005 + 0.00125/2.4))/2.4 = 1.8779668366051129 s -> "1.878 s"
const std::vector<std::string> kThm21Args = {"budget", "thm2.1", "--k1",    "0.2",  "--k2",  "0.8", "--k3",
                                             "1.2",    "--c",    "0.7",     "--d_bar", "0.05", "--V_M", "0.5",
                                             "--V_T",  "0.005"};

TEST(BudgetCli, Thm21FlagsGiveTheHandComputedTimes) {
  const Result r = RunCli(kThm21Args);
  ASSERT_EQ(r.code, kOk) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_TRUE(Contains(r.out, "Theorem 2.1, (2-35), (2-36) and (2-40)")) << r.out;
  EXPECT_TRUE(Contains(r.out, "11.513 s")) << r.out;
  EXPECT_TRUE(Contains(r.out, "1.878 s")) << r.out;
  EXPECT_TRUE(Contains(r.out, "sup |v1|")) << r.out;  // the reading of c, shown with its value
}

TEST(BudgetCli, Thm21ExamplesMatchTheirHandValues) {
  struct Example {
    const char* name;
    double min_inside_s, max_outside_s, lambda_s, lambda_u, epsilon;
  };
  // ch2-sim: lambda_s = 2 min(10, 10, 20) = 20, lambda_u = 2 * 1 + 1 = 3, eps = 0.5 (1.5 sqrt 3)^2 = 3.375;
  //   min = ln(100/0.05)/20 = 0.38004512297710413; max = ln((100 + 1.125)/(0.05 + 1.125))/3 = 1.4850297425941779.
  // ch2-turtlebot: lambda_s = 0.4, lambda_u = 2.4, eps = 0.5 * 0.1^2 = 0.005;
  //   min = ln(1/0.01)/0.4 = 11.512925464970228; max = ln((1 + 0.005/2.4)/(0.01 + 0.005/2.4))/2.4 = 1.8408372302305781.
  // ch2-certified (the built-in scenario's k1 = k2 = 2, k3 = 4, c = 0.8): lambda_s = 4, lambda_u = 2.6, eps = 0.00125;
  //   min = ln(0.5/0.005)/4 = 1.151292546497023; max = ln((0.5 + 0.00125/2.6)/(0.005 + 0.00125/2.6))/2.6 = 1.7362783512363533.
  for (const Example& e : {Example{"ch2-sim", 0.38004512297710413, 1.4850297425941779, 20.0, 3.0, 3.375},
                           Example{"ch2-turtlebot", 11.512925464970228, 1.8408372302305781, 0.4, 2.4, 0.005},
                           Example{"ch2-certified", 1.151292546497023, 1.7362783512363533, 4.0, 2.6, 0.00125}}) {
    SCOPED_TRACE(e.name);
    const Result r = RunCli({"budget", "--example", e.name, "--json"});
    ASSERT_EQ(r.code, kOk) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("condition").get<std::string>(), "thm2.1");
    EXPECT_NEAR(j.at("min_inside_s").get<double>(), e.min_inside_s, 1e-12 * e.min_inside_s);
    EXPECT_NEAR(j.at("max_outside_s").get<double>(), e.max_outside_s, 1e-12 * e.max_outside_s);
    EXPECT_NEAR(j.at("derived").at("lambda_s").get<double>(), e.lambda_s, 1e-15 * e.lambda_s);
    EXPECT_NEAR(j.at("derived").at("lambda_u").get<double>(), e.lambda_u, 1e-15 * e.lambda_u);
    EXPECT_NEAR(j.at("derived").at("epsilon").get<double>(), e.epsilon, 1e-14 * e.epsilon);
  }
}

TEST(BudgetCli, Thm21WithoutCIsAUsageErrorNamingC) {
  std::vector<std::string> args = kThm21Args;
  args.erase(std::find(args.begin(), args.end(), "--c"), std::find(args.begin(), args.end(), "--c") + 2);
  const Result r = RunCli(args);
  ExpectUsageError(r);
  EXPECT_TRUE(Contains(r.err, "thm2.1: parameter c is required")) << r.err;
}

TEST(BudgetCli, Thm21BadParametersNameTheParameter) {
  for (const auto& [flag, value, shown] :
       std::vector<std::array<std::string, 3>>{{"--k3", "0", "k3 = 0"},
                                               {"--k1", "-1", "k1 = -1"},
                                               {"--c", "-0.7", "c = -0.7"},
                                               {"--V_T", "0.5", "V_T = 0.5 is invalid; expected < V_M = 0.5"}}) {
    std::vector<std::string> args = kThm21Args;
    *(std::find(args.begin(), args.end(), flag) + 1) = value;
    const Result r = RunCli(args);
    ExpectUsageError(r);
    EXPECT_TRUE(Contains(r.err, shown)) << r.err;
  }
}

TEST(BudgetCli, ListExamplesNamesEachBuiltInExample) {
  const Result r = RunCli({"budget", "--list-examples"});
  ASSERT_EQ(r.code, kOk) << r.err;
  for (const auto& e : BudgetExamples()) EXPECT_TRUE(Contains(r.out, std::string(e.name))) << r.out;
  EXPECT_TRUE(Contains(r.out, "ch4-reset")) << r.out;
  // By name: ch3-quadcopter before ch3-quadcopter-z (as file paths, "-z.yaml" sorts before ".yaml").
  std::vector<std::string> names;
  for (const auto& e : BudgetExamples()) names.emplace_back(e.name);
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  EXPECT_LT(r.out.find("ch3-quadcopter "), r.out.find("ch3-quadcopter-z")) << r.out;
}

TEST(BudgetCli, HelpListsTheConditions) {
  const Result r = RunCli({"budget", "--help"});
  EXPECT_EQ(r.code, kOk);
  EXPECT_EQ(r.err, "");
  for (const auto& c : theory::BudgetConditions()) EXPECT_TRUE(Contains(r.out, c.name)) << c.name << "\n" << r.out;
}

TEST(BudgetCli, ConditionHelpListsItsParametersAndDefaults) {
  const Result r = RunCli({"budget", "thm3.1", "--help"});
  EXPECT_EQ(r.code, kOk);
  for (const auto& p : theory::FindBudgetCondition("thm3.1").parameters) {
    EXPECT_TRUE(Contains(r.out, "--" + p.name)) << p.name << "\n" << r.out;
  }
  EXPECT_TRUE(Contains(r.out, "(default = V_M)")) << r.out;
  EXPECT_TRUE(Contains(r.out, "(required)")) << r.out;
}

TEST(BudgetCli, ConfigFileComputesLikeFlags) {
  const TempFile file("ok", kThm31Yaml);
  const Result r = RunCli({"budget", "--config", file.path(), "--json"});
  ASSERT_EQ(r.code, kOk) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j.at("min_inside_s").get<double>(), kMinInside, 1e-12 * kMinInside);
  EXPECT_NEAR(j.at("max_outside_s").get<double>(), kMaxOutside, 1e-12 * kMaxOutside);
}

TEST(BudgetCli, FlagsOverrideTheFile) {
  const TempFile file("override", kThm31Yaml);
  // --V_T 1e-3: min = ln(0.2025/1e-3)/5 = ln(202.5)/5 = 5.3107398865465938/5 = 1.0621479773093188
  const Result r = RunCli({"budget", "--config", file.path(), "thm3.1", "--V_T", "1e-3", "--json"});
  ASSERT_EQ(r.code, kOk) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("inputs").at("V_T").get<double>(), 1e-3);
  EXPECT_NEAR(j.at("min_inside_s").get<double>(), 1.0621479773093188, 1e-12 * 1.0621479773093188);
}

TEST(BudgetCli, UnknownKeyInFileGivesItsLine) {
  const TempFile file("unknown", std::string(kThm31Yaml) + "k9: 1\n");  // line 9
  const Result r = RunCli({"budget", "--config", file.path()});
  ExpectUsageError(r);
  EXPECT_TRUE(Contains(r.err, file.path() + ":9:")) << r.err;
  EXPECT_TRUE(Contains(r.err, "'k9'")) << r.err;
  EXPECT_TRUE(Contains(r.err, "k1, k2, c, d_bar, V_M, V_T, V_entry, V_exit")) << r.err;
}

TEST(BudgetCli, NonNumberInFileGivesItsLine) {
  const TempFile file("nan", "condition: thm3.1\nk1: 3\nk2: abc\n");  // k2 on line 3
  const Result r = RunCli({"budget", "--config", file.path()});
  ExpectUsageError(r);
  EXPECT_TRUE(Contains(r.err, file.path() + ":3:")) << r.err;
  EXPECT_TRUE(Contains(r.err, "k2 = 'abc' is not a number")) << r.err;
}

TEST(BudgetCli, InvalidValueInFileGivesItsLine) {
  // V_T = 0.3 >= V_M = 0.2025, V_T on line 8.
  std::string text = kThm31Yaml;
  text.replace(text.find("V_T: 1e-4"), 9, "V_T: 0.3");
  const TempFile file("vt", text);
  const Result r = RunCli({"budget", "--config", file.path()});
  ExpectUsageError(r);
  EXPECT_TRUE(Contains(r.err, file.path() + ":8:")) << r.err;
  EXPECT_TRUE(Contains(r.err, "V_T = 0.3")) << r.err;
}

TEST(BudgetCli, GainsWhoseRateOverflowsNameTheFileLineAndTheRate) {
  // Before: "Theorem 3.1 (3-16): lambda_s = inf is invalid", without the file or the gains.
  std::string text = kThm31Yaml;
  text.replace(text.find("k1: 3"), 5, "k1: 1e308");
  text.replace(text.find("k2: 3"), 5, "k2: 1e308");
  const TempFile file("overflow", text);
  const Result r = RunCli({"budget", "--config", file.path()});
  ExpectUsageError(r);
  EXPECT_TRUE(Contains(r.err, file.path() + ":3: Theorem 3.1 rates (3-19), (3-20): k1 = 1e+308 is invalid")) << r.err;
  EXPECT_TRUE(Contains(r.err, "lambda_s = 2 min(k1, k2 - c) (3-20) is finite")) << r.err;
}

TEST(BudgetCli, NegativeEMInFileGivesItsLine) {
  const TempFile file("em", "condition: rem4.2-reset\nd_bar: 0.05\ne_M: -0.9\n");  // e_M on line 3
  const Result r = RunCli({"budget", "--config", file.path()});
  ExpectUsageError(r);
  EXPECT_TRUE(Contains(r.err, file.path() + ":3:")) << r.err;
  EXPECT_TRUE(Contains(r.err, "e_M = -0.9")) << r.err;
}

TEST(BudgetCli, NegativeVMInFileGivesItsLine) {
  std::string text = kThm31Yaml;
  text.replace(text.find("V_M: 0.2025"), 11, "V_M: -1");  // V_M on line 7
  const TempFile file("vm", text);
  const Result r = RunCli({"budget", "--config", file.path()});
  ExpectUsageError(r);
  EXPECT_TRUE(Contains(r.err, file.path() + ":7:")) << r.err;
  EXPECT_TRUE(Contains(r.err, "V_M = -1")) << r.err;
}

TEST(BudgetCli, InvalidFlagValueHasNoFileLine) {
  const TempFile file("flag", kThm31Yaml);
  const Result r = RunCli({"budget", "--config", file.path(), "thm3.1", "--V_T", "0.3"});
  ExpectUsageError(r);
  EXPECT_FALSE(Contains(r.err, file.path() + ":")) << r.err;  // the flag, not the file, set it
  EXPECT_TRUE(Contains(r.err, "V_T = 0.3")) << r.err;
}

TEST(BudgetCli, UnknownConditionInFileListsTheKnownOnes) {
  const TempFile file("cond", "condition: nope\nk1: 3\n");
  const Result r = RunCli({"budget", "--config", file.path()});
  ExpectUsageError(r);
  EXPECT_TRUE(Contains(r.err, file.path())) << r.err;
  EXPECT_TRUE(Contains(r.err, "'nope'")) << r.err;
  for (const auto& c : theory::BudgetConditions()) EXPECT_TRUE(Contains(r.err, c.name)) << r.err;
}

TEST(BudgetCli, DuplicateKeyInFileNamesBothLines) {
  // yaml-cpp keeps both; the budget used to take the second (k1 = 30), a scenario the first.
  const TempFile file("dup", std::string(kThm31Yaml) + "k1: 30\n");  // k1 on lines 3 and 9
  const Result r = RunCli({"budget", "--config", file.path()});
  ExpectUsageError(r);
  EXPECT_TRUE(Contains(r.err, file.path() + ":9: duplicate key k1 (lines 3 and 9)")) << r.err;
}

TEST(BudgetCli, ComplexKeyAndDirectoryNameTheRealCause) {
  const TempFile file("complex", std::string(kThm31Yaml) + "[k1, k2]: 3\n");
  Result r = RunCli({"budget", "--config", file.path()});
  ExpectUsageError(r);
  EXPECT_TRUE(Contains(r.err, file.path() + ":9: a key is a list ([k1, k2])")) << r.err;
  EXPECT_FALSE(Contains(r.err, "bad conversion")) << r.err;
  const std::string dir = std::filesystem::temp_directory_path().string();
  r = RunCli({"budget", "--config", dir});
  ExpectUsageError(r);
  EXPECT_TRUE(Contains(r.err, "--config " + dir + ": is a directory; expected a YAML file")) << r.err;
}

/// A stream buffer that refuses every write, as stdout on a full disk.
class FullBuffer : public std::streambuf {
 protected:
  int_type overflow(int_type) override { return traits_type::eof(); }
  std::streamsize xsputn(const char*, std::streamsize) override { return 0; }
};

TEST(BudgetCli, AWriteErrorOnStdoutIsAFailure) {
  FullBuffer full;
  std::ostream out(&full);
  std::ostringstream err;
  EXPECT_EQ(dwell::cli::Run({"budget", "--example", "ch4-reset", "--json"}, out, err), kFailure);
  EXPECT_EQ(err.str().rfind("dwell: error: cannot write to standard output", 0), 0u) << err.str();
  EXPECT_EQ(LineCount(err.str()), 1u) << err.str();
}

TEST(BudgetCli, MissingFile) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("dwell_budget_cli_test_missing_" + std::to_string(::getpid()) + ".yaml"))
                               .string();
  const Result r = RunCli({"budget", "--config", path});
  ExpectUsageError(r);
  EXPECT_TRUE(Contains(r.err, path)) << r.err;
  EXPECT_TRUE(Contains(r.err, "cannot open")) << r.err;
}

TEST(BudgetCli, BadFlagValue) {
  std::vector<std::string> args = kThm31Args;
  args[3] = "abc";  // --k1 abc
  const Result r = RunCli(args);
  ExpectUsageError(r);
  EXPECT_TRUE(Contains(r.err, "k1")) << r.err;
  EXPECT_TRUE(Contains(r.err, "abc")) << r.err;
}

TEST(BudgetCli, UnknownConditionOnTheCommandLine) {
  const Result r = RunCli({"budget", "nope", "--k1", "3"});
  ExpectUsageError(r);
  EXPECT_TRUE(Contains(r.err, "nope")) << r.err;
}

TEST(BudgetCli, MissingRequiredParameter) {
  const Result r = RunCli({"budget", "thm3.1", "--k2", "3", "--d_bar", "0.06", "--V_M", "0.2025", "--V_T", "1e-4"});
  ExpectUsageError(r);
  EXPECT_TRUE(Contains(r.err, "parameter k1 is required")) << r.err;
}

TEST(BudgetCli, NoConditionAtAll) {
  const Result r = RunCli({"budget"});
  ExpectUsageError(r);
  EXPECT_TRUE(Contains(r.err, "needs a condition")) << r.err;
}

TEST(BudgetCli, ConfigAndExampleAreExclusive) {
  const TempFile file("both", kThm31Yaml);
  const Result r = RunCli({"budget", "--config", file.path(), "--example", "ch4-reset"});
  ExpectUsageError(r);
}

TEST(BudgetCli, FileAndCommandLineMustAgreeOnTheCondition) {
  const TempFile file("disagree", kThm31Yaml);
  const Result r = RunCli({"budget", "--config", file.path(), "thm2.1", "--k3", "1"});
  ExpectUsageError(r);
  EXPECT_TRUE(Contains(r.err, "thm3.1")) << r.err;
  EXPECT_TRUE(Contains(r.err, "thm2.1")) << r.err;
}

TEST(BudgetCli, UnknownExample) {
  const Result r = RunCli({"budget", "--example", "nope"});
  ExpectUsageError(r);
  EXPECT_TRUE(Contains(r.err, "ch4-reset")) << r.err;  // lists the known examples
}

// ---------------------------------------------------------------------------
// End to end: the real binary
// ---------------------------------------------------------------------------

using dwell::testing::ShellQuote;

Result RunBinary(const std::vector<std::string>& args) { return dwell::testing::RunBinary(DWELL_BINARY, args); }

TEST(DwellBinary, AWriteErrorOnStdoutFailsEveryCommand) {
  // As coreutils: output lost to a full disk is not a success.
  const std::filesystem::path err_path =
      std::filesystem::temp_directory_path() / ("dwell_budget_cli_test_" + std::to_string(::getpid()) + "_full.stderr");
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"budget", "--example", "ch4-reset", "--json"}, std::vector<std::string>{"list"},
        std::vector<std::string>{"--help"}, std::vector<std::string>{"budget", "--list-examples"}}) {
    std::string command = ShellQuote(DWELL_BINARY);
    for (const auto& a : args) command += " " + ShellQuote(a);
    command += " >/dev/full 2>" + ShellQuote(err_path.string());
    const int status = std::system(command.c_str());
    ASSERT_TRUE(WIFEXITED(status)) << command;
    EXPECT_EQ(WEXITSTATUS(status), 1) << command;
    std::ifstream in(err_path);
    std::stringstream err;
    err << in.rdbuf();
    EXPECT_EQ(err.str(), "dwell: error: cannot write to standard output: No space left on device\n") << command;
  }
  std::error_code ignored;
  std::filesystem::remove(err_path, ignored);
}

TEST(DwellBinary, HelpExitsZeroAndNamesTheBudgetCommand) {
  const Result r = RunBinary({"--help"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_TRUE(Contains(r.out, "budget")) << r.out;
}

TEST(DwellBinary, TopLevelHelpListsTheConditions) {
  const Result r = RunBinary({"--help"});
  EXPECT_EQ(r.code, 0) << r.err;
  for (const auto& c : theory::BudgetConditions()) EXPECT_TRUE(Contains(r.out, c.name)) << c.name << "\n" << r.out;
}

TEST(DwellBinary, BudgetHelpExitsZeroAndListsTheConditions) {
  const Result r = RunBinary({"budget", "--help"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  for (const auto& c : theory::BudgetConditions()) EXPECT_TRUE(Contains(r.out, c.name)) << c.name << "\n" << r.out;
}

TEST(DwellBinary, Thm31TableHasTheHandComputedTimes) {
  const Result r = RunBinary(kThm31Args);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_TRUE(Contains(r.out, "1.523 s")) << r.out;  // ln(2025)/5 = 1.5226649959081279
  EXPECT_TRUE(Contains(r.out, "2.658 s")) << r.out;  // 0.5 ln(203.4) = 2.6575872418072298
}

TEST(DwellBinary, Thm31JsonParsesAndHasTheNumbers) {
  std::vector<std::string> args = kThm31Args;
  args.push_back("--json");
  const Result r = RunBinary(args);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j.at("min_inside_s").get<double>(), kMinInside, 1e-12 * kMinInside);
  EXPECT_NEAR(j.at("max_outside_s").get<double>(), kMaxOutside, 1e-12 * kMaxOutside);
  EXPECT_EQ(j.at("derived").at("lambda_s").get<double>(), 5.0);
}

TEST(DwellBinary, ExampleCh4ResetGives18Seconds) {
  const Result r = RunBinary({"budget", "--example", "ch4-reset"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(Contains(r.out, "18.000 s")) << r.out;  // 0.9/0.05
}

TEST(DwellBinary, Thm21ExampleCh2SimTable) {
  const Result r = RunBinary({"budget", "--example", "ch2-sim"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_TRUE(Contains(r.out, "[thm2.1]")) << r.out;
  EXPECT_TRUE(Contains(r.out, "0.380 s")) << r.out;  // ln(100/0.05)/20 = 0.38004512297710413
  EXPECT_TRUE(Contains(r.out, "1.485 s")) << r.out;  // ln(101.125/1.175)/3 = 1.4850297425941779
}

TEST(DwellBinary, Thm21FlagsJson) {
  std::vector<std::string> args = kThm21Args;
  args.push_back("--json");
  const Result r = RunBinary(args);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j.at("max_outside_s").get<double>(), 1.8779668366051129, 1e-12 * 1.8779668366051129);
  EXPECT_NEAR(j.at("derived").at("eps_over_lambda").get<double>(), 0.00125 / 2.4, 1e-15);
}

TEST(DwellBinary, UnknownKeyInFileIsOneLineWithFileAndLine) {
  const TempFile file("unknown", std::string(kThm31Yaml) + "k9: 1\n");  // line 9
  const Result r = RunBinary({"budget", "--config", file.path()});
  ExpectUsageError(r);
  EXPECT_TRUE(Contains(r.err, file.path() + ":9:")) << r.err;
  EXPECT_TRUE(Contains(r.err, "k9")) << r.err;
}

TEST(DwellBinary, NonNumberInFile) {
  const TempFile file("nan", "condition: thm3.1\nk1: 3\nk2: abc\n");
  const Result r = RunBinary({"budget", "--config", file.path()});
  ExpectUsageError(r);
  EXPECT_TRUE(Contains(r.err, file.path() + ":3:")) << r.err;
  EXPECT_TRUE(Contains(r.err, "abc")) << r.err;
}

TEST(DwellBinary, MissingFile) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("dwell_budget_cli_test_missing_bin_" + std::to_string(::getpid()) + ".yaml"))
                               .string();
  const Result r = RunBinary({"budget", "--config", path});
  ExpectUsageError(r);
  EXPECT_TRUE(Contains(r.err, "cannot open")) << r.err;
}

TEST(DwellBinary, BadFlagValue) {
  std::vector<std::string> args = kThm31Args;
  args[3] = "abc";  // --k1 abc
  const Result r = RunBinary(args);
  ExpectUsageError(r);
  EXPECT_TRUE(Contains(r.err, "abc")) << r.err;
}

TEST(DwellBinary, UnknownCondition) {
  const Result r = RunBinary({"budget", "nope"});
  ExpectUsageError(r);
  EXPECT_TRUE(Contains(r.err, "nope")) << r.err;
}

TEST(DwellBinary, NegativeVMInFileReportsTheFilesLine) {
  std::string text = kThm31Yaml;
  text.replace(text.find("V_M: 0.2025"), 11, "V_M: -1");  // V_M on line 7
  const TempFile file("vm", text);
  const Result r = RunBinary({"budget", "--config", file.path()});
  ExpectUsageError(r);
  EXPECT_TRUE(Contains(r.err, file.path() + ":7:")) << r.err;
  EXPECT_TRUE(Contains(r.err, "V_M = -1")) << r.err;
}

TEST(DwellBinary, NegativeEMInFileReportsTheFilesLine) {
  const TempFile file("em", "condition: rem4.2-reset\nd_bar: 0.05\ne_M: -0.9\n");
  const Result r = RunBinary({"budget", "--config", file.path()});
  ExpectUsageError(r);
  EXPECT_TRUE(Contains(r.err, file.path() + ":3:")) << r.err;
  EXPECT_TRUE(Contains(r.err, "e_M = -0.9")) << r.err;
}

}  // namespace
}  // namespace dwell::cli
