#include "dwell/sim/simulation.hpp"

#include <boost/random/normal_distribution.hpp>
#include <fmt/format.h>

#include <cmath>
#include <new>
#include <optional>
#include <stdexcept>
#include <utility>

#include "dwell/error.hpp"

namespace dwell::sim {
namespace {

/// The first of x, x̂ and v with a NaN or infinite entry ("x", "x_hat", "v"), or empty.
std::string_view FirstNonFinite(const Vec& x, const Vec& x_hat, const Vec& v) {
  return !AllFiniteEntries(x) ? "x" : !AllFiniteEntries(x_hat) ? "x_hat" : !AllFiniteEntries(v) ? "v" : std::string_view();
}

/// False only when x, x̂ and v are all finite, from what the tick computed
/// anyway: ‖x − x̂‖ finite implies x and x̂ finite, a finite sum of v's
/// entries that v is. True may still be all finite (an overflow of the norm
/// or the sum): FirstNonFinite decides then.
bool MayBeNonFinite(const TrueErrors& errors, const Vec& v) {
  double sum = 0.0;
  ForEachEntry(v.size(), [&](Eigen::Index i) { sum += v[i]; });
  return !std::isfinite(errors.e_tilde + sum);
}

/// k such that period = k · control period, or 0 when it is not a whole multiple.
long WholeTicks(double period_s, double control_period_s) {
  const double k = period_s / control_period_s;
  const double rounded = std::round(k);
  return rounded >= 1.0 && std::abs(k - rounded) < 1e-9 * rounded ? static_cast<long>(rounded) : 0;
}

/// The design values the time series records (DesignInfo::record_values), by name.
std::vector<std::string> RecordedValues(const supervisor::Supervisor& supervisor) {
  const supervisor::DesignInfo& info = supervisor.design().info();
  return info.record_values ? info.value_names : std::vector<std::string>{};
}

/// The result of a finished or stopped loop (either plant): the recorded table,
/// the cycles and metrics, and the inputs the supervisor refused, never silent.
SimulationResult FinishRun(CycleAnalysis& analysis, Recorder& recorder, const supervisor::Supervisor& supervisor,
                           const Divergence& divergence) {
  CycleReport report = analysis.Finish();
  SimulationResult result;
  result.series = recorder.TakeTable();
  result.series_streamed = recorder.streams();
  result.cycles = std::move(report.cycles);
  result.metrics = report.metrics;
  const supervisor::Status& last = supervisor.status();
  result.metrics.rejected_measurements = last.rejected_measurements;
  result.metrics.rejected_odometry = last.rejected_odometry;
  result.metrics.invalid_ticks = last.invalid_ticks;
  result.divergence = divergence;
  result.design_counters_name = supervisor.design().info().run_counters_name;
  if (!result.design_counters_name.empty()) {
    result.design_counters = supervisor.design().RunCounters(*supervisor.state().design);
  }
  return result;
}

}  // namespace

std::optional<double> SimulationResult::DesignCounter(std::string_view name) const {
  for (const supervisor::RunCounter& c : design_counters) {
    if (c.name == name) return c.value;
  }
  return std::nullopt;
}

std::string SimulationConfig::Validate() const {
  if (!(duration_s > 0.0) || !std::isfinite(duration_s)) return fmt::format("duration_s = {}; expected > 0", duration_s);
  if (!(control_period_s > 0.0) || !std::isfinite(control_period_s)) {
    return fmt::format("control_period_s = {}; expected > 0", control_period_s);
  }
  // Before anything counts or reserves ticks (a double beyond 2^63 has no llround).
  if (const double ticks = duration_s / control_period_s; !(ticks <= kMaxTicks)) {
    return fmt::format("duration_s = {} at control_period_s = {} is {:.3g} ticks; expected at most {:.0e} ticks "
                       "(duration_s <= {:.6g} s at this control period)",
                       duration_s, control_period_s, ticks, kMaxTicks, kMaxTicks * control_period_s);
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

std::string CheckRunSize(const SimulationConfig& config, int dim, bool rows_streamed) {
  if (auto error = config.Validate(); !error.empty()) return error;
  if (rows_streamed || config.series_sink != nullptr) return {};  // the analysis's ring alone: a few MB
  const double ticks = std::round(config.duration_s / config.control_period_s) + 1.0;
  const double columns = static_cast<double>(Recorder(dim).columns().size());
  const double rows = std::floor((ticks - 1.0) / config.record_every) + 2.0;  // as Recorder::Reserve
  // The analysis keeps a ring of recent ticks (its length does not grow with the duration).
  const double analysis_bytes =
      static_cast<double>(CycleAnalysis::RetainedTicks(config.control_period_s, 0.0, static_cast<std::int64_t>(ticks)) *
                          CycleAnalysis::kBytesPerRetainedTick);
  const double record_bytes = rows * columns * kBytesPerRecordedValue;
  if (analysis_bytes + record_bytes <= kMaxRunBytes) return {};
  const double gib = 1024.0 * 1024.0 * 1024.0;
  // The smallest record_every whose rows fit beside the analysis.
  const double room_rows = (kMaxRunBytes - analysis_bytes) / (columns * kBytesPerRecordedValue) - 2.0;
  const double needed = std::ceil((ticks - 1.0) / room_rows);
  return fmt::format("output.record_every = {} keeps {:.3g} rows of {} columns in memory ({:.3g} GiB); expected at "
                     "most {:.0f} GiB: set output.record_every >= {:.0f} or shorten duration_s",
                     config.record_every, rows, columns, (analysis_bytes + record_bytes) / gib, kMaxRunBytes / gib,
                     needed);
}

std::string Divergence::Message() const {
  if (!diverged) return {};
  return fmt::format("diverged at t = {:.9g} s (tick {}): {} {}", time_s, tick, signal, reason);
}

SimulationResult Simulate(const SimulationConfig& config, const models::Drift& plant_drift,
                          const regions::Region& region, supervisor::Supervisor& supervisor, const Vec& x0,
                          const Vec& x_hat0, TickObserver* observer) {
  if (auto error = config.Validate(); !error.empty()) throw std::invalid_argument("simulation: " + error);
  const int n = plant_drift.dim();
  if (auto error = CheckRunSize(config, n); !error.empty()) {
    throw InvalidParameter(error.starts_with("output.") ? "record_every" : "duration_s", "simulation: " + error);
  }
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
  record.sink = config.series_sink;
  record.values = RecordedValues(supervisor);
  Recorder recorder(n, record);
  std::optional<CycleAnalysis> reserved;
  try {
    recorder.Reserve(ticks);
    reserved.emplace(facts, T, ticks + 1);
  } catch (const std::bad_alloc&) {
    throw std::runtime_error(fmt::format("simulation: cannot reserve the memory of {} ticks (duration_s = {}, "
                                         "control_period_s = {}, record_every = {}) on this machine",
                                         ticks + 1, config.duration_s, T, config.record_every));
  }
  CycleAnalysis& analysis = *reserved;
  Divergence divergence;

  Vec x = x0, v = Vec::Zero(n), velocity = Vec::Zero(n), f(n);
  supervisor.Reset(0.0, x_hat0);
  CrossingList crossings;
  Measurement measurement;  // the sensor's sample of a tick, written in place
  bool inside = true;
  bool have_velocity = false;

  long sensor_countdown = 1;  // tick 0 is sampled
  long cancel_countdown = 1;  // tick 0 is polled
  for (std::int64_t k = 0; k <= ticks; ++k) {
    const double t = static_cast<double>(k) * T;
    // Cancellation (SimulationConfig::cancel): polled every kCancelPollTicks ticks at the tick boundary.
    if (--cancel_countdown == 0) {
      cancel_countdown = kCancelPollTicks;
      if (config.cancel != nullptr && config.cancel->load(std::memory_order_relaxed)) throw Cancelled(t);
    }
    const Measurement* measured = nullptr;
    // Countdowns instead of k % period: an integer division per tick costs more than the rest of this loop's bookkeeping.
    if (--sensor_countdown == 0) {
      sensor_countdown = sensor_every;
      if (sensor.Sample(t, x, measurement)) measured = &measurement;
    }
    const Vec* odometry = nullptr;
    if (config.odometry.enabled && have_velocity) {
      if (config.odometry.noise_std > 0.0) {
        boost::random::normal_distribution<double> normal(0.0, config.odometry.noise_std);
        for (int i = 0; i < n; ++i) velocity[i] += normal(odometry_rng);
      }
      odometry = &velocity;
    }
    const supervisor::Status& s = supervisor.Step(t, measured, odometry, v);

    if (const auto plan = ExcursionBegun(s)) analysis.AddPlan(*plan);
    if (const auto t_u = FeedbackLost(s)) analysis.AddFeedbackLoss(*t_u);
    const TrueErrors errors = CalcTrueErrors(x, s, facts);
    analysis.AddTick(errors, !inside, OnPath(s));
    const AgentTick tick{x, v, inside, s, errors};
    recorder.Record(t, tick);
    if (observer != nullptr) observer->OnTick(t, tick, supervisor);
    // Once per tick, the signals that feed everything after: the run stops at
    // the first tick where one is NaN or infinite, and keeps that tick.
    const std::string_view bad = MayBeNonFinite(errors, v) ? FirstNonFinite(x, s.x_hat, v) : std::string_view();
    if (!bad.empty()) {
      recorder.RecordIfSkipped(t, tick);
      divergence = Divergence{true, k, t, bad};
      break;
    }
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

  return FinishRun(analysis, recorder, supervisor, divergence);
}

SimulationResult Simulate(const SimulationConfig& config, UnicyclePlant& plant, supervisor::Supervisor& supervisor,
                          const Vec& pose0, const Vec& x_hat0) {
  constexpr int n = UnicyclePlant::kPoseDim;
  if (auto error = config.Validate(); !error.empty()) throw std::invalid_argument("simulation: " + error);
  if (auto error = CheckRunSize(config, n); !error.empty()) {
    throw InvalidParameter(error.starts_with("output.") ? "record_every" : "duration_s", "simulation: " + error);
  }
  if (supervisor.dim() != n || supervisor.input_dim() != 2 || pose0.size() != n || x_hat0.size() != n) {
    throw std::invalid_argument(fmt::format(
        "simulation: dimensions differ (unicycle pose 3 and command 2; supervisor {} and {}, x0 {}, x_hat0 {})",
        supervisor.dim(), supervisor.input_dim(), pose0.size(), x_hat0.size()));
  }
  if (config.odometry.enabled && !plant.config().encoder_odometry) {
    throw std::invalid_argument("simulation: odometry.enabled = true; expected the plant's encoder_odometry = true");
  }
  if (config.odometry.noise_std != 0.0) {
    throw std::invalid_argument(fmt::format(
        "simulation: odometry.noise_std = {}; expected 0 with a unicycle plant (its encoder_noise_radps is the noise)",
        config.odometry.noise_std));
  }
  const regions::Region& region = plant.pose_region();
  if (!region.Contains(pose0)) {
    throw std::invalid_argument("simulation: x0 lies outside the feedback region (Assumption 3.2: start in F)");
  }
  Disturbance disturbance(config.disturbance, n, config.seed);
  Sensor sensor(config.sensor, region, config.seed);
  const long sensor_every = WholeTicks(config.sensor.period_s, config.control_period_s);
  const double T = config.control_period_s;
  const auto ticks = static_cast<std::int64_t>(std::llround(config.duration_s / T));
  const DesignFacts facts = ReadDesignFacts(supervisor);

  Recorder::Options record;
  record.record_every = config.record_every;
  record.sink = config.series_sink;
  record.values = RecordedValues(supervisor);
  record.input_dim = 2;
  Recorder recorder(n, record);
  recorder.Reserve(ticks);
  CycleAnalysis analysis(facts, T, ticks + 1);

  Vec x = plant.InitialState(pose0), pose = pose0, v = Vec::Zero(2), body = Vec::Zero(2), velocity = Vec::Zero(n);
  supervisor.Reset(0.0, x_hat0);
  CrossingList crossings;
  bool inside = true;
  bool have_velocity = false;
  Divergence divergence;
  Measurement measurement;  // the sensor's sample of a tick, written in place

  long sensor_countdown = 1;  // tick 0 is sampled
  long cancel_countdown = 1;  // tick 0 is polled
  for (std::int64_t k = 0; k <= ticks; ++k) {
    const double t = static_cast<double>(k) * T;
    // Cancellation (SimulationConfig::cancel): polled every kCancelPollTicks ticks at the tick boundary.
    if (--cancel_countdown == 0) {
      cancel_countdown = kCancelPollTicks;
      if (config.cancel != nullptr && config.cancel->load(std::memory_order_relaxed)) throw Cancelled(t);
    }
    const Measurement* measured = nullptr;
    if (--sensor_countdown == 0) {
      sensor_countdown = sensor_every;
      if (sensor.Sample(t, pose, measurement)) measured = &measurement;
    }
    const Vec* odometry = nullptr;
    if (config.odometry.enabled && have_velocity) odometry = &velocity;
    const supervisor::Status& s = supervisor.Step(t, measured, odometry, v);

    if (const auto plan = ExcursionBegun(s)) analysis.AddPlan(*plan);
    if (const auto t_u = FeedbackLost(s)) analysis.AddFeedbackLoss(*t_u);
    const TrueErrors errors = CalcTrueErrors(pose, s, facts);
    analysis.AddTick(errors, !inside, OnPath(s));
    const AgentTick tick{pose, v, inside, s, errors};
    recorder.Record(t, tick);
    // As the holonomic loop, and beyond kDivergedPositionM / kDivergedCommand:
    // nothing saturates the commands, the run ends here, visibly.
    const std::string_view bad = FirstNonFinite(x, s.x_hat, v);
    const std::string_view beyond =
        std::abs(pose[0]) > kDivergedPositionM || std::abs(pose[1]) > kDivergedPositionM ? "x"
        : std::abs(v[0]) > kDivergedCommand || std::abs(v[1]) > kDivergedCommand        ? "v"
                                                                                         : std::string_view();
    if (!bad.empty() || !beyond.empty()) {
      recorder.RecordIfSkipped(t, tick);
      divergence = bad.empty() ? Divergence{true, k, t, beyond, "is beyond 1e6"} : Divergence{true, k, t, bad};
      break;
    }
    if (k == ticks) break;

    // Plant over [t, t + T] with the command and disturbance held (zero-order hold).
    const Vec& d = disturbance.At(t);
    crossings.clear();
    plant.Advance(x, t, t + T, v, d, crossings);
    UnicyclePlant::Pose(x, pose);
    analysis.AddCrossings(crossings);
    if (crossings.size > 0) inside = crossings.items[crossings.size - 1].entering;
    // Odometry for the next tick: the encoders' (v1, v2) mapped by S(q̂) at the period's start (2-3).
    if (config.odometry.enabled && plant.Odometry(body)) {
      const double theta_hat = s.x_hat[2];
      velocity[0] = body[0] * std::cos(theta_hat);
      velocity[1] = body[0] * std::sin(theta_hat);
      velocity[2] = body[1];
      have_velocity = true;
    }
  }

  SimulationResult result = FinishRun(analysis, recorder, supervisor, divergence);
  result.saturation = plant.saturation();
  return result;
}

}  // namespace dwell::sim
