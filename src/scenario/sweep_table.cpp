// The results table: a SampleRow's one text form and its inverse, the
// explicit rounding to that form, and the per grid point summaries with
// their CSV and JSON files. Columns come from kSampleMetricColumns and
// kPointSummaryColumns only.
#include "dwell/scenario/sweep_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <map>
#include <stdexcept>
#include <type_traits>

#include "dwell/sim/provenance.hpp"
#include "dwell/sim/run_output.hpp"
#include "sweep_spec_json.hpp"
#include "sweep_summary.hpp"
#include "sweep_text.hpp"

namespace dwell::scenario {
namespace {

using sweep_detail::CsvField;
using sweep_detail::Number;

/// index, seed and grid_point come before the grid values.
constexpr std::size_t kLeadingColumns = 3;

/// A column value as the tables write it: integers as such, reals {:.12g}.
template <class T>
std::string FormatValue(T value) {
  if constexpr (std::is_floating_point_v<T>) {
    return Number(value);
  } else {
    return fmt::format("{}", value);
  }
}

template <class T>
T ParseValue(const std::string& text) {
  if constexpr (std::is_floating_point_v<T>) {
    return sweep_detail::ParseDouble(text);
  } else {
    return sweep_detail::ParseInteger<T>(text);
  }
}

/// Appends ",<value>" for every column of `columns` read from `record`.
template <class Record, class Columns>
void AppendColumns(std::string& line, const Record& record, const Columns& columns) {
  for (const auto& column : columns) {
    std::visit([&](auto member) { line.append(",").append(FormatValue(record.*member)); }, column.member);
  }
}

template <class Columns>
void AppendNames(std::string& header, const Columns& columns) {
  for (const auto& column : columns) header.append(",").append(column.name);
}

}  // namespace

std::string FormatHeader(const std::vector<std::string>& grid_keys) {
  std::string header = "index,seed,grid_point";
  for (const auto& key : grid_keys) header.append(",").append(CsvField(key));
  AppendNames(header, kSampleMetricColumns);
  return header;
}

std::string FormatHeader(const SweepSpec& spec) {
  std::vector<std::string> keys;
  for (const auto& axis : spec.grid) keys.push_back(axis.key);
  return FormatHeader(keys);
}

std::string FormatRow(const SampleRow& r) {
  std::string line = fmt::format("{},{},{}", r.index, r.seed, r.grid_point);
  for (const auto& v : r.grid_values) line.append(",").append(CsvField(v));
  AppendColumns(line, r, kSampleMetricColumns);
  return line;
}

SampleRow ParseRow(const std::string& line, std::size_t grid_axes) {
  const auto f = sweep_detail::SplitCsv(line);
  const std::size_t expected = kLeadingColumns + grid_axes + kSampleMetricColumns.size();
  if (f.size() != expected) throw std::invalid_argument(fmt::format("{} fields, expected {}", f.size(), expected));
  SampleRow r;
  r.index = ParseValue<std::size_t>(f[0]);
  r.seed = ParseValue<std::uint64_t>(f[1]);
  r.grid_point = ParseValue<std::size_t>(f[2]);
  r.grid_values.assign(f.begin() + kLeadingColumns, f.begin() + static_cast<std::ptrdiff_t>(kLeadingColumns + grid_axes));
  std::size_t k = kLeadingColumns + grid_axes;
  for (const auto& column : kSampleMetricColumns) {
    std::visit([&](auto member) { r.*member = ParseValue<std::remove_reference_t<decltype(r.*member)>>(f[k]); },
               column.member);
    ++k;
  }
  if (FormatRow(r) != line) throw std::invalid_argument("not in the canonical form FormatRow writes");
  return r;
}

SampleRow RoundAsWritten(SampleRow row) {
  for (const auto& column : kSampleMetricColumns) {
    std::visit(
        [&](auto member) {
          auto& value = row.*member;
          if constexpr (std::is_floating_point_v<std::remove_reference_t<decltype(value)>>) {
            value = sweep_detail::ParseDouble(Number(value));
          }
        },
        column.member);
  }
  return row;
}

std::vector<PointSummary> Summarize(const SweepSpec& spec, const std::vector<SampleRow>& rows) {
  std::map<std::size_t, PointSummary> points;
  for (const auto& full : rows) {
    // Statistics of the rows as results.csv holds them, so the summary of
    // rows fresh from RunSample equals the summary of the same rows read back
    // from a table, resumed or merged.
    const SampleRow r = RoundAsWritten(full);
    PointSummary& p = points[r.grid_point];
    if (p.samples == 0) {
      p.grid_point = r.grid_point;
      p.grid_values = GridValues(spec, r.grid_point);
    }
    ++p.samples;
    if (r.diverged != 0) {  // counted, never averaged in
      ++p.diverged_samples;
      continue;
    }
    if (p.samples - p.diverged_samples == 1) {
      p.max_peak_over_bound = r.peak_over_bound;
      p.max_peak_e = r.peak_e;
    }
    if (r.violations > 0) ++p.samples_with_violations;
    if (r.excursions == 0) ++p.no_excursion_samples;
    if (r.limited_ticks > 0) ++p.limited_samples;
    p.limited_ticks += r.limited_ticks;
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
    const std::size_t finished = p.samples - p.diverged_samples;
    if (finished == 0) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      p.max_peak_over_bound = p.mean_peak_over_bound = p.mean_max_dwell_s = p.mean_min_dwell_s = nan;
      p.mean_rms_e = p.max_peak_e = nan;
    } else {
      const double n = static_cast<double>(finished);
      p.mean_peak_over_bound /= n;
      p.mean_max_dwell_s /= n;
      p.mean_min_dwell_s /= n;
      p.mean_rms_e /= n;
    }
    out.push_back(p);
  }
  return out;
}

namespace sweep_detail {

std::string SummaryCsv(const SweepSpec& spec, const std::vector<PointSummary>& points) {
  std::string text = "grid_point";
  for (const auto& axis : spec.grid) text.append(",").append(CsvField(axis.key));
  AppendNames(text, kPointSummaryColumns);
  text += '\n';
  for (const auto& p : points) {
    text += std::to_string(p.grid_point);
    for (const auto& v : p.grid_values) text.append(",").append(CsvField(v));
    AppendColumns(text, p, kPointSummaryColumns);
    text += '\n';
  }
  return text;
}

nlohmann::json SummaryJson(const SweepSpec& spec, const Shard& shard, std::size_t total,
                           const std::vector<PointSummary>& points) {
  nlohmann::json out = {{"scenario", spec.scenario},
                        {"overrides", spec.overrides},
                        {"grid", GridJson(spec.grid)},
                        {"samples_per_point", spec.samples_per_point},
                        {"master_seed", spec.master_seed},
                        {"shard", shard.ToString()},
                        {"samples", total},
                        {"points", nlohmann::json::array()}};
  std::size_t diverged = 0, limited = 0, no_excursion = 0;
  for (const auto& p : points) {
    nlohmann::json values = nlohmann::json::object();
    for (std::size_t a = 0; a < spec.grid.size(); ++a) values[spec.grid[a].key] = p.grid_values[a];
    nlohmann::json point = {{"grid_point", p.grid_point}, {"grid", values}};
    for (const auto& column : kPointSummaryColumns) {
      std::visit(
          [&](auto member) {
            if constexpr (std::is_floating_point_v<std::remove_reference_t<decltype(p.*member)>>) {
              point[column.name] = sim::RealToJson(p.*member);  // "inf" or "nan", never null
            } else {
              point[column.name] = p.*member;
            }
          },
          column.member);
    }
    point["conservatism"] = sim::RealToJson(p.mean_peak_over_bound);
    diverged += p.diverged_samples;
    limited += p.limited_samples;
    no_excursion += p.no_excursion_samples;
    out["points"].push_back(std::move(point));
  }
  out["diverged_samples"] = diverged;
  out["limited_samples"] = limited;  // commands limited by the base: not clean (SampleRow::limited_ticks)
  out["no_excursion_samples"] = no_excursion;  // never left F: nothing tested (SampleRow::excursions = 0)
  out["dwell_version"] = std::string(sim::DwellVersion());
  out["source_commit"] = std::string(sim::SourceCommit());
  return out;
}

}  // namespace sweep_detail
}  // namespace dwell::scenario
