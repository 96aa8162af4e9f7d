#pragma once
/// The sampled-data closed loop of one agent: the true plant (Boost.Odeint
/// between ticks), a bounded disturbance, a sensor that measures only inside
/// F, optional odometry, and the same Supervisor a robot runs, stepped at the
/// control period. The loop feeds a Recorder (the time series, optionally
/// decimated; recorder.hpp) and a CycleAnalysis (the switching cycles and the
/// metrics the dissertation reports, from every tick; cycle_analysis.hpp),
/// which a multi-agent world reuses per agent. The supervisor is read through
/// design_facts.hpp and the recorder's column table only.

#include <cstdint>
#include <string>
#include <vector>

#include "dwell/config_field.hpp"
#include "dwell/math/vector.hpp"
#include "dwell/models/drift.hpp"
#include "dwell/regions/region.hpp"
#include "dwell/sim/cycle_analysis.hpp"
#include "dwell/sim/design_facts.hpp"
#include "dwell/sim/disturbance.hpp"
#include "dwell/sim/plant.hpp"
#include "dwell/sim/recorder.hpp"
#include "dwell/sim/sensor.hpp"
#include "dwell/supervisor/supervisor.hpp"

namespace dwell::sim {

struct OdometryConfig {
  bool enabled = false;    ///< feed the measured velocity ẋ to the predictor (§3.7, §4.6)
  double noise_std = 0.0;  ///< per-component Gaussian noise on it (stream Stream::kOdometryNoise, random.hpp)

  /// The fields, their scenario keys (section `odometry`) and rules (config_field.hpp).
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(DWELL_FIELD(enabled).Meaning("feed the measured velocity ẋ to the predictor (§3.7, §4.6)"));
    a->Visit(DWELL_FIELD(noise_std).Rule(">= 0").Meaning("per-component Gaussian noise on the measured velocity"));
  }
};

struct SimulationConfig {
  double duration_s = 0.0;
  double control_period_s = 0.0;  ///< controller / estimator tick (> 0)
  DisturbanceConfig disturbance;  ///< period_s must be a whole number of control periods
  SensorConfig sensor;            ///< period_s must be a whole number of control periods
  OdometryConfig odometry;
  PlantSettings plant;
  int record_every = 1;           ///< keep one row in `record_every` ticks (metrics use all)
  std::uint64_t seed = 1;
  /// Empty when valid, else a one-line reason naming the field.
  std::string Validate() const;
};

struct SimulationResult {
  Table series;
  std::vector<Cycle> cycles;
  Metrics metrics;
};

/// Runs the closed loop from x(0) = x0 with the supervisor reset to x̂(0) = x_hat0.
/// Throws std::invalid_argument for an invalid configuration or mismatched dimensions.
SimulationResult Simulate(const SimulationConfig& config, const models::Drift& plant, const regions::Region& region,
                          supervisor::Supervisor& supervisor, const Vec& x0, const Vec& x_hat0);

}  // namespace dwell::sim
