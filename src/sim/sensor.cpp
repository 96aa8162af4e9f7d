#include "dwell/sim/sensor.hpp"

#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_real_distribution.hpp>
#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace dwell::sim {

std::string SensorConfig::Validate() const {
  if (!(period_s > 0.0) || !std::isfinite(period_s)) return fmt::format("period_s = {}; expected > 0", period_s);
  if (!(noise_std >= 0.0) || !std::isfinite(noise_std)) return fmt::format("noise_std = {}; expected >= 0", noise_std);
  if (!(dropout_probability >= 0.0 && dropout_probability < 1.0)) {
    return fmt::format("dropout_probability = {}; expected in [0, 1)", dropout_probability);
  }
  return {};
}

Sensor::Sensor(const SensorConfig& config, const regions::Region& region, std::uint64_t seed, AgentIndex agent)
    : config_(config),
      region_(region),
      noise_rng_(StreamSeed(seed, Stream::kSensorNoise, agent)),
      dropout_rng_(StreamSeed(seed, Stream::kSensorDropout, agent)) {
  if (auto error = config.Validate(); !error.empty()) throw std::invalid_argument("sensor: " + error);
}

std::optional<Measurement> Sensor::Sample(double t, const Vec& x_true) {
  Measurement m;
  if (!Sample(t, x_true, m)) return std::nullopt;
  return m;
}

bool Sensor::Sample(double t, const Vec& x_true, Measurement& out) {
  if (!region_.Contains(x_true)) return false;  // feedback exists iff x ∈ F (§3.2)
  if (config_.dropout_probability > 0.0 &&
      boost::random::uniform_real_distribution<double>(0.0, 1.0)(dropout_rng_) < config_.dropout_probability) {
    return false;
  }
  // The whole state, measured now (no mask, no sender's bound).
  out.time_s = t;
  CopyVec(x_true, out.state);
  out.measured = estimation::ComponentMask::All();
  out.error_bound.reset();
  if (config_.noise_std > 0.0) {
    boost::random::normal_distribution<double> normal(0.0, config_.noise_std);
    for (int i = 0; i < out.state.size(); ++i) out.state[i] += normal(noise_rng_);
  }
  return true;
}

}  // namespace dwell::sim
