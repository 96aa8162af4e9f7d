#pragma once
/// The run directory of DESIGN.md: timeseries.csv (one row per recorded
/// tick), cycles.csv (per excursion: planned and actual dwell times, value at
/// exit, peak outside, violations), summary.json (metrics and the run's
/// metadata, which the report reads to draw regions, paths and bounds), and
/// the scenario that produced it. Every file is written under a temporary
/// name in the same directory and renamed, so an interrupted run never
/// leaves a half file that looks whole.

#include <filesystem>
#include <string>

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
/// "design_values" (the names of the design's monitor values).
nlohmann::json DesignMetadata(const supervisor::Supervisor& supervisor);

/// Metrics as JSON (the "metrics" object of summary.json).
nlohmann::json MetricsToJson(const Metrics& metrics);

/// Writes `text` to `path` atomically (temporary name, then rename).
/// Throws std::runtime_error naming the file on failure.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& text);

/// CSV of a table; numbers with 12 significant digits (deterministic).
std::string TableToCsv(const Table& table);
std::string CyclesToCsv(const std::vector<Cycle>& cycles);

/// Writes the whole run directory (created if missing). `metadata` goes into
/// summary.json beside the metrics; `scenario_yaml` is saved as scenario.yaml.
void WriteRunDirectory(const std::filesystem::path& directory, const SimulationResult& result,
                       const nlohmann::json& metadata, const std::string& scenario_yaml);

}  // namespace dwell::sim
