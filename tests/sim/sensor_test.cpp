// The simulated state sensor (sensor.hpp): a measurement exists iff the TRUE
// state is in F (§3.2), time-stamped, with seeded Gaussian noise and
// dropout; noise and dropout come from separate streams of the master seed.
//
// Statistics over N = 40000 samples; each tolerance is 5 standard errors of
// the estimated quantity (a correct sensor fails one with probability ~6e-7):
//   mean:        σ/√N
//   std:         σ/√(2N)   (asymptotic standard error of a sample std, normal data)
//   correlation: 1/√N
//   dropout:     sqrt(p(1 − p)/N)

#include "dwell/sim/sensor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "dwell/regions/ball.hpp"
#include "dwell/sim/random.hpp"
#include "../support/membership_regions.hpp"
#include "../support/test_helpers.hpp"

namespace dwell::sim {
namespace {

using dwell::testing::MakeVec;

constexpr int kSamples = 40000;
constexpr double kSigmas = 5.0;

/// §3.6's feedback region: the unit disc in (x, y) of a 3-D state.
regions::BallRegion Disc() { return regions::BallRegion(3, {0, 1}, MakeVec({0.0, 0.0}), 1.0); }

SensorConfig Config(double noise_std, double dropout) {
  SensorConfig c;
  c.period_s = 0.01;
  c.noise_std = noise_std;
  c.dropout_probability = dropout;
  return c;
}

TEST(SensorGate, MeasuresOnlyWhenTheTrueStateIsInF) {
  const auto disc = Disc();
  Sensor sensor(Config(0.0, 0.0), disc, 1);
  // Inside, on the boundary (F is closed), and outside; z is unconstrained.
  const Vec inside = MakeVec({0.1, 0.2, 7.0}), on_boundary = MakeVec({0.6, 0.8, -1.0}),
            outside = MakeVec({0.6, 0.8 + 1e-12, 0.0}), far = MakeVec({2.0, 0.0, 0.0});
  const auto m = sensor.Sample(1.25, inside);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->time_s, 1.25);
  EXPECT_EQ(m->state, inside);  // noise-free: exactly the truth
  ASSERT_TRUE(sensor.Sample(1.26, on_boundary).has_value());
  EXPECT_FALSE(sensor.Sample(1.27, outside).has_value());
  EXPECT_FALSE(sensor.Sample(1.28, far).has_value());
}

TEST(SensorGate, NoisyButGatedOnTheTruthNotOnTheMeasurement) {
  // Right inside ∂F with σ = 0.1 noise the measured point often lies outside
  // F; it is still delivered (gating is on x, not on the measurement), and a
  // state just outside is never measured, however the noise would fall.
  const auto disc = Disc();
  Sensor sensor(Config(0.1, 0.0), disc, 2);
  const Vec just_inside = MakeVec({0.999, 0.0, 0.0}), just_outside = MakeVec({1.001, 0.0, 0.0});
  int measured_outside = 0;
  for (int k = 0; k < 1000; ++k) {
    const auto m = sensor.Sample(0.01 * k, just_inside);
    ASSERT_TRUE(m.has_value());
    if (!disc.Contains(m->state)) ++measured_outside;
    EXPECT_FALSE(sensor.Sample(0.01 * k, just_outside).has_value());
  }
  // P(noisy x > 1) ≈ P(N(0, 0.1) > 0.001) ≈ 0.496: about half of 1000.
  EXPECT_GT(measured_outside, 400);
}

TEST(SensorGate, AMembershipOnlyRegionOverTheJointStateGatesTheSensor) {
  // The relay's communication range over [relay x, y, z; explorer x, y, θ] (dim 6): a region
  // without a shape (regions::CommunicationRangeRegion); the sensor needs its witness only.
  const regions::CommunicationRangeRegion range(dwell::testing::JointRange(3, 3, 2.5));
  Sensor sensor(Config(0.0, 0.0), range, 3);
  const Vec near = MakeVec({1.0, 1.0, 5.0, 2.0, -0.5, 0.3});  // 1.80 m apart (z and θ are not compared)
  const Vec rim = MakeVec({0.0, 0.0, 0.0, 1.5, 2.0, 0.0});    // exactly 2.5 m: F is closed
  const Vec far = MakeVec({-1.5, 0.0, 0.0, 1.0, 0.1, 0.0});   // 2.502 m
  const auto m = sensor.Sample(0.5, near);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->state, near);
  EXPECT_TRUE(sensor.Sample(0.51, rim).has_value());
  EXPECT_FALSE(sensor.Sample(0.52, far).has_value());
}

TEST(SensorNoise, ZeroMeanWithTheConfiguredStdAndIndependentComponents) {
  const auto disc = Disc();
  const double sigma = 0.01;
  Sensor sensor(Config(sigma, 0.0), disc, 3);
  const Vec x = MakeVec({0.3, -0.4, 1.5});
  double sum[3] = {0, 0, 0}, sum_sq[3] = {0, 0, 0}, sum_01 = 0.0;
  for (int k = 0; k < kSamples; ++k) {
    const auto m = sensor.Sample(0.01 * k, x);
    ASSERT_TRUE(m.has_value());
    const Vec n = m->state - x;
    for (int i = 0; i < 3; ++i) {
      sum[i] += n[i];
      sum_sq[i] += n[i] * n[i];
    }
    sum_01 += n[0] * n[1];
  }
  const double N = kSamples;
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    const double mean = sum[i] / N;
    const double std = std::sqrt(sum_sq[i] / N - mean * mean);
    EXPECT_NEAR(mean, 0.0, kSigmas * sigma / std::sqrt(N));
    EXPECT_NEAR(std, sigma, kSigmas * sigma / std::sqrt(2.0 * N));
  }
  const double correlation = (sum_01 / N) / (sigma * sigma);
  EXPECT_NEAR(correlation, 0.0, kSigmas / std::sqrt(N));
}

TEST(SensorDropout, LosesTheConfiguredShareOfSamplesInsideF) {
  const auto disc = Disc();
  const Vec x = MakeVec({0.0, 0.5, 0.0});
  for (double p : {0.1, 0.3, 0.8}) {
    SCOPED_TRACE(p);
    Sensor sensor(Config(0.0, p), disc, 4);
    int lost = 0, longest_run = 0, run = 0;
    for (int k = 0; k < kSamples; ++k) {
      if (sensor.Sample(0.01 * k, x)) {
        run = 0;
      } else {
        ++lost;
        longest_run = std::max(longest_run, ++run);
      }
    }
    EXPECT_NEAR(static_cast<double>(lost) / kSamples, p, kSigmas * std::sqrt(p * (1.0 - p) / kSamples));
    EXPECT_GT(longest_run, 1);  // losses are independent, so runs happen
  }
  // p = 0: nothing is ever lost.
  Sensor perfect(Config(0.0, 0.0), disc, 4);
  for (int k = 0; k < 1000; ++k) EXPECT_TRUE(perfect.Sample(0.01 * k, x).has_value());
}

/// The measurement sequence of one sensor: nullopt for a lost sample.
std::vector<std::optional<Measurement>> Record(const SensorConfig& config, std::uint64_t seed, int count = 2000) {
  const auto disc = Disc();
  Sensor sensor(config, disc, seed);
  std::vector<std::optional<Measurement>> out;
  for (int k = 0; k < count; ++k) {
    // A path that leaves and re-enters F (x = 1.5 sin(k/100)).
    const Vec x = MakeVec({1.5 * std::sin(0.01 * k), 0.1, 0.0});
    out.push_back(sensor.Sample(0.01 * k, x));
  }
  return out;
}

TEST(SensorSeeds, SameSeedSameMeasurementsDifferentSeedDiffers) {
  const SensorConfig config = Config(0.02, 0.25);
  const auto a = Record(config, 77), b = Record(config, 77), c = Record(config, 78);
  int differing = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].has_value(), b[k].has_value()) << "sample " << k;
    if (a[k]) {
      EXPECT_EQ(a[k]->state, b[k]->state) << "sample " << k;  // bit for bit
      EXPECT_EQ(a[k]->time_s, b[k]->time_s);
    }
    if (a[k].has_value() != c[k].has_value() || (a[k] && a[k]->state != c[k]->state)) ++differing;
  }
  EXPECT_GT(differing, 500);
}

TEST(SensorInPlace, WritesTheSameSamplesAsTheOptionalForm) {
  // The per-tick form (Sample(t, x, out), what the simulator calls) draws the
  // same numbers in the same order: the same sequence bit for bit, and every
  // field of `out` rewritten (a stale mask or sender's bound never survives).
  const SensorConfig config = Config(0.02, 0.25);
  const auto expected = Record(config, 77);
  const auto disc = Disc();
  Sensor sensor(config, disc, 77);
  Measurement out;
  int delivered = 0;
  for (int k = 0; k < static_cast<int>(expected.size()); ++k) {
    out.time_s = -1.0;
    out.measured = estimation::ComponentMask::Of({0});
    out.error_bound = 0.5;
    const Vec x = MakeVec({1.5 * std::sin(0.01 * k), 0.1, 0.0});
    const bool sampled = sensor.Sample(0.01 * k, x, out);
    ASSERT_EQ(sampled, expected[k].has_value()) << "sample " << k;
    if (!sampled) continue;
    ++delivered;
    EXPECT_EQ(out.state, expected[k]->state) << "sample " << k;
    EXPECT_EQ(out.time_s, 0.01 * k);
    EXPECT_EQ(out.measured, estimation::ComponentMask::All());
    EXPECT_FALSE(out.error_bound.has_value());
  }
  EXPECT_GT(delivered, 500);
}

TEST(SensorSeeds, NoiseAndDropoutAreSeparateStreams) {
  // Same seed: which samples drop does not depend on the noise level, and the
  // noise of the k-th delivered sample does not depend on the dropout rate.
  const auto quiet = Record(Config(0.0, 0.3), 5), noisy = Record(Config(0.05, 0.3), 5);
  for (std::size_t k = 0; k < quiet.size(); ++k) {
    EXPECT_EQ(quiet[k].has_value(), noisy[k].has_value()) << "sample " << k;
  }
  // (The truth differs between the j-th deliveries of the two sensors, so the
  // noise is recovered as measurement − truth, exact to one rounding of
  // |x| <= 1.5: 4.5e-16 per component; 1e-15 tolerance.)
  const auto all = Record(Config(0.05, 0.0), 5);
  std::vector<Vec> noise_all, noise_dropped;
  for (std::size_t k = 0; k < all.size(); ++k) {
    const Vec x = MakeVec({1.5 * std::sin(0.01 * static_cast<double>(k)), 0.1, 0.0});
    if (all[k]) noise_all.push_back(all[k]->state - x);
    if (noisy[k]) noise_dropped.push_back(noisy[k]->state - x);
  }
  ASSERT_GT(noise_dropped.size(), 100u);
  ASSERT_LT(noise_dropped.size(), noise_all.size());
  for (std::size_t j = 0; j < noise_dropped.size(); ++j) {
    EXPECT_LE((noise_dropped[j] - noise_all[j]).cwiseAbs().maxCoeff(), 1e-15) << "delivered sample " << j;
  }
  // The streams themselves: distinct seeds per stream.
  EXPECT_NE(StreamSeed(5, Stream::kSensorNoise), StreamSeed(5, Stream::kSensorDropout));
  EXPECT_NE(StreamSeed(5, Stream::kSensorNoise), StreamSeed(5, Stream::kDisturbance));
  EXPECT_NE(StreamSeed(5, Stream::kSensorNoise), StreamSeed(6, Stream::kSensorNoise));
}

TEST(SensorValidate, NamesTheOffendingField) {
  const auto disc = Disc();
  const auto expect_error = [&](SensorConfig c, const std::string& field) {
    const std::string error = c.Validate();
    EXPECT_NE(error.find(field), std::string::npos) << "'" << error << "' should name " << field;
    EXPECT_THROW(Sensor(c, disc, 1), std::invalid_argument);
  };
  EXPECT_EQ(Config(0.0, 0.0).Validate(), "");
  EXPECT_EQ(Config(0.1, 0.999).Validate(), "");
  SensorConfig c = Config(0.0, 0.0);
  c.period_s = 0.0;
  expect_error(c, "period_s");
  c.period_s = std::numeric_limits<double>::infinity();
  expect_error(c, "period_s");
  expect_error(Config(-0.1, 0.0), "noise_std");
  expect_error(Config(std::nan(""), 0.0), "noise_std");
  expect_error(Config(0.0, 1.0), "dropout_probability");  // [0, 1): 1 would never measure
  expect_error(Config(0.0, -0.1), "dropout_probability");
  expect_error(Config(0.0, std::nan("")), "dropout_probability");
}

}  // namespace
}  // namespace dwell::sim
