#pragma once
// The sweep directory (private to src/scenario): its file names, the lock,
// the journals a resumed run continues from, the checks that a directory
// holds the same sweep, and the final files written from a complete journal.

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "dwell/scenario/sweep_spec.hpp"
#include "dwell/scenario/sweep_table.hpp"

namespace dwell::scenario::sweep_detail {

inline constexpr const char* kSpecFile = "sweep.json";
inline constexpr const char* kJournal = "results.partial.csv";
inline constexpr const char* kTimingJournal = "timings.partial.csv";
inline constexpr const char* kTimingHeader = "index,wall_s,worker";

/// Wall time and worker of one sample (timings.csv; never part of the results).
struct Timing {
  double wall_s = 0.0;
  std::size_t worker = 0;
};

/// One line of timings.csv: index,wall_s ({:.6f}),worker.
std::string TimingLine(std::size_t index, const Timing& t);

/// The lines of a timings file (the first line, its header, skipped) by
/// index; a damaged line costs only its own timing; a later line of an
/// index replaces an earlier one.
std::map<std::size_t, Timing> ParseTimings(const std::vector<std::string>& lines);

/// What a directory's journals hold: valid rows by index, their timings.
struct Journal {
  std::map<std::size_t, std::string> lines;  ///< index → FormatRow text
  std::map<std::size_t, Timing> timings;
};

/// `header`, then the journal's result lines, each ended by '\n', by index.
std::string ResultsText(const std::string& header, const Journal& journal);
/// kTimingHeader, then the journal's timing lines, by index.
std::string TimingsText(const Journal& journal);

/// Throws InvalidParameter("-o") unless `directory` is a directory or a path
/// where one can be made: not empty, and neither it nor the nearest existing
/// path above it is a file; and, existing, it holds no file only a run writes
/// (CheckNotARunDirectory).
void CheckOutputPath(const std::filesystem::path& directory);

/// Throws InvalidParameter (key `key`) unless `stored` (the sweep.json `file`)
/// has this dwell's format: one line for a directory an earlier dwell wrote
/// with the symmetric sample seeds (format "dwell-sweep-1", SampleSeed), whose
/// rows hold other seeds than this dwell gives the same samples, and one for a
/// directory whose rows have no column excursions and read the threshold at
/// the longest spell's exit instead of t_u ("dwell-sweep-2").
void CheckSweepFormat(const std::filesystem::path& file, const nlohmann::json& stored, const std::string& key);

/// Throws InvalidParameter naming the first field in which `stored` (the
/// sweep.json `file`) differs from `wanted`; "-o" when it is not a sweep.json
/// of this format (CheckSweepFormat).
void CheckSameSweep(const std::filesystem::path& file, const nlohmann::json& stored, const nlohmann::json& wanted);

/// Reads DIR/sweep.json (`spec_file`, which exists) and throws InvalidParameter
/// unless it describes the sweep `wanted` (CheckSameSweep).
void CheckStoredSweep(const std::filesystem::path& spec_file, const nlohmann::json& wanted);

/// An exclusive lock on DIR/sweep.lock for the lifetime of the object.
class DirectoryLock {
 public:
  explicit DirectoryLock(const std::filesystem::path& directory);
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

/// True when `header` is this sweep's results header as dwell wrote it before
/// the column limited_ticks (a journal or shard of an earlier version: its
/// chapter 2 rows do not say whether the base limited a command, so they are
/// refused rather than read as clean).
bool IsHeaderWithoutLimitedTicks(const std::string& header, const SweepSpec& spec);

/// Reads DIR/results.partial.csv and DIR/timings.partial.csv, keeps the rows
/// that belong to `indices` of `spec`, drops a truncated last line, and
/// rewrites both files to exactly what was kept (so appending continues on a
/// line boundary). Missing files start empty journals.
Journal ReadJournals(const std::filesystem::path& directory, const SweepSpec& spec,
                     const std::vector<std::size_t>& indices);

/// Appends whole lines to a journal file, flushing each.
class Appender {
 public:
  /// Opens `path` for appending; writes `header` first when the file is new or empty.
  Appender(const std::filesystem::path& path, const std::string& header);
  void Append(const std::string& line);

 private:
  std::filesystem::path path_;
  std::ofstream out_;
};

/// Writes results.csv, timings.csv, summary.json and summary.csv from a
/// complete journal and returns the summary.
std::vector<PointSummary> WriteFinalFiles(const std::filesystem::path& directory, const SweepSpec& spec,
                                          const Shard& shard, const Journal& journal);

}  // namespace dwell::scenario::sweep_detail
