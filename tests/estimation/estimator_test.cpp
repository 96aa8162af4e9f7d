// Laws of the switched estimator, each checked in a closed loop against a true
// plant ẋ = f(x, t) + v + d, ‖d‖ <= d̄ (3-1), integrated independently
// (adaptive Dormand–Prince, test_support.hpp), the estimator running at a tick
// of period T with its inputs held over the tick, as on a robot.
#include "dwell/estimation/estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <ostream>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "dwell/error.hpp"
#include "dwell/estimation/update_laws.hpp"
#include "dwell/models/dynamics.hpp"
#include "dwell/models/input_map.hpp"
#include "dwell/theory/dwell_time.hpp"
#include "test_support.hpp"
#include "../support/test_helpers.hpp"

namespace dwell::estimation {
namespace {

using testing::Adversarial;
using testing::LinearTestDrift;
using testing::PlantTick;
using testing::SineDrift;
using testing::UniformInBall;
using testing::Vec3;
using testing::ZeroTestDrift;

constexpr double kPeriod = 0.01;                   // 100 Hz supervisor tick
const double kDBar = 0.06 * std::sqrt(3.0);        // §3.6: d_i ∈ [0, 0.06] ⇒ ‖d‖ <= 0.06√3
constexpr double kGain = 3.0;                      // §3.6: k2 = 3 I3
constexpr double kEpsilon = 0.02;                  // §4.6: ε = 0.02

Vec Command(double t) { return Vec3(0.3 * std::cos(t), 0.3 * std::sin(t), 0.1); }

enum class DisturbanceKind { kRandom, kAdversarial };

/// One run of the loop. `measured(k)` says whether tick k has a measurement.
struct LoopRun {
  std::vector<double> time_s;
  std::vector<double> error_norm;  ///< ‖x(t_k) − x̂(t_k)‖ at the start of tick k, before its correction
  std::vector<EstimatorState> states;
};

LoopRun Simulate(const Estimator& estimator, const models::Drift& plant, Vec x, const Vec& x_hat0, int ticks,
             DisturbanceKind kind, const std::function<bool(int)>& measured, std::uint64_t seed = 7,
             bool with_odometry = false) {
  std::mt19937_64 rng(seed);
  EstimatorState state = estimator.MakeState(0.0, x_hat0);
  LoopRun run;
  for (int k = 0; k <= ticks; ++k) {
    const double t = k * kPeriod;
    const Vec e_tilde = x - state.x_hat;
    run.time_s.push_back(t);
    run.error_norm.push_back(e_tilde.norm());
    if (k == ticks) break;
    const Vec v = Command(t);
    const Vec d = kind == DisturbanceKind::kRandom ? UniformInBall(rng, 3, kDBar) : Adversarial(e_tilde, kDBar);
    // On-board odometry: the true velocity at the tick's start (exact for a plant without drift).
    Vec f_true;
    plant.Evaluate(x, t, f_true);
    const Vec odometry = f_true + v + d;
    const std::optional<Vec> measurement = measured(k) ? std::optional<Vec>(x) : std::nullopt;
    const auto status = estimator.Step(state, t, kPeriod, measurement,
                                       with_odometry ? std::optional<Vec>(odometry) : std::nullopt, v);
    EXPECT_TRUE(status.clean()) << "tick " << k;
    run.states.push_back(state);
    PlantTick(plant, t, kPeriod, v, d, x);
  }
  return run;
}

std::shared_ptr<const models::Drift> Section36Drift() {
  return std::make_shared<LinearTestDrift>(Mat::Identity(3, 3) * 0.5);  // §3.6: f = A x, A = 0.5 I3
}

const Vec kX0 = Vec3(0.1, 0.2, 0.0);              // §3.6 initial state
const Vec kXHat0 = Vec3(0.2, 0.3, M_PI / 6.0);    // §3.6 initial estimate

// ---------------------------------------------------------------------------
// Observer: exponential decay while feedback is available
// ---------------------------------------------------------------------------

struct ObserverCase {
  const char* name;
  bool sine_drift;
  DisturbanceKind disturbance;
};

void PrintTo(const ObserverCase& c, std::ostream* os) { *os << c.name; }

class ObserverDecay : public ::testing::TestWithParam<ObserverCase> {};

// GIVEN the sliding-mode observer (3-5)/(3-6) with k2 = k I, sampled at T,
// WHEN feedback is available at every tick,
// THEN ‖ẽ(t)‖ <= ‖ẽ(0)‖ e^{-(k - c) t} + B for all t, (3-19)/(4-13), and ‖ẽ‖ ends inside B, where
//   B = 2√n d̄ T / (1 − c√n T)
// is the chattering band of the sampled sgn: per component, a tick moves ẽ_i by
// T(−k ẽ_i − d̄ sgn ẽ_i + Δf_i + d_i) with |Δf_i| <= c√n max|ẽ_j| and |d_i| <= d̄,
// so once |ẽ_i| <= b it stays there if b >= T(2d̄ + c√n b) (and k >= c√n, kT <= 1).
// B is of order d̄ T (here 3.6e-3 m with d̄ = 0.104, T = 0.01); a continuous-time
// sgn would give B = 0. Between samples ẽ may leave the band by O(T²); we
// assert 1.1 B.
TEST_P(ObserverDecay, SlidingModeDecaysAtKMinusCUpToTheSamplingBand) {
  const ObserverCase& param = GetParam();
  const std::shared_ptr<const models::Drift> drift =
      param.sine_drift ? std::shared_ptr<const models::Drift>(std::make_shared<SineDrift>(3, 0.5)) : Section36Drift();
  const Estimator estimator(drift, {}, RobustifyingTerm::SlidingMode(3, kGain, kDBar));
  const double c = drift->LipschitzConstant(), n = 3.0;
  const double rate = kGain - c;  // λ_ẽ = k̲ − c (4-13); V2 decays at 2(k2 − c) (3-19)
  const double band = 2.0 * std::sqrt(n) * kDBar * kPeriod / (1.0 - c * std::sqrt(n) * kPeriod);

  const LoopRun run = Simulate(estimator, *drift, kX0, kXHat0, 600, param.disturbance, [](int) { return true; });
  const double e0 = run.error_norm.front();
  double tail_max = 0.0;
  for (std::size_t k = 0; k < run.time_s.size(); ++k) {
    const double envelope = e0 * std::exp(-rate * run.time_s[k]) + 1.1 * band;
    ASSERT_LE(run.error_norm[k], envelope) << param.name << " t = " << run.time_s[k];
    if (run.time_s[k] >= 5.0) tail_max = std::max(tail_max, run.error_norm[k]);
  }
  EXPECT_LE(tail_max, 1.1 * band) << param.name;
  // The band is real (sampled sgn chatters), not an artefact of a loose bound.
  EXPECT_GT(tail_max, 0.1 * kDBar * kPeriod) << param.name;
}

// GIVEN the high-gain observer v_r = (k + d̄²/ε) ẽ (footnote 1 of ch. 3),
// THEN ‖ẽ‖² <= ‖ẽ(0)‖² e^{-2λt} + (ε/(4λ))(1 − e^{-2λt}), λ = k − c: from
// V̇ <= −2λV − (d̄²/ε)‖ẽ‖² + d̄‖ẽ‖ <= −2λV + ε/4. Sampling at T perturbs this by
// O(d̄ T); we allow 2√n d̄ T on the norm.
TEST_P(ObserverDecay, HighGainIsUltimatelyBoundedBySqrtEpsilonOver4Lambda) {
  const ObserverCase& param = GetParam();
  const std::shared_ptr<const models::Drift> drift =
      param.sine_drift ? std::shared_ptr<const models::Drift>(std::make_shared<SineDrift>(3, 0.5)) : Section36Drift();
  const Estimator estimator(drift, {}, RobustifyingTerm::HighGain(3, kGain, kDBar, kEpsilon));
  const double lambda = kGain - drift->LipschitzConstant();
  const double ultimate_sq = kEpsilon / (4.0 * lambda);
  const double slack = 2.0 * std::sqrt(3.0) * kDBar * kPeriod;

  const LoopRun run = Simulate(estimator, *drift, kX0, kXHat0, 600, param.disturbance, [](int) { return true; });
  const double e0 = run.error_norm.front();
  for (std::size_t k = 0; k < run.time_s.size(); ++k) {
    const double decay = std::exp(-2.0 * lambda * run.time_s[k]);
    const double bound = std::sqrt(e0 * e0 * decay + ultimate_sq * (1.0 - decay)) + slack;
    ASSERT_LE(run.error_norm[k], bound) << param.name << " t = " << run.time_s[k];
  }
  EXPECT_LE(run.error_norm.back(), std::sqrt(ultimate_sq) + slack) << param.name;
}

INSTANTIATE_TEST_SUITE_P(Drifts, ObserverDecay,
                         ::testing::Values(ObserverCase{"linear_random", false, DisturbanceKind::kRandom},
                                           ObserverCase{"linear_adversarial", false, DisturbanceKind::kAdversarial},
                                           ObserverCase{"sine_random", true, DisturbanceKind::kRandom},
                                           ObserverCase{"sine_adversarial", true, DisturbanceKind::kAdversarial}),
                         [](const auto& test_info) { return std::string(test_info.param.name); });

TEST(ObserverDecay, BothFormsConvergeAndSlidingModeEndsCloser) {
  // Under the worst disturbance the high-gain form settles near d̄/(k + d̄²/ε − c)
  // (a continuous term cannot reject d), the sliding mode inside its O(d̄ T) band.
  const auto drift = Section36Drift();
  const Estimator sliding(drift, {}, RobustifyingTerm::SlidingMode(3, kGain, kDBar));
  const Estimator high_gain(drift, {}, RobustifyingTerm::HighGain(3, kGain, kDBar, kEpsilon));
  const auto always = [](int) { return true; };
  const LoopRun a = Simulate(sliding, *drift, kX0, kXHat0, 600, DisturbanceKind::kAdversarial, always);
  const LoopRun b = Simulate(high_gain, *drift, kX0, kXHat0, 600, DisturbanceKind::kAdversarial, always);
  EXPECT_LT(a.error_norm.back(), 0.02 * a.error_norm.front());
  EXPECT_LT(b.error_norm.back(), 0.1 * b.error_norm.front());
  EXPECT_LT(a.error_norm.back(), b.error_norm.back());
  const double high_gain_rest = kDBar / (kGain + kDBar * kDBar / kEpsilon - 0.5);
  EXPECT_NEAR(b.error_norm.back(), high_gain_rest, 0.1 * high_gain_rest);
}

// ---------------------------------------------------------------------------
// Predictor: growth bounded by (3-22) / (4-15)
// ---------------------------------------------------------------------------

struct PredictorCase {
  const char* name;
  bool sine_drift;
  double c;
  DisturbanceKind disturbance;
};

void PrintTo(const PredictorCase& c, std::ostream* os) { *os << c.name; }

class PredictorGrowth : public ::testing::TestWithParam<PredictorCase> {};

// GIVEN no feedback after t = 0 (the predictor (3-7)/(4-18) p = u, exact model),
// THEN V2 = ½‖ẽ‖² stays below (3-22): (V2(0) + d̄²/(2λ_u)) e^{λ_u t} − d̄²/(2λ_u),
// λ_u = 2c + 1, and ‖ẽ‖ below (4-15) (with V_ẽ = ½‖ẽ‖², see docs/FIDELITY.md).
TEST_P(PredictorGrowth, StaysBelowTheoremBounds) {
  const PredictorCase& param = GetParam();
  std::shared_ptr<const models::Drift> drift;
  if (param.sine_drift) {
    drift = std::make_shared<SineDrift>(3, param.c);
  } else {
    drift = std::make_shared<LinearTestDrift>(Mat::Identity(3, 3) * param.c);
  }
  const Estimator estimator(drift, {}, RobustifyingTerm::SlidingMode(3, kGain, kDBar));
  const LoopRun run =
      Simulate(estimator, *drift, kX0, kXHat0, 400, param.disturbance, [](int) { return false; });
  const double e0 = run.error_norm.front();
  const double lambda_u = 2.0 * param.c + 1.0;  // (3-19)
  const auto rates = theory::Sec45RatesFromGains(1.0, kGain, param.c, kDBar);
  for (std::size_t k = 0; k < run.time_s.size(); ++k) {
    const double t = run.time_s[k], e = run.error_norm[k];
    const double v2_bound = theory::AffineGrowthBound(lambda_u, 0.5 * kDBar * kDBar, 0.5 * e0 * e0, t);  // (3-22)
    ASSERT_LE(0.5 * e * e, v2_bound * (1.0 + 1e-12)) << param.name << " t = " << t;
    const double norm_bound = theory::Thm41ErrorBound(rates, {1e6, 0.0, e0}, t);  // (4-15)
    ASSERT_LE(e, norm_bound * (1.0 + 1e-12)) << param.name << " t = " << t;
  }
  // An expanding drift under the worst disturbance makes the error grow (a sine
  // drift may contract it: f(x) − f(x̂) need not push ẽ outward).
  if (!param.sine_drift && param.disturbance == DisturbanceKind::kAdversarial) {
    EXPECT_GT(run.error_norm.back(), 1.5 * e0);
  }
}

INSTANTIATE_TEST_SUITE_P(Drifts, PredictorGrowth,
                         ::testing::Values(PredictorCase{"linear_c05_adversarial", false, 0.5,
                                                         DisturbanceKind::kAdversarial},
                                           PredictorCase{"linear_c05_random", false, 0.5, DisturbanceKind::kRandom},
                                           PredictorCase{"sine_c1_adversarial", true, 1.0,
                                                         DisturbanceKind::kAdversarial},
                                           PredictorCase{"sine_c1_random", true, 1.0, DisturbanceKind::kRandom}),
                         [](const auto& test_info) { return std::string(test_info.param.name); });

TEST(PredictorGrowth, MatchesTheExactWorstCaseForALinearDrift) {
  // f = c x in plant and model, d = d̄ ẽ/‖ẽ‖: ẽ̇ = c ẽ + d̄ ẽ/‖ẽ‖ keeps its direction, so
  // ‖ẽ(t)‖ = (‖ẽ0‖ + d̄/c) e^{ct} − d̄/c exactly (a check of the harness itself).
  const double c = 0.5;
  const auto drift = std::make_shared<LinearTestDrift>(Mat::Identity(3, 3) * c);
  const Estimator estimator(drift, {}, RobustifyingTerm::SlidingMode(3, kGain, kDBar));
  const LoopRun run =
      Simulate(estimator, *drift, kX0, kXHat0, 300, DisturbanceKind::kAdversarial, [](int) { return false; });
  const double e0 = run.error_norm.front();
  for (std::size_t k = 0; k < run.time_s.size(); ++k) {
    const double exact = (e0 + kDBar / c) * std::exp(c * run.time_s[k]) - kDBar / c;
    ASSERT_NEAR(run.error_norm[k], exact, 1e-9 * exact) << run.time_s[k];
  }
}

// ---------------------------------------------------------------------------
// Odometry (§3.7): measured velocity replaces the model in the predictor
// ---------------------------------------------------------------------------

TEST(Odometry, ExactVelocityHoldsTheErrorWhereTheModelFails) {
  // GIVEN a single-integrator plant (f = 0) but a model that assumes f = 0.5 x,
  // WHEN feedback is lost and the true velocity f + v + d is measured on board,
  // THEN the estimate moves with the agent (ẽ frozen at its value at t = 0),
  // while the model-based predictor drifts away.
  const ZeroTestDrift plant(3);
  const Estimator estimator(Section36Drift(), {}, RobustifyingTerm::SlidingMode(3, kGain, kDBar));
  const auto never = [](int) { return false; };
  const LoopRun with = Simulate(estimator, plant, kX0, kXHat0, 300, DisturbanceKind::kRandom, never, 7, true);
  const LoopRun without = Simulate(estimator, plant, kX0, kXHat0, 300, DisturbanceKind::kRandom, never, 7, false);
  for (double e : with.error_norm) EXPECT_NEAR(e, with.error_norm.front(), 1e-12);
  EXPECT_GT(without.error_norm.back(), with.error_norm.back() + 0.3);
}

TEST(Odometry, IsIgnoredWhileTheObserverRuns) {
  const Estimator estimator(Section36Drift(), {}, RobustifyingTerm::SlidingMode(3, kGain, kDBar));
  EstimatorState a = estimator.MakeState(0.0, kXHat0), b = a;
  const Vec v = Command(0.0);
  ASSERT_TRUE(estimator.Step(a, 0.0, kPeriod, kX0, Vec3(5.0, 5.0, 5.0), v).clean());
  ASSERT_TRUE(estimator.Step(b, 0.0, kPeriod, kX0, std::nullopt, v).clean());
  EXPECT_EQ(a.x_hat, b.x_hat);
}

// ---------------------------------------------------------------------------
// Reset map (§4.3)
// ---------------------------------------------------------------------------

TEST(ResetMap, LandsTheEstimateExactlyOnTheMeasurement) {
  const Estimator estimator(Section36Drift(), {CorrectionMode::kResetMap, 4});
  EstimatorState state = estimator.MakeState(0.0, kXHat0);
  const Vec x = Vec3(0.1 + 1e-15, -0.2, 1.0 / 3.0);
  const auto status = estimator.Correct(state, 0.0, x);
  EXPECT_TRUE(status.clean());
  EXPECT_EQ(state.x_hat, x);  // bitwise: x̂ ← x
  EXPECT_TRUE(state.reset_applied);
  EXPECT_TRUE(state.entered_feedback);
  EXPECT_EQ(state.mode, FeedbackMode::kAvailable);
  EXPECT_EQ(state.e_tilde, x - kXHat0);  // the jump the reset removed
  EXPECT_EQ(state.v_r, Vec::Zero(3));
}

TEST(ResetMap, BetweenMeasuredTicksTheErrorIsOneTickOfGrowth) {
  // Reset at every measured tick, predict in between: ẽ(t_k+1) starts from 0 at
  // t_k, so ‖ẽ‖ <= (d̄/c)(e^{cT} − 1) (the growth of (3-12) p = u over one tick).
  const auto drift = Section36Drift();
  const Estimator estimator(drift, {CorrectionMode::kResetMap, 4});
  const LoopRun run =
      Simulate(estimator, *drift, kX0, kXHat0, 300, DisturbanceKind::kAdversarial, [](int) { return true; });
  const double c = 0.5, one_tick = (kDBar / c) * std::expm1(c * kPeriod);
  for (std::size_t k = 1; k < run.error_norm.size(); ++k) ASSERT_LE(run.error_norm[k], one_tick * (1 + 1e-9)) << k;
  for (const auto& state : run.states) EXPECT_TRUE(state.reset_applied);
}

TEST(ResetMap, NeedsNoRobustifyingTerm) {
  EXPECT_NO_THROW(Estimator(Section36Drift(), {CorrectionMode::kResetMap, 1}));
  EXPECT_EQ(Estimator(Section36Drift(), {CorrectionMode::kResetMap, 1}).robustifying_term(), nullptr);
}

// ---------------------------------------------------------------------------
// Switching: modes and events over a scenario
// ---------------------------------------------------------------------------

TEST(Switching, ReportsEntriesExitsAndTheLastMeasurement) {
  // GIVEN feedback for 1 s, none for 2 s, feedback again for 1 s,
  const auto drift = Section36Drift();
  const Estimator estimator(drift, {}, RobustifyingTerm::SlidingMode(3, kGain, kDBar));
  const auto window = [](int k) { return k < 100 || k >= 300; };
  const LoopRun run = Simulate(estimator, *drift, kX0, kXHat0, 400, DisturbanceKind::kAdversarial, window);
  // THEN the modes follow the measurements, with one event at each switch,
  for (int k = 0; k < 400; ++k) {
    const auto& s = run.states[static_cast<std::size_t>(k)];
    EXPECT_EQ(s.mode, window(k) ? FeedbackMode::kAvailable : FeedbackMode::kDenied) << k;
    EXPECT_EQ(s.entered_feedback, k == 0 || k == 300) << k;
    EXPECT_EQ(s.left_feedback, k == 100) << k;
    if (!window(k)) {
      EXPECT_EQ(s.v_r, Vec::Zero(3)) << k;
    }
    EXPECT_DOUBLE_EQ(*s.last_measurement_time_s, window(k) ? k * kPeriod : 99 * kPeriod) << k;
  }
  // AND the error decays in F at k − c (up to the band), grows outside, and the
  // re-entry ẽ is what the predictor let through.
  const double rate = kGain - 0.5, band = 1.1 * 2.0 * std::sqrt(3.0) * kDBar * kPeriod / (1.0 - 0.5 * std::sqrt(3.0) * kPeriod);
  EXPECT_LE(run.error_norm[100], run.error_norm[0] * std::exp(-rate * 1.0) + band);
  EXPECT_GT(run.error_norm[300], 5.0 * run.error_norm[100]);
  EXPECT_DOUBLE_EQ(run.states[300].e_tilde_norm, run.error_norm[300]);
  EXPECT_LE(run.error_norm[400], run.error_norm[300] * std::exp(-rate * 1.0) + band);
}

// ---------------------------------------------------------------------------
// Per-tick status: refusals never throw and never corrupt the state
// ---------------------------------------------------------------------------

class EstimatorStatusTest : public ::testing::Test {
 protected:
  Estimator estimator_{Section36Drift(), {}, RobustifyingTerm::SlidingMode(3, kGain, kDBar)};
  EstimatorState state_ = estimator_.MakeState(0.0, kXHat0);
};

TEST_F(EstimatorStatusTest, NonFiniteOrMisSizedMeasurementIsDroppedAsNoFeedback) {
  Vec bad = kX0;
  bad[1] = std::numeric_limits<double>::quiet_NaN();
  auto status = estimator_.Step(state_, 0.0, kPeriod, bad, std::nullopt, Command(0.0));
  EXPECT_TRUE(status.ok());
  EXPECT_TRUE(status.measurement_rejected);
  EXPECT_EQ(state_.mode, FeedbackMode::kDenied);
  EXPECT_TRUE(state_.x_hat.allFinite());
  EXPECT_FALSE(state_.last_measurement_time_s.has_value());
  status = estimator_.Correct(state_, kPeriod, Vec::Zero(2));
  EXPECT_TRUE(status.measurement_rejected);
  EXPECT_EQ(state_.mode, FeedbackMode::kDenied);
}

TEST_F(EstimatorStatusTest, NonFiniteOdometryFallsBackToTheModel) {
  EstimatorState reference = state_;
  const Vec v = Command(0.0);
  const auto status =
      estimator_.Step(state_, 0.0, kPeriod, std::nullopt, Vec3(0.0, std::numeric_limits<double>::infinity(), 0.0), v);
  EXPECT_TRUE(status.ok());
  EXPECT_TRUE(status.odometry_rejected);
  ASSERT_TRUE(estimator_.Step(reference, 0.0, kPeriod, std::nullopt, std::nullopt, v).clean());
  EXPECT_EQ(state_.x_hat, reference.x_hat);
}

TEST_F(EstimatorStatusTest, BadPeriodOrCommandChangesNothing) {
  const EstimatorState before = state_;
  for (double dt : {0.0, -0.01, std::numeric_limits<double>::quiet_NaN()}) {
    const auto status = estimator_.Step(state_, 0.0, dt, kX0, std::nullopt, Command(0.0));
    EXPECT_TRUE(status.invalid_input) << dt;
    EXPECT_FALSE(status.ok());
  }
  EXPECT_TRUE(estimator_.Step(state_, 0.0, kPeriod, kX0, std::nullopt, Vec::Zero(2)).invalid_input);
  EXPECT_TRUE(
      estimator_.Step(state_, 0.0, kPeriod, kX0, std::nullopt, Vec3(0.0, std::nan(""), 0.0)).invalid_input);
  EXPECT_EQ(state_.x_hat, before.x_hat);
  EXPECT_EQ(state_.time_s, before.time_s);
  EXPECT_EQ(state_.mode, before.mode);
  EXPECT_TRUE(estimator_.Propagate(state_, -1.0, Command(0.0), std::nullopt).invalid_input);
  EXPECT_EQ(state_.x_hat, before.x_hat);
}

TEST_F(EstimatorStatusTest, TimeGapIsReportedAndTheClockFollowsTheCaller) {
  ASSERT_TRUE(estimator_.Step(state_, 0.0, kPeriod, kX0, std::nullopt, Command(0.0)).clean());
  EXPECT_DOUBLE_EQ(state_.time_s, kPeriod);
  const auto status = estimator_.Step(state_, 0.5, kPeriod, kX0, std::nullopt, Command(0.5));
  EXPECT_TRUE(status.ok());
  EXPECT_TRUE(status.time_gap);
  EXPECT_DOUBLE_EQ(state_.time_s, 0.5 + kPeriod);
}

// ---------------------------------------------------------------------------
// Configuration: validated once, one-line messages
// ---------------------------------------------------------------------------

using dwell::testing::MessageOf;

TEST(EstimatorConfiguration, RejectsWhatCannotWork) {
  const auto drift = Section36Drift();
  EXPECT_EQ(MessageOf([&] { Estimator(nullptr, {}, RobustifyingTerm::SlidingMode(3, 3.0, 0.1)); }).second,
            "estimator: model = null is invalid; expected a drift model");
  EXPECT_EQ(MessageOf([&] { Estimator(drift, {}); }).second,
            "estimator: robustifying_term = none is invalid; expected a robustifying term for correction = observer");
  EXPECT_EQ(MessageOf([&] { Estimator(drift, {}, RobustifyingTerm::SlidingMode(2, 3.0, 0.1)); }).second,
            "estimator: robustifying_term.dim = 2 is invalid; expected 3 (the model's dimension)");
  const auto [key, message] =
      MessageOf([&] { Estimator(drift, {}, RobustifyingTerm::SlidingMode(3, 0.5, 0.1)); });
  EXPECT_EQ(key, "robustifying_term.gain");
  EXPECT_EQ(message,
            "estimator: robustifying_term.gain = min eigenvalue 0.5 is invalid; expected > the model's Lipschitz "
            "constant c = 0.5, so that the observer converges at k - c > 0 ((3-19), (4-9))");
  EXPECT_EQ(MessageOf([&] { Estimator(drift, {CorrectionMode::kObserver, 0}, RobustifyingTerm::SlidingMode(3, 3.0, 0.1)); })
                .second,
            "estimator: substeps = 0 is invalid; expected >= 1");
  EXPECT_THROW(Estimator(drift, {CorrectionMode::kResetMap, -2}), std::invalid_argument);
}

TEST(EstimatorConfiguration, MakeStateChecksTheInitialEstimate) {
  const Estimator estimator(Section36Drift(), {CorrectionMode::kResetMap, 1});
  EXPECT_EQ(MessageOf([&] { (void)estimator.MakeState(0.0, Vec::Zero(2)); }).second,
            "estimator: x_hat0 = a vector of dimension 2 is invalid; expected dimension 3");
  EXPECT_THROW((void)estimator.MakeState(0.0, Vec3(0.0, std::nan(""), 0.0)), std::invalid_argument);
  const EstimatorState state = estimator.MakeState(2.0, kXHat0);
  EXPECT_EQ(state.time_s, 2.0);
  EXPECT_EQ(state.mode, FeedbackMode::kDenied);  // no feedback used yet: the first measured tick is an entry
  EXPECT_FALSE(state.last_measurement_time_s.has_value());
}

TEST(EstimatorConfiguration, IsValidExplainsItself) {
  std::string error;
  EXPECT_TRUE(EstimatorConfig{}.IsValid(&error));
  EXPECT_FALSE((EstimatorConfig{CorrectionMode::kObserver, 0}.IsValid(&error)));
  EXPECT_EQ(error, "estimator: substeps = 0 is invalid; expected >= 1");
  EXPECT_FALSE((EstimatorConfig{CorrectionMode::kObserver, 0}.IsValid(nullptr)));
}

TEST(EstimatorConfiguration, EnumsRoundTripThroughStrings) {
  for (auto mode : {CorrectionMode::kObserver, CorrectionMode::kResetMap}) {
    CorrectionMode parsed{};
    ASSERT_TRUE(ParseCorrectionMode(ToString(mode), &parsed));
    EXPECT_EQ(parsed, mode);
  }
  CorrectionMode untouched = CorrectionMode::kResetMap;
  EXPECT_FALSE(ParseCorrectionMode("Observer", &untouched));
  EXPECT_EQ(untouched, CorrectionMode::kResetMap);
  EXPECT_EQ(ToString(FeedbackMode::kAvailable), "a");
  EXPECT_EQ(ToString(FeedbackMode::kDenied), "u");
}

// ---------------------------------------------------------------------------
// Input maps: x̂' = f(x̂, t) + B(x̂) v (models::Dynamics)
// ---------------------------------------------------------------------------

bool SameBits(const Vec& a, const Vec& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), static_cast<std::size_t>(a.size()) * sizeof(double)) == 0;
}

TEST(EstimatorInputMap, IdentityGivesTheDriftOnlyResultsBitForBit) {
  // The same ticks (measured, dropped, odometry, the caller's f(x̂, t)) through
  // the Drift-only estimator, a Dynamics with B = I (detected: the holonomic
  // code) and a ConstantInput(I) (the input-map code, f + (B v + v_r)): same bits.
  for (const CorrectionMode mode : {CorrectionMode::kObserver, CorrectionMode::kResetMap}) {
    SCOPED_TRACE(ToString(mode));
    const auto drift = std::make_shared<const SineDrift>(3, 0.4);
    const EstimatorConfig config{mode, 4};
    const auto term = RobustifyingTerm::SlidingMode(3, kGain, kDBar);
    const Estimator reference(drift, config, term);
    const Estimator detected(models::Dynamics(drift), config, term);
    const Estimator mapped(
        models::Dynamics(drift, std::make_shared<const models::ConstantInput>(Mat::Identity(3, 3))), config, term);
    EXPECT_EQ(detected.input_dim(), 3);
    std::vector<EstimatorState> states = {reference.MakeState(0.0, Vec3(0.3, -0.2, 0.1)),
                                          detected.MakeState(0.0, Vec3(0.3, -0.2, 0.1)),
                                          mapped.MakeState(0.0, Vec3(0.3, -0.2, 0.1))};
    const std::vector<const Estimator*> estimators = {&reference, &detected, &mapped};
    for (int k = 0; k < 300; ++k) {
      const double t = k * kPeriod;
      const Vec x = Vec3(std::cos(0.7 * t), std::sin(0.5 * t), 0.2 * t);
      const bool measured = k % 50 < 20;
      const Vec odometry = Vec3(0.1, -0.2, 0.05);
      for (std::size_t e = 0; e < 3; ++e) {
        const Estimator& est = *estimators[e];
        EstimatorState& state = states[e];
        ASSERT_TRUE(est.CorrectWith(state, t, measured ? &x : nullptr).clean());
        Vec f;
        est.model().Evaluate(state.x_hat, state.time_s, f);
        const Vec* odometry_given = (k % 7 == 0) ? &odometry : nullptr;
        ASSERT_TRUE(est.PropagateWith(state, kPeriod, Command(t), odometry_given, k % 3 == 0 ? &f : nullptr).ok());
      }
      ASSERT_TRUE(SameBits(states[0].x_hat, states[1].x_hat)) << "tick " << k;
      ASSERT_TRUE(SameBits(states[0].x_hat, states[2].x_hat)) << "tick " << k;
    }
  }
}

TEST(EstimatorInputMap, UnicyclePredictorFollowsTheAnalyticCircle) {
  // (2-8) without proj: q̂' = S(q̂) v at constant v = (1, 0.5) from (0, 0, 0):
  // θ = 0.5 t, x = 2 sin θ, y = 2 − 2 cos θ. RK4 at h = 2.5 ms: ~1e-11 per step.
  const models::Dynamics unicycle(std::make_shared<const models::ZeroDrift>(3),
                                  std::make_shared<const models::UnicycleInput>());
  const Estimator estimator(unicycle, {CorrectionMode::kResetMap, 4});
  EXPECT_EQ(estimator.input_dim(), 2);
  EstimatorState state = estimator.MakeState(0.0, Vec3(0.0, 0.0, 0.0));
  const Vec v = testing::MakeVec({1.0, 0.5});
  for (int k = 0; k < 1600; ++k) {
    ASSERT_TRUE(estimator.CorrectWith(state, k * kPeriod, nullptr).clean());
    ASSERT_TRUE(estimator.PropagateWith(state, kPeriod, v, nullptr, nullptr).clean());
  }
  const double theta = 8.0;  // past π and 2π: unwrapped
  EXPECT_NEAR(state.x_hat[2], theta, 1e-10);
  EXPECT_NEAR(state.x_hat[0], 2.0 * std::sin(theta), 1e-8);
  EXPECT_NEAR(state.x_hat[1], 2.0 - 2.0 * std::cos(theta), 1e-8);
}

TEST(EstimatorInputMap, UnicycleObserverAddsTheStateSpaceTermOf2_7) {
  // (2-7): q̂' = S(q̂) v + R with R = v_r ∈ R^3 held over the tick. Against the
  // same RK4 over a drift that carries S(q) v + v_r itself.
  const auto S = std::make_shared<const models::UnicycleInput>();
  const models::Dynamics unicycle(std::make_shared<const models::ZeroDrift>(3), S);
  const auto term = RobustifyingTerm::SlidingMode(3, kGain, kDBar);
  const Estimator estimator(unicycle, {CorrectionMode::kObserver, 4}, term);
  EstimatorState state = estimator.MakeState(0.0, Vec3(0.0, 0.0, 0.3));
  const Vec measured = Vec3(0.05, -0.02, 0.35), v = testing::MakeVec({0.8, -0.4});
  ASSERT_TRUE(estimator.CorrectWith(state, 0.0, &measured).clean());
  ASSERT_EQ(state.mode, FeedbackMode::kAvailable);
  const Vec v_r = state.v_r;
  EXPECT_GT(v_r.norm(), 0.0);
  const Vec start = state.x_hat;
  ASSERT_TRUE(estimator.PropagateWith(state, kPeriod, v, nullptr, nullptr).clean());
  const models::FunctionDrift composed(
      3,
      [&](const Vec& x, double /*t*/, Vec& f) {
        Vec b;
        S->Apply(x, v, b);
        f = b + v_r;
      },
      0.0, "S(q) v + v_r");
  Vec expected = start;
  PropagateThroughModel(composed, 0.0, kPeriod, Vec::Zero(3), 4, expected);
  EXPECT_NEAR((state.x_hat - expected).norm(), 0.0, 1e-15);
}

TEST(EstimatorInputMap, CommandHasTheInputDimension) {
  const models::Dynamics unicycle(std::make_shared<const models::ZeroDrift>(3),
                                  std::make_shared<const models::UnicycleInput>());
  const Estimator estimator(unicycle, {CorrectionMode::kResetMap, 1});
  EstimatorState state = estimator.MakeState(0.0, Vec3(0.0, 0.0, 0.0));
  const EstimatorState before = state;
  EXPECT_TRUE(estimator.Propagate(state, kPeriod, Vec3(1.0, 0.0, 0.0), std::nullopt).invalid_input);  // n, not m
  EXPECT_EQ(state.x_hat, before.x_hat);
  EXPECT_EQ(state.time_s, before.time_s);
  EXPECT_TRUE(estimator.Step(state, 0.0, kPeriod, std::nullopt, std::nullopt, Vec3(1.0, 0.0, 0.0)).invalid_input);
  EXPECT_TRUE(estimator.Propagate(state, kPeriod, testing::MakeVec({1.0, 0.0}), std::nullopt).clean());
  EXPECT_NEAR(state.x_hat[0], kPeriod, 1e-15);
  // Measurements, odometry and the robustifying term stay in R^n.
  const Vec wrong = testing::MakeVec({0.0, 0.0});
  EXPECT_TRUE(estimator.Correct(state, kPeriod, wrong).measurement_rejected);
  EXPECT_TRUE(estimator.Propagate(state, kPeriod, testing::MakeVec({1.0, 0.0}), wrong).odometry_rejected);
  EXPECT_EQ(MessageOf([&] { Estimator(unicycle, {}, RobustifyingTerm::SlidingMode(2, 3.0, 0.1)); }).second,
            "estimator: robustifying_term.dim = 2 is invalid; expected 3 (the model's dimension)");
}

}  // namespace
}  // namespace dwell::estimation
