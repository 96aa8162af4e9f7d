#pragma once
/// The output directory of `dwell run` and `dwell sweep` (their -o), checked
/// before any simulation: a directory that cannot be created or written is an
/// error of the command line (exit code 2, one line), never found out after
/// the work is done. A run directory is moreover written as a whole
/// (StagedRunDirectory): into a fresh directory beside it, swapped in when
/// complete, under a lock, so a rerun that is killed, fails or runs beside
/// another leaves the earlier run or the new one, never a mix of the two. Not
/// for files written later in the run: their write errors (disk full, ...)
/// are I/O failures reported where they happen.

#include <filesystem>
#include <string>

namespace dwell::scenario {

/// Throws InvalidParameter("-o", "-o PATH: ...") unless `directory` is a
/// directory or a path where one can be made: not empty, and neither it nor
/// the nearest existing path above it is a file. Creates nothing. `kind`
/// names it in the message ("run directory", "sweep directory").
void CheckOutputLocation(const std::filesystem::path& directory, const std::string& kind);

/// Throws InvalidParameter("-o", "-o DIR: holds NAME, an earlier run's ...")
/// when an existing `directory` holds a file that only a run writes
/// (timeseries.csv, cycles.csv, scenario.yaml, relay_excursions.csv): a sweep
/// there would write its summary.json over the run's and mix the two. Creates
/// nothing; a missing directory passes.
void CheckNotARunDirectory(const std::filesystem::path& directory, const std::string& kind);

/// CheckOutputLocation, then creates `directory` (and its parents) and checks
/// that a file can be created in it (a probe file, removed at once). Throws
/// InvalidParameter("-o", "-o PATH: cannot create ... (reason)") otherwise.
void PrepareOutputDirectory(const std::filesystem::path& directory, const std::string& kind);

/// A run directory DIR replaced as a whole. The constructor, before any
/// simulation: CheckOutputLocation; creates DIR's parent; takes the lock
/// PARENT/.NAME.lock (flock: released by the kernel if the process dies);
/// refuses an existing DIR that holds anything a run does not write (a run
/// replaces its whole directory) or the current directory; removes what
/// killed runs into DIR left beside it (PARENT/.NAME.tmp-PID; PARENT/.NAME.old-PID
/// is put back as DIR when DIR is missing); creates the empty staging
/// directory PARENT/.NAME.tmp-PID. Write the run into staging(), then Commit().
///
/// Throws InvalidParameter("-o", "-o DIR: ...") when DIR cannot be made or is
/// not a run directory (exit code 2), std::runtime_error("-o DIR: another dwell
/// run is writing this directory ...") when another process holds the lock
/// (exit code 1). Destroyed without Commit (an exception, a failed write), it
/// removes the staging directory: DIR keeps the earlier run. The lock is held
/// until destruction (so `dwell run` keeps it while it makes the report).
class StagedRunDirectory {
 public:
  StagedRunDirectory(const std::filesystem::path& directory, const std::string& kind);
  ~StagedRunDirectory();
  StagedRunDirectory(const StagedRunDirectory&) = delete;
  StagedRunDirectory& operator=(const StagedRunDirectory&) = delete;

  /// Where the run is written (empty, on the same file system as DIR).
  const std::filesystem::path& staging() const { return staging_; }

  /// Swaps the complete staging directory in as DIR: fsync of staging, an
  /// atomic exchange of the two names (renameat2 RENAME_EXCHANGE; where the
  /// file system lacks it, DIR is renamed to PARENT/.NAME.old-PID first),
  /// then the earlier run is removed and PARENT is fsynced. Throws
  /// std::runtime_error naming DIR when the swap fails (DIR unchanged).
  void Commit();

 private:
  std::string shown_;              // DIR as given, for messages
  std::filesystem::path target_;   // DIR, absolute
  std::filesystem::path staging_;  // PARENT/.NAME.tmp-PID
  std::filesystem::path lock_path_;
  int lock_fd_ = -1;
  bool committed_ = false;
  void Release() noexcept;
};

}  // namespace dwell::scenario
