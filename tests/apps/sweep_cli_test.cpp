// `dwell sweep`, end to end through the real binary: bad numbers, grids and
// output directories are one line on stderr with exit code 2 and write
// nothing; --merge never replaces another sweep or one of its own inputs.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../support/run_binary.hpp"

namespace {

namespace fs = std::filesystem;

using Result = dwell::testing::BinaryResult;

fs::path ScratchRoot() { return fs::temp_directory_path() / ("dwell-sweep-cli-" + std::to_string(::getpid())); }

fs::path ScratchDir(const std::string& name) {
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

/// Runs the binary's `sweep` with `args`, in `cwd` when given.
Result RunBinary(std::vector<std::string> args, const fs::path& cwd = {}) {
  args.insert(args.begin(), "sweep");
  return dwell::testing::RunBinary(DWELL_BINARY, args, {.env = {}, .cwd = cwd});
}

/// Starts the binary's `sweep` with `args`, stdout to /dev/null and stderr to `stderr_file`; the child's pid.
pid_t SpawnSweep(const std::vector<std::string>& args, const fs::path& stderr_file) {
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  std::vector<std::string> argv = {DWELL_BINARY, "sweep"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> pointers;
  for (auto& a : argv) pointers.push_back(a.data());
  pointers.push_back(nullptr);
  const int out = ::open("/dev/null", O_WRONLY);
  const int err = ::open(stderr_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (out < 0 || err < 0 || ::dup2(out, STDOUT_FILENO) < 0 || ::dup2(err, STDERR_FILENO) < 0) ::_exit(127);
  ::signal(SIGINT, SIG_DFL);  // whatever this process inherited (a background job ignores SIGINT)
  ::execv(DWELL_BINARY, pointers.data());
  ::_exit(127);
}

std::size_t Lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

/// Every file of `dir` with its contents.
std::map<std::string, std::string> Snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().filename() != "sweep.lock") {
      files[entry.path().filename().string()] = Slurp(entry.path());
    }
  }
  return files;
}

/// A usage error: exit code 2, one line "dwell: error: ..." naming `option`, nothing on stdout.
void ExpectUsageError(const Result& r, const std::string& option, const std::string& what) {
  EXPECT_EQ(r.code, 2) << what << ": " << r.err;
  EXPECT_EQ(Lines(r.err), 1u) << what << ": " << r.err;
  EXPECT_EQ(r.err.rfind("dwell: error: ", 0), 0u) << what << ": " << r.err;
  EXPECT_NE(r.err.find(option), std::string::npos) << what << ": " << r.err;
  EXPECT_EQ(r.out, "") << what;
}

const std::vector<std::string> kSmall = {"ch4-reset", "--duration", "10", "--seed", "4", "-q"};

std::vector<std::string> Small(std::vector<std::string> extra) {
  std::vector<std::string> args = kSmall;
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

TEST(DwellSweep, BadNumbersAndGridsAreOneLineExitCode2AndWriteNothing) {
  const fs::path dir = ScratchDir("bad");
  const std::string o = dir.string();
  struct Case {
    std::vector<std::string> args;
    std::string option, value;
  };
  const std::vector<Case> cases = {
      {Small({"-n", "-3", "-o", o}), "--samples", "-3"},
      {Small({"-n", "2", "-j", "-1", "-o", o}), "--jobs", "-1"},
      {{"ch4-reset", "-n", "2", "--seed", "-1", "-o", o}, "--seed", "-1"},
      {Small({"-n", "2.5", "-o", o}), "--samples", "2.5"},
      {Small({"-n", "100000000000", "-o", o}), "--samples", "100000000000"},  // more than kMaxSweepSamples
      {Small({"-n", "5000000", "--grid", "disturbance.scale=1,2,3", "-o", o}), "--samples", "5000000"},
      {Small({"-n", "2", "--grid", "disturbance.scale=1,1", "-o", o}), "--grid", "disturbance.scale"},
      {Small({"-n", "2", "--grid", "disturbance.scale=1, 2 ,2", "-o", o}), "--grid", "2"},
      {Small({"-n", "2", "--jobs", "0", "-o", o}), "--jobs", "0"},
  };
  for (const auto& c : cases) {
    const Result r = RunBinary(c.args);
    const std::string what = c.option + " " + c.value;
    ExpectUsageError(r, c.option, what);
    EXPECT_NE(r.err.find(c.value), std::string::npos) << what << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir)) << what << ": the error came after the directory was made";
  }
}

TEST(DwellSweep, ARunTooLongLeavesNothingBehind) {
  // Before: "vector::reserve" from a worker, with the sweep directory and its journals made.
  // (1e8 s at 100 Hz is 1e10 ticks, beyond the 1e9 a run may have; memory no longer limits a sample.)
  const fs::path root = ScratchDir("too-large");
  fs::create_directories(root);
  const fs::path dir = root / "out";
  for (const char* duration : {"1e308", "1e8"}) {
    const Result r = RunBinary({"ch4-reset", "--duration", duration, "-n", "2", "-o", dir.string()});
    ExpectUsageError(r, "duration_s", duration);
    EXPECT_EQ(r.err.find("reserve"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir)) << duration;
    EXPECT_TRUE(fs::is_empty(root)) << duration << ": something was left in " << root;
  }
}

TEST(DwellSweep, DivergedSamplesAreShownCountedAndExitWithCode4) {
  const fs::path dir = ScratchDir("diverged");
  const Result r = RunBinary({"ch4-reset", "--duration", "20", "-n", "2", "--grid", "disturbance.bound=0.05,1e300", "-j",
                              "2", "-o", dir.string()});
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_EQ(Lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("dwell: error: 2 of 4 samples diverged"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("diverged"), std::string::npos) << r.out;  // the table's column
  const std::string summary = Slurp(dir / "summary.csv");
  EXPECT_NE(summary.find("diverged_samples"), std::string::npos) << summary;
  EXPECT_TRUE(fs::exists(dir / "results.csv"));
}

TEST(DwellSweep, OutputThatIsAFileOrEmptyIsAUsageError) {
  const fs::path root = ScratchDir("files");
  fs::create_directories(root);
  const fs::path file = root / "notes.txt";
  std::ofstream(file) << "keep me\n";
  for (const std::string& o : {file.string(), (file / "sub").string(), std::string()}) {
    const Result r = RunBinary(Small({"-n", "1", "-o", o}));
    ExpectUsageError(r, "-o", "-o '" + o + "'");
    EXPECT_NE(r.err.find("-o " + (o.empty() ? "''" : o)), std::string::npos) << r.err;
    EXPECT_EQ(Slurp(file), "keep me\n");
  }
  // --merge checks -o the same way, before it reads the shards.
  const Result r = RunBinary({"--merge", root.string(), "-o", file.string()});
  ExpectUsageError(r, "-o " + file.string(), "--merge -o file");
  EXPECT_EQ(Slurp(file), "keep me\n");
}

// Before: a sweep into a run's directory wrote its summary.json over the
// run's and left the two mixed, exit 0.
TEST(DwellSweep, ARunsDirectoryIsAUsageErrorAndLeftAsItWas) {
  for (const std::string run_file : {"timeseries.csv", "cycles.csv", "scenario.yaml", "relay_excursions.csv"}) {
    const fs::path dir = ScratchDir("run-" + run_file);
    fs::create_directories(dir);
    std::ofstream(dir / "summary.json") << "{\"the run's\": true}\n";
    std::ofstream(dir / run_file) << "the run's\n";
    const auto before = Snapshot(dir);
    const Result r = RunBinary(Small({"-n", "1", "-o", dir.string()}));
    ExpectUsageError(r, "-o " + dir.string() + ": holds " + run_file + ", an earlier run's", run_file);
    EXPECT_EQ(Snapshot(dir), before) << run_file;
    EXPECT_FALSE(fs::exists(dir / "sweep.lock")) << run_file;
    // --merge checks its -o the same way, before it reads the shards.
    const Result merge = RunBinary({"--merge", ScratchRoot().string(), "-o", dir.string()});
    ExpectUsageError(merge, "-o " + dir.string() + ": holds " + run_file, "--merge " + run_file);
    EXPECT_EQ(Snapshot(dir), before) << run_file;
  }
}

// Before: Ctrl-C killed the sweep with no word; the journal kept the finished samples all the same.
TEST(DwellSweep, CtrlCStopsTheSweepSaysHowFarItGotAndTheSameCallResumes) {
  const fs::path dir = ScratchDir("interrupted");
  const fs::path err = ScratchRoot() / "interrupted-stderr.txt";
  const std::vector<std::string> args = {"ch4-reset", "--duration", "1000", "-n", "4", "-j", "1", "-q", "-o", dir.string()};
  const pid_t pid = SpawnSweep(args, err);
  ASSERT_GT(pid, 0);
  // Once the first sample is in the journal (its header and one row), while the second runs.
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (Lines(Slurp(dir / "results.partial.csv")) < 2 && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ::kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "SIGINT killed the process (status " << status << ")";
  const std::string message = Slurp(err);
  if (WEXITSTATUS(status) == 0) GTEST_SKIP() << "the sweep ended before the signal";
  EXPECT_EQ(WEXITSTATUS(status), 130) << message;
  EXPECT_EQ(Lines(message), 1u) << message;
  EXPECT_EQ(message.rfind("dwell: interrupted by SIGINT: sweep: cancelled with ", 0), 0u) << message;
  EXPECT_NE(message.find(" of 4 samples done"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(dir / "results.csv"));  // nothing final written
  // The same call, without -q to read the counts: the finished samples are resumed, the rest run.
  std::vector<std::string> again = args;
  again.erase(std::find(again.begin(), again.end(), "-q"));
  const Result r = RunBinary(again);
  ASSERT_EQ(r.code, 0) << r.err;
  std::smatch counts;
  ASSERT_TRUE(std::regex_search(r.out, counts, std::regex(R"(4 samples \(shard 1/1\): (\d+) run, (\d+) resumed)")))
      << r.out;
  EXPECT_GE(std::stoi(counts[2]), 1) << r.out;
  EXPECT_EQ(std::stoi(counts[1]) + std::stoi(counts[2]), 4) << r.out;
  EXPECT_TRUE(fs::exists(dir / "results.csv"));
}

TEST(DwellSweep, MergeRefusesAnotherSweepAndItsOwnInputs) {
  const fs::path s1 = ScratchDir("s1"), s2 = ScratchDir("s2"), other = ScratchDir("other"), merged = ScratchDir("m");
  ASSERT_EQ(RunBinary(Small({"-n", "2", "--shard", "1/2", "-o", s1.string()})).code, 0);
  ASSERT_EQ(RunBinary(Small({"-n", "2", "--shard", "2/2", "-o", s2.string()})).code, 0);
  ASSERT_EQ(RunBinary(Small({"-n", "1", "-o", other.string()})).code, 0);  // another sweep: one sample
  const auto other_before = Snapshot(other), s1_before = Snapshot(s1), s2_before = Snapshot(s2);

  // OUT holds a different sweep: refused, naming the difference, and left as it was.
  Result r = RunBinary({"--merge", s1.string(), s2.string(), "-o", other.string()});
  ExpectUsageError(r, "--samples 1", "--merge into another sweep");
  EXPECT_EQ(Snapshot(other), other_before);

  // OUT is one of the inputs, however it is spelled.
  fs::create_symlink(s1, ScratchDir("link"));
  for (const fs::path& out :
       {s1, s2, s1 / ".." / "s1", fs::path(s1.string() + "/"), ScratchRoot() / "link"}) {
    r = RunBinary({"--merge", s1.string(), s2.string(), "-o", out.string()});
    ExpectUsageError(r, "-o " + out.string(), "--merge -o " + out.string());
  }
  r = RunBinary({"--merge", "s1", "s2", "-o", "./s2"}, ScratchRoot());  // relative spellings
  ExpectUsageError(r, "-o ./s2", "--merge -o ./s2");
  EXPECT_EQ(Snapshot(s1), s1_before);
  EXPECT_EQ(Snapshot(s2), s2_before);

  // A new directory, then the same merge again (the same sweep, so allowed).
  r = RunBinary({"--merge", s1.string(), s2.string(), "-q", "-o", merged.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, merged.string() + "\n");
  const auto merged_files = Snapshot(merged);
  r = RunBinary({"--merge", s1.string(), s2.string(), "-q", "-o", merged.string()});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(Snapshot(merged).at("results.csv"), merged_files.at("results.csv"));
  // And the merged directory is the finished unsharded sweep ("002" is decimal 2, not octal).
  r = RunBinary(Small({"-n", "002", "-o", merged.string()}));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(Snapshot(merged).at("results.csv"), merged_files.at("results.csv"));
}

}  // namespace
