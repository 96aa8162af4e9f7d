#include "dwell/scenario/sweep.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <exception>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <thread>

#include "dwell/error.hpp"
#include "dwell/scenario/scenario.hpp"
#include "dwell/sim/random.hpp"
#include "dwell/sim/run_output.hpp"

namespace dwell::scenario {
namespace {

namespace fs = std::filesystem;

constexpr const char* kSpecFile = "sweep.json";
constexpr const char* kJournal = "results.partial.csv";
constexpr const char* kTimingJournal = "timings.partial.csv";
constexpr const char* kTimingHeader = "index,wall_s,worker";
constexpr const char* kFormat = "dwell-sweep-1";

/// The fixed columns after index, seed, grid_point and the grid values.
constexpr std::size_t kLeadingColumns = 3;
constexpr std::size_t kMetricColumns = 12;

std::string Trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t");
  if (begin == std::string::npos) return {};
  const auto end = s.find_last_not_of(" \t");
  return s.substr(begin, end - begin + 1);
}

/// Splits at commas outside brackets, braces and quotes.
std::vector<std::string> SplitTopLevel(const std::string& text) {
  std::vector<std::string> parts;
  std::string current;
  int depth = 0;
  char quote = 0;
  for (char c : text) {
    if (quote != 0) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}') {
      --depth;
    } else if (c == ',' && depth == 0) {
      parts.push_back(current);
      current.clear();
      continue;
    }
    current += c;
  }
  parts.push_back(current);
  return parts;
}

std::string CsvField(const std::string& value) {
  if (value.find_first_of(",\"\n\r") == std::string::npos && Trim(value) == value) return value;
  std::string quoted = "\"";
  for (char c : value) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

/// Splits one CSV line (RFC 4180 quoting). Throws std::invalid_argument on an unterminated quote.
std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::string current;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          current += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        current += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(current);
      current.clear();
    } else {
      current += c;
    }
  }
  if (quoted) throw std::invalid_argument("unterminated quote");
  fields.push_back(current);
  return fields;
}

template <class T>
T ParseInteger(const std::string& text) {
  T value{};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) throw std::invalid_argument("not an integer: '" + text + "'");
  return value;
}

double ParseDouble(const std::string& text) {
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) throw std::invalid_argument("not a number: '" + text + "'");
  return value;
}

std::string Number(double value) { return fmt::format("{:.12g}", value); }

/// FNV-1a, 64 bit: a fingerprint of the scenario text, to notice a file edited between runs.
std::string Fingerprint(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return fmt::format("{:016x}", h);
}

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot read {}", path.string()));
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Complete lines of `text` (each ended by '\n', without it); a last line
/// without its newline (a write cut short) is dropped and reported in `truncated`.
std::vector<std::string> CompleteLines(const std::string& text, bool& truncated) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const auto end = text.find('\n', start);
    if (end == std::string::npos) break;
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  truncated = start < text.size();
  return lines;
}

nlohmann::json SpecJson(const SweepSpec& spec, const Shard& shard, const std::string& fingerprint) {
  nlohmann::json grid = nlohmann::json::array();
  for (const auto& axis : spec.grid) grid.push_back({{"key", axis.key}, {"values", axis.values}});
  return {{"format", kFormat},
          {"scenario", spec.scenario},
          {"overrides", spec.overrides},
          {"grid", grid},
          {"samples_per_point", spec.samples_per_point},
          {"master_seed", spec.master_seed},
          {"shard", shard.ToString()},
          {"scenario_fingerprint", fingerprint}};
}

SweepSpec SpecFromJson(const nlohmann::json& j) {
  SweepSpec spec;
  spec.scenario = j.at("scenario").get<std::string>();
  spec.overrides = j.at("overrides").get<std::vector<std::string>>();
  for (const auto& axis : j.at("grid")) {
    spec.grid.push_back({axis.at("key").get<std::string>(), axis.at("values").get<std::vector<std::string>>()});
  }
  spec.samples_per_point = j.at("samples_per_point").get<std::size_t>();
  spec.master_seed = j.at("master_seed").get<std::uint64_t>();
  return spec;
}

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

/// Throws InvalidParameter naming the first field in which `stored` (sweep.json) differs.
void CheckSameSweep(const fs::path& file, const nlohmann::json& stored, const nlohmann::json& wanted) {
  const auto fail = [&](const std::string& what, const std::string& was, const std::string& is) {
    throw InvalidParameter(what, fmt::format("{}: the sweep in this directory was started with {}, this invocation has {}; "
                                             "resume with the same arguments or use another -o directory",
                                             file.string(), was, is));
  };
  if (stored.value("format", "") != kFormat) {
    throw InvalidParameter("-o", fmt::format("{}: not a {} file", file.string(), kFormat));
  }
  const SweepSpec a = SpecFromJson(stored), b = SpecFromJson(wanted);
  if (a.scenario != b.scenario) fail("scenario", "scenario '" + a.scenario + "'", "scenario '" + b.scenario + "'");
  if (a.overrides != b.overrides) fail("--set", OverridesText(a.overrides), OverridesText(b.overrides));
  if (GridText(a.grid) != GridText(b.grid)) fail("--grid", GridText(a.grid), GridText(b.grid));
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

/// Reads DIR/sweep.json (`spec_file`, which exists) and throws InvalidParameter
/// unless it describes the sweep `wanted` (CheckSameSweep).
void CheckStoredSweep(const fs::path& spec_file, const nlohmann::json& wanted) {
  try {
    CheckSameSweep(spec_file, nlohmann::json::parse(ReadText(spec_file)), wanted);
  } catch (const nlohmann::json::exception& e) {
    throw InvalidParameter("-o", fmt::format("{}: not a readable sweep description ({})", spec_file.string(), e.what()));
  }
}

/// Throws InvalidParameter("-o") unless `directory` is a directory or a path
/// where one can be made: not empty, and neither it nor the nearest existing
/// path above it is a file.
void CheckOutputPath(const fs::path& directory) {
  if (directory.empty()) throw InvalidParameter("-o", "-o '': expected the path of a sweep directory");
  for (fs::path p = directory; !p.empty(); p = p.parent_path()) {
    std::error_code ec;
    const fs::file_status st = fs::status(p, ec);
    if (fs::exists(st)) {
      if (fs::is_directory(st)) return;
      if (p == directory) {
        throw InvalidParameter("-o", fmt::format("-o {}: is a file, not a directory; expected a sweep directory",
                                                 directory.string()));
      }
      throw InvalidParameter("-o", fmt::format("-o {}: {} is a file, not a directory; expected a sweep directory",
                                               directory.string(), p.string()));
    }
    if (p == p.parent_path()) return;
  }
}

/// Loads every grid point once (bad keys and values fail before any sample runs)
/// and returns the fingerprint of the scenario with the spec's overrides.
std::string CheckScenario(const SweepSpec& spec) {
  const Scenario base = LoadScenario(spec.scenario, spec.overrides);
  for (std::size_t p = 0; p < GridPointCount(spec); ++p) {
    (void)LoadScenario(spec.scenario, SampleOverrides(spec, p * spec.samples_per_point));
  }
  return Fingerprint(base.yaml);
}

/// An exclusive lock on DIR/sweep.lock for the lifetime of the object.
class DirectoryLock {
 public:
  explicit DirectoryLock(const fs::path& directory) {
    const fs::path path = directory / "sweep.lock";
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error(fmt::format("cannot create {}", path.string()));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw std::runtime_error(fmt::format("{}: another dwell sweep is running in this directory", directory.string()));
    }
  }
  ~DirectoryLock() {
    ::flock(fd_, LOCK_UN);
    ::close(fd_);
  }
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

struct Timing {
  double wall_s = 0.0;
  std::size_t worker = 0;
};

std::string TimingLine(std::size_t index, const Timing& t) { return fmt::format("{},{:.6f},{}", index, t.wall_s, t.worker); }

/// What a directory's journals hold: valid rows by index, their timings.
struct Journal {
  std::map<std::size_t, std::string> lines;  ///< index → FormatRow text
  std::map<std::size_t, Timing> timings;
};

/// Reads DIR/results.partial.csv and DIR/timings.partial.csv, keeps the rows
/// that belong to `indices` of `spec`, drops a truncated last line, and
/// rewrites both files to exactly what was kept (so appending continues on a
/// line boundary). Missing files start empty journals.
Journal ReadJournals(const fs::path& directory, const SweepSpec& spec, const std::vector<std::size_t>& indices) {
  Journal journal;
  const std::string header = FormatHeader(spec);
  const std::set<std::size_t> wanted(indices.begin(), indices.end());
  const fs::path results = directory / kJournal;
  if (fs::exists(results)) {
    bool truncated = false;
    const auto lines = CompleteLines(ReadText(results), truncated);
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
    if (truncated || lines.empty()) {
      std::string text = header + "\n";
      for (const auto& [index, line] : journal.lines) text += line + "\n";
      sim::WriteFileAtomically(results, text);
    }
  }
  const fs::path timings = directory / kTimingJournal;
  if (fs::exists(timings)) {
    bool truncated = false;
    const auto lines = CompleteLines(ReadText(timings), truncated);
    for (std::size_t k = 1; k < lines.size(); ++k) {
      const auto fields = SplitCsv(lines[k]);
      if (fields.size() != 3) continue;
      try {
        const auto index = ParseInteger<std::size_t>(fields[0]);
        if (journal.lines.count(index) == 0) continue;
        journal.timings[index] = Timing{ParseDouble(fields[1]), ParseInteger<std::size_t>(fields[2])};
      } catch (const std::invalid_argument&) {
        continue;  // a damaged timing costs only that timing
      }
    }
    std::string text = std::string(kTimingHeader) + "\n";
    for (const auto& [index, t] : journal.timings) text += TimingLine(index, t) + "\n";
    sim::WriteFileAtomically(timings, text);
  }
  return journal;
}

/// Appends whole lines to a journal file, flushing each.
class Appender {
 public:
  Appender(const fs::path& path, const std::string& header) : path_(path) {
    const bool fresh = !fs::exists(path) || fs::file_size(path) == 0;
    out_.open(path, std::ios::binary | std::ios::app);
    if (!out_) throw std::runtime_error(fmt::format("cannot open {} for appending", path.string()));
    if (fresh) Append(header);
  }
  void Append(const std::string& line) {
    out_ << line << '\n';
    out_.flush();
    if (!out_) throw std::runtime_error(fmt::format("cannot write {}", path_.string()));
  }

 private:
  fs::path path_;
  std::ofstream out_;
};

std::string SummaryCsv(const SweepSpec& spec, const std::vector<PointSummary>& points) {
  std::string text = "grid_point";
  for (const auto& axis : spec.grid) text.append(",").append(CsvField(axis.key));
  text += ",samples,samples_with_violations,violations,bound_violations,threshold_violations,late_reentries,cycles,"
          "max_peak_over_bound,mean_peak_over_bound,mean_max_dwell_s,mean_min_dwell_s,mean_rms_e,max_peak_e\n";
  for (const auto& p : points) {
    text += std::to_string(p.grid_point);
    for (const auto& v : p.grid_values) text.append(",").append(CsvField(v));
    text += fmt::format(",{},{},{},{},{},{},{},{},{},{},{},{},{}\n", p.samples, p.samples_with_violations, p.violations,
                        p.bound_violations, p.threshold_violations, p.late_reentries, p.cycles,
                        Number(p.max_peak_over_bound), Number(p.mean_peak_over_bound), Number(p.mean_max_dwell_s),
                        Number(p.mean_min_dwell_s), Number(p.mean_rms_e), Number(p.max_peak_e));
  }
  return text;
}

nlohmann::json SummaryJson(const SweepSpec& spec, const Shard& shard, std::size_t total,
                           const std::vector<PointSummary>& points) {
  nlohmann::json grid = nlohmann::json::array();
  for (const auto& axis : spec.grid) grid.push_back({{"key", axis.key}, {"values", axis.values}});
  nlohmann::json out = {{"scenario", spec.scenario},   {"overrides", spec.overrides},
                        {"grid", grid},                {"samples_per_point", spec.samples_per_point},
                        {"master_seed", spec.master_seed}, {"shard", shard.ToString()},
                        {"samples", total},            {"points", nlohmann::json::array()}};
  for (const auto& p : points) {
    nlohmann::json values = nlohmann::json::object();
    for (std::size_t a = 0; a < spec.grid.size(); ++a) values[spec.grid[a].key] = p.grid_values[a];
    out["points"].push_back({{"grid_point", p.grid_point},
                             {"grid", values},
                             {"samples", p.samples},
                             {"samples_with_violations", p.samples_with_violations},
                             {"violations", p.violations},
                             {"bound_violations", p.bound_violations},
                             {"threshold_violations", p.threshold_violations},
                             {"late_reentries", p.late_reentries},
                             {"cycles", p.cycles},
                             {"max_peak_over_bound", p.max_peak_over_bound},
                             {"conservatism", p.mean_peak_over_bound},
                             {"mean_peak_over_bound", p.mean_peak_over_bound},
                             {"mean_max_dwell_s", p.mean_max_dwell_s},
                             {"mean_min_dwell_s", p.mean_min_dwell_s},
                             {"mean_rms_e", p.mean_rms_e},
                             {"max_peak_e", p.max_peak_e}});
  }
  return out;
}

/// Writes results.csv, timings.csv, summary.json and summary.csv from a complete journal.
std::vector<PointSummary> WriteFinalFiles(const fs::path& directory, const SweepSpec& spec, const Shard& shard,
                                          const Journal& journal) {
  std::string results = FormatHeader(spec) + "\n";
  std::vector<SampleRow> rows;
  rows.reserve(journal.lines.size());
  for (const auto& [index, line] : journal.lines) {
    results += line + "\n";
    rows.push_back(ParseRow(line, spec.grid.size()));
  }
  std::string timings = std::string(kTimingHeader) + "\n";
  for (const auto& [index, t] : journal.timings) timings += TimingLine(index, t) + "\n";
  const auto summary = Summarize(spec, rows);
  sim::WriteFileAtomically(directory / "results.csv", results);
  sim::WriteFileAtomically(directory / "timings.csv", timings);
  sim::WriteFileAtomically(directory / "summary.csv", SummaryCsv(spec, summary));
  sim::WriteFileAtomically(directory / "summary.json", SummaryJson(spec, shard, rows.size(), summary).dump(2) + "\n");
  return summary;
}

}  // namespace

GridAxis ParseGridAxis(const std::string& text) {
  const auto eq = text.find('=');
  const std::string key = eq == std::string::npos ? std::string() : Trim(text.substr(0, eq));
  if (eq == std::string::npos || key.empty()) {
    throw InvalidParameter("--grid", fmt::format("--grid {}: expected key=v1,v2,..., e.g. --grid disturbance.scale=1,2,3", text));
  }
  GridAxis axis{key, {}};
  for (const auto& part : SplitTopLevel(text.substr(eq + 1))) {
    const std::string value = Trim(part);
    if (value.empty()) {
      throw InvalidParameter("--grid", fmt::format("--grid {}: empty value in the list (expected key=v1,v2,...)", text));
    }
    axis.values.push_back(value);
  }
  return axis;
}

void ValidateSpec(const SweepSpec& spec) {
  if (spec.scenario.empty()) throw InvalidParameter("scenario", "sweep: no scenario given");
  if (spec.samples_per_point < 1) throw InvalidParameter("--samples", "--samples = 0; expected >= 1");
  const auto is_seed = [](const std::string& key) { return Trim(key) == "seed"; };
  for (const auto& o : spec.overrides) {
    if (is_seed(o.substr(0, o.find('=')))) {
      throw InvalidParameter("--set", fmt::format("--set {}: a sweep derives each sample's seed from the master seed; use --seed", o));
    }
  }
  std::set<std::string> keys;
  std::size_t points = 1;
  for (const auto& axis : spec.grid) {
    if (axis.key.empty()) throw InvalidParameter("--grid", "--grid: empty key");
    if (is_seed(axis.key)) {
      throw InvalidParameter("--grid", "--grid seed=...: a sweep derives each sample's seed from the master seed; use --samples");
    }
    if (axis.values.empty()) throw InvalidParameter("--grid", fmt::format("--grid {}=: no values", axis.key));
    if (!keys.insert(axis.key).second) throw InvalidParameter("--grid", fmt::format("--grid {}: key given twice", axis.key));
    std::set<std::string> values;
    for (const auto& v : axis.values) {
      if (!values.insert(v).second) {
        throw InvalidParameter("--grid", fmt::format("--grid {}: value {} given twice", axis.key, v));
      }
    }
    if (points > kMaxSweepSamples / axis.values.size()) {
      throw InvalidParameter("--grid", fmt::format("--grid: more than {0} grid points; expected at most {0} samples in one sweep",
                                                   kMaxSweepSamples));
    }
    points *= axis.values.size();
  }
  if (spec.samples_per_point > kMaxSweepSamples / points) {
    throw InvalidParameter("--samples", fmt::format("--samples {} × {} grid point(s): expected at most {} samples in one sweep",
                                                    spec.samples_per_point, points, kMaxSweepSamples));
  }
}

std::size_t GridPointCount(const SweepSpec& spec) {
  std::size_t points = 1;
  for (const auto& axis : spec.grid) points *= axis.values.size();
  return points;
}

std::size_t SampleCount(const SweepSpec& spec) { return GridPointCount(spec) * spec.samples_per_point; }

std::size_t GridPointOf(const SweepSpec& spec, std::size_t index) { return index / spec.samples_per_point; }

std::vector<std::string> GridValues(const SweepSpec& spec, std::size_t point) {
  std::vector<std::string> values(spec.grid.size());
  for (std::size_t a = spec.grid.size(); a-- > 0;) {  // last axis fastest
    const auto& axis = spec.grid[a].values;
    values[a] = axis[point % axis.size()];
    point /= axis.size();
  }
  return values;
}

std::uint64_t SampleSeed(std::uint64_t master_seed, std::size_t index) {
  return sim::SplitMix64(sim::SplitMix64(master_seed) ^ sim::SplitMix64(static_cast<std::uint64_t>(index)));
}

std::vector<std::string> SampleOverrides(const SweepSpec& spec, std::size_t index) {
  std::vector<std::string> overrides = spec.overrides;
  const auto values = GridValues(spec, GridPointOf(spec, index));
  for (std::size_t a = 0; a < spec.grid.size(); ++a) overrides.push_back(spec.grid[a].key + "=" + values[a]);
  overrides.push_back(fmt::format("seed={}", SampleSeed(spec.master_seed, index)));
  return overrides;
}

SampleRow RunSample(const SweepSpec& spec, std::size_t index) {
  if (index >= SampleCount(spec)) {
    throw InvalidParameter("index", fmt::format("sample {} out of range: the sweep has {} samples", index, SampleCount(spec)));
  }
  Scenario s = LoadScenario(spec.scenario, SampleOverrides(spec, index));
  // The metrics use every tick whatever the decimation; keep only the first
  // row of the time series, which a sweep does not store.
  s.simulation.record_every = std::numeric_limits<int>::max();
  const sim::Metrics m = RunScenario(s).metrics;
  SampleRow row;
  row.index = index;
  row.seed = s.simulation.seed;
  row.grid_point = GridPointOf(spec, index);
  row.grid_values = GridValues(spec, row.grid_point);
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
  return row;
}

std::string FormatHeader(const std::vector<std::string>& grid_keys) {
  std::string header = "index,seed,grid_point";
  for (const auto& key : grid_keys) header.append(",").append(CsvField(key));
  return header +
         ",cycles,violations,bound_violations,threshold_violations,late_reentries,peak_over_bound,"
         "peak_bounded_value,upper_bound,mean_max_dwell_s,mean_min_dwell_s,rms_e,peak_e";
}

std::string FormatHeader(const SweepSpec& spec) {
  std::vector<std::string> keys;
  for (const auto& axis : spec.grid) keys.push_back(axis.key);
  return FormatHeader(keys);
}

std::string FormatRow(const SampleRow& r) {
  std::string line = fmt::format("{},{},{}", r.index, r.seed, r.grid_point);
  for (const auto& v : r.grid_values) line.append(",").append(CsvField(v));
  line += fmt::format(",{},{},{},{},{},{},{},{},{},{},{},{}", r.cycles, r.violations, r.bound_violations,
                      r.threshold_violations, r.late_reentries, Number(r.peak_over_bound), Number(r.peak_bounded_value),
                      Number(r.upper_bound), Number(r.mean_max_dwell_s), Number(r.mean_min_dwell_s), Number(r.rms_e),
                      Number(r.peak_e));
  return line;
}

SampleRow ParseRow(const std::string& line, std::size_t grid_axes) {
  const auto f = SplitCsv(line);
  if (f.size() != kLeadingColumns + grid_axes + kMetricColumns) {
    throw std::invalid_argument(
        fmt::format("{} fields, expected {}", f.size(), kLeadingColumns + grid_axes + kMetricColumns));
  }
  SampleRow r;
  r.index = ParseInteger<std::size_t>(f[0]);
  r.seed = ParseInteger<std::uint64_t>(f[1]);
  r.grid_point = ParseInteger<std::size_t>(f[2]);
  r.grid_values.assign(f.begin() + 3, f.begin() + 3 + static_cast<std::ptrdiff_t>(grid_axes));
  std::size_t k = kLeadingColumns + grid_axes;
  r.cycles = ParseInteger<int>(f[k++]);
  r.violations = ParseInteger<int>(f[k++]);
  r.bound_violations = ParseInteger<int>(f[k++]);
  r.threshold_violations = ParseInteger<int>(f[k++]);
  r.late_reentries = ParseInteger<int>(f[k++]);
  r.peak_over_bound = ParseDouble(f[k++]);
  r.peak_bounded_value = ParseDouble(f[k++]);
  r.upper_bound = ParseDouble(f[k++]);
  r.mean_max_dwell_s = ParseDouble(f[k++]);
  r.mean_min_dwell_s = ParseDouble(f[k++]);
  r.rms_e = ParseDouble(f[k++]);
  r.peak_e = ParseDouble(f[k++]);
  if (FormatRow(r) != line) throw std::invalid_argument("not in the canonical form FormatRow writes");
  return r;
}

std::string Shard::ToString() const { return fmt::format("{}/{}", index + 1, count); }

Shard ParseShard(const std::string& text) {
  const auto slash = text.find('/');
  const auto fail = [&]() -> Shard {
    throw InvalidParameter("--shard", fmt::format("--shard {}: expected k/N with 1 <= k <= N, e.g. --shard 2/4", text));
  };
  if (slash == std::string::npos) return fail();
  std::size_t k = 0, n = 0;
  try {
    k = ParseInteger<std::size_t>(text.substr(0, slash));
    n = ParseInteger<std::size_t>(text.substr(slash + 1));
  } catch (const std::invalid_argument&) {
    return fail();
  }
  if (n < 1 || k < 1 || k > n) return fail();
  return Shard{k - 1, n};
}

std::vector<std::size_t> ShardIndices(const SweepSpec& spec, const Shard& shard) {
  std::vector<std::size_t> indices;
  for (std::size_t i = shard.index; i < SampleCount(spec); i += shard.count) indices.push_back(i);
  return indices;
}

std::vector<PointSummary> Summarize(const SweepSpec& spec, const std::vector<SampleRow>& rows) {
  std::map<std::size_t, PointSummary> points;
  for (const auto& full : rows) {
    // Statistics of the rows as results.csv holds them (12 significant
    // digits), so the summary of rows fresh from RunSample equals the summary
    // of the same rows read back from a table, resumed or merged.
    const SampleRow r = ParseRow(FormatRow(full), full.grid_values.size());
    PointSummary& p = points[r.grid_point];
    if (p.samples == 0) {
      p.grid_point = r.grid_point;
      p.grid_values = GridValues(spec, r.grid_point);
      p.max_peak_over_bound = r.peak_over_bound;
      p.max_peak_e = r.peak_e;
    }
    ++p.samples;
    if (r.violations > 0) ++p.samples_with_violations;
    p.violations += r.violations;
    p.bound_violations += r.bound_violations;
    p.threshold_violations += r.threshold_violations;
    p.late_reentries += r.late_reentries;
    p.cycles += r.cycles;
    p.max_peak_over_bound = std::max(p.max_peak_over_bound, r.peak_over_bound);
    p.max_peak_e = std::max(p.max_peak_e, r.peak_e);
    p.mean_peak_over_bound += r.peak_over_bound;  // sums in row order, divided below
    p.mean_max_dwell_s += r.mean_max_dwell_s;
    p.mean_min_dwell_s += r.mean_min_dwell_s;
    p.mean_rms_e += r.rms_e;
  }
  std::vector<PointSummary> out;
  for (auto& [point, p] : points) {
    const double n = static_cast<double>(p.samples);
    p.mean_peak_over_bound /= n;
    p.mean_max_dwell_s /= n;
    p.mean_min_dwell_s /= n;
    p.mean_rms_e /= n;
    out.push_back(p);
  }
  return out;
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

  fs::create_directories(directory);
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
    const auto work = [&](std::size_t worker) {
      while (!stop.load()) {
        const std::size_t k = next.fetch_add(1);
        if (k >= todo.size()) return;
        try {
          const auto t0 = std::chrono::steady_clock::now();
          const SampleRow row = RunSample(spec, todo[k]);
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
    if (error) std::rethrow_exception(error);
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
      const auto timing_lines = CompleteLines(ReadText(dir / "timings.csv"), cut);
      for (std::size_t k = 1; k < timing_lines.size(); ++k) {
        const auto fields = SplitCsv(timing_lines[k]);
        if (fields.size() != 3) continue;
        try {
          merged.timings[ParseInteger<std::size_t>(fields[0])] =
              Timing{ParseDouble(fields[1]), ParseInteger<std::size_t>(fields[2])};
        } catch (const std::invalid_argument&) {
        }
      }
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
  fs::create_directories(output);
  const DirectoryLock lock(output);
  if (fs::exists(output / kSpecFile)) CheckStoredSweep(output / kSpecFile, spec_json);
  sim::WriteFileAtomically(output / kSpecFile, spec_json.dump(2) + "\n");
  std::string journal = FormatHeader(*spec) + "\n";
  for (const auto& [index, line] : merged.lines) journal += line + "\n";
  std::string timing_journal = std::string(kTimingHeader) + "\n";
  for (const auto& [index, t] : merged.timings) timing_journal += TimingLine(index, t) + "\n";
  sim::WriteFileAtomically(output / kJournal, journal);
  sim::WriteFileAtomically(output / kTimingJournal, timing_journal);
  SweepReport report;
  report.total = report.resumed = merged.lines.size();
  report.summary = WriteFinalFiles(output, *spec, whole, merged);
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace dwell::scenario
