// `dwell run` and `dwell list`, end to end through the real binary: the run
// directory, exit codes, one-line errors, and byte-identical output for the
// same scenario and seed; a rerun that is killed, fails to write or meets
// another run leaves the earlier run directory whole.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../support/run_binary.hpp"

namespace {

namespace fs = std::filesystem;

using Result = dwell::testing::BinaryResult;

fs::path ScratchRoot() { return fs::temp_directory_path() / ("dwell-run-cli-" + std::to_string(::getpid())); }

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

/// Runs the binary with `args`; `env` ("NAME=value ...") is set for it.
Result RunBinary(const std::vector<std::string>& args, const std::string& env = "") {
  return dwell::testing::RunBinary(DWELL_BINARY, args, {.env = env, .cwd = {}});
}

std::size_t Lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

TEST(DwellList, ShowsEachBuiltinScenarioOnOneLine) {
  const Result r = RunBinary({"list"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(Lines(r.out), 8u) << r.out;
  for (const char* name : {"ch2-certified ", "ch2-sim ", "ch3-sim ", "ch3-quadcopter ", "ch4-observer ", "ch4-reset ",
                           "ch5-relay-learning ", "ch5-relay-learning-out-of-span "}) {
    EXPECT_NE(r.out.find(name), std::string::npos) << name;
  }
}

TEST(DwellRun, TheRelayScenarioWritesItsExcursionsAndPrintsThem) {
  const fs::path dir = ScratchDir("ch5-relay");
  const Result r = RunBinary({"run", "ch5-relay-learning", "--duration", "40", "--no-report", "-o", dir.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("ch5-relay-learning (seed 1, 40 s simulated, condition thm5.1)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("relay excursions"), std::string::npos) << r.out;
  // Theorem 5.1 bounds ‖ẽ_r‖ (5-37), in metres: the peak is named as the condition names it, not "V".
  EXPECT_NE(r.out.find("peak |e_tilde_r| outside F"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" m (e_M = 0.6 m,"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("relay violations            0"), std::string::npos) << r.out;
  EXPECT_GT(fs::file_size(dir / "relay_excursions.csv"), 0u);
  const auto summary = nlohmann::json::parse(Slurp(dir / "summary.json"));
  EXPECT_EQ(summary.at("design"), "chapter5-relay");
  EXPECT_GE(summary.at("relay").at("excursions").get<int>(), 1);
}

TEST(DwellRun, TheDesignsOwnCountersArePrintedAndInTheSummary) {
  // GIVEN ch2-certified whose online planner holds before each predicted loss
  // until V_sigma <= V_T (2-34), with a V_T it meets only by holding.
  const fs::path dir = ScratchDir("ch2-counters");
  const Result r = RunBinary({"run", "ch2-certified", "--duration", "12", "--set", "planner.hold_before_loss=true",
                              "--set", "dwell.V_T=1e-5", "--no-report", "-o", dir.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  // THEN summary.json has the design's counters (Design::RunCounters) and dwell run prints them.
  const auto events = nlohmann::json::parse(Slurp(dir / "summary.json")).at("planner_events");
  ASSERT_TRUE(events.at("holds").is_number_integer()) << events;
  EXPECT_GE(events.at("holds").get<int>(), 1);
  EXPECT_GT(events.at("held_s").get<double>(), 0.0);
  EXPECT_EQ(events.at("budget_exhausted_turns"), 0);
  EXPECT_NE(r.out.find(fmt::format("  planner_events: holds {},", events.at("holds").get<int>())), std::string::npos)
      << r.out;
  // The holonomic designs keep none: no object, no line.
  const fs::path holonomic = ScratchDir("ch3-no-counters");
  const Result h = RunBinary({"run", "ch3-sim", "--duration", "2", "--no-report", "-o", holonomic.string()});
  ASSERT_EQ(h.code, 0) << h.err;
  EXPECT_FALSE(nlohmann::json::parse(Slurp(holonomic / "summary.json")).contains("planner_events"));
  EXPECT_EQ(h.out.find("planner_events"), std::string::npos) << h.out;
}

TEST(DwellRun, WritesTheRunDirectoryAndASummary) {
  const fs::path dir = ScratchDir("ch4-reset");
  const Result r = RunBinary({"run", "ch4-reset", "--duration", "40", "--seed", "3", "--no-report", "-o", dir.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("ch4-reset (seed 3, 40 s simulated"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("results in " + dir.string()), std::string::npos) << r.out;
  for (const char* file : {"timeseries.csv", "cycles.csv", "summary.json", "scenario.yaml"}) {
    EXPECT_GT(fs::file_size(dir / file), 0u) << file;
  }
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
  }
  const auto summary = nlohmann::json::parse(Slurp(dir / "summary.json"));
  EXPECT_EQ(summary.at("scenario"), "ch4-reset");
  EXPECT_EQ(summary.at("seed"), 3);
  EXPECT_EQ(summary.at("metrics").at("violations"), 0);
  EXPECT_DOUBLE_EQ(summary.at("metrics").at("mean_max_dwell_s").get<double>(), 18.0);  // Remark 4.2, reset: e_M/d̄
  // 40 s at 100 Hz: 4001 rows plus the header.
  EXPECT_EQ(Lines(Slurp(dir / "timeseries.csv")), 4002u);
}

TEST(DwellRun, SameScenarioAndSeedGiveByteIdenticalFiles) {
  const fs::path a = ScratchDir("a"), b = ScratchDir("b");
  ASSERT_EQ(RunBinary({"run", "ch3-sim", "--duration", "6", "-o", a.string(), "-q", "--no-report"}).code, 0);
  ASSERT_EQ(RunBinary({"run", "ch3-sim", "--duration", "6", "-o", b.string(), "-q", "--no-report"}).code, 0);
  for (const char* file : {"timeseries.csv", "cycles.csv", "summary.json", "scenario.yaml"}) {
    EXPECT_EQ(Slurp(a / file), Slurp(b / file)) << file;
  }
  const fs::path c = ScratchDir("c");
  ASSERT_EQ(RunBinary({"run", "ch3-sim", "--duration", "6", "--seed", "2", "-o", c.string(), "-q", "--no-report"}).code, 0);
  EXPECT_NE(Slurp(a / "timeseries.csv"), Slurp(c / "timeseries.csv"));  // the seed matters
}

TEST(DwellRun, BadInputIsOneLineAndExitCode2) {
  const fs::path dir = ScratchDir("bad");
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"run", "no-such-scenario", "-o", dir.string()},
        std::vector<std::string>{"run", "ch3-sim", "--set", "estimator.gain=-3", "-o", dir.string()},
        std::vector<std::string>{"run", "ch3-sim", "--set", "planner.colour=red", "-o", dir.string()},
        std::vector<std::string>{"run", "ch3-sim", "--set", "nonsense", "-o", dir.string()},
        std::vector<std::string>{"run", "ch3-sim", "--duration", "-1", "-o", dir.string()},
        std::vector<std::string>{"run"}}) {
    const Result r = RunBinary(args);
    EXPECT_EQ(r.code, 2) << args[1] << ": " << r.err;
    EXPECT_EQ(Lines(r.err), 1u) << r.err;
    EXPECT_EQ(r.err.rfind("dwell: error: ", 0), 0u) << r.err;
    EXPECT_EQ(r.out, "");
  }
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
}

TEST(DwellRun, AReportThatFailsFailsTheRunButAMissingPythonDoesNot) {
  // A package directory that passes MakeReport's check, so the interpreter is run.
  const fs::path package = ScratchDir("package");
  fs::create_directories(package / "dwell" / "report");
  std::ofstream(package / "dwell" / "report" / "__main__.py") << "";
  const std::string pythonpath = "DWELL_PYTHONPATH='" + package.string() + "'";

  const fs::path failed = ScratchDir("report-failed");
  Result r = RunBinary({"run", "ch4-reset", "--duration", "5", "-q", "-o", failed.string()},
                       pythonpath + " DWELL_PYTHON=/bin/false");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("dwell: error: making the report for " + failed.string() + " failed"), std::string::npos) << r.err;
  EXPECT_GT(fs::file_size(failed / "summary.json"), 0u);  // the data is kept

  const fs::path skipped = ScratchDir("report-skipped");
  r = RunBinary({"run", "ch4-reset", "--duration", "5", "-q", "-o", skipped.string()},
                pythonpath + " DWELL_PYTHON=/nonexistent/python3");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, skipped.string() + "\n");
  EXPECT_EQ(Lines(r.err), 1u) << r.err;
  EXPECT_EQ(r.err.rfind("dwell: report skipped: ", 0), 0u) << r.err;
  EXPECT_GT(fs::file_size(skipped / "summary.json"), 0u);
}

TEST(DwellRun, ScenarioFileErrorsNameTheFileAndLine) {
  const fs::path dir = ScratchDir("file");
  fs::create_directories(dir);
  const fs::path file = dir / "mine.yaml";
  std::ofstream(file) << "name: mine\nstate_dim: 2\nduration_s: nope\n";
  const Result r = RunBinary({"run", file.string(), "-o", (dir / "out").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(file.string() + ":"), std::string::npos) << r.err;
}

/// A usage error: exit code 2, one line "dwell: error: ..." containing each of `parts`, nothing on stdout.
void ExpectUsageError(const Result& r, const std::vector<std::string>& parts, const std::string& what) {
  EXPECT_EQ(r.code, 2) << what << ": " << r.err;
  EXPECT_EQ(Lines(r.err), 1u) << what << ": " << r.err;
  EXPECT_EQ(r.err.rfind("dwell: error: ", 0), 0u) << what << ": " << r.err;
  for (const auto& part : parts) EXPECT_NE(r.err.find(part), std::string::npos) << what << ": " << r.err;
  EXPECT_EQ(r.out, "") << what;
}

TEST(DwellRun, SeedsAreDecimalIn64BitsAsInSweep) {
  // CLI11 alone read -1 as 2^64 - 1, clamped 2^64, and read 010 as octal 8 and 0x10 as 16.
  const fs::path dir = ScratchDir("seeds");
  for (const std::string seed : {"-1", "18446744073709551616", "0x10", "1e3", ""}) {
    for (const std::string command : {"run", "sweep"}) {
      std::vector<std::string> args{command, "ch4-reset", "--duration", "1", "--seed", seed, "-o", dir.string()};
      if (command == "sweep") args.insert(args.end(), {"-n", "1"});
      ExpectUsageError(RunBinary(args), {"--seed: got '" + seed + "'", "expected a decimal integer in 0..18446744073709551615"},
                       command + " --seed " + seed);
    }
  }
  EXPECT_FALSE(fs::exists(dir));
  ASSERT_EQ(RunBinary({"run", "ch4-reset", "--duration", "1", "--seed", "010", "--no-report", "-q", "-o", dir.string()}).code, 0);
  EXPECT_EQ(nlohmann::json::parse(Slurp(dir / "summary.json")).at("seed"), 10);
  const fs::path top = ScratchDir("seed-max");
  ASSERT_EQ(RunBinary({"run", "ch4-reset", "--duration", "1", "--seed", "18446744073709551615", "--no-report", "-q", "-o",
                       top.string()}).code, 0);
  EXPECT_EQ(nlohmann::json::parse(Slurp(top / "summary.json")).at("seed").get<std::uint64_t>(), 18446744073709551615u);
}

TEST(DwellRun, EmptyValuesAndNamesThatLeaveTheOutputDirectoryAreRefused) {
  const fs::path cwd = ScratchDir("cwd");
  fs::create_directories(cwd / "a" / "b");
  const std::string in_cwd = "cd '" + (cwd / "a" / "b").string() + "' &&";
  ExpectUsageError(RunBinary({"run", "ch4-reset", "--duration", "1", "--no-report", "-o", ""}, in_cwd),
                   {"-o '': expected the path of a run directory"}, "-o ''");
  ExpectUsageError(RunBinary({"run", "ch4-reset", "--duration", "1", "--no-report", "--set", "planner.blend="}, in_cwd),
                   {"--set planner.blend=: no value"}, "--set planner.blend=");
  ExpectUsageError(RunBinary({"run", "ch4-reset", "--duration", "1", "--no-report", "--set", "name=../../escape"}, in_cwd),
                   {"ch4-reset.yaml:2: name = ../../escape", "expected a name usable as a directory name"},
                   "--set name=../../escape");
  EXPECT_FALSE(fs::exists(cwd / "a" / "b" / "runs"));  // nothing written in the default place ...
  EXPECT_FALSE(fs::exists(cwd / "escape-seed1"));       // ... nor two levels above it
}

TEST(DwellRun, CommandAndFileErrorsNameTheRealCause) {
  const fs::path dir = ScratchDir("causes");
  fs::create_directories(dir);
  const auto file = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  ExpectUsageError(RunBinary({"frobnicate"}), {"unknown command 'frobnicate'; expected one of: budget, run"}, "frobnicate");
  ExpectUsageError(RunBinary({"run", "ch3-sim", "a", "b", "c"}), {"unexpected arguments a b c"}, "extras");
  ExpectUsageError(RunBinary({"run", dir.string()}), {"scenario '" + dir.string() + "': is a directory"}, "directory");
  const std::string dup = file("dup.yaml", "name: mine\nstate_dim: 2\nduration_s: 1\nname: other\n");
  ExpectUsageError(RunBinary({"run", dup}), {dup + ":4: duplicate key name (lines 1 and 4)"}, "duplicate");
  const std::string complex = file("complex.yaml", "name: mine\n[a, b]: 1\n");
  ExpectUsageError(RunBinary({"run", complex}), {complex + ":2: a key is a list ([a, b])"}, "complex key");
  const std::string deep = file("deep.yaml", "name: " + std::string(600, '[') + std::string(600, ']') + "\n");
  ExpectUsageError(RunBinary({"run", deep}), {deep + ":1: nesting reaches yaml-cpp's depth limit"}, "deep");
  // k1 = k2 = 1e308: finite gains whose rate 2 min(k1, k2 - c) (3-20) is inf, at the gain's line
  // (before: "Theorem 3.1 (3-16): lambda_s = inf is invalid", after the output was made).
  ExpectUsageError(RunBinary({"run", "ch3-sim", "--set", "controller.gain=1e308", "--set", "estimator.gain=1e308",
                              "--no-report", "-o", (dir / "gains-run").string()}),
                   {"ch3-sim.yaml:31: controller.gain = 1e+308, estimator.gain = 1e+308: Theorem 3.1 rates",
                    "lambda_s = 2 min(k1, k2 - c) (3-20) is finite"},
                   "k1 = k2 = 1e308");
  EXPECT_FALSE(fs::exists(dir / "gains-run"));
  for (const std::string& path : {dup, complex, deep}) {
    const Result r = RunBinary({"run", path});
    EXPECT_EQ(r.err.find("bad conversion"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("bad file"), std::string::npos) << r.err;
  }
}

TEST(DwellRun, AnOutputThatCannotBeMadeFailsBeforeTheSimulationWithExitCode2) {
  // Before: 600 s simulated, then exit code 1 (sweep: 1 as well, with a raw filesystem_error).
  const std::string unmakeable = "/proc/dwell-run-cli-no-such/x";  // not even root can mkdir there
  ExpectUsageError(RunBinary({"run", "ch4-reset", "--duration", "600", "--no-report", "-o", unmakeable}),
                   {"-o " + unmakeable + ": cannot create the directory", "expected a writable run directory"}, "run -o");
  ExpectUsageError(RunBinary({"sweep", "ch4-reset", "--duration", "1", "-n", "1", "-o", unmakeable}),
                   {"-o " + unmakeable + ": cannot create the directory", "expected a writable sweep directory"}, "sweep -o");
  if (::geteuid() != 0) {  // permissions bind only others than root
    const fs::path locked = ScratchDir("read-only");
    fs::create_directories(locked);
    fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
    const Result r = RunBinary({"run", "ch4-reset", "--duration", "600", "--no-report", "-o", (locked / "x").string()});
    fs::permissions(locked, fs::perms::owner_all);
    ExpectUsageError(r, {"-o " + (locked / "x").string() + ": cannot create the directory"}, "read-only -o");
  }
}

TEST(DwellRun, ADivergedRunSaysWhereWritesWhatItHasAndExitsWithCode4) {
  // Before: exit 0, "peak |e| 0 m ... violations 0", and an all-NaN timeseries.csv.
  const fs::path dir = ScratchDir("diverged");
  const Result r = RunBinary({"run", "ch4-reset", "--duration", "30", "--set", "disturbance.bound=1e300", "--no-report",
                              "-o", dir.string()});
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_EQ(Lines(r.err), 1u) << r.err;
  EXPECT_EQ(r.err.rfind("dwell: error: ch4-reset diverged at t = 0 s (tick 0): v is not finite", 0), 0u) << r.err;
  EXPECT_EQ(r.out.find("violations"), std::string::npos) << "no metrics of a run cut short: " << r.out;
  EXPECT_NE(r.out.find("diverged at t = "), std::string::npos) << r.out;
  const auto summary = nlohmann::json::parse(Slurp(dir / "summary.json"));
  EXPECT_EQ(summary.at("status"), "diverged");
  EXPECT_EQ(summary.at("diverged_signal"), "v");
  EXPECT_EQ(Slurp(dir / "summary.json").find("null"), std::string::npos);

  // Mid-run: a true plant ẋ = 20 x + v + d the agent does not know overflows after about 36 s.
  const fs::path later = ScratchDir("diverged-later");
  const Result m = RunBinary({"run", "ch4-reset", "--duration", "60", "--set", "plant.drift=linear", "--set",
                              "plant.A=[[20,0,0],[0,20,0],[0,0,20]]", "--set", "model.drift=zero", "--no-report", "-q",
                              "-o", later.string()});
  EXPECT_EQ(m.code, 4) << m.err;
  EXPECT_NE(m.err.find(": x is not finite"), std::string::npos) << m.err;
  const auto s2 = nlohmann::json::parse(Slurp(later / "summary.json"));
  const double t = s2.at("diverged_at_s").get<double>();
  EXPECT_GT(t, 10.0);
  EXPECT_LT(t, 60.0);
  std::istringstream csv(Slurp(later / "timeseries.csv"));
  std::string line, last;
  while (std::getline(csv, line)) last = line;
  EXPECT_DOUBLE_EQ(std::stod(last.substr(0, last.find(','))), t);  // the series ends where the run stopped
}

TEST(DwellRun, ANormalRunSaysStatusOkAndNamesItsProvenance) {
  const fs::path dir = ScratchDir("provenance");
  ASSERT_EQ(RunBinary({"run", "ch4-reset", "--duration", "2", "--no-report", "-q", "-o", dir.string()}).code, 0);
  const auto summary = nlohmann::json::parse(Slurp(dir / "summary.json"));
  EXPECT_EQ(summary.at("status"), "ok");
  EXPECT_FALSE(summary.at("dwell_version").get<std::string>().empty());
  EXPECT_FALSE(summary.at("source_commit").get<std::string>().empty());
  EXPECT_EQ(summary.at("scenario_sha256").get<std::string>().size(), 64u);
}

TEST(DwellRun, ARunTooLargeForMemoryIsRefusedBeforeAnythingIsMade) {
  // Before: "vector::reserve" or "std::bad_alloc" after the run directory was made.
  const fs::path dir = ScratchDir("too-large");
  struct Case {
    std::vector<std::string> args;
    std::vector<std::string> parts;
  };
  const std::vector<Case> cases = {
      {{"--duration", "1e308"}, {"duration_s = 1e+308", "expected at most 1e+09 ticks"}},
      {{"--duration", "1e9"}, {"duration_s = 1000000000", "expected at most 1e+09 ticks"}},
      {{"--set", "timing.control_period_s=1e-300"}, {"control_period_s = 1e-300", "ticks"}},
      // timeseries.csv is written as the run goes: against the free disk space (1e9 rows, about 364 GB), not the memory.
      {{"--duration", "1e7"}, {"output.record_every = 1 writes about 364 GB of timeseries.csv (1e+09 rows of 26 columns)",
                               "GB free: set output.record_every >= "}},
  };
  for (const auto& c : cases) {
    std::vector<std::string> args = {"run", "ch4-reset", "--no-report", "-o", dir.string()};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const Result r = RunBinary(args);
    ExpectUsageError(r, c.parts, c.args.back());
    EXPECT_EQ(r.err.find("reserve"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("bad_alloc"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir)) << c.args.back() << ": the run directory was made";
  }
}

/// Names in `dir` (not recursive), sorted.
std::vector<std::string> Names(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

/// Every file of run directory `a` (recursively) has the same bytes in `b`, and `b` has no other file.
::testing::AssertionResult SameRun(const fs::path& a, const fs::path& b) {
  std::vector<std::string> files_a, files_b;
  for (const auto& e : fs::recursive_directory_iterator(a)) files_a.push_back(fs::relative(e.path(), a).string());
  for (const auto& e : fs::recursive_directory_iterator(b)) files_b.push_back(fs::relative(e.path(), b).string());
  std::sort(files_a.begin(), files_a.end());
  std::sort(files_b.begin(), files_b.end());
  if (files_a != files_b) return ::testing::AssertionFailure() << a << " and " << b << " hold different files";
  for (const auto& f : files_a) {
    if (Slurp(a / f) != Slurp(b / f)) return ::testing::AssertionFailure() << f << " differs";
  }
  return ::testing::AssertionSuccess();
}

/// Starts the binary with `args` in the background (stdout and stderr to /dev/null); returns its pid.
pid_t SpawnBinary(const std::vector<std::string>& args, const fs::path& stderr_file = "/dev/null") {
  std::vector<std::string> argv = {DWELL_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> pointers;
  for (auto& a : argv) pointers.push_back(a.data());
  pointers.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, stderr_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  // SIGINT and SIGTERM at their defaults in the child, whatever this process inherited (a background job ignores SIGINT).
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  posix_spawnattr_setsigdefault(&attributes, &defaults);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGDEF);
  pid_t pid = -1;
  const int spawned = ::posix_spawn(&pid, DWELL_BINARY, &actions, &attributes, pointers.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  return spawned == 0 ? pid : -1;
}

/// Polls (every 0.2 ms, at most `seconds`) until `ready()` or the child `pid` has exited; true when ready() held.
template <class F>
bool WaitFor(pid_t pid, F&& ready, double seconds = 60.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (ready()) return true;
    if (::waitpid(pid, nullptr, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return false;
}

// The simulated time of each run below: 600 s (an 18 MB timeseries.csv, about
// 0.3 s of CPU in the release build), 100 s under AddressSanitizer, where a run
// is some 20 times slower: the windows the kills aim at, while simulating and
// while writing, stay wider than the release build's, and the 3 MB timeseries
// still far exceeds the file size limit below. The test records whether each
// kill landed (killed_while_simulating, killed_while_writing).
#if defined(__SANITIZE_ADDRESS__)
constexpr const char* kRerunDuration = "100";
#else
constexpr const char* kRerunDuration = "600";
#endif

TEST(DwellRun, ARerunThatFailsToWriteOrIsKilledLeavesTheEarlierRunWhole) {
  // Before: files written one by one over the earlier run's, so a rerun that
  // stopped midway left seed 2's timeseries.csv beside seed 1's summary.json.
  const fs::path root = ScratchDir("rerun");
  const fs::path refs = ScratchDir("rerun-refs");
  const auto run = [](const std::string& seed, const fs::path& dir, const std::string& prefix = "") {
    return RunBinary(
        {"run", "ch4-reset", "--duration", kRerunDuration, "--seed", seed, "--no-report", "-q", "-o", dir.string()},
        prefix);
  };
  ASSERT_EQ(run("1", refs / "seed1").code, 0);
  ASSERT_EQ(run("2", refs / "seed2").code, 0);
  const fs::path dir = root / "run";
  ASSERT_EQ(run("1", dir).code, 0);
  ASSERT_TRUE(SameRun(refs / "seed1", dir));

  // A write that fails (the disk full, here a file size limit: write(2) gives
  // EFBIG once SIGXFSZ is ignored): one line, exit code 1, the earlier run
  // as it was and nothing left beside it.
  const Result full = run("2", dir, "ulimit -f 64; trap '' XFSZ; exec");
  EXPECT_EQ(full.code, 1) << full.err;
  EXPECT_EQ(Lines(full.err), 1u) << full.err;
  EXPECT_NE(full.err.find("dwell: error: cannot write "), std::string::npos) << full.err;
  EXPECT_NE(full.err.find("timeseries.csv"), std::string::npos) << full.err;
  EXPECT_NE(full.err.find("File too large"), std::string::npos) << full.err;
  EXPECT_TRUE(SameRun(refs / "seed1", dir));
  EXPECT_EQ(Names(root), std::vector<std::string>{"run"});

  // SIGKILL while it simulates and once it has begun writing (if it gets
  // there before the kill, its run is whole): the old run or the new, whole.
  for (const bool while_writing : {false, true}) {
    const pid_t pid = SpawnBinary({"run", "ch4-reset", "--duration", kRerunDuration, "--seed", "2", "--no-report", "-q",
                                   "-o", dir.string()});
    ASSERT_GT(pid, 0);
    const fs::path staging = root / fmt::format(".run.tmp-{}", static_cast<long>(pid));
    const bool reached = WaitFor(pid, [&] {
      std::error_code ec;
      return fs::is_directory(staging, ec) && (!while_writing || !fs::is_empty(staging, ec));
    });
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    EXPECT_TRUE(SameRun(refs / "seed1", dir) || (!reached && SameRun(refs / "seed2", dir)))
        << (while_writing ? "killed while writing" : "killed while simulating");
    if (!SameRun(refs / "seed1", dir)) {
      ASSERT_EQ(run("1", dir).code, 0);  // the next case starts from seed 1 again
    }
    RecordProperty(while_writing ? "killed_while_writing" : "killed_while_simulating", reached ? "yes" : "no, it had ended");
  }
  // The next run cleans what the killed ones left beside the directory.
  const Result next = run("2", dir);
  ASSERT_EQ(next.code, 0) << next.err;
  EXPECT_TRUE(SameRun(refs / "seed2", dir));
  EXPECT_EQ(Names(root), std::vector<std::string>{"run"});
}

// Before: Ctrl-C killed the run where it stood, leaving its staging directory
// beside -o until the next run, with no word of what happened.
TEST(DwellRun, CtrlCOrSigtermStopsTheSimulationSaysSoAndLeavesTheEarlierRunWhole) {
  const fs::path root = ScratchDir("interrupt");
  const fs::path refs = ScratchDir("interrupt-refs");
  const auto run = [](const fs::path& dir) {
    return RunBinary({"run", "ch4-reset", "--duration", "5", "--no-report", "-q", "-o", dir.string()});
  };
  ASSERT_EQ(run(refs / "earlier").code, 0);
  const fs::path dir = root / "run";
  ASSERT_EQ(run(dir).code, 0);
  for (const auto& [signal, name] : {std::pair{SIGINT, "SIGINT"}, std::pair{SIGTERM, "SIGTERM"}}) {
    const fs::path err = ScratchDir("interrupt-stderr.txt");
    // Long enough never to end before the signal (2 · 10^7 ticks, about a second of the release build).
    const pid_t pid = SpawnBinary({"run", "ch4-reset", "--duration", "20000", "--set", "output.record_every=100",
                                   "--no-report", "-q", "-o", dir.string()},
                                  err);
    ASSERT_GT(pid, 0);
    const fs::path staging = root / fmt::format(".run.tmp-{}", static_cast<long>(pid));
    ASSERT_TRUE(WaitFor(pid, [&] { return fs::is_directory(staging); })) << name;
    ::kill(pid, signal);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status)) << name << " killed the process (status " << status << ")";
    EXPECT_EQ(WEXITSTATUS(status), 128 + signal) << name;
    const std::string message = Slurp(err);
    EXPECT_EQ(Lines(message), 1u) << message;
    EXPECT_EQ(message.rfind(fmt::format("dwell: interrupted by {}: simulation: cancelled at t = ", name), 0), 0u)
        << message;
    EXPECT_NE(message.find("nothing was written to " + dir.string()), std::string::npos) << message;
    EXPECT_TRUE(SameRun(refs / "earlier", dir)) << name;
    EXPECT_EQ(Names(root), std::vector<std::string>{"run"}) << name;  // no staging directory left
  }
}

TEST(DwellRun, ARerunWithoutTheReportLeavesNoFigureOfTheEarlierRun) {
  const fs::path dir = ScratchDir("no-report") / "run";
  ASSERT_EQ(RunBinary({"run", "ch4-reset", "--duration", "5", "--no-report", "-q", "-o", dir.string()}).code, 0);
  fs::create_directories(dir / "figures");
  std::ofstream(dir / "figures" / "errors.png") << "seed 1's figure";
  std::ofstream(dir / "report.html") << "seed 1's report";
  const Result r = RunBinary({"run", "ch4-reset", "--duration", "5", "--seed", "2", "--no-report", "-q", "-o", dir.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(Names(dir), (std::vector<std::string>{"cycles.csv", "scenario.yaml", "summary.json", "timeseries.csv"}));
  // A directory holding something no run writes is not replaced: one line, exit code 2, untouched.
  std::ofstream(dir / "notes.txt") << "mine";
  ExpectUsageError(RunBinary({"run", "ch4-reset", "--duration", "5", "--no-report", "-o", dir.string()}),
                   {"-o " + dir.string() + ": holds notes.txt, which a run does not write"}, "notes.txt");
  EXPECT_EQ(Slurp(dir / "notes.txt"), "mine");
}

TEST(DwellRun, ASecondRunIntoTheSameDirectoryIsRefusedWhileTheFirstRuns) {
  const fs::path root = ScratchDir("concurrent");
  const fs::path dir = root / "run";
  ASSERT_EQ(RunBinary({"run", "ch4-reset", "--duration", "5", "--no-report", "-q", "-o", dir.string()}).code, 0);
  const std::string before = Slurp(dir / "timeseries.csv");
  const auto expect_refused = [&](const std::string& what) {
    const Result r = RunBinary({"run", "ch4-reset", "--duration", "5", "--seed", "7", "--no-report", "-o", dir.string()});
    EXPECT_EQ(r.code, 1) << what << ": " << r.err;
    EXPECT_EQ(Lines(r.err), 1u) << what << ": " << r.err;
    EXPECT_NE(r.err.find("dwell: error: -o " + dir.string() + ": another dwell run is writing this directory"),
              std::string::npos)
        << what << ": " << r.err;
  };
  // Another dwell run, simulating (killed afterwards: the kernel drops its lock).
  const pid_t pid = SpawnBinary({"run", "ch4-reset", "--duration", "3000", "--seed", "2", "--no-report", "-o", dir.string()});
  ASSERT_GT(pid, 0);
  const bool locked = WaitFor(pid, [&] { return fs::exists(root / fmt::format(".run.tmp-{}", static_cast<long>(pid))); });
  if (locked) expect_refused("during a run");
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  ASSERT_TRUE(locked) << "the first run ended before its staging directory was seen";
  EXPECT_EQ(Slurp(dir / "timeseries.csv"), before);
  // Any process holding the lock file the same way.
  const int fd = ::open((root / ".run.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  expect_refused("lock held");
  ::close(fd);
  const Result after = RunBinary({"run", "ch4-reset", "--duration", "5", "--no-report", "-q", "-o", dir.string()});
  EXPECT_EQ(after.code, 0) << after.err;
  EXPECT_EQ(Names(root), std::vector<std::string>{"run"});
}

}  // namespace
