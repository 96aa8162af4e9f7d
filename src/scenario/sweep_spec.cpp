// The sample list of a sweep: grid axes, validation, grid points, sample
// seeds and overrides, shards, and the spec's JSON form.
#include <fmt/format.h>

#include <set>

#include "dwell/error.hpp"
#include "dwell/scenario/sweep_spec.hpp"
#include "dwell/sim/random.hpp"
#include "sweep_spec_json.hpp"
#include "sweep_text.hpp"

namespace dwell::scenario {

using sweep_detail::ParseInteger;
using sweep_detail::Trim;

GridAxis ParseGridAxis(const std::string& text) {
  const auto eq = text.find('=');
  const std::string key = eq == std::string::npos ? std::string() : Trim(text.substr(0, eq));
  if (eq == std::string::npos || key.empty()) {
    throw InvalidParameter("--grid", fmt::format("--grid {}: expected key=v1,v2,..., e.g. --grid disturbance.scale=1,2,3", text));
  }
  GridAxis axis{key, {}};
  for (const auto& part : sweep_detail::SplitTopLevel(text.substr(eq + 1))) {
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
  // Each word hashed with its position's own salt, then the two combined in
  // order (the idea of numpy's SeedSequence): swapping them changes the
  // inputs, so (m, i) and (i, m) are different streams, and for a fixed
  // master seed the map index -> seed is a bijection (SplitMix64 and adding
  // a constant mod 2^64 are), so no two samples of one sweep share a seed.
  const std::uint64_t master = sim::SplitMix64(master_seed ^ kSampleSeedMasterSalt);
  const std::uint64_t sample = sim::SplitMix64(static_cast<std::uint64_t>(index) ^ kSampleSeedIndexSalt);
  return sim::SplitMix64(master + sample);  // + mod 2^64
}

std::vector<std::string> SampleOverrides(const SweepSpec& spec, std::size_t index) {
  std::vector<std::string> overrides = spec.overrides;
  const auto values = GridValues(spec, GridPointOf(spec, index));
  for (std::size_t a = 0; a < spec.grid.size(); ++a) overrides.push_back(spec.grid[a].key + "=" + values[a]);
  overrides.push_back(fmt::format("seed={}", SampleSeed(spec.master_seed, index)));
  return overrides;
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

namespace sweep_detail {

nlohmann::json GridJson(const std::vector<GridAxis>& grid) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& axis : grid) out.push_back({{"key", axis.key}, {"values", axis.values}});
  return out;
}

nlohmann::json SpecJson(const SweepSpec& spec, const Shard& shard, const std::string& fingerprint) {
  return {{"format", kSweepFormat},
          {"scenario", spec.scenario},
          {"overrides", spec.overrides},
          {"grid", GridJson(spec.grid)},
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

}  // namespace sweep_detail
}  // namespace dwell::scenario
