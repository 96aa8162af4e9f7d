#pragma once
/// The run directory of DESIGN.md: timeseries.csv (one row per recorded
/// tick), cycles.csv (per excursion: planned and actual dwell times, value at
/// exit, peak outside, violations), summary.json (metrics and the run's
/// metadata, which the report reads to draw regions, paths and bounds), and
/// the scenario that produced it; for the chapter 5 relay also
/// relay_excursions.csv (relay_report.hpp). Every file is written under a temporary
/// name in the same directory and renamed, so an interrupted run never
/// leaves a half file that looks whole.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "dwell/sim/simulation.hpp"

namespace dwell::sim {

/// What the run metadata says about a supervisor's design, read from the
/// design and the condition registry (never re-derived by a reader):
/// "design", "design_description", "condition", "theorem" (the citation with
/// equation numbers), "bounded_quantity" ("V" or "e"), "threshold_quantity"
/// ("V", "e_hat" or "none"), "upper_bound" and "threshold" with their names in
/// "bound_names", "phases" (the planner phase of each `phase` value),
/// "budget_kinds" (the meaning of each `budget_kind` value) and
/// "design_values" (the names of the design's monitor values). For the chapter
/// 5 relay and explorer (a condition with a reset_bound_name,
/// theory/online_condition.hpp), which have no threshold (0), also bound_names
/// "reset" ("etilde_r_I") and its value "reset_bound", ẽ_r,I: the relay's bound
/// on ‖ẽ_r‖ at its target, the explorer's worst-case reset error.
nlohmann::json DesignMetadata(const supervisor::Supervisor& supervisor);

/// A real for summary.json: the number when finite, else the string "inf",
/// "-inf" or "nan" (JSON has no such numbers; nlohmann::json would write null).
nlohmann::json RealToJson(double value);

/// Metrics as JSON (the "metrics" object of summary.json); every real through RealToJson.
nlohmann::json MetricsToJson(const Metrics& metrics);

/// summary.json without "files": `metadata`, "status" ("ok", or "diverged"
/// with "diverged_at_s", "diverged_tick", "diverged_signal" and
/// "diverged_message" from result.divergence), the provenance
/// ("dwell_version", "source_commit", "scenario_sha256": SHA-256 of
/// `scenario_yaml`, the text saved as scenario.yaml; provenance.hpp) and "metrics"
/// (and "saturation", "relay" when the result has them).
nlohmann::json RunSummary(const SimulationResult& result, const nlohmann::json& metadata,
                          const std::string& scenario_yaml);

/// Writes `text` to `path` atomically: to PATH.tmp-PID, fsync, rename, fsync
/// of the directory, so `path` holds the old bytes or the new ones, also after
/// a crash. Throws std::runtime_error naming `path` and the cause (disk full,
/// file too large, ...) on failure, and then leaves no temporary behind.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& text);

/// CSV of a table; numbers with 12 significant digits (deterministic).
std::string TableToCsv(const Table& table);
/// The header line of TableToCsv, and its rows appended to `out`.
std::string CsvHeader(const std::vector<std::string>& columns);
void AppendCsvRows(const double* values, std::size_t rows, std::size_t columns, std::string& out);

/// The file WriteFileAtomically writes, in pieces: PATH.tmp-PID is created at
/// construction, Write appends, Commit does fsync, rename to PATH and fsync of
/// the directory. Every failure throws std::runtime_error "cannot write PATH:
/// ..." naming the step and the cause, and removes the temporary; so does the
/// destructor of a file never committed.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void Write(const std::string& text);
  void Commit();

 private:
  [[noreturn]] void Fail(const std::string& what, int error);

  std::filesystem::path path_, temporary_;
  int fd_ = -1;
  std::size_t written_ = 0;
};

/// A RowSink that writes the rows as `path` (TableToCsv's bytes) while the run
/// goes, each block as it comes, through an AtomicFile; Finish() commits it.
/// Destroyed unfinished (a run that stopped), it leaves nothing.
class CsvFileSink final : public RowSink {
 public:
  explicit CsvFileSink(std::filesystem::path path) : file_(std::move(path)) {}

  void Begin(const std::vector<std::string>& columns) override { file_.Write(CsvHeader(columns)); }
  void Rows(const double* values, std::size_t rows, std::size_t columns) override;
  void Finish() override { file_.Commit(); }

 private:
  AtomicFile file_;
  std::string buffer_;  ///< one block's text; its capacity stays
};
std::string CyclesToCsv(const std::vector<Cycle>& cycles);

/// Writes the whole run directory (created if missing): summary.json is
/// RunSummary plus "files"; `scenario_yaml` is saved as scenario.yaml;
/// timeseries.csv from result.series, unless result.series_streamed (a
/// CsvFileSink wrote DIRECTORY/timeseries.csv during the run). A
/// diverged run is written like any other (its series ends at the tick where
/// it stopped); its summary says "status": "diverged".
void WriteRunDirectory(const std::filesystem::path& directory, const SimulationResult& result,
                       const nlohmann::json& metadata, const std::string& scenario_yaml);

}  // namespace dwell::sim
