#pragma once
// Runs a program as a user's shell would and keeps what it printed: the CLI
// tests' end-to-end runs of the dwell binary (tests/apps).

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "test_helpers.hpp"

namespace dwell::testing {

/// The exit code (-1 when the program did not exit normally) and both output streams.
struct BinaryResult {
  int code = -1;
  std::string out;
  std::string err;
};

/// `s` single-quoted for /bin/sh, quotes inside it included.
inline std::string ShellQuote(const std::string& s) {
  std::string quoted = "'";
  for (const char ch : s) quoted += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return quoted + "'";
}

struct RunOptions {
  std::string env;            ///< "NAME=value ..." set for the program
  std::filesystem::path cwd;  ///< its working directory; empty: this process's
};

/// Runs `binary args...` through /bin/sh: stdout read from the pipe, stderr
/// through a file of this process and test (removed afterwards), so a test
/// sees both exactly.
inline BinaryResult RunBinary(const std::string& binary, const std::vector<std::string>& args,
                              const RunOptions& options = {}) {
  const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path err_path =
      std::filesystem::temp_directory_path() /
      ("dwell-test-" + std::to_string(::getpid()) + "-" + (test != nullptr ? test->name() : "none") + ".stderr");
  std::string command = options.cwd.empty() ? std::string() : "cd " + ShellQuote(options.cwd.string()) + " && ";
  if (!options.env.empty()) command += options.env + " ";
  command += ShellQuote(binary);
  for (const auto& a : args) command += " " + ShellQuote(a);
  command += " 2>" + ShellQuote(err_path.string());
  BinaryResult r;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) {
    ADD_FAILURE() << "popen failed: " << command;
    return r;
  }
  std::array<char, 4096> buffer{};
  while (const std::size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe)) r.out.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = ReadFile(err_path);
  std::error_code ignored;
  std::filesystem::remove(err_path, ignored);
  return r;
}

}  // namespace dwell::testing
