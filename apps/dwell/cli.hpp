#pragma once
/// The `dwell` command line as a testable function: main() forwards argv here,
/// tests call it with strings and inspect the streams and the exit code.

#include <CLI/CLI.hpp>

#include <atomic>
#include <iosfwd>
#include <string>
#include <vector>

namespace dwell::cli {

/// Exit codes of every subcommand (README.md, "Exit codes").
enum ExitCode : int {
  kOk = 0,
  kFailure = 1,  ///< the work itself failed: a write error (disk full, stdout closed), a failed report, an output
                 ///< directory another run or sweep is writing (its lock is held), ...
  kUsage = 2,    ///< bad flags, bad values, bad input file, an output directory (-o) that cannot be created
                 ///< or written, a run too large for memory; reported before any simulation
  // 3: `dwell report` and `dwell export` only, the report or export cannot be made here (kReportUnavailable,
  // kExportUnavailable)
  kDiverged = 4,  ///< a simulation diverged (x, x̂ or v not finite): `run` stopped at that tick and wrote what it
                  ///< had, or a `sweep` finished with diverged samples
  /// `run --check-only` (chapter 2): a predicted loss of the landmark along the nominal path lasts longer than
  /// Theorem 2.1's worst-case maximum loss dwell (2-36) (scenario/visibility_check.hpp)
  kLossOverBudget = 5,
  // 128 + signal (130 SIGINT, 143 SIGTERM): interrupted while simulating (InterruptScope::ExitCode)
};

/// Ctrl-C (SIGINT) or SIGTERM while a simulation runs. In scope, the first
/// signal sets flag(), which the simulation polls (sim::SimulationConfig::cancel,
/// every kCancelPollTicks ticks) and a sweep reads before each sample: the work
/// stops with sim::Cancelled, the command cleans up (a run's staging directory;
/// a sweep keeps its finished samples for the same call to resume) and exits
/// ExitCode(), 128 + the signal as shells do. The handler is one-shot: a second
/// signal stops the process at once. A signal ignored when the scope begins
/// (a shell's background job ignores SIGINT) stays ignored. Out of scope the
/// previous handlers are back.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

  const std::atomic<bool>* flag() const;
  int ExitCode() const;            ///< 130 after SIGINT, 143 after SIGTERM
  std::string SignalName() const;  ///< "SIGINT" or "SIGTERM"
};

/// The transform of every seed and count option (--seed, --samples, --jobs):
/// plain decimal digits, 0..2^64 - 1 (scenario::ParseDecimalUint64). CLI11
/// alone reads "-1" as 2^64 - 1, "010" as octal 8, "0x10" as 16 and clamps
/// 2^64; with this the error is "--seed: got '-1'; expected ..." (exit code 2).
const CLI::Validator& DecimalInteger();

/// Runs `dwell <args...>` (args exclude the program name). Errors are one line
/// on `err` starting with "dwell: error: ". Whatever the subcommand, `out` is
/// flushed at the end and a write error on it is an error (exit code 1), as in
/// coreutils: `dwell budget ... > /dev/full` does not succeed.
int Run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace dwell::cli
