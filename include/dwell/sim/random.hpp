#pragma once
/// Seeded random streams for the simulator. Every stream is a Boost.Random
/// mt19937_64 (the same sequence on every platform), seeded from the master
/// seed and a stream identifier through SplitMix64, so disturbance, sensor
/// noise and Monte-Carlo samples never share or depend on draw order.

#include <boost/random/mersenne_twister.hpp>

#include <cstdint>

namespace dwell::sim {

/// SplitMix64 finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mixer.
constexpr std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// Identifiers of the independent streams of one run.
enum class Stream : std::uint64_t { kDisturbance = 1, kSensorNoise = 2, kSensorDropout = 3 };

/// Seed of `stream` for master seed `seed`.
constexpr std::uint64_t StreamSeed(std::uint64_t seed, Stream stream) {
  return SplitMix64(SplitMix64(seed) ^ static_cast<std::uint64_t>(stream));
}

using Rng = boost::random::mt19937_64;

}  // namespace dwell::sim
