// The practical floor for the numpy comparison: the ch3-sim closed loop (§3.6)
// written as plain hand-fused C++, a line-by-line translation of
// bench/ch3_sim_numpy.py with fixed-size 3-vectors, no virtual calls, no
// runtime dimension and nothing dwell's seams add (no crossing localisation
// beyond linear interpolation, no per-tick metrics beyond peak V).
//
// It is not part of dwell and nothing uses it: it answers "how fast can this
// arithmetic go at all", so bench/compare_numpy.py can report dwell against
// numpy *and* against the fastest code a user could write by hand for this one
// scenario (bench/README.md, "The floor"). Same compiler flags as dwell
// (-ffp-contract=off, no -march), same random engine (Boost's mt19937_64 and
// uniform_real_distribution, 3 draws per tick inside the loop), the same
// recording of one row per tick (19 doubles) and the same timed region as the
// numpy script's simulate(): allocation, loop and metrics.

#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/uniform_real_distribution.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace {

using V2 = Eigen::Vector2d;
using V3 = Eigen::Vector3d;

// ---- scenario ch3-sim (values as bench/ch3_sim_numpy.py) -----------------------
constexpr double kA = 0.5;          // f(x) = A x, A = 0.5 I3
constexpr double kLipschitz = 0.5;  // ‖A‖₂
constexpr double kK1 = 3.0;         // (3-10)
constexpr double kK2 = 3.0;         // (3-6)
constexpr double kDisturbanceHigh = 0.06;
constexpr double kDBarComponent = 0.06;
constexpr double kVM = 0.2025, kVT = 1e-4;
constexpr double kPeriodS = 1e-3;
constexpr double kRegionRadiusM = 1.0;
constexpr double kPathRadiusM = 2.0;
constexpr double kOmega = std::numbers::pi / 5.0;
constexpr double kWeights[4] = {0.0, 0.3, 0.4, 0.3};
constexpr double kAlphaS = 0.05;  // minimum inside duration (Remark 3.3)
constexpr double kTimeoutS = 1.5 * kPeriodS;
constexpr double kLambdaS = 2.0 * std::min(kK1, kK2 - kLipschitz);  // (3-20)
constexpr double kLambdaU = 2.0 * kLipschitz + 1.0;                 // (3-19)
const double kCushionM = 2.0 * std::sqrt(kVM);
const double kDelta = 0.5 * (0.06 * std::sqrt(3.0)) * (0.06 * std::sqrt(3.0));  // δ = d̄₂²/2 (3-19)

enum Phase { kIdle, kInside, kAwaitingExit, kU0, kU1, kU2, kU3, kAtCushion };
enum ScheduleMode { kScheduleIdle, kScheduleInside, kScheduleExcursion };

double MinDwell(double V) { return V <= kVT ? 0.0 : std::log(V / kVT) / kLambdaS; }  // (3-16)

double MaxDwell(double V) {  // (3-17)
  return V >= kVM ? 0.0 : std::log1p(kLambdaU * (kVM - V) / (kLambdaU * V + kDelta)) / kLambdaU;
}

double WorstCaseBound(double V0, double tau) {  // (3-22)
  return V0 * std::exp(kLambdaU * tau) + kDelta * std::expm1(kLambdaU * tau) / kLambdaU;
}

double SmootherStep(double r) {  // (3-23)
  r = std::clamp(r, 0.0, 1.0);
  return r * r * r * (r * (6.0 * r - 15.0) + 10.0);
}

double SmootherStepSlope(double r) {
  if (r <= 0.0 || r >= 1.0) return 0.0;
  const double s = r * (r - 1.0);
  return 30.0 * s * s;
}

/// H(S, q, r) = S q + (1 − S) r and its time derivative (3-24).
void Blend(double rho, double rho_rate, const V3& q, const V3& q_dot, const V3& r, const V3& r_dot, V3& x, V3& x_dot) {
  const double s = SmootherStep(rho);
  const double s_rate = SmootherStepSlope(rho) * rho_rate;
  x = s * q + (1.0 - s) * r;
  x_dot = s_rate * (q - r) + s * q_dot + (1.0 - s) * r_dot;
}

V2 Tangential(const V2& u_hat, double scale, const V2& u_dot) { return scale * (u_dot - u_hat * u_hat.dot(u_dot)); }

struct ReferencePoints {
  V3 g, g_dot, x_b, x_b_dot, x_eps, x_eps_dot;  // x_int = x_b
};

void EvaluateReferencePoints(double t, ReferencePoints& p) {
  const double c = std::cos(kOmega * t), s = std::sin(kOmega * t);
  p.g = V3(kPathRadiusM * c, kPathRadiusM * s, 0.0);
  p.g_dot = V3(-kPathRadiusM * kOmega * s, kPathRadiusM * kOmega * c, 0.0);
  const V2 u = p.g.head<2>();
  const double nu = std::sqrt(u.dot(u));
  const V2 u_hat = u / nu;
  p.x_b = p.g;
  p.x_b_dot = p.g_dot;
  p.x_b.head<2>() = kRegionRadiusM * u_hat;
  p.x_b_dot.head<2>() = Tangential(u_hat, kRegionRadiusM / nu, p.g_dot.head<2>());
  const V2 ub = p.x_b.head<2>();
  const double nb = std::sqrt(ub.dot(ub));
  const V2 ub_hat = ub / nb;
  p.x_eps = p.x_b;
  p.x_eps_dot = p.x_b_dot;
  p.x_eps.head<2>() += -kCushionM * ub_hat;  // (4-16)
  p.x_eps_dot.head<2>() += Tangential(ub_hat, -kCushionM / nb, p.x_b_dot.head<2>());
}

struct Schedule {
  ScheduleMode mode = kScheduleIdle;
  double inside_start_s = 0.0, inside_duration_s = 0.0;
  double bounds[5] = {0, 0, 0, 0, 0};
};

/// x_σ, ẋ_σ and the phase at t (3-24).
Phase EvaluateTrajectory(double t, const Schedule& schedule, V3& x, V3& x_dot) {
  ReferencePoints p;
  EvaluateReferencePoints(t, p);
  if (schedule.mode == kScheduleIdle) {
    x = p.x_eps, x_dot = p.x_eps_dot;
    return kIdle;
  }
  if (schedule.mode == kScheduleInside) {
    const double elapsed = std::max(t - schedule.inside_start_s, 0.0);
    if (!(elapsed < schedule.inside_duration_s)) {
      x = p.x_b, x_dot = p.x_b_dot;
      return kAwaitingExit;
    }
    const double rate = 1.0 / schedule.inside_duration_s;
    Blend(elapsed * rate, rate, p.x_b, p.x_b_dot, p.x_eps, p.x_eps_dot, x, x_dot);
    return kInside;
  }
  const double* b = schedule.bounds;
  const double tc = std::max(t, b[0]);
  if (!(tc < b[4])) {
    x = p.x_eps, x_dot = p.x_eps_dot;
    return kAtCushion;
  }
  int j = 3;
  while (tc < b[j]) --j;
  const double span = 1.0 / (b[j + 1] - b[j]);
  const double rho = std::min((tc - b[j]) * span, 1.0);
  const double rate = t < b[0] ? 0.0 : span;
  switch (j) {
    case 0: x = p.x_b, x_dot = p.x_b_dot; return kU0;
    case 1: Blend(rho, rate, p.g, p.g_dot, p.x_b, p.x_b_dot, x, x_dot); return kU1;
    case 2: x = p.g, x_dot = p.g_dot; return kU2;
    default: Blend(rho, rate, p.x_eps, p.x_eps_dot, p.g, p.g_dot, x, x_dot); return kU3;
  }
}

/// One RK4 step of ẋ = A x + u with u held ((3-1), (3-5), (3-7)).
V3 Rk4Held(const V3& x, const V3& u, double h) {
  const V3 k1 = kA * x + u;
  const V3 k2 = kA * (x + 0.5 * h * k1) + u;
  const V3 k3 = kA * (x + 0.5 * h * k2) + u;
  const V3 k4 = kA * (x + h * k3) + u;
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

double Norm(const V3& v) { return std::sqrt(v.dot(v)); }
double PlanarNorm(const V3& v) { return std::sqrt(v.head<2>().dot(v.head<2>())); }
double Sign(double a) { return a > 0.0 ? 1.0 : (a < 0.0 ? -1.0 : 0.0); }

struct Errors {
  double e = 0.0, e_hat = 0.0, e_tilde = 0.0;
  double V() const { return 0.5 * (e_hat * e_hat + e_tilde * e_tilde); }  // (3-13)-(3-15)
};
struct Plan {
  double max_dwell_s, min_dwell_s, start_s;
};
struct Crossing {
  double time_s;
  bool entering;
};
struct Result {
  int excursions = 0;
  double mean_max_dwell_s = 0.0, mean_min_dwell_s = 0.0, mean_outside_s = 0.0, peak_V = 0.0;
};

Result Simulate(double duration_s, unsigned long long seed) {
  constexpr int kColumns = 19;  // t, x, x_hat, x_sigma, v, mode, V, |e|, bound, budget, phase
  const long ticks = std::lround(duration_s / kPeriodS);
  boost::random::mt19937_64 rng(seed);
  boost::random::uniform_real_distribution<double> disturbance(0.0, kDisturbanceHigh);
  std::vector<double> series;
  series.reserve(static_cast<std::size_t>(ticks + 1) * kColumns);

  double cumulative[4], weight_sum = 0.0, running = 0.0;
  for (double w : kWeights) weight_sum += w;
  for (int i = 0; i < 4; ++i) cumulative[i] = (running += kWeights[i]) / weight_sum;

  V3 x(0.1, 0.2, 0.0), x_hat(0.2, 0.3, std::numbers::pi / 6.0), v_r = V3::Zero(), v_prev = V3::Zero(), y = V3::Zero();
  double estimate_time_s = 0.0, e_tilde_norm = 0.0, last_measurement_s = 0.0;
  double min_dwell_s = 0.0, max_dwell_s = 0.0, last_entry_s = 0.0, excursion_start_s = 0.0;
  bool estimator_corrected = false, feedback_mode = false, have_measurement = false, inside_pending = false;
  bool inside = true;
  Errors last_measured, at_exit;
  Schedule schedule;
  std::vector<Plan> plans;
  std::vector<Crossing> crossings;
  Result result;

  for (long k = 0; k <= ticks; ++k) {
    const double t = static_cast<double>(k) * kPeriodS;
    const double w = PlanarNorm(x) - kRegionRadiusM;
    const bool measured = w <= 0.0;

    // 1. x̂ over the last period, command (and v_r) held: (3-5) in F, (3-7) outside.
    if (t > estimate_time_s) {
      x_hat = Rk4Held(x_hat, estimator_corrected ? V3(v_prev + v_r) : v_prev, t - estimate_time_s);
      estimate_time_s = t;
    }
    // 2. measurement: observer correction (3-6).
    if (measured) {
      y = x;
      have_measurement = true;
      last_measurement_s = t;
      estimator_corrected = true;
      const V3 e_tilde = y - x_hat;
      e_tilde_norm = Norm(e_tilde);
      v_r = kK2 * e_tilde + kDBarComponent * V3(Sign(e_tilde[0]), Sign(e_tilde[1]), Sign(e_tilde[2]));
    } else {
      estimator_corrected = false;
      v_r = V3::Zero();
    }
    V3 x_sigma, x_sigma_dot;
    Phase phase = EvaluateTrajectory(t, schedule, x_sigma, x_sigma_dot);
    if (measured) last_measured = {Norm(y - x_sigma), Norm(x_hat - x_sigma), e_tilde_norm};
    // 3. mode; at entry the minimum dwell (3-16).
    const bool feedback = have_measurement && t - last_measurement_s <= kTimeoutS;
    const bool entered = feedback && !feedback_mode;
    feedback_mode = feedback;
    if (entered) {
      last_entry_s = t;
      min_dwell_s = MinDwell(last_measured.V());
      inside_pending = true;
    }
    // 4. planner; at exit the maximum dwell (3-17).
    bool begin = false, replanned = false;
    Errors begin_errors;
    double begin_already_s = 0.0;
    if (inside_pending && feedback && (phase == kAtCushion || phase == kIdle)) {
      replanned = true;
      schedule.mode = kScheduleInside;
      schedule.inside_start_s = t;
      schedule.inside_duration_s = std::max(std::max(0.0, min_dwell_s - (t - last_entry_s)), kAlphaS);
      inside_pending = false;
    } else if (phase == kAwaitingExit && feedback && measured) {
      const Errors now{Norm(y - x_sigma), Norm(x_hat - x_sigma), e_tilde_norm};
      if (now.V() <= kVT) begin = true, begin_errors = now;
    } else if (!feedback && (phase == kInside || phase == kAwaitingExit)) {
      inside_pending = false;
      begin = true, begin_errors = last_measured, begin_already_s = t - last_measurement_s;
    }
    if (begin) {
      const double budget_s = MaxDwell(begin_errors.V()) - begin_already_s;
      const double dt_u = std::max(budget_s, 1e-6);
      schedule.mode = kScheduleExcursion;
      schedule.bounds[0] = t;
      for (int i = 0; i < 3; ++i) schedule.bounds[1 + i] = t + cumulative[i] * dt_u;
      schedule.bounds[4] = t + dt_u;
      max_dwell_s = budget_s;
      at_exit = begin_errors;
      excursion_start_s = t - begin_already_s;
      plans.push_back({budget_s, min_dwell_s, excursion_start_s});
      replanned = true;
    }
    if (replanned) phase = EvaluateTrajectory(t, schedule, x_sigma, x_sigma_dot);
    // 5. controller (3-10).
    const V3 e_hat_vec = x_hat - x_sigma;
    V3 v = x_sigma_dot - kA * x_hat - kK1 * e_hat_vec;
    if (estimator_corrected) v -= v_r;
    v_prev = v;
    // 6. status: budget left and the bound, (3-22) while denied.
    const double e_hat = Norm(e_hat_vec);
    const double e_tilde_status = measured ? e_tilde_norm : last_measured.e_tilde;
    const double V_estimated = 0.5 * (e_hat * e_hat + e_tilde_status * e_tilde_status);
    double budget_left_s = 0.0, bound = V_estimated;
    if (schedule.mode == kScheduleExcursion && !(feedback && phase == kAtCushion)) {
      const double elapsed_s = t - excursion_start_s;
      budget_left_s = max_dwell_s - elapsed_s;
      if (!feedback) bound = WorstCaseBound(at_exit.V(), elapsed_s);
    } else {
      budget_left_s = std::max(0.0, min_dwell_s - (t - last_entry_s));
    }

    // Simulator: true errors and the recorded row.
    const double e_true = Norm(x - x_sigma);
    const double e_tilde_true = Norm(x - x_hat);
    const double V = 0.5 * (e_hat * e_hat + e_tilde_true * e_tilde_true);
    result.peak_V = std::max(result.peak_V, V);
    series.push_back(t);
    for (const V3* vec : {&x, &x_hat, &x_sigma, &v}) {
      for (int i = 0; i < 3; ++i) series.push_back((*vec)[i]);
    }
    for (double value : {feedback ? 0.0 : 1.0, V, e_true, bound, budget_left_s, static_cast<double>(phase)}) {
      series.push_back(value);
    }
    if (k == ticks) break;

    // Plant over [t, t + T], v and d held (3-1); crossings interpolated linearly.
    const V3 d(disturbance(rng), disturbance(rng), disturbance(rng));
    x = Rk4Held(x, v + d, kPeriodS);
    const double w_next = PlanarNorm(x) - kRegionRadiusM;
    if ((w_next <= 0.0) != inside) {
      crossings.push_back({t + kPeriodS * (w != w_next ? w / (w - w_next) : 1.0), w_next <= 0.0});
      inside = w_next <= 0.0;
    }
  }

  // Per excursion, the longest spell outside F whose exit lies in its window (as the numpy script).
  std::vector<std::pair<double, double>> spells;
  double exit_s = -1.0;
  for (const Crossing& c : crossings) {
    if (!c.entering) {
      exit_s = c.time_s;
    } else if (exit_s >= 0.0) {
      spells.emplace_back(exit_s, c.time_s);
      exit_s = -1.0;
    }
  }
  const double lag_s = kTimeoutS + kPeriodS;
  double sum_outside = 0.0;
  int with_spell = 0;
  for (std::size_t i = 0; i < plans.size(); ++i) {
    const double lo = plans[i].start_s - lag_s;
    const double hi = i + 1 < plans.size() ? plans[i + 1].start_s - lag_s : std::numeric_limits<double>::infinity();
    double longest = -1.0;
    for (const auto& [a, b] : spells) {
      if (lo <= a && a < hi) longest = std::max(longest, b - a);
    }
    if (longest >= 0.0) sum_outside += longest, ++with_spell;
  }
  result.excursions = static_cast<int>(plans.size());
  for (const Plan& p : plans) {
    result.mean_max_dwell_s += p.max_dwell_s / static_cast<double>(plans.size());
    result.mean_min_dwell_s += p.min_dwell_s / static_cast<double>(plans.size());
  }
  result.mean_outside_s = with_spell > 0 ? sum_outside / with_spell : 0.0;
  benchmark::DoNotOptimize(series.data());
  return result;
}

void BM_PlainLoop(benchmark::State& state) {
  constexpr double kDurationS = 30.0;
  Result result;
  double simulated_s = 0.0;
  for (auto _ : state) {
    result = Simulate(kDurationS, 1);
    simulated_s += kDurationS;
    benchmark::ClobberMemory();
  }
  state.counters["sim_s_per_s"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
  state.counters["excursions"] = result.excursions;
  state.counters["mean_max_dwell_s"] = result.mean_max_dwell_s;
  state.counters["mean_min_dwell_s"] = result.mean_min_dwell_s;
  state.counters["mean_outside_s"] = result.mean_outside_s;
  state.counters["peak_V"] = result.peak_V;
}
BENCHMARK(BM_PlainLoop)->Name("BM_PlainLoop/ch3_sim")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
