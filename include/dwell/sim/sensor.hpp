#pragma once
/// The state sensor of the simulated world (GPS, motion capture, a camera):
/// it gives a measurement of the true state only when the true state is in
/// the feedback region F at the sample instant (§3.2: "feedback is available
/// when x(t) ∈ F"), optionally with seeded Gaussian noise and random dropout.
/// Measurements carry their timestamp.

#include <cstdint>
#include <optional>
#include <string>

#include "dwell/config_field.hpp"
#include "dwell/math/vector.hpp"
#include "dwell/regions/region.hpp"
#include "dwell/sim/random.hpp"
#include "dwell/supervisor/supervisor.hpp"

namespace dwell::sim {

struct SensorConfig {
  double period_s = 0.0;             ///< time between samples (> 0)
  double noise_std = 0.0;            ///< per-component Gaussian noise, same units as x (>= 0)
  double dropout_probability = 0.0;  ///< chance a sample inside F is lost, in [0, 1)

  /// The fields, their scenario keys (section `sensor`) and rules (config_field.hpp).
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(DWELL_FIELD(period_s).Rule("> 0").Auto("the control period").Meaning(
        "time between samples; a whole number of control periods"));
    a->Visit(DWELL_FIELD(noise_std).Rule(">= 0").Meaning("per-component Gaussian noise on each measurement, same units as x"));
    a->Visit(DWELL_FIELD(dropout_probability).Rule("in [0, 1)").Meaning("chance that a sample inside F is lost"));
  }
  /// Empty when valid, else a one-line reason naming the field.
  std::string Validate() const;
};

using supervisor::Measurement;

class Sensor {
 public:
  /// `region` must outlive the sensor. Noise and dropout draw from the streams
  /// of `agent` for master seed `seed` (random.hpp; agent 0 for a single agent).
  Sensor(const SensorConfig& config, const regions::Region& region, std::uint64_t seed, AgentIndex agent = 0);
  /// A measurement of `x_true` at time t, or nothing when x_true ∉ F or the
  /// sample dropped out. No allocation.
  std::optional<Measurement> Sample(double t, const Vec& x_true);
  /// The same sample (the same draws) written into `out`, which a per-tick
  /// loop keeps: returns false, leaving `out` as it was, when there is none.
  bool Sample(double t, const Vec& x_true, Measurement& out);

 private:
  SensorConfig config_;
  const regions::Region& region_;
  Rng noise_rng_;
  Rng dropout_rng_;
};

}  // namespace dwell::sim
