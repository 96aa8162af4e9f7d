#pragma once
// The JSON form of a sweep spec (private to src/scenario): sweep.json holds
// SpecJson, summary.json repeats its grid (GridJson).

#include <nlohmann/json.hpp>

#include <string>

#include "dwell/scenario/sweep_spec.hpp"

namespace dwell::scenario::sweep_detail {

/// The "format" of sweep.json: 3 since the rows have the column excursions
/// and a cycle's exit is the supervisor's t_u (2: SampleSeed hashes
/// (master seed, index) as an ordered pair).
inline constexpr const char* kSweepFormat = "dwell-sweep-3";
/// The format of sweep directories whose rows have no column excursions and
/// whose threshold violations were read at the longest spell's exit, refused
/// on resume and merge.
inline constexpr const char* kSweepFormatPhysicalExits = "dwell-sweep-2";
/// The format of sweep directories written with the symmetric SampleSeed,
/// refused on resume and merge (their rows' seeds are not this dwell's).
inline constexpr const char* kSweepFormatSymmetricSeeds = "dwell-sweep-1";

/// [{"key": ..., "values": [...]}, ...], one object per axis, in order.
nlohmann::json GridJson(const std::vector<GridAxis>& grid);

/// sweep.json: format, the spec's fields, the shard ("k/N") and the
/// fingerprint of the scenario text.
nlohmann::json SpecJson(const SweepSpec& spec, const Shard& shard, const std::string& fingerprint);

/// The spec of a SpecJson. Throws nlohmann::json::exception when a field is missing or of another type.
SweepSpec SpecFromJson(const nlohmann::json& j);

}  // namespace dwell::scenario::sweep_detail
