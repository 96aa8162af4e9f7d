// The run directory (run_output.hpp): WriteRunDirectory writes the four
// files of DESIGN.md ("Outputs of a run") with the contents of the result,
// through temporary names that never remain; WriteFileAtomically reports a
// failure with the file's path and cause and leaves no temporary; the CSV writers are deterministic; summary.json
// says whether the run diverged, names its provenance, and writes no
// non-finite number as null.

#include "dwell/sim/run_output.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dwell/scenario/scenario.hpp"
#include "dwell/sim/provenance.hpp"
#include "../support/test_helpers.hpp"

namespace dwell::sim {
namespace {

namespace fs = std::filesystem;

using dwell::testing::ReadFile;

/// A fresh directory under the system temporary directory, removed at the end.
class TempDir {
 public:
  explicit TempDir(const std::string& tag)
      : path_(fs::temp_directory_path() /
              ("dwell-run-output-" + tag + "-" + std::to_string(static_cast<long>(::getpid())))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

/// Names of the entries of `dir` (recursively) containing ".tmp-".
std::vector<std::string> TemporaryLeftovers(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".tmp-") != std::string::npos) out.push_back(name);
  }
  return out;
}

TEST(WriteRunDirectory, WritesTheFourFilesWithTheResultsContentsAndNoTemporaries) {
  TempDir tmp("four");
  const scenario::Scenario s = scenario::LoadScenario("ch4-reset", {"duration_s=3"});
  const SimulationResult result = scenario::RunScenario(s);
  const fs::path dir = tmp.path() / "nested" / "run";  // created if missing
  WriteRunDirectory(dir, result, s.metadata, s.yaml);

  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"cycles.csv", "scenario.yaml", "summary.json", "timeseries.csv"}));
  EXPECT_TRUE(TemporaryLeftovers(tmp.path()).empty());

  EXPECT_EQ(ReadFile(dir / "timeseries.csv"), TableToCsv(result.series));
  EXPECT_EQ(ReadFile(dir / "cycles.csv"), CyclesToCsv(result.cycles));
  EXPECT_EQ(ReadFile(dir / "scenario.yaml"), s.yaml);
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(dir / "summary.json"));
  EXPECT_EQ(summary.at("metrics"), MetricsToJson(result.metrics));
  EXPECT_EQ(summary.at("scenario"), "ch4-reset");  // metadata beside the metrics
  EXPECT_EQ(summary.at("files").at("timeseries"), "timeseries.csv");
  // One CSV line per recorded tick plus the header.
  const std::string csv = ReadFile(dir / "timeseries.csv");
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), result.series.rows() + 1);
}

TEST(WriteRunDirectory, RewritingARunDirectoryReplacesEveryFile) {
  TempDir tmp("rewrite");
  const scenario::Scenario s = scenario::LoadScenario("ch4-reset", {"duration_s=2"});
  const SimulationResult result = scenario::RunScenario(s);
  WriteRunDirectory(tmp.path(), result, s.metadata, "first\n");
  WriteRunDirectory(tmp.path(), result, s.metadata, "second\n");
  EXPECT_EQ(ReadFile(tmp.path() / "scenario.yaml"), "second\n");
  EXPECT_TRUE(TemporaryLeftovers(tmp.path()).empty());
}

TEST(WriteFileAtomically, WritesTheTextAndLeavesNoTemporary) {
  TempDir tmp("atomic");
  const fs::path file = tmp.path() / "a.txt";
  WriteFileAtomically(file, "hello\n");
  EXPECT_EQ(ReadFile(file), "hello\n");
  WriteFileAtomically(file, "");  // an empty text is a valid file
  EXPECT_EQ(ReadFile(file), "");
  EXPECT_TRUE(fs::exists(file));
  EXPECT_TRUE(TemporaryLeftovers(tmp.path()).empty());
}

/// what() of the std::runtime_error `write` throws; fails the test if none.
template <class F>
std::string RuntimeErrorOf(F&& write) {
  try {
    write();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::runtime_error";
  return "";
}

TEST(WriteFileAtomically, UnwritableDirectoryThrowsWithThePath) {
  TempDir tmp("unwritable");
  // A directory that does not exist (root can write anywhere, so this is the
  // portable way to be refused).
  const fs::path missing = tmp.path() / "no-such-dir" / "summary.json";
  std::string message = RuntimeErrorOf([&] { WriteFileAtomically(missing, "{}"); });
  EXPECT_NE(message.find(missing.string()), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(missing));

  // A "directory" that is a regular file.
  const fs::path plain = tmp.path() / "plain";
  WriteFileAtomically(plain, "x");
  const fs::path under_file = plain / "timeseries.csv";
  message = RuntimeErrorOf([&] { WriteFileAtomically(under_file, "t\n"); });
  EXPECT_NE(message.find(under_file.string()), std::string::npos) << message;

  // A read-only directory (only meaningful when not running as root).
  if (::geteuid() != 0) {
    const fs::path locked = tmp.path() / "locked";
    fs::create_directories(locked);
    fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
    const fs::path target = locked / "cycles.csv";
    message = RuntimeErrorOf([&] { WriteFileAtomically(target, "c\n"); });
    EXPECT_NE(message.find(target.string()), std::string::npos) << message;
    fs::permissions(locked, fs::perms::owner_all);
  }
  EXPECT_TRUE(TemporaryLeftovers(tmp.path()).empty());
}

TEST(WriteFileAtomically, FailedRenameRemovesTheTemporaryAndNamesTheTarget) {
  // The target is an existing non-empty directory: the temporary is written,
  // the rename fails, and the temporary must not be left behind.
  TempDir tmp("rename");
  const fs::path target = tmp.path() / "occupied";
  fs::create_directories(target / "child");
  const std::string message = RuntimeErrorOf([&] { WriteFileAtomically(target, "data"); });
  EXPECT_NE(message.find(target.string()), std::string::npos) << message;
  EXPECT_TRUE(fs::is_directory(target));
  EXPECT_TRUE(TemporaryLeftovers(tmp.path()).empty());
}

/// Runs `write` in a child whose files may not grow past `limit_bytes`, with
/// SIGXFSZ ignored, so write(2) fails with EFBIG part of the way (the disk
/// full, portably). The child's exit code: 0 when `write` threw "cannot write
/// PATH: ..." naming "File too large", 10 when it did not throw, 11 when the
/// message lacks the file or the cause.
template <class Write>
int ExitCodeOfAWriteThatOverflows(rlim_t limit_bytes, const fs::path& path, Write&& write) {
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{limit_bytes, limit_bytes};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    int code = 10;
    try {
      write();
    } catch (const std::runtime_error& e) {
      const std::string message = e.what();
      code = message.starts_with("cannot write " + path.string() + ": ") &&
                     message.find("File too large") != std::string::npos
                 ? 0
                 : 11;
    }
    std::_Exit(code);
  }
  int status = 0;
  if (::waitpid(pid, &status, 0) != pid || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

TEST(WriteFileAtomically, AWriteThatFailsMidwayRemovesTheTemporaryAndNamesTheCause) {
  // The disk full, portably: a child with a 64 KiB file size limit and SIGXFSZ
  // ignored, so write(2) fails with EFBIG part of the way (before: the
  // temporary, 64 KiB of it, stayed behind at every try).
  TempDir tmp("full");
  const fs::path target = tmp.path() / "timeseries.csv";
  WriteFileAtomically(target, "the earlier file\n");
  EXPECT_EQ(ExitCodeOfAWriteThatOverflows(64 * 1024, target, [&] { WriteFileAtomically(target, std::string(1 << 20, 'x')); }),
            0)
      << "10: no error, 11: the message lacks the file or the cause";
  EXPECT_EQ(ReadFile(target), "the earlier file\n");
  EXPECT_TRUE(TemporaryLeftovers(tmp.path()).empty());
}

TEST(WriteRunDirectory, UncreatableDirectoryThrowsWithThePath) {
  TempDir tmp("uncreatable");
  const fs::path plain = tmp.path() / "plain";
  WriteFileAtomically(plain, "x");
  const SimulationResult empty;
  const std::string message =
      RuntimeErrorOf([&] { WriteRunDirectory(plain / "run", empty, nlohmann::json::object(), ""); });
  EXPECT_NE(message.find((plain / "run").string()), std::string::npos) << message;
}

// GIVEN a table WHEN its rows go to a CsvFileSink in uneven blocks THEN the
// file has TableToCsv's bytes and no temporary is left; unfinished, the sink
// leaves neither the file nor its temporary; a write that fails midway (the
// disk full) names the file and the cause and leaves nothing.
TEST(CsvFileSink, WritesTableToCsvsBytesBlockByBlockAndLeavesNothingWhenUnfinishedOrFailed) {
  TempDir tmp("sink");
  Table table;
  table.columns = {"t", "x_0", "v_0"};
  for (int r = 0; r < 1000; ++r) {
    for (double v : {0.001 * r, std::sin(r) * 1e-7, r % 7 == 0 ? 1.0 / 3.0 : -2.5e10}) table.values.push_back(v);
  }
  const fs::path target = tmp.path() / "timeseries.csv";
  {
    CsvFileSink sink(target);
    sink.Begin(table.columns);
    std::size_t row = 0;
    for (const std::size_t block : {1u, 0u, 400u, 599u}) {
      sink.Rows(table.values.data() + row * 3, block, 3);
      row += block;
    }
    EXPECT_FALSE(fs::exists(target));  // not before Finish
    sink.Finish();
  }
  EXPECT_EQ(ReadFile(target), TableToCsv(table));
  EXPECT_TRUE(TemporaryLeftovers(tmp.path()).empty());

  const fs::path unfinished = tmp.path() / "unfinished.csv";
  {
    CsvFileSink sink(unfinished);
    sink.Begin(table.columns);
    sink.Rows(table.values.data(), 10, 3);
  }
  EXPECT_FALSE(fs::exists(unfinished));
  EXPECT_TRUE(TemporaryLeftovers(tmp.path()).empty());

  const std::string missing = RuntimeErrorOf([&] { CsvFileSink sink(tmp.path() / "no" / "such.csv"); });
  EXPECT_TRUE(missing.starts_with("cannot write " + (tmp.path() / "no" / "such.csv").string())) << missing;

  const fs::path full = tmp.path() / "full.csv";
  EXPECT_EQ(ExitCodeOfAWriteThatOverflows(16 * 1024, full,
                                          [&] {
                                            CsvFileSink sink(full);
                                            sink.Begin(table.columns);
                                            for (int i = 0; i < 10; ++i) sink.Rows(table.values.data(), 1000, 3);
                                            sink.Finish();
                                          }),
            0)
      << "10: no error, 11: the message lacks the file or the cause";
  EXPECT_FALSE(fs::exists(full));
  EXPECT_TRUE(TemporaryLeftovers(tmp.path()).empty());
}

TEST(TableToCsv, HeaderThenOneLinePerRowWithTwelveSignificantDigits) {
  Table table;
  table.columns = {"t", "x_0"};
  table.values = {0.0, 1.0 / 3.0, 0.01, -2.5e-7, 1e6, 123456789.123456789};
  ASSERT_EQ(table.rows(), 3u);
  EXPECT_EQ(TableToCsv(table), "t,x_0\n0,0.333333333333\n0.01,-2.5e-07\n1000000,123456789.123\n");
  EXPECT_EQ(TableToCsv(Table{}), "\n");  // no columns, no rows
}

TEST(CyclesToCsv, HasAHeaderAndSeventeenFieldsPerCycle) {
  Cycle c;
  c.index = 2;
  c.planned_max_dwell_s = 16.25;
  c.late = true;
  const std::string csv = CyclesToCsv({c, c});
  std::istringstream lines(csv);
  std::string line;
  int n = 0;
  while (std::getline(lines, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 16) << line;
    if (n == 0) {
      EXPECT_TRUE(line.ends_with(",late,threshold_violated,bound_violated,min_dwell_shortfall")) << line;
    } else {
      EXPECT_EQ(line.rfind("2,", 0), 0u) << line;
      EXPECT_NE(line.find(",16.25,"), std::string::npos) << line;
      EXPECT_TRUE(line.ends_with(",1,0,0,0")) << line;  // late, threshold_violated, bound_violated, min_dwell_shortfall
    }
    ++n;
  }
  EXPECT_EQ(n, 3);
}

TEST(MetricsToJson, ViolationsAreTheSumOfTheirKinds) {
  Metrics m;
  m.bound_violation_cycles = 2;
  m.threshold_violations = 3;
  m.late_reentries = 5;
  const nlohmann::json j = MetricsToJson(m);
  EXPECT_EQ(j.at("violations"), 10);
  EXPECT_EQ(j.at("late_reentries"), 5);
}

TEST(MetricsToJson, NonFiniteRealsAreStringsNeverNull) {
  Metrics m;
  m.peak_e = std::numeric_limits<double>::infinity();
  m.rms_e = std::numeric_limits<double>::quiet_NaN();
  m.peak_V = -std::numeric_limits<double>::infinity();
  const nlohmann::json j = MetricsToJson(m);
  EXPECT_EQ(j.at("peak_e"), "inf");
  EXPECT_EQ(j.at("rms_e"), "nan");
  EXPECT_EQ(j.at("peak_V"), "-inf");
  EXPECT_EQ(j.at("peak_z"), 0.0);
  EXPECT_EQ(j.dump().find("null"), std::string::npos) << j.dump();
}

TEST(Provenance, Sha256MatchesTheStandardsTestVectorsAndTheVersionAndCommitAreNamed) {
  // FIPS 180-2, appendix B.1 and the empty message.
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_FALSE(DwellVersion().empty());
  const std::string_view commit = SourceCommit();
  EXPECT_TRUE(commit == "unknown" || (commit.size() == 40 && commit.find_first_not_of("0123456789abcdef") ==
                                                                 std::string_view::npos))
      << commit;
}

TEST(RunSummary, NamesStatusProvenanceAndTheScenarioHash) {
  TempDir dir("summary");
  const scenario::Scenario s = scenario::LoadScenario("ch4-reset", {"duration_s=2"});
  const SimulationResult r = scenario::RunScenario(s);
  WriteRunDirectory(dir.path(), r, s.metadata, s.yaml);
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir.path() / "summary.json"));
  EXPECT_EQ(j.at("status"), "ok");
  EXPECT_FALSE(j.contains("diverged_at_s"));
  EXPECT_EQ(j.at("dwell_version"), std::string(DwellVersion()));
  EXPECT_EQ(j.at("source_commit"), std::string(SourceCommit()));
  // The hash of scenario.yaml as written: `sha256sum scenario.yaml` gives it.
  EXPECT_EQ(j.at("scenario_sha256"), Sha256Hex(ReadFile(dir.path() / "scenario.yaml")));
  const scenario::Scenario other = scenario::LoadScenario("ch4-reset", {"duration_s=3"});
  EXPECT_NE(RunSummary(r, other.metadata, other.yaml).at("scenario_sha256"), j.at("scenario_sha256"));
}

TEST(RunSummary, ADivergedRunIsMarkedWithTimeTickAndSignalAndItsFilesAreWritten) {
  TempDir dir("diverged");
  const scenario::Scenario s = scenario::LoadScenario("ch4-reset", {"duration_s=30", "disturbance.bound=1e300"});
  const SimulationResult r = scenario::RunScenario(s);
  ASSERT_TRUE(r.divergence.diverged);
  WriteRunDirectory(dir.path(), r, s.metadata, s.yaml);
  const std::string text = ReadFile(dir.path() / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j.at("status"), "diverged");
  EXPECT_EQ(j.at("diverged_at_s"), r.divergence.time_s);
  EXPECT_EQ(j.at("diverged_tick"), r.divergence.tick);
  EXPECT_EQ(j.at("diverged_signal"), std::string(r.divergence.signal));
  EXPECT_EQ(j.at("diverged_message"), r.divergence.Message());
  EXPECT_EQ(j.at("metrics").dump().find("null"), std::string::npos) << j.at("metrics").dump();
  EXPECT_GT(fs::file_size(dir.path() / "timeseries.csv"), 0u);
}

}  // namespace
}  // namespace dwell::sim
