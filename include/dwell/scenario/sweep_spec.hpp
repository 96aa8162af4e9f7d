#pragma once
/// What a Monte-Carlo sweep computes, as a list of samples: a scenario, the
/// overrides of every sample, an optional grid of scenario keys, the samples
/// per grid point and a master seed (SweepSpec), and the pure arithmetic that
/// names each sample (grid point, replicate, seed, overrides) and splits the
/// list into shards. Nothing here loads a scenario or touches a file; use
/// sweep.hpp to run samples and keep a sweep directory.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace dwell::scenario {

/// One axis of a parameter grid: a scenario key and the values it takes
/// (YAML text each, applied as the override "key=value").
struct GridAxis {
  std::string key;
  std::vector<std::string> values;

  friend bool operator==(const GridAxis&, const GridAxis&) = default;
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

/// Salts of SampleSeed's two positions: the first 64 bits of the fractional
/// parts of √2 and √3 (SHA-512's first two initial hash words), chosen so that
/// nothing is hidden in them.
inline constexpr std::uint64_t kSampleSeedMasterSalt = 0x6a09e667f3bcc909ULL;
inline constexpr std::uint64_t kSampleSeedIndexSalt = 0xbb67ae8584caa73bULL;

/// Seed of sample `index`:
///   SplitMix64(SplitMix64(master_seed ^ kSampleSeedMasterSalt) + SplitMix64(index ^ kSampleSeedIndexSalt))
/// (+ mod 2^64, SplitMix64 of sim/random.hpp); the scenario then derives its
/// streams from it (StreamSeed). Each word is hashed with a salt of its own
/// position, so the pair is ordered: (m, i) and (i, m) differ, and so does
/// SampleSeed(m, m) across m. For one master seed, distinct indices always
/// get distinct seeds (a bijection of the index); across master seeds a
/// collision is a 64-bit coincidence (none among 0..9999 x 0..999).
/// The earlier SplitMix64(SplitMix64(m) ^ SplitMix64(i)) was symmetric in
/// (m, i); sweep directories written with it (sweep.json format
/// "dwell-sweep-1") are refused on resume and merge, as are those of format
/// "dwell-sweep-2" (rows without the column excursions, exits not at t_u).
std::uint64_t SampleSeed(std::uint64_t master_seed, std::size_t index);

/// The overrides that define sample `index`: spec.overrides, then the grid
/// point's "key=value" each, then "seed=SampleSeed(master_seed, index)".
std::vector<std::string> SampleOverrides(const SweepSpec& spec, std::size_t index);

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

}  // namespace dwell::scenario
