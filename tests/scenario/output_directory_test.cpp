// The run directory replaced as a whole (output_directory.hpp,
// StagedRunDirectory): a committed run replaces every file of the earlier
// one, an uncommitted one leaves the earlier run as it was, a second writer is
// refused while the lock is held, a directory holding anything a run does not
// write is refused untouched, and what a killed run left beside the directory
// is cleaned up (or put back) by the next one.

#include "dwell/scenario/output_directory.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dwell/error.hpp"
#include "../support/test_helpers.hpp"

namespace dwell::scenario {
namespace {

namespace fs = std::filesystem;

using dwell::testing::ReadFile;

void WriteFile(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

/// Names in `dir` (not recursive), sorted.
std::vector<std::string> Names(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

class StagedRunDirectoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("dwell-output-directory-" + std::to_string(static_cast<long>(::getpid())) +
                                         "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(root_, ignored);
  }
  /// An earlier run in root/run: its four files and a report.
  fs::path EarlierRun() {
    const fs::path dir = root_ / "run";
    for (const char* name : {"summary.json", "timeseries.csv", "cycles.csv", "scenario.yaml", "report.html"}) {
      WriteFile(dir / name, std::string("old ") + name);
    }
    WriteFile(dir / "figures" / "errors.png", "old figure");
    return dir;
  }
  fs::path root_;
};

TEST_F(StagedRunDirectoryTest, ANewDirectoryIsMadeOnlyAtCommitAndNothingIsLeftBeside) {
  const fs::path dir = root_ / "runs" / "new";  // parents made too
  {
    StagedRunDirectory staged(dir, "run directory");
    EXPECT_FALSE(fs::exists(dir));  // nothing under the final name until the run is complete
    EXPECT_TRUE(fs::is_directory(staged.staging()));
    EXPECT_TRUE(fs::is_empty(staged.staging()));
    EXPECT_EQ(staged.staging().parent_path(), fs::absolute(dir).parent_path());
    WriteFile(staged.staging() / "summary.json", "new");
    staged.Commit();
    EXPECT_EQ(ReadFile(dir / "summary.json"), "new");
  }
  EXPECT_EQ(Names(root_ / "runs"), std::vector<std::string>{"new"});  // no staging, no lock file
}

TEST_F(StagedRunDirectoryTest, ACommittedRunReplacesEveryFileOfTheEarlierOne) {
  const fs::path dir = EarlierRun();
  {
    StagedRunDirectory staged(dir, "run directory");
    WriteFile(staged.staging() / "summary.json", "new summary");
    WriteFile(staged.staging() / "timeseries.csv", "new series");
    staged.Commit();
  }
  // The earlier figures and report.html are gone with the rest (a --no-report rerun keeps none of them).
  EXPECT_EQ(Names(dir), (std::vector<std::string>{"summary.json", "timeseries.csv"}));
  EXPECT_EQ(ReadFile(dir / "summary.json"), "new summary");
  EXPECT_EQ(Names(root_), std::vector<std::string>{"run"});
}

TEST_F(StagedRunDirectoryTest, WithoutCommitTheEarlierRunIsLeftAsItWas) {
  const fs::path dir = EarlierRun();
  try {
    StagedRunDirectory staged(dir, "run directory");
    WriteFile(staged.staging() / "timeseries.csv", "half of a new series");
    throw std::runtime_error("disk full");  // a write that failed
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(ReadFile(dir / "timeseries.csv"), "old timeseries.csv");
  EXPECT_EQ(ReadFile(dir / "figures" / "errors.png"), "old figure");
  EXPECT_EQ(Names(root_), std::vector<std::string>{"run"});
}

TEST_F(StagedRunDirectoryTest, ASecondWriterIsRefusedWhileTheLockIsHeld) {
  const fs::path dir = EarlierRun();
  {
    StagedRunDirectory first(dir, "run directory");
    try {
      StagedRunDirectory second(dir, "run directory");
      ADD_FAILURE() << "a second writer was let in";
    } catch (const InvalidParameter& e) {
      ADD_FAILURE() << "refused as bad input: " << e.what();
    } catch (const std::runtime_error& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("-o " + dir.string() + ": another dwell run is writing this directory"), std::string::npos)
          << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
    EXPECT_TRUE(fs::is_directory(first.staging()));  // the refused one removed nothing of the first
  }
  // The lock is taken by another process the same way (flock on PARENT/.NAME.lock).
  const fs::path lock = root_ / ".run.lock";
  const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  EXPECT_THROW(StagedRunDirectory(dir, "run directory"), std::runtime_error);
  ::close(fd);
  StagedRunDirectory after(dir, "run directory");  // released: the next one goes in
  after.Commit();
}

TEST_F(StagedRunDirectoryTest, ADirectoryHoldingWhatARunDoesNotWriteIsRefusedUntouched) {
  const fs::path dir = EarlierRun();
  WriteFile(dir / "notes.txt", "mine");
  try {
    StagedRunDirectory staged(dir, "run directory");
    ADD_FAILURE() << "a directory with notes.txt would have been replaced";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "-o");
    EXPECT_NE(std::string(e.what()).find("holds notes.txt, which a run does not write"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ReadFile(dir / "notes.txt"), "mine");
  EXPECT_EQ(Names(root_), std::vector<std::string>{"run"});  // lock and staging gone
  // An empty directory is fine, and so is the current directory's parent, not the current directory itself.
  fs::create_directories(root_ / "empty");
  StagedRunDirectory(root_ / "empty", "run directory").Commit();
  const fs::path cwd = fs::current_path();
  fs::current_path(root_ / "empty");
  EXPECT_THROW(StagedRunDirectory(".", "run directory"), InvalidParameter);
  fs::current_path(cwd);
}

TEST_F(StagedRunDirectoryTest, WhatAKilledRunLeftBesideIsRemovedOrPutBack) {
  const fs::path dir = EarlierRun();
  WriteFile(root_ / ".run.tmp-999999" / "timeseries.csv", "a killed run's half series");
  WriteFile(root_ / ".run.tmp-x" / "kept", "not a staging directory of ours");  // not PID digits: kept
  {
    StagedRunDirectory staged(dir, "run directory");
    EXPECT_FALSE(fs::exists(root_ / ".run.tmp-999999"));
    EXPECT_TRUE(fs::exists(root_ / ".run.tmp-x" / "kept"));
  }
  // Killed between the two renames of the fallback swap: DIR missing, the earlier run aside.
  fs::rename(dir, root_ / ".run.old-999999");
  { StagedRunDirectory staged(dir, "run directory"); }  // not committed
  EXPECT_EQ(ReadFile(dir / "summary.json"), "old summary.json");
  EXPECT_FALSE(fs::exists(root_ / ".run.old-999999"));
}

TEST_F(StagedRunDirectoryTest, ALinkToARunDirectoryReplacesTheDirectoryItNames) {
  const fs::path dir = EarlierRun();
  fs::create_directory_symlink(dir, root_ / "link");
  {
    StagedRunDirectory staged(root_ / "link", "run directory");
    WriteFile(staged.staging() / "summary.json", "new");
    staged.Commit();
  }
  EXPECT_TRUE(fs::is_symlink(root_ / "link"));
  EXPECT_EQ(ReadFile(dir / "summary.json"), "new");
}

TEST_F(StagedRunDirectoryTest, AnOutputThatCannotBeMadeIsOneLineNamingIt) {
  WriteFile(root_ / "plain", "a file");
  for (const fs::path& bad : {root_ / "plain", root_ / "plain" / "run", fs::path("/proc/dwell-no-such/x")}) {
    try {
      StagedRunDirectory staged(bad, "run directory");
      ADD_FAILURE() << bad;
    } catch (const InvalidParameter& e) {
      EXPECT_EQ(e.parameter(), "-o");
      EXPECT_TRUE(std::string(e.what()).starts_with("-o " + bad.string() + ": ")) << e.what();
    }
  }
  EXPECT_FALSE(fs::exists("/proc/dwell-no-such"));
}

}  // namespace
}  // namespace dwell::scenario
