#pragma once
/// Monte-Carlo sweeps over a scenario: many seeds, optionally over a grid of
/// scenario keys, each sample one row of a results table.
///
/// One sample is a pure function (spec, sample index) → SampleRow: the sample
/// index names a grid point and a replicate, and the sample's seed is
/// SampleSeed(master_seed, index), never anything that depends on worker
/// order, so any sample can be re-run alone and the table is the same for any
/// thread count, shard split or executor (local threads here, Dask through the
/// Python package, which calls RunSample and FormatRow). FormatRow is the one
/// place a row becomes text.
///
/// RunSweep runs the samples of one shard on local threads and keeps a run
/// directory that survives interruption:
///   sweep.json           the spec (a second invocation must match it, then resumes)
///   results.partial.csv  journal: header, then one line per finished sample in
///                        completion order, flushed line by line
///   timings.partial.csv  journal of wall time and worker per sample
///   results.csv          at the end: every row, sorted by index, no timing columns
///   timings.csv          index, wall_s, worker (sorted by index)
///   summary.json/.csv    per grid point: samples, violations, peak/bound, dwell times
/// Final files are written under a temporary name and renamed.
///
/// Use RunScenario for one run with its time series; a sweep keeps only the
/// metrics of each sample.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace dwell::scenario {

/// One axis of a parameter grid: a scenario key and the values it takes
/// (YAML text each, applied as the override "key=value").
struct GridAxis {
  std::string key;
  std::vector<std::string> values;
};

/// Parses "key=v1,v2,...". Commas inside [...] or {...} do not split, so
/// "planner.weights=[0,0.3,0.4,0.3],[0,0.4,0.3,0.3]" has two values.
/// Throws dwell::InvalidParameter ("--grid ...: ...") on bad syntax.
GridAxis ParseGridAxis(const std::string& text);

/// What a sweep computes. The samples are grid points × samples_per_point;
/// sample index i is replicate i % samples_per_point of grid point
/// i / samples_per_point; grid points are numbered with the last axis varying
/// fastest (nested loops in the order the axes are given).
struct SweepSpec {
  std::string scenario;                ///< built-in name or YAML path (as for LoadScenario)
  std::vector<std::string> overrides;  ///< "key=value" applied to every sample ("seed" is not allowed)
  std::vector<GridAxis> grid;          ///< empty: one grid point
  std::size_t samples_per_point = 1;   ///< >= 1
  std::uint64_t master_seed = 1;
};

/// Most samples one sweep may have (grid points × samples_per_point): the
/// sample list and the results table are held in memory.
inline constexpr std::size_t kMaxSweepSamples = 10'000'000;

/// Throws dwell::InvalidParameter naming the field when the spec is malformed
/// (no scenario, samples_per_point 0, empty or duplicate grid axes, a value
/// given twice in one axis, "seed" in overrides or grid, more than
/// kMaxSweepSamples samples). Does not load the scenario.
void ValidateSpec(const SweepSpec& spec);

/// Number of grid points (1 without a grid) and of samples (points × samples_per_point).
std::size_t GridPointCount(const SweepSpec& spec);
std::size_t SampleCount(const SweepSpec& spec);

/// Grid point of sample `index` (index / samples_per_point).
std::size_t GridPointOf(const SweepSpec& spec, std::size_t index);

/// The axis values of grid point `point`, one per axis.
std::vector<std::string> GridValues(const SweepSpec& spec, std::size_t point);

/// Seed of sample `index`: SplitMix64(SplitMix64(master_seed) ^ SplitMix64(index))
/// (sim/random.hpp); the scenario then derives its streams from it (StreamSeed).
std::uint64_t SampleSeed(std::uint64_t master_seed, std::size_t index);

/// The overrides that define sample `index`: spec.overrides, then the grid
/// point's "key=value" each, then "seed=SampleSeed(master_seed, index)".
std::vector<std::string> SampleOverrides(const SweepSpec& spec, std::size_t index);

/// One result row: the sample's identity and its metrics (sim::Metrics).
struct SampleRow {
  std::size_t index = 0;
  std::uint64_t seed = 0;
  std::size_t grid_point = 0;
  std::vector<std::string> grid_values;  ///< one per axis
  int cycles = 0;                        ///< completed excursions
  int violations = 0;                    ///< bound + threshold + late
  int bound_violations = 0;              ///< excursions whose bound was exceeded (2-33)
  int threshold_violations = 0;          ///< exits above the threshold (2-34)
  int late_reentries = 0;                ///< excursions that overran Δt_u
  double peak_over_bound = 0.0;          ///< peak bounded value outside F / its bound (V/V_M ch. 3, ‖e‖/e_M ch. 4)
  double peak_bounded_value = 0.0;
  double upper_bound = 0.0;              ///< V_M (ch. 3) or e_M (ch. 4)
  double mean_max_dwell_s = 0.0;         ///< average planned Δt_u
  double mean_min_dwell_s = 0.0;         ///< average planned Δt_a
  double rms_e = 0.0;                    ///< RMS of ‖e‖ = ‖x − x_d‖ over the run
  double peak_e = 0.0;
};

/// Runs sample `index` (< SampleCount(spec)): loads the scenario with
/// SampleOverrides(spec, index) and simulates it. Pure: the same arguments
/// give the same row on any thread, process or machine with the same build.
/// Throws dwell::InvalidParameter for a bad scenario or override.
SampleRow RunSample(const SweepSpec& spec, std::size_t index);

/// CSV header (no newline): index,seed,grid_point,<grid keys...>,cycles,violations,
/// bound_violations,threshold_violations,late_reentries,peak_over_bound,
/// peak_bounded_value,upper_bound,mean_max_dwell_s,mean_min_dwell_s,rms_e,peak_e
std::string FormatHeader(const std::vector<std::string>& grid_keys);
std::string FormatHeader(const SweepSpec& spec);

/// One CSV line (no newline); numbers as {:.12g}, grid values quoted when
/// they hold a comma or a quote. The single source of a row's text.
std::string FormatRow(const SampleRow& row);

/// Inverse of FormatRow for a row with `grid_axes` grid columns. Throws
/// std::invalid_argument unless FormatRow(ParseRow(line)) == line.
SampleRow ParseRow(const std::string& line, std::size_t grid_axes);

/// "k/N" with 1 <= k <= N: 0-based index k-1 and count N. A shard runs the
/// sample indices i with i % N == k - 1.
struct Shard {
  std::size_t index = 0;  ///< 0-based
  std::size_t count = 1;
  std::string ToString() const;  ///< "k/N"
};
/// Throws dwell::InvalidParameter ("--shard ...") unless text is "k/N", 1 <= k <= N.
Shard ParseShard(const std::string& text);

/// Sample indices of `shard`, ascending.
std::vector<std::size_t> ShardIndices(const SweepSpec& spec, const Shard& shard);

struct SweepProgress {
  std::size_t done = 0;     ///< samples of the shard finished (resumed ones included)
  std::size_t total = 0;    ///< samples of the shard
  std::size_t resumed = 0;  ///< found done in the journal at the start
};

struct SweepOptions {
  std::size_t jobs = 1;  ///< worker threads (>= 1)
  Shard shard;
  /// Called after each finished sample (and once at the start), serialised;
  /// keep it cheap (the progress bar throttles its own redraws).
  std::function<void(const SweepProgress&)> on_progress;
};

/// Per grid point statistics over the rows of that point.
struct PointSummary {
  std::size_t grid_point = 0;
  std::vector<std::string> grid_values;
  std::size_t samples = 0;
  std::size_t samples_with_violations = 0;
  long long violations = 0, bound_violations = 0, threshold_violations = 0, late_reentries = 0;
  long long cycles = 0;
  double max_peak_over_bound = 0.0;   ///< worst sample: actual peak / theoretical bound
  double mean_peak_over_bound = 0.0;  ///< conservatism: mean of actual peak / theoretical bound
  double mean_max_dwell_s = 0.0, mean_min_dwell_s = 0.0;
  double mean_rms_e = 0.0, max_peak_e = 0.0;
};

/// Summaries of `rows` (sorted by index) grouped by grid point, ascending.
/// Computed from the rows as FormatRow writes them (12 significant digits),
/// so it is a function of the results table: rows fresh from RunSample and
/// the same rows parsed back from results.csv give the same summary.
std::vector<PointSummary> Summarize(const SweepSpec& spec, const std::vector<SampleRow>& rows);

struct SweepReport {
  std::size_t total = 0;     ///< samples in the shard
  std::size_t resumed = 0;   ///< already done at the start
  std::size_t computed = 0;  ///< run by this call
  double wall_s = 0.0;       ///< this call
  std::vector<PointSummary> summary;
};

/// Runs (or resumes) the sweep of `options.shard` into `directory` (created
/// if missing) and writes the final files. Throws dwell::InvalidParameter for
/// a bad spec, scenario or override (every grid point is loaded once before
/// any sample runs), when `directory` is empty or is (or lies under) a file
/// that is not a directory, and when `directory` holds a sweep with another
/// spec or shard (the message names the difference); all before anything is
/// written. std::runtime_error for I/O errors.
SweepReport RunSweep(const SweepSpec& spec, const std::filesystem::path& directory, const SweepOptions& options);

/// Merges the directories of all N shards of one sweep (each finished) into
/// `output`: results.csv (byte-identical to the unsharded sweep's), timings,
/// summary and a sweep.json of shard 1/1, plus a journal, so resuming
/// `output` with the unsharded arguments finds every sample done. Throws
/// dwell::InvalidParameter when the inputs are not the complete, finished,
/// distinct shards of one spec, when `output` is one of them (same canonical
/// path), is not a usable directory path (as for RunSweep) or holds a
/// different sweep (output/sweep.json must describe the same spec, shard 1/1).
SweepReport MergeSweeps(const std::vector<std::filesystem::path>& shards, const std::filesystem::path& output);

}  // namespace dwell::scenario
