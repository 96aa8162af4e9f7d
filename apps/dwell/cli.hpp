#pragma once
/// The `dwell` command line as a testable function: main() forwards argv here,
/// tests call it with strings and inspect the streams and the exit code.

#include <iosfwd>
#include <string>
#include <vector>

namespace dwell::cli {

/// Exit codes of every subcommand.
enum ExitCode : int {
  kOk = 0,
  kFailure = 1,  ///< the run itself failed (I/O error, ...)
  kUsage = 2,    ///< bad flags, bad values, bad input file
};

/// Runs `dwell <args...>` (args exclude the program name). Errors are one line
/// on `err` starting with "dwell: error: ".
int Run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace dwell::cli
