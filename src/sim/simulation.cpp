#include "dwell/sim/simulation.hpp"

#include <boost/random/normal_distribution.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dwell::sim {
namespace {

/// k such that period = k · control period, or 0 when it is not a whole multiple.
long WholeTicks(double period_s, double control_period_s) {
  const double k = period_s / control_period_s;
  const double rounded = std::round(k);
  return rounded >= 1.0 && std::abs(k - rounded) < 1e-9 * rounded ? static_cast<long>(rounded) : 0;
}

void AddColumns(std::vector<std::string>& columns, const std::string& name, int n) {
  for (int i = 0; i < n; ++i) columns.push_back(fmt::format("{}_{}", name, i));
}

/// Accumulates peak and sum of squares of one signal.
struct PeakRms {
  double peak = 0.0, sum_sq = 0.0;
  void Add(double v) {
    peak = std::max(peak, v);
    sum_sq += v * v;
  }
  double Rms(std::int64_t n) const { return n > 0 ? std::sqrt(sum_sq / static_cast<double>(n)) : 0.0; }
};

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
  Rng odometry_rng(StreamSeed(config.seed, Stream::kSensorNoise) ^ 0x6f646f6dULL);
  const long sensor_every = WholeTicks(config.sensor.period_s, config.control_period_s);
  const double T = config.control_period_s;
  const auto ticks = static_cast<std::int64_t>(std::llround(config.duration_s / T));
  const bool chapter3 = supervisor::BoundsLyapunovValue(supervisor.policy().config().condition);
  // With reset maps there is no minimum dwell and no threshold to meet at exit (§4.3).
  const bool check_threshold = !supervisor::UsesResetMap(supervisor.policy().config().condition);

  SimulationResult result;
  auto& columns = result.series.columns;
  columns.push_back("t");
  AddColumns(columns, "x", n);
  AddColumns(columns, "x_hat", n);
  AddColumns(columns, "x_sigma", n);
  AddColumns(columns, "v", n);
  for (const char* c : {"mode", "inside", "phase", "cycle", "e", "e_hat", "e_tilde", "z", "V", "bounded", "bound",
                        "budget_left"}) {
    columns.emplace_back(c);
  }
  result.series.values.reserve(static_cast<std::size_t>(ticks / config.record_every + 2) * columns.size());

  Metrics& m = result.metrics;
  m.upper_bound = supervisor.policy().UpperBound();
  m.threshold = supervisor.policy().Threshold();
  PeakRms e_acc, e_hat_acc, e_tilde_acc, z_acc;

  Vec x = x0, v = Vec::Zero(n), velocity = Vec::Zero(n), f(n);
  supervisor.Reset(0.0, x_hat0);
  CrossingList crossings;
  bool inside = true;
  bool have_velocity = false;
  std::vector<Cycle>& cycles = result.cycles;
  // Per-tick values and events for the cycle analysis after the run.
  std::vector<Crossing> all_crossings;
  struct Plan {
    double start_s, max_dwell_s, min_dwell_s;
  };
  std::vector<Plan> plans;
  std::vector<double> tick_value_at_exit, tick_bounded;
  std::vector<unsigned char> tick_outside, tick_on_path;
  tick_value_at_exit.reserve(static_cast<std::size_t>(ticks + 1));
  tick_bounded.reserve(static_cast<std::size_t>(ticks + 1));
  tick_outside.reserve(static_cast<std::size_t>(ticks + 1));
  tick_on_path.reserve(static_cast<std::size_t>(ticks + 1));

  long sensor_countdown = 1, record_countdown = 1;  // tick 0 is sampled and recorded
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

    if (s.excursion_began) plans.push_back({s.excursion_start_s, s.max_dwell_s, s.min_dwell_s});

    // True errors: e = x − x_σ (4-1), ê = x̂ − x_σ (3-3)/(4-2), ẽ = x − x̂ (3-4)/(4-3), z = [ê; ẽ].
    const double e = Distance(x, s.x_sigma);
    const double e_hat = Distance(s.x_hat, s.x_sigma);
    const double e_tilde = Distance(x, s.x_hat);
    const double z = std::sqrt(e_hat * e_hat + e_tilde * e_tilde);
    const double V = 0.5 * z * z;  // (3-13)-(3-15)
    const double bounded = chapter3 ? V : e;
    e_acc.Add(e);
    e_hat_acc.Add(e_hat);
    e_tilde_acc.Add(e_tilde);
    z_acc.Add(z);
    m.peak_V = std::max(m.peak_V, V);
    tick_value_at_exit.push_back(chapter3 ? V : e_hat);
    tick_bounded.push_back(bounded);
    tick_outside.push_back(static_cast<unsigned char>(!inside));
    tick_on_path.push_back(static_cast<unsigned char>(s.phase == planning::SwitchingPhase::kU2));

    if (--record_countdown == 0) {
      record_countdown = config.record_every;
      double row[1 + 4 * kMaxStateDim + 12];
      double* cell = row;
      *cell++ = t;
      for (const Vec* vec : std::initializer_list<const Vec*>{&x, &s.x_hat, &s.x_sigma, &v}) {
        cell = std::copy_n(vec->data(), n, cell);
      }
      for (double value : {static_cast<double>(s.mode == supervisor::Mode::kDenied), static_cast<double>(inside),
                           static_cast<double>(s.phase), static_cast<double>(s.cycle), e, e_hat, e_tilde, z, V,
                           bounded, s.worst_case_bound, s.budget_left_s}) {
        *cell++ = value;
      }
      result.series.values.insert(result.series.values.end(), row, cell);
    }
    if (k == ticks) break;

    // Plant over [t, t + T] with the command and disturbance held (zero-order hold).
    const Vec& d = disturbance.At(t);
    crossings.clear();
    plant.Advance(x, t, t + T, v, d, crossings);
    m.crossing_overflow = m.crossing_overflow || crossings.overflowed;
    for (std::size_t i = 0; i < crossings.size; ++i) {
      all_crossings.push_back(crossings.items[i]);
      inside = crossings.items[i].entering;
    }
    // Odometry for the next tick: the velocity the plant had over the last period.
    if (config.odometry.enabled) {
      plant_drift.Evaluate(x, t + T, f);
      velocity = f + v + d;
      have_velocity = true;
    }
  }

  m.ticks = ticks + 1;
  m.simulated_s = static_cast<double>(ticks) * T;
  m.peak_e = e_acc.peak, m.rms_e = e_acc.Rms(m.ticks);
  m.peak_e_hat = e_hat_acc.peak, m.rms_e_hat = e_hat_acc.Rms(m.ticks);
  m.peak_e_tilde = e_tilde_acc.peak, m.rms_e_tilde = e_tilde_acc.Rms(m.ticks);
  m.peak_z = z_acc.peak, m.rms_z = z_acc.Rms(m.ticks);

  // Physical spells outside F: [exit, entry) from the localised crossings.
  struct Spell {
    double exit_s, entry_s;  // entry_s < 0: never came back
  };
  std::vector<Spell> spells;
  for (const Crossing& c : all_crossings) {
    if (!c.entering) {
      spells.push_back({c.time_s, -1.0});
    } else if (!spells.empty() && spells.back().entry_s < 0.0) {
      spells.back().entry_s = c.time_s;
    }
  }
  const auto tick_of = [&](double time_s) {
    return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::ceil(time_s / T - 1e-9)), 0, ticks);
  };
  // A cycle is one planned excursion. Its spell is the longest spell outside F
  // whose exit lies in the excursion's window (from its start, less the
  // supervisor's detection lag, to the next start); short grazes of the
  // boundary around the exit are ignored. Detection lags by at most one
  // feedback timeout plus a tick.
  const double lag = supervisor.config().feedback_timeout_s + T;
  for (std::size_t i = 0; i < plans.size(); ++i) {
    Cycle c;
    c.index = static_cast<int>(i);
    c.excursion_start_s = plans[i].start_s;
    c.planned_max_dwell_s = plans[i].max_dwell_s;
    c.planned_min_dwell_s = plans[i].min_dwell_s;
    const double window_begin = plans[i].start_s - lag;
    const double window_end = i + 1 < plans.size() ? plans[i + 1].start_s - lag : m.simulated_s + 1.0;
    const Spell* best = nullptr;
    for (const Spell& spell : spells) {
      if (spell.exit_s < window_begin || spell.exit_s >= window_end) continue;
      const double length = (spell.entry_s < 0.0 ? m.simulated_s : spell.entry_s) - spell.exit_s;
      const double best_length = best ? (best->entry_s < 0.0 ? m.simulated_s : best->entry_s) - best->exit_s : -1.0;
      if (length > best_length) best = &spell;
    }
    const double deadline = c.excursion_start_s + c.planned_max_dwell_s;
    if (best != nullptr) {
      c.exit_s = best->exit_s;
      c.entry_s = best->entry_s;
      c.actual_outside_s = best->entry_s < 0.0 ? 0.0 : best->entry_s - best->exit_s;
      c.value_at_exit = tick_value_at_exit[static_cast<std::size_t>(tick_of(best->exit_s))];
      c.threshold_violated = check_threshold && c.value_at_exit > m.threshold * (1.0 + 1e-9);
      c.late = best->entry_s < 0.0 ? m.simulated_s > deadline + 1e-9 : best->entry_s > deadline + 1e-9;
    }
    const std::int64_t k0 = tick_of(std::max(0.0, window_begin));
    const std::int64_t k1 = i + 1 < plans.size() ? tick_of(window_end) : ticks + 1;
    for (std::int64_t k = k0; k < k1; ++k) {
      const auto idx = static_cast<std::size_t>(k);
      if (tick_on_path[idx]) c.time_on_path_s += T;
      if (!tick_outside[idx]) continue;
      c.peak_outside = std::max(c.peak_outside, tick_bounded[idx]);
      if (tick_bounded[idx] > m.upper_bound) {
        ++m.bound_violation_ticks;
        c.bound_violated = true;
      }
    }
    m.peak_bounded_value = std::max(m.peak_bounded_value, c.peak_outside);
    cycles.push_back(c);
  }
  // Time inside before each cycle's exit: from the previous cycle's re-entry (or 0).
  for (std::size_t i = 0; i < cycles.size(); ++i) {
    const double since = i == 0 ? 0.0 : cycles[i - 1].entry_s;
    cycles[i].inside_start_s = since;
    if (cycles[i].exit_s >= 0.0 && since >= 0.0) cycles[i].actual_inside_s = cycles[i].exit_s - since;
  }
  double sum_max = 0, sum_min = 0, sum_out = 0, sum_in = 0, total_on_path = 0, sum_max_completed = 0;
  for (const Cycle& c : cycles) {
    m.late_reentries += c.late ? 1 : 0;
    m.min_dwell_shortfalls += c.exit_s >= 0.0 && c.actual_inside_s < c.planned_min_dwell_s ? 1 : 0;
    m.threshold_violations += c.threshold_violated ? 1 : 0;
    m.bound_violation_cycles += c.bound_violated ? 1 : 0;
    sum_max += c.planned_max_dwell_s;
    sum_min += c.planned_min_dwell_s;
    if (c.entry_s >= 0.0) {
      sum_max_completed += c.planned_max_dwell_s;
      total_on_path += c.time_on_path_s;
      ++m.cycles;
      sum_out += c.actual_outside_s;
      sum_in += c.actual_inside_s;
    }
  }
  if (!cycles.empty()) {
    const auto n_planned = static_cast<double>(cycles.size());
    m.mean_max_dwell_s = sum_max / n_planned;
    m.mean_min_dwell_s = sum_min / n_planned;
    m.planned_outside_inside_ratio = m.mean_min_dwell_s > 0 ? m.mean_max_dwell_s / m.mean_min_dwell_s : 0.0;
    m.path_share_of_max_dwell = sum_max_completed > 0 ? total_on_path / sum_max_completed : 0.0;
  }
  if (m.cycles > 0) {
    m.mean_outside_s = sum_out / m.cycles;
    m.mean_inside_s = sum_in / m.cycles;
    m.time_outside_inside_ratio = sum_in > 0 ? sum_out / sum_in : 0.0;
  }
  m.peak_over_bound = m.upper_bound > 0 ? m.peak_bounded_value / m.upper_bound : 0.0;
  return result;
}

}  // namespace dwell::sim
