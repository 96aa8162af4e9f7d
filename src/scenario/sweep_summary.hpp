#pragma once
// The file forms of a sweep's summaries (private to src/scenario):
// summary.csv and summary.json, both driven by kPointSummaryColumns.

#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <vector>

#include "dwell/scenario/sweep_spec.hpp"
#include "dwell/scenario/sweep_table.hpp"

namespace dwell::scenario::sweep_detail {

/// summary.csv: grid_point, the grid keys, then kPointSummaryColumns; one line per point.
std::string SummaryCsv(const SweepSpec& spec, const std::vector<PointSummary>& points);

/// summary.json: the spec (as sweep.json, without format and fingerprint),
/// the shard, the number of samples and one object per point.
nlohmann::json SummaryJson(const SweepSpec& spec, const Shard& shard, std::size_t total,
                           const std::vector<PointSummary>& points);

}  // namespace dwell::scenario::sweep_detail
