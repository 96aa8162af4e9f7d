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
/// The spec and its sample list are declared in sweep_spec.hpp, the results
/// table and its summaries in sweep_table.hpp; this header includes both.
///
/// Use RunScenario for one run with its time series; a sweep keeps only the
/// metrics of each sample.

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <vector>

#include "dwell/scenario/sweep_spec.hpp"
#include "dwell/scenario/sweep_table.hpp"

namespace dwell::scenario {

/// Runs sample `index` (< SampleCount(spec)): loads the scenario with
/// SampleOverrides(spec, index) and simulates it. Pure: the same arguments
/// give the same row on any thread, process or machine with the same build.
/// Throws dwell::InvalidParameter for a bad scenario or override, and
/// sim::Cancelled when `cancel` is given and becomes true while it runs
/// (sim::SimulationConfig::cancel).
SampleRow RunSample(const SweepSpec& spec, std::size_t index, const std::atomic<bool>* cancel = nullptr);

/// ValidateSpec, then loads every grid point's scenario once and checks the
/// size of its runs (sim::CheckRunSize, without a time series), as RunSweep
/// does before anything is written. Throws dwell::InvalidParameter.
void CheckSweep(const SweepSpec& spec);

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
  /// When set and it becomes true, no further sample starts, the running ones
  /// stop at their next poll (sim::SimulationConfig::cancel) and RunSweep
  /// throws sim::Cancelled without writing the final files: the journal keeps
  /// the samples that finished, so the next call resumes from them.
  const std::atomic<bool>* cancel = nullptr;
};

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
