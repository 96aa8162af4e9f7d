#include "dwell/sim/simulation.hpp"

#include <boost/random/normal_distribution.hpp>
#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>

namespace dwell::sim {
namespace {

/// k such that period = k · control period, or 0 when it is not a whole multiple.
long WholeTicks(double period_s, double control_period_s) {
  const double k = period_s / control_period_s;
  const double rounded = std::round(k);
  return rounded >= 1.0 && std::abs(k - rounded) < 1e-9 * rounded ? static_cast<long>(rounded) : 0;
}

}  // namespace

std::string SimulationConfig::Validate() const {
  if (!(duration_s > 0.0) || !std::isfinite(duration_s)) return fmt::format("duration_s = {}; expected > 0", duration_s);
  if (!(control_period_s > 0.0) || !std::isfinite(control_period_s)) {
    return fmt::format("control_period_s = {}; expected > 0", control_period_s);
  }
  if (auto e = sensor.Validate(); !e.empty()) return "sensor." + e;
  if (WholeTicks(sensor.period_s, control_period_s) == 0) {
    return fmt::format("sensor.period_s = {}; expected a whole multiple of control_period_s = {}", sensor.period_s,
                       control_period_s);
  }
  if (WholeTicks(disturbance.period_s, control_period_s) == 0) {
    return fmt::format("disturbance.period_s = {}; expected a whole multiple of control_period_s = {}",
                       disturbance.period_s, control_period_s);
  }
  if (!(odometry.noise_std >= 0.0)) return fmt::format("odometry.noise_std = {}; expected >= 0", odometry.noise_std);
  if (record_every < 1) return fmt::format("record_every = {}; expected >= 1", record_every);
  return {};
}

SimulationResult Simulate(const SimulationConfig& config, const models::Drift& plant_drift,
                          const regions::Region& region, supervisor::Supervisor& supervisor, const Vec& x0,
                          const Vec& x_hat0) {
  if (auto error = config.Validate(); !error.empty()) throw std::invalid_argument("simulation: " + error);
  const int n = plant_drift.dim();
  if (supervisor.dim() != n || x0.size() != n || x_hat0.size() != n) {
    throw std::invalid_argument(fmt::format(
        "simulation: dimensions differ (plant {}, supervisor {}, x0 {}, x_hat0 {})", n, supervisor.dim(), x0.size(),
        x_hat0.size()));
  }
  if (!region.Contains(x0)) {
    throw std::invalid_argument("simulation: x0 lies outside the feedback region (Assumption 3.2: start in F)");
  }
  const Plant plant(plant_drift, region, config.plant);
  Disturbance disturbance(config.disturbance, n, config.seed);
  Sensor sensor(config.sensor, region, config.seed);
  Rng odometry_rng(StreamSeed(config.seed, Stream::kOdometryNoise));
  const long sensor_every = WholeTicks(config.sensor.period_s, config.control_period_s);
  const double T = config.control_period_s;
  const auto ticks = static_cast<std::int64_t>(std::llround(config.duration_s / T));
  const DesignFacts facts = ReadDesignFacts(supervisor);

  Recorder::Options record;
  record.record_every = config.record_every;
  Recorder recorder(n, record);
  recorder.Reserve(ticks);
  CycleAnalysis analysis(facts, T, ticks + 1);

  Vec x = x0, v = Vec::Zero(n), velocity = Vec::Zero(n), f(n);
  supervisor.Reset(0.0, x_hat0);
  CrossingList crossings;
  bool inside = true;
  bool have_velocity = false;

  long sensor_countdown = 1;  // tick 0 is sampled
  for (std::int64_t k = 0; k <= ticks; ++k) {
    const double t = static_cast<double>(k) * T;
    std::optional<Measurement> measurement;
    // Countdowns instead of k % period: an integer division per tick costs more than the rest of this loop's bookkeeping.
    if (--sensor_countdown == 0) {
      sensor_countdown = sensor_every;
      measurement = sensor.Sample(t, x);
    }
    const Vec* odometry = nullptr;
    if (config.odometry.enabled && have_velocity) {
      if (config.odometry.noise_std > 0.0) {
        boost::random::normal_distribution<double> normal(0.0, config.odometry.noise_std);
        for (int i = 0; i < n; ++i) velocity[i] += normal(odometry_rng);
      }
      odometry = &velocity;
    }
    const supervisor::Status& s = supervisor.Step(t, measurement ? &*measurement : nullptr, odometry, v);

    if (const auto plan = ExcursionBegun(s)) analysis.AddPlan(*plan);
    const TrueErrors errors = CalcTrueErrors(x, s, facts);
    analysis.AddTick(errors, !inside, OnPath(s));
    recorder.Record(t, AgentTick{x, v, inside, s, errors});
    if (k == ticks) break;

    // Plant over [t, t + T] with the command and disturbance held (zero-order hold).
    const Vec& d = disturbance.At(t);
    crossings.clear();
    plant.Advance(x, t, t + T, v, d, crossings);
    analysis.AddCrossings(crossings);
    if (crossings.size > 0) inside = crossings.items[crossings.size - 1].entering;
    // Odometry for the next tick: the velocity the plant had over the last period.
    if (config.odometry.enabled) {
      plant_drift.Evaluate(x, t + T, f);
      velocity = f + v + d;
      have_velocity = true;
    }
  }

  CycleReport report = analysis.Finish();
  SimulationResult result;
  result.series = recorder.TakeTable();
  result.cycles = std::move(report.cycles);
  result.metrics = report.metrics;
  const supervisor::Status& last = supervisor.status();
  result.metrics.rejected_measurements = last.rejected_measurements;
  result.metrics.rejected_odometry = last.rejected_odometry;
  result.metrics.invalid_ticks = last.invalid_ticks;
  return result;
}

}  // namespace dwell::sim
