#pragma once
/// The sampled-data closed loop of one agent: the true plant (Boost.Odeint
/// between ticks), a bounded disturbance, a sensor that measures only inside
/// F, optional odometry, and the same Supervisor a robot runs, stepped at the
/// control period. The loop feeds a Recorder (the time series, optionally
/// decimated; recorder.hpp) and a CycleAnalysis (the switching cycles and the
/// metrics the dissertation reports, from every tick; cycle_analysis.hpp),
/// which a multi-agent world reuses per agent. The supervisor is read through
/// design_facts.hpp and the recorder's column table only.
///
/// A run whose true state x, estimate x̂ or command v stops being finite
/// (a disturbance far beyond what the design assumes, a gain that makes the
/// loop blow up) stops at that tick: the tick is the last one recorded and
/// analysed, and SimulationResult::divergence says when and which signal.
/// The size of a run (its ticks and the rows it keeps in memory) is checked
/// before anything is reserved (Validate, CheckRunSize).
///
/// A caller that must be able to stop a long run (Ctrl-C in the Python
/// package, a sweep cancelling its remaining samples) sets
/// SimulationConfig::cancel: the loop polls the flag every kCancelPollTicks
/// ticks and throws Cancelled at that tick boundary, returning nothing.

#include <atomic>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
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
#include "dwell/sim/relay_report.hpp"
#include "dwell/sim/sensor.hpp"
#include "dwell/sim/unicycle_plant.hpp"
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
  /// Not a scenario key: when set, the run throws Cancelled at the first
  /// tick boundary it polls (every kCancelPollTicks ticks, and tick 0) with
  /// *cancel true. The caller owns the flag and keeps it alive for the run;
  /// it never changes the arithmetic of a run that completes.
  const std::atomic<bool>* cancel = nullptr;
  /// Not a scenario key: when set, the recorded rows go to this sink as the
  /// run goes (Recorder::Options::sink; e.g. CsvFileSink, run_output.hpp) and
  /// SimulationResult::series has the columns but no rows. Not owned.
  RowSink* series_sink = nullptr;
  /// Empty when valid, else a one-line reason naming the field. Includes the
  /// number of ticks, duration_s / control_period_s <= kMaxTicks.
  std::string Validate() const;
};

/// Most ticks one run may have (duration_s / control_period_s): the run's
/// counters are 32-bit, and at a microsecond a tick it is a quarter of an
/// hour of computing.
inline constexpr double kMaxTicks = 1e9;
/// Most memory a run may reserve up front: the recorded rows, each value as a
/// double and as the text of timeseries.csv (kBytesPerRecordedValue), and the
/// cycle analysis's ring of recent ticks (a few MB at most, whatever the duration).
inline constexpr double kMaxRunBytes = 4.0 * 1024 * 1024 * 1024;  // 4 GiB
inline constexpr double kBytesPerRecordedValue = sizeof(double) + 14;   ///< the double and its CSV text

/// Ticks between two polls of SimulationConfig::cancel (a countdown, as the
/// sensor's): a relaxed atomic load every 1024 ticks, about every 10 ms of
/// computing for the built-in scenarios.
inline constexpr long kCancelPollTicks = 1024;

/// Thrown by Simulate when SimulationConfig::cancel was set: the run stopped
/// at a tick boundary and produced no result (and by whatever runs several,
/// as RunSweep, with its own message).
class Cancelled : public std::runtime_error {
 public:
  explicit Cancelled(double time_s)
      : std::runtime_error("simulation: cancelled at t = " + std::to_string(time_s) + " s") {}
  explicit Cancelled(const std::string& message) : std::runtime_error(message) {}
};

/// Empty when `config` (Validate) with a state of dimension `dim` keeps at
/// most kMaxRunBytes in memory, else one line naming the key to change
/// (output.record_every for the recorded rows) and the limit. With
/// `rows_streamed` (config.series_sink, or a caller that will set one) the
/// rows are not kept and only Validate's limits apply. Simulate checks it
/// before reserving anything; `dwell run` and sweeps check it before they
/// create their output directory.
std::string CheckRunSize(const SimulationConfig& config, int dim, bool rows_streamed = false);

/// Where a run stopped because a signal was no longer finite. Simulate checks
/// the true state x, the estimate x̂ and the command v once per tick, after
/// the supervisor's step, in that order, and stops at the first tick where
/// one of them has a NaN or infinite entry.
struct Divergence {
  bool diverged = false;
  std::int64_t tick = 0;        ///< the last tick of the run (recorded and analysed)
  double time_s = 0.0;          ///< t of that tick
  std::string_view signal;      ///< "x" (true state), "x_hat" (estimate) or "v" (command); empty if not diverged
  /// Why: "is not finite", or for the unicycle loop "is beyond 1e6" (kDivergedPositionM, kDivergedCommand).
  std::string_view reason = "is not finite";
  /// "diverged at t = 12.345 s (tick 12345): x_hat is not finite"; empty if not diverged.
  std::string Message() const;
};

/// |x| or |y| beyond this (m), or a command |v1| (m/s) or |v2| (rad/s)
/// beyond kDivergedCommand, also ends a unicycle run as diverged (chapter 2's
/// loop is stiff, docs/FIDELITY.md; a crossing search on a 1e50 m state is
/// meaningless): the run stops there and says so; the command is never limited.
inline constexpr double kDivergedPositionM = 1e6;
inline constexpr double kDivergedCommand = 1e6;


struct SimulationResult {
  Table series;  ///< the recorded rows; with SimulationConfig::series_sink, the columns only
  bool series_streamed = false;  ///< the rows went to SimulationConfig::series_sink
  std::vector<Cycle> cycles;
  Metrics metrics;
  Divergence divergence;  ///< diverged == false for a run that reached duration_s
  /// Chapter 2's base: how often it limited the command (summary.json
  /// "saturation"); absent for the holonomic plant, which has no limits.
  std::optional<SaturationCounts> saturation;
  /// The design's own counts over the run (Design::RunCounters), e.g. chapter
  /// 2's online planner's pauses and turns; summary.json writes them as the
  /// object design_counters_name (DesignInfo::run_counters_name), absent when empty.
  std::string design_counters_name;
  std::vector<supervisor::RunCounter> design_counters;
  /// The counter `name`, or nullopt when the design keeps none of that name.
  std::optional<double> DesignCounter(std::string_view name) const;
  /// The chapter 5 relay's excursions with the true weight error (summary.json
  /// "relay", relay_excursions.csv); set by whoever ran the loop with a
  /// RelayObserver (relay_observer.hpp), absent otherwise.
  std::optional<RelayReport> relay;
};

/// What only the simulator knows, read once per tick: the holonomic loop calls
/// OnTick after the supervisor's step and the recorder, with the true state
/// at t (before the plant advances), the tick as recorded and the supervisor
/// (its per-tick state included). It must not change the run: the loop's
/// arithmetic is the same with or without an observer.
class TickObserver {
 public:
  virtual ~TickObserver() = default;
  virtual void OnTick(double t, const AgentTick& tick, const supervisor::Supervisor& supervisor) = 0;
};

/// Runs the closed loop from x(0) = x0 with the supervisor reset to x̂(0) = x_hat0,
/// until duration_s or the first tick where x, x̂ or v is not finite (Divergence);
/// `observer`, when given, sees every tick (TickObserver).
/// Throws std::invalid_argument for an invalid configuration or mismatched
/// dimensions, InvalidParameter for a run larger than CheckRunSize allows,
/// std::runtime_error when the memory it needs cannot be reserved.
SimulationResult Simulate(const SimulationConfig& config, const models::Drift& plant, const regions::Region& region,
                          supervisor::Supervisor& supervisor, const Vec& x0, const Vec& x_hat0,
                          TickObserver* observer = nullptr);

/// Chapter 2's loop: the same, with a differential-drive plant (its state the
/// pose, plus the wheel velocities with a lag) whose pose the sensor samples
/// in plant.pose_region() and the recorder writes (x_0..x_2; v_0, v_1 the
/// command). The plant was built with its integrator settings, so
/// config.plant is not read. Odometry (config.odometry.enabled) needs the
/// plant's encoders and is their body velocity (v1, v2) of the last period
/// mapped by S(q̂) (2-3) at the estimate of its start, the velocity q̇̂ the
/// predictor takes; config.odometry.noise_std must be 0 (the encoders carry
/// their own noise). Stops early as the holonomic loop does (Divergence), and
/// also at a position or command beyond kDivergedPositionM, kDivergedCommand.
/// Throws std::invalid_argument for an
/// invalid configuration, mismatched dimensions or a start outside the view.
SimulationResult Simulate(const SimulationConfig& config, UnicyclePlant& plant, supervisor::Supervisor& supervisor,
                          const Vec& pose0, const Vec& x_hat0);

}  // namespace dwell::sim
