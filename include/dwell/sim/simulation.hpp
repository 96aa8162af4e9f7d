#pragma once
/// The sampled-data closed loop: the true plant (Boost.Odeint between ticks),
/// a bounded disturbance, a sensor that measures only inside F, optional
/// odometry, and the same Supervisor a robot runs, stepped at the control
/// period. Records the time series (optionally decimated), the switching
/// cycles and the metrics the dissertation reports; the metrics are computed
/// from every tick, never from the decimated record.

#include <cstdint>
#include <string>
#include <vector>

#include "dwell/math/vector.hpp"
#include "dwell/models/drift.hpp"
#include "dwell/regions/region.hpp"
#include "dwell/sim/disturbance.hpp"
#include "dwell/sim/plant.hpp"
#include "dwell/sim/sensor.hpp"
#include "dwell/supervisor/supervisor.hpp"

namespace dwell::sim {

struct OdometryConfig {
  bool enabled = false;    ///< feed the measured velocity ẋ to the predictor (§3.7, §4.6)
  double noise_std = 0.0;  ///< per-component Gaussian noise on it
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

/// Column-major-free table: names and row-major values.
struct Table {
  std::vector<std::string> columns;
  std::vector<double> values;  ///< rows × columns
  std::size_t rows() const { return columns.empty() ? 0 : values.size() / columns.size(); }
};

/// One excursion: from the planner's decision to leave until the next entry.
struct Cycle {
  int index = 0;
  double inside_start_s = 0.0;     ///< physical entry that began the preceding inside spell (0 for the first)
  double planned_min_dwell_s = 0.0;
  double excursion_start_s = 0.0;  ///< planner began the excursion (budget clock starts)
  double planned_max_dwell_s = 0.0;
  double exit_s = -1.0;            ///< physical exit from F (crossing time), -1 if none
  double entry_s = -1.0;           ///< physical re-entry (crossing time), -1 if none
  double actual_inside_s = 0.0;    ///< physical time in F before this exit
  double actual_outside_s = 0.0;   ///< entry_s − exit_s
  double value_at_exit = 0.0;      ///< true V_σ (ch. 3) or ‖ê‖ (ch. 4) at the physical exit, vs the threshold
  double peak_outside = 0.0;       ///< peak true bounded value (V_σ or ‖e‖) while outside
  double time_on_path_s = 0.0;     ///< time the trajectory spent in u2 (on the path)
  bool late = false;               ///< re-entered after excursion_start + Δt_u (or never)
  bool threshold_violated = false; ///< value_at_exit > threshold
  bool bound_violated = false;     ///< peak_outside > upper bound
};

struct Metrics {
  int cycles = 0;                   ///< excursions that ended with a re-entry
  double mean_max_dwell_s = 0.0;    ///< average planned Δt_u
  double mean_min_dwell_s = 0.0;    ///< average planned Δt_a
  double planned_outside_inside_ratio = 0.0;  ///< mean Δt_u / mean Δt_a
  double mean_outside_s = 0.0, mean_inside_s = 0.0;  ///< physical
  double time_outside_inside_ratio = 0.0;            ///< physical
  double path_share_of_max_dwell = 0.0;   ///< Σ time on path / Σ Δt_u, over completed cycles
  double peak_e = 0, rms_e = 0, peak_e_hat = 0, rms_e_hat = 0, peak_e_tilde = 0, rms_e_tilde = 0, peak_z = 0, rms_z = 0;
  double peak_V = 0.0;                     ///< true V_σ = ½‖z‖²
  double peak_bounded_value = 0.0;         ///< V_σ (ch. 3) or ‖e‖ (ch. 4)
  double upper_bound = 0.0, threshold = 0.0;
  double peak_over_bound = 0.0;            ///< peak_bounded_value / upper_bound
  int bound_violation_ticks = 0;           ///< ticks outside F with the true bounded value above its bound
  int bound_violation_cycles = 0;          ///< excursions with such a tick
  int threshold_violations = 0;            ///< exits with the threshold not met
  int late_reentries = 0;                  ///< excursions that overran Δt_u (incl. one never ended)
  /// Exits after less time in F than the planned minimum dwell (the agent
  /// drifted out before the inside phase ended). Not a violation by itself:
  /// the threshold at exit, which the minimum dwell exists to guarantee, is
  /// checked separately.
  int min_dwell_shortfalls = 0;
  /// Violations of the theorems' promises: excursions whose bound was exceeded
  /// (2-33), exits above the threshold (2-34), excursions that overran Δt_u.
  int violations() const { return bound_violation_cycles + threshold_violations + late_reentries; }
  std::int64_t ticks = 0;
  double simulated_s = 0.0;
  bool crossing_overflow = false;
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
