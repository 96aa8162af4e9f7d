// `dwell export`, end to end through the real binary: its one-line refusals
// and, in a dwell built without the ROS component (the asan preset), the line
// that says so. The bags themselves are tested with the ROS component
// (ros/tests/bag_export_test.py).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../support/run_binary.hpp"

namespace {

namespace fs = std::filesystem;

using Result = dwell::testing::BinaryResult;

/// Runs the binary with `args`; `env` ("NAME=value ...") is set for it.
Result RunBinary(const std::vector<std::string>& args, const std::string& env = "") {
  return dwell::testing::RunBinary(DWELL_BINARY, args, {.env = env, .cwd = {}});
}

std::size_t Lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

const std::string kNoDir = "/nonexistent/dwell-export-run";
const std::string kOut = "/nonexistent/dwell-export.bag";

TEST(DwellExport, WithoutAFormatIsAUsageError) {
  const Result r = RunBinary({"export", kNoDir, kOut});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(Lines(r.err), 1u) << r.err;
  EXPECT_EQ(r.err.rfind("dwell: error: export: no format given; expected --bag", 0), 0u) << r.err;
}

TEST(DwellExport, AnExporterThatIsNotThereIsOneLineAndExitCode3) {
  const Result r = RunBinary({"export", "--bag", kNoDir, kOut}, "DWELL_BAG_EXPORT=/nonexistent/dwell_bag_export");
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(Lines(r.err), 1u) << r.err;
  EXPECT_EQ(r.err.rfind("dwell: export unavailable: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/dwell_bag_export"), std::string::npos) << r.err;
}

#ifdef DWELL_TEST_WITH_BAG_EXPORT
TEST(DwellExport, WithTheRosComponentTheExporterNamesABadRunDirectory) {
  const Result r = RunBinary({"export", "--bag", kNoDir, kOut});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(Lines(r.err), 1u) << r.err;
  EXPECT_EQ(r.err, "dwell: error: '" + kNoDir + "' is not a run directory: no such directory; expected a directory "
                   "written by dwell run\n");
}
#else
TEST(DwellExport, WithoutTheRosComponentSaysSoInOneLine) {
  const Result r = RunBinary({"export", "--bag", kNoDir, kOut});
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err,
            "dwell: export unavailable: this dwell was built without the ROS component (DWELL_ROS=OFF, or ROS 1 not "
            "found), which writes bags; see ros/README.md\n");
}
#endif

}  // namespace
