// The sweep directory: lock, journals and resume, checks of a stored sweep,
// final files. Every file but the appended journals is written with
// sim::WriteFileAtomically.
#include "sweep_journal.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <fmt/format.h>

#include <set>
#include <stdexcept>
#include <system_error>

#include "dwell/error.hpp"
#include "dwell/scenario/output_directory.hpp"
#include "dwell/sim/run_output.hpp"
#include "sweep_spec_json.hpp"
#include "sweep_summary.hpp"
#include "sweep_text.hpp"

namespace dwell::scenario::sweep_detail {
namespace {

namespace fs = std::filesystem;

std::string GridText(const std::vector<GridAxis>& grid) {
  if (grid.empty()) return "no --grid";
  std::string text;
  for (const auto& axis : grid) {
    text += (text.empty() ? "--grid " : " --grid ") + axis.key + "=";
    for (std::size_t i = 0; i < axis.values.size(); ++i) text.append(i ? "," : "").append(axis.values[i]);
  }
  return text;
}

std::string OverridesText(const std::vector<std::string>& overrides) {
  if (overrides.empty()) return "no --set";
  std::string text;
  for (const auto& o : overrides) text += (text.empty() ? "--set " : " --set ") + o;
  return text;
}

}  // namespace

std::string TimingLine(std::size_t index, const Timing& t) { return fmt::format("{},{:.6f},{}", index, t.wall_s, t.worker); }

std::map<std::size_t, Timing> ParseTimings(const std::vector<std::string>& lines) {
  std::map<std::size_t, Timing> timings;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const auto fields = SplitCsv(lines[k]);
    if (fields.size() != 3) continue;
    try {
      const auto index = ParseInteger<std::size_t>(fields[0]);
      timings[index] = Timing{ParseDouble(fields[1]), ParseInteger<std::size_t>(fields[2])};
    } catch (const std::invalid_argument&) {
      continue;  // a damaged timing costs only that timing
    }
  }
  return timings;
}

std::string ResultsText(const std::string& header, const Journal& journal) {
  std::string text = header + "\n";
  for (const auto& [index, line] : journal.lines) text += line + "\n";
  return text;
}

std::string TimingsText(const Journal& journal) {
  std::string text = std::string(kTimingHeader) + "\n";
  for (const auto& [index, t] : journal.timings) text += TimingLine(index, t) + "\n";
  return text;
}

void CheckOutputPath(const fs::path& directory) {
  CheckOutputLocation(directory, "sweep directory");
  CheckNotARunDirectory(directory, "sweep");
}

void CheckSweepFormat(const fs::path& file, const nlohmann::json& stored, const std::string& key) {
  const std::string format = stored.is_object() ? stored.value("format", "") : "";
  if (format == kSweepFormatSymmetricSeeds) {
    throw InvalidParameter(key, fmt::format("{}: written by an earlier dwell whose sample seeds were symmetric "
                                            "(SplitMix64(SplitMix64(m) ^ SplitMix64(i))); its samples have other seeds "
                                            "than this dwell gives them and cannot be resumed or merged: use another -o "
                                            "directory",
                                            file.string()));
  }
  if (format == kSweepFormatPhysicalExits) {
    throw InvalidParameter(key, fmt::format("{}: written by an earlier dwell whose rows have no column excursions and "
                                            "read the threshold at the exit of the longest spell outside F, not at the "
                                            "supervisor's t_u; its rows cannot be resumed or merged: use another -o "
                                            "directory",
                                            file.string()));
  }
  if (format != kSweepFormat) throw InvalidParameter(key, fmt::format("{}: not a {} file", file.string(), kSweepFormat));
}

void CheckSameSweep(const fs::path& file, const nlohmann::json& stored, const nlohmann::json& wanted) {
  const auto fail = [&](const std::string& what, const std::string& was, const std::string& is) {
    throw InvalidParameter(what, fmt::format("{}: the sweep in this directory was started with {}, this invocation has {}; "
                                             "resume with the same arguments or use another -o directory",
                                             file.string(), was, is));
  };
  CheckSweepFormat(file, stored, "-o");
  const SweepSpec a = SpecFromJson(stored), b = SpecFromJson(wanted);
  if (a.scenario != b.scenario) fail("scenario", "scenario '" + a.scenario + "'", "scenario '" + b.scenario + "'");
  if (a.overrides != b.overrides) fail("--set", OverridesText(a.overrides), OverridesText(b.overrides));
  if (a.grid != b.grid) {
    // Compared as axes and values; the text form only names the difference
    // (and cannot, when a value holds a comma: then the JSON form does).
    std::string was = GridText(a.grid), is = GridText(b.grid);
    if (was == is) {
      was = "grid " + GridJson(a.grid).dump();
      is = "grid " + GridJson(b.grid).dump();
    }
    fail("--grid", was, is);
  }
  if (a.samples_per_point != b.samples_per_point) {
    fail("--samples", fmt::format("--samples {}", a.samples_per_point), fmt::format("--samples {}", b.samples_per_point));
  }
  if (a.master_seed != b.master_seed) fail("--seed", fmt::format("--seed {}", a.master_seed), fmt::format("--seed {}", b.master_seed));
  if (stored.at("shard") != wanted.at("shard")) {
    fail("--shard", "--shard " + stored.at("shard").get<std::string>(), "--shard " + wanted.at("shard").get<std::string>());
  }
  if (stored.at("scenario_fingerprint") != wanted.at("scenario_fingerprint")) {
    fail("scenario", "another text of scenario '" + a.scenario + "' (the file or the built-in changed since)",
         "the current text");
  }
}

void CheckStoredSweep(const fs::path& spec_file, const nlohmann::json& wanted) {
  try {
    CheckSameSweep(spec_file, nlohmann::json::parse(ReadText(spec_file)), wanted);
  } catch (const nlohmann::json::exception& e) {
    throw InvalidParameter("-o", fmt::format("{}: not a readable sweep description ({})", spec_file.string(), e.what()));
  }
}

DirectoryLock::DirectoryLock(const fs::path& directory) {
  const fs::path path = directory / "sweep.lock";
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(fmt::format("cannot create {}", path.string()));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    throw std::runtime_error(fmt::format("{}: another dwell sweep is running in this directory", directory.string()));
  }
}

DirectoryLock::~DirectoryLock() {
  ::flock(fd_, LOCK_UN);
  ::close(fd_);
}

bool IsHeaderWithoutLimitedTicks(const std::string& header, const SweepSpec& spec) {
  std::string old = FormatHeader(spec);
  const std::string column = ",limited_ticks";
  const auto at = old.rfind(column);
  if (at == std::string::npos) return false;
  old.erase(at, column.size());
  return header == old;
}

Journal ReadJournals(const fs::path& directory, const SweepSpec& spec, const std::vector<std::size_t>& indices) {
  Journal journal;
  const std::string header = FormatHeader(spec);
  const std::set<std::size_t> wanted(indices.begin(), indices.end());
  const fs::path results = directory / kJournal;
  if (fs::exists(results)) {
    bool truncated = false;
    const auto lines = CompleteLines(ReadText(results), truncated);
    if (!lines.empty() && IsHeaderWithoutLimitedTicks(lines.front(), spec)) {
      throw InvalidParameter("-o", fmt::format("{}: written by an earlier dwell, without the column limited_ticks "
                                               "(ticks the base limited the command); its rows cannot be resumed: "
                                               "use another -o directory",
                                               results.string()));
    }
    if (!lines.empty() && lines.front() != header) {
      throw InvalidParameter("-o", fmt::format("{}: header does not match this sweep's columns ({}); "
                                               "use another -o directory",
                                               results.string(), header));
    }
    for (std::size_t k = 1; k < lines.size(); ++k) {
      SampleRow row;
      try {
        row = ParseRow(lines[k], spec.grid.size());
      } catch (const std::invalid_argument& e) {
        throw InvalidParameter("-o", fmt::format("{}:{}: not a result row ({}); delete the line to recompute it",
                                                 results.string(), k + 1, e.what()));
      }
      const bool consistent = wanted.count(row.index) != 0 && row.seed == SampleSeed(spec.master_seed, row.index) &&
                              row.grid_point == GridPointOf(spec, row.index) &&
                              row.grid_values == GridValues(spec, row.grid_point);
      if (!consistent) {
        throw InvalidParameter("-o", fmt::format("{}:{}: row of sample {} does not belong to this sweep or shard; "
                                                 "delete the line to recompute it",
                                                 results.string(), k + 1, row.index));
      }
      journal.lines[row.index] = lines[k];
    }
    if (truncated || lines.empty()) sim::WriteFileAtomically(results, ResultsText(header, journal));
  }
  const fs::path timings = directory / kTimingJournal;
  if (fs::exists(timings)) {
    bool truncated = false;
    for (const auto& [index, t] : ParseTimings(CompleteLines(ReadText(timings), truncated))) {
      if (journal.lines.count(index) != 0) journal.timings[index] = t;
    }
    sim::WriteFileAtomically(timings, TimingsText(journal));
  }
  return journal;
}

Appender::Appender(const fs::path& path, const std::string& header) : path_(path) {
  const bool fresh = !fs::exists(path) || fs::file_size(path) == 0;
  out_.open(path, std::ios::binary | std::ios::app);
  if (!out_) throw std::runtime_error(fmt::format("cannot open {} for appending", path.string()));
  if (fresh) Append(header);
}

void Appender::Append(const std::string& line) {
  out_ << line << '\n';
  out_.flush();
  if (!out_) throw std::runtime_error(fmt::format("cannot write {}", path_.string()));
}

std::vector<PointSummary> WriteFinalFiles(const fs::path& directory, const SweepSpec& spec, const Shard& shard,
                                          const Journal& journal) {
  std::vector<SampleRow> rows;
  rows.reserve(journal.lines.size());
  for (const auto& [index, line] : journal.lines) rows.push_back(ParseRow(line, spec.grid.size()));
  const auto summary = Summarize(spec, rows);
  sim::WriteFileAtomically(directory / "results.csv", ResultsText(FormatHeader(spec), journal));
  sim::WriteFileAtomically(directory / "timings.csv", TimingsText(journal));
  sim::WriteFileAtomically(directory / "summary.csv", SummaryCsv(spec, summary));
  sim::WriteFileAtomically(directory / "summary.json", SummaryJson(spec, shard, rows.size(), summary).dump(2) + "\n");
  return summary;
}

}  // namespace dwell::scenario::sweep_detail
