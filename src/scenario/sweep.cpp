// The sweep runner: one sample (RunSample), a shard on local threads with
// its journal (RunSweep), and the merge of finished shards (MergeSweeps).
// The spec is in sweep_spec.cpp, the table in sweep_table.cpp, the
// directory's files in sweep_journal.cpp.
#include "dwell/scenario/sweep.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <stdexcept>
#include <system_error>
#include <thread>

#include "dwell/error.hpp"
#include "dwell/scenario/output_directory.hpp"
#include "dwell/scenario/scenario.hpp"
#include "dwell/sim/run_output.hpp"
#include "sweep_journal.hpp"
#include "sweep_spec_json.hpp"
#include "sweep_text.hpp"

namespace dwell::scenario {
namespace {

namespace fs = std::filesystem;
using namespace sweep_detail;

/// A sample keeps no time series: the metrics use every tick whatever the
/// decimation, so only the first row is recorded.
void DropTimeSeries(Scenario& s) { s.simulation.record_every = std::numeric_limits<int>::max(); }

/// Loads every grid point once and checks the size of its runs (bad keys,
/// values and runs too large for memory fail before any sample runs or
/// anything is written) and returns the fingerprint of the scenario with the
/// spec's overrides.
std::string CheckScenario(const SweepSpec& spec) {
  const Scenario base = LoadScenario(spec.scenario, spec.overrides);
  for (std::size_t p = 0; p < GridPointCount(spec); ++p) {
    Scenario s = LoadScenario(spec.scenario, SampleOverrides(spec, p * spec.samples_per_point));
    DropTimeSeries(s);
    if (auto error = sim::CheckRunSize(s.simulation, s.dim); !error.empty()) {
      throw InvalidParameter("duration_s", fmt::format("{}: {}", s.source, error));
    }
  }
  return Fingerprint(base.yaml);
}

}  // namespace

void CheckSweep(const SweepSpec& spec) {
  ValidateSpec(spec);
  (void)CheckScenario(spec);
}

SampleRow RunSample(const SweepSpec& spec, std::size_t index, const std::atomic<bool>* cancel) {
  if (index >= SampleCount(spec)) {
    throw InvalidParameter("index", fmt::format("sample {} out of range: the sweep has {} samples", index, SampleCount(spec)));
  }
  Scenario s = LoadScenario(spec.scenario, SampleOverrides(spec, index));
  DropTimeSeries(s);
  s.simulation.cancel = cancel;
  const sim::SimulationResult result = RunScenario(s);
  const sim::Metrics& m = result.metrics;
  SampleRow row;
  row.index = index;
  row.seed = s.simulation.seed;
  row.grid_point = GridPointOf(spec, index);
  row.grid_values = GridValues(spec, row.grid_point);
  row.excursions = m.excursions;
  row.cycles = m.cycles;
  row.violations = m.violations();
  row.bound_violations = m.bound_violation_cycles;
  row.threshold_violations = m.threshold_violations;
  row.late_reentries = m.late_reentries;
  row.peak_over_bound = m.peak_over_bound;
  row.peak_bounded_value = m.peak_bounded_value;
  row.upper_bound = m.upper_bound;
  row.mean_max_dwell_s = m.mean_max_dwell_s;
  row.mean_min_dwell_s = m.mean_min_dwell_s;
  row.rms_e = m.rms_e;
  row.peak_e = m.peak_e;
  // The base's limited commands (chapter 2); none for a plant without limits.
  row.limited_ticks = result.saturation ? static_cast<int>(result.saturation->ticks) : 0;
  row.diverged = result.divergence.diverged ? 1 : 0;  // a finished sample, counted apart (Summarize)
  return row;
}

SweepReport RunSweep(const SweepSpec& spec, const fs::path& directory, const SweepOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  ValidateSpec(spec);
  if (options.jobs < 1) throw InvalidParameter("--jobs", "--jobs = 0; expected >= 1");
  if (options.shard.count < 1 || options.shard.index >= options.shard.count) {
    throw InvalidParameter("--shard", fmt::format("--shard {}: expected k/N with 1 <= k <= N", options.shard.ToString()));
  }
  CheckOutputPath(directory);
  const std::string fingerprint = CheckScenario(spec);
  const nlohmann::json spec_json = SpecJson(spec, options.shard, fingerprint);

  PrepareOutputDirectory(directory, "sweep directory");  // created and writable, before any sample
  const DirectoryLock lock(directory);
  const fs::path spec_file = directory / kSpecFile;
  if (fs::exists(spec_file)) {
    CheckStoredSweep(spec_file, spec_json);
  } else {
    sim::WriteFileAtomically(spec_file, spec_json.dump(2) + "\n");
  }

  const std::vector<std::size_t> indices = ShardIndices(spec, options.shard);
  Journal journal = ReadJournals(directory, spec, indices);
  std::vector<std::size_t> todo;
  for (std::size_t i : indices) {
    if (journal.lines.count(i) == 0) todo.push_back(i);
  }
  SweepReport report;
  report.total = indices.size();
  report.resumed = indices.size() - todo.size();

  SweepProgress progress{report.resumed, report.total, report.resumed};
  if (options.on_progress) options.on_progress(progress);
  if (!todo.empty()) {
    Appender results(directory / kJournal, FormatHeader(spec));
    Appender timings(directory / kTimingJournal, kTimingHeader);
    std::mutex mutex;  // guards the appenders, the journal, progress and the first error
    std::atomic<std::size_t> next{0};
    std::atomic<bool> stop{false};
    std::exception_ptr error;
    const auto cancelled = [&] { return options.cancel != nullptr && options.cancel->load(); };
    const auto work = [&](std::size_t worker) {
      while (!stop.load() && !cancelled()) {
        const std::size_t k = next.fetch_add(1);
        if (k >= todo.size()) return;
        try {
          const auto t0 = std::chrono::steady_clock::now();
          const SampleRow row = RunSample(spec, todo[k], options.cancel);
          const Timing timing{std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), worker};
          std::string line = FormatRow(row);
          const std::lock_guard<std::mutex> guard(mutex);
          results.Append(line);
          timings.Append(TimingLine(row.index, timing));
          journal.lines[row.index] = std::move(line);
          journal.timings[row.index] = timing;
          ++progress.done;
          ++report.computed;
          if (options.on_progress) options.on_progress(progress);
        } catch (...) {
          const std::lock_guard<std::mutex> guard(mutex);
          if (!error) error = std::current_exception();
          stop.store(true);
          return;
        }
      }
    };
    const std::size_t workers = std::min(options.jobs, todo.size());
    std::vector<std::thread> pool;
    pool.reserve(workers);
    for (std::size_t w = 0; w < workers; ++w) pool.emplace_back(work, w);
    for (auto& t : pool) t.join();
    if (error) {
      try {
        std::rethrow_exception(error);
      } catch (const sim::Cancelled&) {  // a sample stopped by options.cancel: reported for the sweep below
      }
    }
    // Cancelled: the unfinished samples stay to do (the journal keeps the rest), nothing final is written.
    if (cancelled() && progress.done < report.total) {
      throw sim::Cancelled(fmt::format("sweep: cancelled with {} of {} samples done (kept in {}; the same call "
                                       "resumes from them)",
                                       progress.done, report.total, (directory / kJournal).string()));
    }
  }
  report.summary = WriteFinalFiles(directory, spec, options.shard, journal);
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

SweepReport MergeSweeps(const std::vector<fs::path>& shards, const fs::path& output) {
  const auto start = std::chrono::steady_clock::now();
  if (shards.empty()) throw InvalidParameter("--merge", "--merge: no shard directories given");
  CheckOutputPath(output);
  for (const auto& dir : shards) {
    // The same directory however it is spelled (fs::equivalent: same file, so
    // same canonical path, symlinks and "a/../a" included).
    std::error_code ec;
    if (fs::equivalent(dir, output, ec)) {
      throw InvalidParameter("-o", fmt::format("-o {}: is also given to --merge ({}); expected a directory other than "
                                               "the shards",
                                               output.string(), dir.string()));
    }
  }
  std::optional<SweepSpec> spec;
  nlohmann::json first;
  std::size_t count = 0;
  std::set<std::size_t> seen;
  Journal merged;
  for (const auto& dir : shards) {
    const fs::path spec_file = dir / kSpecFile;
    if (!fs::exists(spec_file)) throw InvalidParameter("--merge", fmt::format("--merge {}: no {} (not a sweep directory)", dir.string(), kSpecFile));
    nlohmann::json stored;
    try {
      stored = nlohmann::json::parse(ReadText(spec_file));
    } catch (const nlohmann::json::exception& e) {
      throw InvalidParameter("--merge", fmt::format("{}: not a readable sweep description ({})", spec_file.string(), e.what()));
    }
    CheckSweepFormat(spec_file, stored, "--merge");
    Shard shard;
    try {
      try {
        shard = ParseShard(stored.at("shard").get<std::string>());
        if (!spec) ValidateSpec(SpecFromJson(stored));
      } catch (const InvalidParameter& e) {
        throw InvalidParameter("--merge", fmt::format("{}: {}", spec_file.string(), e.what()));
      }
      if (!spec) {
        spec = SpecFromJson(stored);
        first = stored;
        count = shard.count;
      } else {
        nlohmann::json same = stored;
        same["shard"] = first.at("shard");
        CheckSameSweep(spec_file, same, first);
      }
    } catch (const nlohmann::json::exception& e) {
      throw InvalidParameter("--merge", fmt::format("{}: not a readable sweep description ({})", spec_file.string(), e.what()));
    }
    if (shard.count != count) {
      throw InvalidParameter("--merge", fmt::format("--merge {}: shard {} is not one of {} shards like {}", dir.string(),
                                                    shard.ToString(), count, shards.front().string()));
    }
    if (!seen.insert(shard.index).second) {
      throw InvalidParameter("--merge", fmt::format("--merge {}: shard {} given twice", dir.string(), shard.ToString()));
    }
    const fs::path results = dir / "results.csv";
    if (!fs::exists(results)) {
      throw InvalidParameter("--merge", fmt::format("--merge {}: no results.csv (the shard has not finished; rerun it)", dir.string()));
    }
    bool truncated = false;
    const auto lines = CompleteLines(ReadText(results), truncated);
    const auto indices = ShardIndices(*spec, shard);
    if (!lines.empty() && IsHeaderWithoutLimitedTicks(lines.front(), *spec)) {
      throw InvalidParameter("--merge", fmt::format("--merge {}: results.csv was written by an earlier dwell, without "
                                                    "the column limited_ticks; rerun the shard into another directory",
                                                    dir.string()));
    }
    if (truncated || lines.empty() || lines.front() != FormatHeader(*spec) || lines.size() != indices.size() + 1) {
      throw InvalidParameter("--merge", fmt::format("--merge {}: results.csv does not hold the {} rows of shard {}",
                                                    dir.string(), indices.size(), shard.ToString()));
    }
    for (std::size_t k = 1; k < lines.size(); ++k) {
      SampleRow row;
      try {
        row = ParseRow(lines[k], spec->grid.size());
      } catch (const std::invalid_argument& e) {
        throw InvalidParameter("--merge", fmt::format("{}:{}: not a result row ({})", results.string(), k + 1, e.what()));
      }
      if (row.index != indices[k - 1]) {
        throw InvalidParameter("--merge", fmt::format("{}:{}: expected sample {}", results.string(), k + 1, indices[k - 1]));
      }
      merged.lines[row.index] = lines[k];
    }
    if (fs::exists(dir / "timings.csv")) {
      bool cut = false;
      for (const auto& [index, t] : ParseTimings(CompleteLines(ReadText(dir / "timings.csv"), cut))) merged.timings[index] = t;
    }
  }
  if (seen.size() != count) {
    std::string missing;
    for (std::size_t k = 0; k < count; ++k) {
      if (seen.count(k) == 0) missing += (missing.empty() ? "" : ", ") + Shard{k, count}.ToString();
    }
    throw InvalidParameter("--merge", fmt::format("--merge: missing shard(s) {}", missing));
  }
  const Shard whole{0, 1};
  nlohmann::json spec_json = first;
  spec_json["shard"] = whole.ToString();
  PrepareOutputDirectory(output, "sweep directory");
  const DirectoryLock lock(output);
  if (fs::exists(output / kSpecFile)) CheckStoredSweep(output / kSpecFile, spec_json);
  sim::WriteFileAtomically(output / kSpecFile, spec_json.dump(2) + "\n");
  sim::WriteFileAtomically(output / kJournal, ResultsText(FormatHeader(*spec), merged));
  sim::WriteFileAtomically(output / kTimingJournal, TimingsText(merged));
  SweepReport report;
  report.total = report.resumed = merged.lines.size();
  report.summary = WriteFinalFiles(output, *spec, whole, merged);
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace dwell::scenario
