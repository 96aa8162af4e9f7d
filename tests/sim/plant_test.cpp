// The true plant ẋ = f(x, t) + v + d (3-1) and its crossing detection
// (plant.hpp), against analytic solutions:
//  - a single integrator (ZeroDrift) at constant velocity through a disc
//    crosses ∂F at the roots of the line–circle quadratic;
//  - a chord through a small disc inside ONE Advance gives both crossings;
//  - a tangential graze is not a crossing (the documented, intended reading:
//    membership is sampled, and F is closed);
//  - ẋ = a x + u (LinearDrift) ends at x0 e^{aT} + u (e^{aT} − 1)/a;
//  - CrossingList keeps at most kCapacity crossings and flags the overflow;
//  - regions with membership only (a heading sector across ±π, a range over
//    two agents' joint state) are crossed at their analytic times.
//
// Tolerances. Along a straight line the Dormand–Prince interpolant is exact
// up to rounding (the solution is a degree-1 polynomial and every stage is
// exact), and TOMS 748 stops at ~4 ulp relative, so crossing times agree with
// the analytic roots to ~1e-12 s; 1e-9 s leaves three decades of margin and is
// still far below anything a 1 kHz controller could notice. For the linear
// drift the integrator's error control (rtol 1e-8, atol 1e-10 per step, with
// local extrapolation of the 5th-order solution) keeps the global error well
// below 1e-8 relative over a few seconds.

#include "dwell/sim/plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <initializer_list>
#include <memory>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "dwell/models/drift.hpp"
#include "dwell/models/dynamics.hpp"
#include "dwell/models/input_map.hpp"
#include "dwell/regions/ball.hpp"
#include "../support/membership_regions.hpp"
#include "../support/test_helpers.hpp"

namespace dwell::sim {
namespace {

using dwell::testing::MakeVec;

constexpr double kCrossingTimeTol = 1e-9;  // s; see the header comment

/// Times at which x0 + u t meets the circle |p − c| = r (2-D), smallest first;
/// empty when the line misses or touches it.
std::vector<double> LineCircleTimes(const Vec& x0, const Vec& u, const Vec& c, double r) {
  const Vec p = x0 - c;
  const double a = u.squaredNorm();
  const double b = 2.0 * p.dot(u);
  const double q = p.squaredNorm() - r * r;
  const double disc = b * b - 4.0 * a * q;
  if (!(disc > 0.0)) return {};
  const double s = std::sqrt(disc);
  return {(-b - s) / (2.0 * a), (-b + s) / (2.0 * a)};
}

/// The fixed-step RK4 plant (crossings on the Hermite interpolant).
PlantSettings Rk4(int substeps = 1) { return PlantSettings{.method = PlantMethod::kRungeKutta4, .substeps = substeps}; }

/// Drives the plant over [0, duration] in ticks of `period_s` (as the
/// simulator does) and collects every crossing.
std::vector<Crossing> RunTicks(const Plant& plant, Vec& x, double duration_s, double period_s, const Vec& v,
                               const Vec& d) {
  std::vector<Crossing> all;
  CrossingList list;
  const auto ticks = static_cast<long>(std::llround(duration_s / period_s));
  for (long k = 0; k < ticks; ++k) {
    list.clear();
    plant.Advance(x, static_cast<double>(k) * period_s, static_cast<double>(k + 1) * period_s, v, d, list);
    EXPECT_FALSE(list.overflowed);
    for (std::size_t i = 0; i < list.size; ++i) all.push_back(list.items[i]);
  }
  return all;
}

// ---------------------------------------------------------------------------
// Single integrator through a disc

struct LineCase {
  const char* name;
  Vec x0, velocity, center;
  double radius;
};

std::vector<LineCase> LineCases() {
  return {
      {"axis aligned, centred disc", MakeVec({-2.0, 0.3}), MakeVec({1.0, 0.0}), MakeVec({0.0, 0.0}), 1.0},
      {"oblique, offset disc", MakeVec({-1.0, -1.0}), MakeVec({0.9, 0.4}), MakeVec({0.5, -0.25}), 0.8},
      {"fast, nearly tangent chord", MakeVec({3.0, 1.7}), MakeVec({-2.5, -0.05}), MakeVec({0.0, 0.0}), 1.75},
  };
}

TEST(PlantSingleIntegrator, CrossingTimesEqualTheLineCircleIntersections) {
  for (const LineCase& c : LineCases()) {
    SCOPED_TRACE(c.name);
    const models::ZeroDrift drift(2);
    const regions::BallRegion disc(2, {0, 1}, c.center, c.radius);
    const Plant plant(drift, disc);
    const std::vector<double> expected = LineCircleTimes(c.x0, c.velocity, c.center, c.radius);
    ASSERT_EQ(expected.size(), 2u);
    ASSERT_GT(expected[0], 0.0);  // the cases start outside and reach F after t = 0
    const double duration = std::ceil(expected[1] + 1.0);

    // (1) in ticks of 10 ms, like the simulator, with either integrator;
    for (const PlantSettings& settings : {PlantSettings{}, Rk4()}) {
      SCOPED_TRACE(ToString(settings.method));
      const Plant ticking(drift, disc, settings);
      Vec x = c.x0;
      const std::vector<Crossing> ticked = RunTicks(ticking, x, duration, 0.01, c.velocity, Vec::Zero(2));
      ASSERT_EQ(ticked.size(), 2u);
      EXPECT_TRUE(ticked[0].entering);
      EXPECT_FALSE(ticked[1].entering);
      EXPECT_NEAR(ticked[0].time_s, expected[0], kCrossingTimeTol);
      EXPECT_NEAR(ticked[1].time_s, expected[1], kCrossingTimeTol);
      // The end state is the straight line (exact up to rounding: 1e-12 m).
      EXPECT_NEAR((x - (c.x0 + duration * c.velocity)).norm(), 0.0, 1e-12 * (1.0 + c.x0.norm() + duration));
    }

    // (2) in one Advance over the whole interval.
    Vec y = c.x0;
    CrossingList list;
    plant.Advance(y, 0.0, duration, c.velocity, Vec::Zero(2), list);
    ASSERT_EQ(list.size, 2u);
    EXPECT_FALSE(list.overflowed);
    EXPECT_TRUE(list.items[0].entering);
    EXPECT_FALSE(list.items[1].entering);
    EXPECT_NEAR(list.items[0].time_s, expected[0], kCrossingTimeTol);
    EXPECT_NEAR(list.items[1].time_s, expected[1], kCrossingTimeTol);
  }
}

TEST(PlantSingleIntegrator, DisturbanceAddsToTheCommand) {
  // ẋ = v + d: the same line as v' = v + d with d = 0.
  const models::ZeroDrift drift(2);
  const regions::BallRegion disc(2, {0, 1}, MakeVec({0.0, 0.0}), 1.0);
  const Plant plant(drift, disc);
  const Vec x0 = MakeVec({-2.0, 0.3}), v = MakeVec({0.7, 0.0}), d = MakeVec({0.3, 0.0});
  const std::vector<double> expected = LineCircleTimes(x0, v + d, MakeVec({0.0, 0.0}), 1.0);
  Vec x = x0;
  CrossingList list;
  plant.Advance(x, 0.0, 4.0, v, d, list);
  ASSERT_EQ(list.size, 2u);
  EXPECT_NEAR(list.items[0].time_s, expected[0], kCrossingTimeTol);
  EXPECT_NEAR(list.items[1].time_s, expected[1], kCrossingTimeTol);
}

TEST(PlantSingleIntegrator, TwoCrossingsInsideOneAdvanceAreBothFound) {
  // A 5 cm disc crossed on a 9.8 cm chord at 1 m/s: in at ~0.051 s, out at
  // ~0.149 s, both inside the single interval (0, 0.2].
  const models::ZeroDrift drift(2);
  const Vec center = MakeVec({0.0, 0.0});
  const regions::BallRegion small_disc(2, {0, 1}, center, 0.05);
  const Plant plant(drift, small_disc);
  const Vec x0 = MakeVec({-0.1, 0.01}), v = MakeVec({1.0, 0.0});
  const std::vector<double> expected = LineCircleTimes(x0, v, center, 0.05);
  ASSERT_EQ(expected.size(), 2u);
  ASSERT_LT(expected[1] - expected[0], 0.2);

  Vec x = x0;
  CrossingList list;
  plant.Advance(x, 0.0, 0.2, v, Vec::Zero(2), list);
  ASSERT_EQ(list.size, 2u);
  EXPECT_TRUE(list.items[0].entering);   // F^c -> F
  EXPECT_FALSE(list.items[1].entering);  // F -> F^c
  EXPECT_NEAR(list.items[0].time_s, expected[0], kCrossingTimeTol);
  EXPECT_NEAR(list.items[1].time_s, expected[1], kCrossingTimeTol);
  EXPECT_LT(list.items[0].time_s, list.items[1].time_s);
  EXPECT_FALSE(small_disc.Contains(x));  // ended outside again

  // The same chord in a plant started at a non-zero time: times shift with t0.
  Vec y = x0;
  list.clear();
  plant.Advance(y, 5.0, 5.2, v, Vec::Zero(2), list);
  ASSERT_EQ(list.size, 2u);
  EXPECT_NEAR(list.items[0].time_s, 5.0 + expected[0], kCrossingTimeTol);
  EXPECT_NEAR(list.items[1].time_s, 5.0 + expected[1], kCrossingTimeTol);
}

TEST(PlantSingleIntegrator, AppendsToTheCallersListWithoutClearingIt) {
  // Advance "appends the region crossings in (t0, t1] to `crossings`".
  const models::ZeroDrift drift(2);
  const regions::BallRegion disc(2, {0, 1}, MakeVec({0.0, 0.0}), 0.05);
  const Plant plant(drift, disc);
  CrossingList list;
  list.push({-1.0, true});
  Vec x = MakeVec({-0.1, 0.0});
  plant.Advance(x, 0.0, 0.2, MakeVec({1.0, 0.0}), Vec::Zero(2), list);
  ASSERT_EQ(list.size, 3u);
  EXPECT_EQ(list.items[0].time_s, -1.0);
  EXPECT_NEAR(list.items[1].time_s, 0.05, kCrossingTimeTol);
  EXPECT_NEAR(list.items[2].time_s, 0.15, kCrossingTimeTol);
}

TEST(PlantSingleIntegrator, CrossingOnATickBoundaryIsReportedOnce) {
  // In at exactly t = 1 s and out at t = 3 s (x = −2 + t on the x axis, r = 1):
  // the crossing lies on a tick instant; it belongs to one interval (t0, t1]
  // (or, after rounding of x, to the next one) and is never reported twice.
  const models::ZeroDrift drift(2);
  const regions::BallRegion disc(2, {0, 1}, MakeVec({0.0, 0.0}), 1.0);
  const Plant plant(drift, disc);
  Vec x = MakeVec({-2.0, 0.0});
  const std::vector<Crossing> all = RunTicks(plant, x, 4.0, 0.01, MakeVec({1.0, 0.0}), Vec::Zero(2));
  ASSERT_EQ(all.size(), 2u);
  EXPECT_TRUE(all[0].entering);
  EXPECT_NEAR(all[0].time_s, 1.0, kCrossingTimeTol);
  EXPECT_FALSE(all[1].entering);
  EXPECT_NEAR(all[1].time_s, 3.0, kCrossingTimeTol);
}

// ---------------------------------------------------------------------------
// Tangential grazes: INTENDED behaviour, not a limitation to fix.
//
// The plant samples membership (w <= 0, F closed) on each step's interpolant
// and reports a crossing only when membership differs between two samples;
// the sensor samples membership the same way, at tick instants. A trajectory
// that touches ∂F at one instant and never enters the interior changes no
// sampled membership, so it is not a crossing, and the agent gets no feedback
// from it. (Only a sample falling exactly on the touching instant — a set of
// measure zero — sees w = 0, i.e. "inside", and reports an in/out pair at
// that instant: see TangentPointOnATickInstant below.)

TEST(PlantGraze, ExactlyTangentLineIsNotACrossing) {
  // The line y = 1 touches the unit circle at (0, 1), at t = 1.2345678901 s,
  // an instant off the tick grid.
  const models::ZeroDrift drift(2);
  const regions::BallRegion disc(2, {0, 1}, MakeVec({0.0, 0.0}), 1.0);
  const Plant plant(drift, disc);
  const double touch_s = 1.2345678901;
  const Vec v = MakeVec({1.0, 0.0});
  const Vec x0 = MakeVec({-touch_s, 1.0});
  for (const PlantSettings& settings : {PlantSettings{}, Rk4()}) {
    SCOPED_TRACE(ToString(settings.method));
    Vec x = x0;
    EXPECT_TRUE(RunTicks(Plant(drift, disc, settings), x, 3.0, 0.01, v, Vec::Zero(2)).empty());
  }
  Vec y = x0;
  CrossingList list;
  plant.Advance(y, 0.0, 3.0, v, Vec::Zero(2), list);
  EXPECT_EQ(list.size, 0u);
  EXPECT_FALSE(list.overflowed);
}

TEST(PlantGraze, LinePassingAtRadiusPlusOneNanometreIsNotACrossing) {
  // Closest approach 1e-9 m outside ∂F: w > 0 everywhere, even at a tick
  // instant right at the closest point (t = 2 s here is on the tick grid).
  const models::ZeroDrift drift(2);
  const regions::BallRegion disc(2, {0, 1}, MakeVec({0.0, 0.0}), 1.0);
  const Plant plant(drift, disc);
  const Vec v = MakeVec({1.0, 0.0});
  for (double touch_s : {2.0, 1.2345678901}) {
    SCOPED_TRACE(touch_s);
    const Vec x0 = MakeVec({-touch_s, 1.0 + 1e-9});
    Vec x = x0;
    EXPECT_TRUE(RunTicks(plant, x, 4.0, 0.01, v, Vec::Zero(2)).empty());
    Vec y = x0;
    CrossingList list;
    plant.Advance(y, 0.0, 4.0, v, Vec::Zero(2), list);
    EXPECT_EQ(list.size, 0u);
  }
}

TEST(PlantGraze, TangentPointOnATickInstantIsAZeroLengthVisit) {
  // Characterisation of the measure-zero case: when the touching instant IS a
  // tick (t = 2 s), the state there has w = 0, which the closed F counts as
  // inside (the sensor would measure at that tick too). The plant reports an
  // entry and an exit at the same instant, so the visit has zero length.
  const models::ZeroDrift drift(2);
  const regions::BallRegion disc(2, {0, 1}, MakeVec({0.0, 0.0}), 1.0);
  const Plant plant(drift, disc);
  Vec x = MakeVec({-2.0, 1.0});
  const std::vector<Crossing> all = RunTicks(plant, x, 4.0, 0.01, MakeVec({1.0, 0.0}), Vec::Zero(2));
  ASSERT_EQ(all.size(), 2u);
  EXPECT_TRUE(all[0].entering);
  EXPECT_FALSE(all[1].entering);
  EXPECT_NEAR(all[0].time_s, 2.0, kCrossingTimeTol);
  EXPECT_NEAR(all[1].time_s, all[0].time_s, kCrossingTimeTol);
}

// ---------------------------------------------------------------------------
// Linear drift ẋ = a x + u, u = v + d constant

TEST(PlantLinearDrift, EndStateMatchesTheMatrixExponential) {
  // x(T) = x0 e^{aT} + u (e^{aT} − 1)/a componentwise (A = a I). The cases
  // keep |aT| <= 1.5: the global error is the per-step error (rtol 1e-8)
  // carried by the growth e^{aT}, so 1e-8 relative holds with margin only
  // while e^{aT} stays moderate (aT = 6 reaches ~1e-8 itself).
  const regions::BallRegion huge(3, {0, 1}, MakeVec({0.0, 0.0}), 1e6);  // no crossing
  struct Case {
    double a, T;
  };
  for (const Case c : {Case{0.5, 0.001}, Case{0.5, 0.5}, Case{0.5, 2.0}, Case{-1.5, 1.0}, Case{2.0, 0.5},
                       Case{-0.25, 3.0}}) {
    SCOPED_TRACE(::testing::Message() << "a = " << c.a << ", T = " << c.T);
    const models::LinearDrift drift(Mat::Identity(3, 3) * c.a);
    const Plant plant(drift, huge);
    const Vec x0 = MakeVec({0.1, 0.2, -0.3});
    const Vec v = MakeVec({0.4, -0.2, 0.05}), d = MakeVec({0.01, 0.02, -0.03});
    const Vec expected = x0 * std::exp(c.a * c.T) + (v + d) * (std::expm1(c.a * c.T) / c.a);
    Vec x = x0;
    CrossingList list;
    const int steps = plant.Advance(x, 0.0, c.T, v, d, list);
    EXPECT_GE(steps, 1);
    EXPECT_EQ(list.size, 0u);
    // Relative to ‖x(T)‖: a component near zero carries the error of the others.
    EXPECT_LE((x - expected).norm(), 1e-8 * expected.norm())
        << "x = " << x.transpose() << ", expected " << expected.transpose();
  }
}

TEST(PlantLinearDrift, MillisecondTicksMatchTheMatrixExponential) {
  // The simulator's 1 ms ticks over 2 s (2000 Advance calls) end where the
  // analytic solution does. Each tick is one step of either integrator, whose
  // local error at a h = 5e-4 is ~(ah)^5/120 relative or smaller: the end
  // state stays at rounding level (measured ~1e-14); 1e-12 leaves margin.
  const regions::BallRegion huge(3, {0, 1}, MakeVec({0.0, 0.0}), 1e6);
  const models::LinearDrift drift(Mat::Identity(3, 3) * 0.5);  // §3.6: A = 0.5 I3
  const Vec x0 = MakeVec({0.1, 0.2, 0.0}), u = MakeVec({0.03, -0.01, 0.02});
  const Vec expected = x0 * std::exp(1.0) + u * (std::expm1(1.0) / 0.5);
  for (const PlantSettings& settings : {PlantSettings{}, Rk4()}) {
    SCOPED_TRACE(ToString(settings.method));
    Vec x = x0;
    EXPECT_TRUE(RunTicks(Plant(drift, huge, settings), x, 2.0, 0.001, u, Vec::Zero(3)).empty());
    EXPECT_LE((x - expected).norm(), 1e-12 * expected.norm());
  }
}

TEST(PlantLinearDrift, CrossingOutOfTheDiscUnderExponentialGrowth) {
  // ẋ = a x from x0 = (0.5, 0): leaves the unit disc when 0.5 e^{at} = 1,
  // t = ln 2 / a. At 1 ms ticks both integrators and their interpolants
  // (dense output, cubic Hermite) are good to ~1e-14 m, so the time is good
  // to far better than kCrossingTimeTol.
  const double a = 0.5;
  const models::LinearDrift drift(Mat::Identity(2, 2) * a);
  const regions::BallRegion disc(2, {0, 1}, MakeVec({0.0, 0.0}), 1.0);
  for (const PlantSettings& settings : {PlantSettings{}, Rk4()}) {
    SCOPED_TRACE(ToString(settings.method));
    Vec x = MakeVec({0.5, 0.0});
    const std::vector<Crossing> all = RunTicks(Plant(drift, disc, settings), x, 2.0, 0.001, Vec::Zero(2), Vec::Zero(2));
    ASSERT_EQ(all.size(), 1u);
    EXPECT_FALSE(all[0].entering);
    EXPECT_NEAR(all[0].time_s, std::log(2.0) / a, kCrossingTimeTol);
  }
}

// ---------------------------------------------------------------------------
// RK4 (PlantMethod::kRungeKutta4): fixed steps, crossings on the cubic Hermite
// interpolant. On a straight line the Hermite interpolant and RK4 are exact
// up to rounding, so the line cases keep the 1e-9 s tolerance.

TEST(PlantRungeKutta4, TwoCrossingsInsideOneStepAreBothFound) {
  const models::ZeroDrift drift(2);
  const Vec center = MakeVec({0.0, 0.0});
  const regions::BallRegion small_disc(2, {0, 1}, center, 0.05);
  const Vec x0 = MakeVec({-0.1, 0.01}), v = MakeVec({1.0, 0.0});
  const std::vector<double> expected = LineCircleTimes(x0, v, center, 0.05);
  for (int substeps : {1, 3}) {
    SCOPED_TRACE(substeps);
    const Plant plant(drift, small_disc, Rk4(substeps));
    Vec x = x0;
    CrossingList list;
    EXPECT_EQ(plant.Advance(x, 5.0, 5.2, v, Vec::Zero(2), list), substeps);
    ASSERT_EQ(list.size, 2u);
    EXPECT_TRUE(list.items[0].entering);
    EXPECT_FALSE(list.items[1].entering);
    EXPECT_NEAR(list.items[0].time_s, 5.0 + expected[0], kCrossingTimeTol);
    EXPECT_NEAR(list.items[1].time_s, 5.0 + expected[1], kCrossingTimeTol);
  }
}

TEST(PlantMethod, ParsesItsNamesAndRejectsOthersNamingTheChoices) {
  EXPECT_EQ(ParsePlantMethod("dopri5"), PlantMethod::kDormandPrince);
  EXPECT_EQ(ParsePlantMethod("rk4"), PlantMethod::kRungeKutta4);
  EXPECT_EQ(ToString(PlantMethod::kRungeKutta4), "rk4");
  try {
    ParsePlantMethod("euler");
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "plant integrator 'euler' is unknown; expected dopri5 or rk4");
  }
}

// ---------------------------------------------------------------------------
// Skipping the crossing search (Plant::MayCross)

/// The same f as `inner`, but not declared time-invariant: the plant built on
/// it never skips the search.
class OpaqueDrift final : public models::Drift {
 public:
  explicit OpaqueDrift(const models::Drift& inner) : inner_(inner) {}
  int dim() const override { return inner_.dim(); }
  void Evaluate(const Vec& x, double t, Vec& f) const override { inner_.Evaluate(x, t, f); }
  double LipschitzConstant() const override { return inner_.LipschitzConstant(); }
  std::string Describe() const override { return "opaque"; }

 private:
  const models::Drift& inner_;
};

TEST(PlantMayCross, IsNeverFalseWhenTheExactSolutionReachesTheBoundary) {
  // ẋ = a x + u from random x0 near the unit circle: whenever MayCross says
  // "cannot cross within T", the exact solution, sampled densely, keeps the
  // sign of w(x0). The bound must also be useful: far from ∂F it says false.
  std::mt19937_64 rng(0xc055);
  std::uniform_real_distribution<double> coordinate(-1.6, 1.6), speed(-3.0, 3.0);
  const regions::BallRegion disc(2, {0, 1}, MakeVec({0.0, 0.0}), 1.0);
  int skipped = 0;
  for (double a : {0.0, 0.5, -2.0}) {
    const models::LinearDrift drift(Mat::Identity(2, 2) * a);
    const Plant plant(drift, disc);
    for (int trial = 0; trial < 2000; ++trial) {
      const Vec x0 = MakeVec({coordinate(rng), coordinate(rng)}), u = MakeVec({speed(rng), speed(rng)});
      const double T = 0.05;
      const Vec dxdt0 = a * x0 + u;
      const double w0 = disc.Witness(x0);
      if (plant.MayCross(w0, x0, dxdt0, T)) continue;
      ++skipped;
      for (int k = 1; k <= 200; ++k) {
        const double t = T * k / 200.0;
        const Vec x = a == 0.0 ? Vec(x0 + u * t) : Vec(x0 * std::exp(a * t) + u * (std::expm1(a * t) / a));
        ASSERT_EQ(disc.Witness(x) <= 0.0, w0 <= 0.0) << "a = " << a << ", x0 = " << x0.transpose();
      }
    }
  }
  EXPECT_GT(skipped, 3000);  // most random starts are farther than ~0.15 m from ∂F
}

TEST(PlantMayCross, IsNeverFalseWhenACoarseRk4TickCrossesTheBoundary) {
  // The skip must hold for the numerical solution the plant would search, not
  // only for the exact one. RK4's margin is the Dormand-Prince tolerances';
  // that is enough because an RK4 step moves x by at most h ‖ẋ0‖ (1 + y/2 +
  // y²/6 + y³/24), y = c h, the exact bound's series cut short. Ticks of c·h up
  // to 6 (far coarser than any scenario's), growing, decaying and rotating
  // drifts, against a plant that always searches (OpaqueDrift).
  std::mt19937_64 rng(0x7c4);
  std::uniform_real_distribution<double> coordinate(-4.0, 4.0), speed(-3.0, 3.0);
  const regions::BallRegion disc(2, {0, 1}, MakeVec({0.0, 0.0}), 1.0);
  Mat rotation(2, 2), spiral(2, 2);
  rotation << 0.0, 3.0, -3.0, 0.0;
  spiral << 1.0, 3.0, -3.0, 1.0;
  int skipped = 0;
  for (const Mat& A : {Mat(Mat::Identity(2, 2) * 2.0), Mat(Mat::Identity(2, 2) * -2.0), rotation, spiral}) {
    const models::LinearDrift drift(A);
    const OpaqueDrift opaque(drift);
    for (const double T : {0.25, 0.5, 1.0, 2.0}) {
      const Plant skipping(drift, disc, Rk4()), searching(opaque, disc, Rk4());
      for (int trial = 0; trial < 2000; ++trial) {
        const Vec x0 = MakeVec({coordinate(rng), coordinate(rng)}), u = MakeVec({speed(rng), speed(rng)});
        if (skipping.MayCross(disc.Witness(x0), x0, Vec(A * x0 + u), T)) continue;
        ++skipped;
        Vec x = x0;
        CrossingList list;
        searching.Advance(x, 0.0, T, u, Vec::Zero(2), list);
        ASSERT_EQ(list.size, 0u) << "A = " << A << ", T = " << T << ", x0 = " << x0.transpose();
      }
    }
  }
  EXPECT_GT(skipped, 1000);  // the bound is still useful at these steps
}

TEST(PlantMayCross, SaysTrueWithoutABoundOnFOrW) {
  const regions::BallRegion disc(2, {0, 1}, MakeVec({0.0, 0.0}), 1.0);
  const models::ZeroDrift zero(2);
  const OpaqueDrift opaque(zero);
  const Vec far = MakeVec({10.0, 0.0}), still = MakeVec({0.0, 0.0});
  EXPECT_FALSE(Plant(zero, disc).MayCross(disc.Witness(far), far, still, 1.0));
  EXPECT_TRUE(Plant(opaque, disc).MayCross(disc.Witness(far), far, still, 1.0));
}

TEST(PlantMayCross, SkippingTheSearchLosesNoCrossing) {
  // A circular walk in and out of a disc, ticked at 1 ms: the plant that may
  // skip the search (time-invariant drift) and the one that never does
  // (OpaqueDrift) report the same crossings.
  const models::LinearDrift drift(Mat::Identity(2, 2) * 0.5);
  const OpaqueDrift opaque(drift);
  const regions::BallRegion disc(2, {0, 1}, MakeVec({0.6, 0.0}), 1.0);  // the circle leaves and re-enters it
  for (const PlantSettings& settings : {PlantSettings{}, Rk4()}) {
    SCOPED_TRACE(ToString(settings.method));
    const Plant skipping(drift, disc, settings), searching(opaque, disc, settings);
    Vec x = MakeVec({0.0, 0.0}), y = x;
    std::vector<Crossing> a, b;
    CrossingList list;
    for (int k = 0; k < 8000; ++k) {
      const double t = 0.001 * k;
      // v = ẋ_ref − 0.5 x + 3 (x_ref − x) tracks a circle of radius 1.4 at 1 rad/s.
      const Vec ref = MakeVec({1.4 * std::cos(t), 1.4 * std::sin(t)});
      const Vec ref_dot = MakeVec({-1.4 * std::sin(t), 1.4 * std::cos(t)});
      const Vec v = ref_dot - 0.5 * x + 3.0 * (ref - x);
      list.clear();
      skipping.Advance(x, t, t + 0.001, v, Vec::Zero(2), list);
      a.insert(a.end(), list.items.begin(), list.items.begin() + static_cast<long>(list.size));
      list.clear();
      searching.Advance(y, t, t + 0.001, v, Vec::Zero(2), list);
      b.insert(b.end(), list.items.begin(), list.items.begin() + static_cast<long>(list.size));
    }
    ASSERT_GE(a.size(), 3u);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].entering, b[i].entering);
      EXPECT_NEAR(a[i].time_s, b[i].time_s, 1e-9);
    }
  }
}

// ---------------------------------------------------------------------------
// CrossingList capacity

TEST(CrossingList, KeepsTheFirstCapacityCrossingsAndFlagsTheRest) {
  CrossingList list;
  for (std::size_t i = 0; i < CrossingList::kCapacity; ++i) list.push({static_cast<double>(i), i % 2 == 0});
  EXPECT_EQ(list.size, CrossingList::kCapacity);
  EXPECT_FALSE(list.overflowed);
  list.push({99.0, true});
  EXPECT_EQ(list.size, CrossingList::kCapacity);
  EXPECT_TRUE(list.overflowed);
  EXPECT_EQ(list.items[CrossingList::kCapacity - 1].time_s, static_cast<double>(CrossingList::kCapacity - 1));
  list.clear();
  EXPECT_EQ(list.size, 0u);
  EXPECT_FALSE(list.overflowed);
}

TEST(CrossingList, AdvanceOverflowsOnManyCrossingsInOneInterval) {
  // ẋ = A x with A a rotation generator (ω = 2π rad/s): the unit circle, once
  // a second. The disc of radius 0.5 about (1, 0) meets it at cos θ = 0.875,
  // so each revolution enters and leaves once: 20 crossings in 10 s, more
  // than kCapacity = 16 in a single Advance.
  const double omega = 2.0 * std::numbers::pi;
  Mat A = Mat::Zero(2, 2);
  A(0, 1) = -omega;
  A(1, 0) = omega;
  const models::LinearDrift rotation(A);
  const regions::BallRegion disc(2, {0, 1}, MakeVec({1.0, 0.0}), 0.5);
  const Plant plant(rotation, disc);
  Vec x = MakeVec({0.0, 1.0});  // θ0 = π/2, outside the disc
  CrossingList list;
  plant.Advance(x, 0.0, 10.0, Vec::Zero(2), Vec::Zero(2), list);
  EXPECT_TRUE(list.overflowed);
  ASSERT_EQ(list.size, CrossingList::kCapacity);
  // Entries at θ = 2π − θc, exits at θ = 2π + θc, θc = acos(0.875), per turn.
  const double theta_c = std::acos(0.875);
  for (std::size_t i = 0; i < list.size; ++i) {
    SCOPED_TRACE(i);
    const double turn = static_cast<double>(i / 2);
    const double theta = 2.0 * std::numbers::pi * (turn + 1.0) + (i % 2 == 0 ? -theta_c : theta_c);
    EXPECT_EQ(list.items[i].entering, i % 2 == 0);
    // The integrator's phase error grows ~linearly with the turns (rtol 1e-8
    // per step; observed ~3e-9 s by the 8th turn): 1e-7 s is 30x that.
    EXPECT_NEAR(list.items[i].time_s, (theta - std::numbers::pi / 2) / omega, 1e-7);
  }
  // The state is still integrated to the end: back at (0, 1) after 10 turns
  // (phase error ~4e-9 s × 2π m/s ≈ 3e-8 m; 1e-6 m tolerance).
  EXPECT_NEAR((x - MakeVec({0.0, 1.0})).norm(), 0.0, 1e-6);
}

// ---------------------------------------------------------------------------
// Regions with membership only (no x_b, no cushion): the plant needs the witness alone

TEST(PlantMembershipRegion, CrossesAHeadingSectorAcrossTheSeamAtPi) {
  // A pose (x, y, θ) turning at ω = 1 rad/s from θ = 2 (θ unwrapped, as the models integrate it)
  // through the sector |θ − π| <= 0.5 on the circle (testing::HeadingSector): in at θ = π ∓ 0.5
  // and again one turn later, t = θ − 2.
  const models::ZeroDrift drift(3);
  const dwell::testing::HeadingSector sector(3, 2, std::numbers::pi, 0.5);
  const Vec v = MakeVec({0.3, -0.2, 1.0});
  const std::vector<double> expected = {std::numbers::pi - 2.5, std::numbers::pi - 1.5, 3.0 * std::numbers::pi - 2.5,
                                        3.0 * std::numbers::pi - 1.5};
  for (const PlantSettings& settings : {PlantSettings{}, Rk4()}) {
    SCOPED_TRACE(ToString(settings.method));
    const Plant plant(drift, sector, settings);
    Vec x = MakeVec({0.0, 0.0, 2.0});
    const std::vector<Crossing> crossings = RunTicks(plant, x, 8.0, 0.01, v, Vec::Zero(3));
    ASSERT_EQ(crossings.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
      EXPECT_EQ(crossings[i].entering, i % 2 == 0) << i;
      EXPECT_NEAR(crossings[i].time_s, expected[i], kCrossingTimeTol) << i;
    }
    EXPECT_NEAR(x(2), 10.0, 1e-12);  // the heading is not wrapped by the plant
  }
}

TEST(PlantMembershipRegion, CrossesACommunicationRangeOfTheJointState) {
  // Joint state [relay x, y; explorer x, y] (dim 4): the relay holds still at the origin, the
  // explorer drives along y = 0.3 at −1 m/s: in range 1 at the line–circle times of the
  // difference, whose rate is the explorer's velocity.
  const models::ZeroDrift drift(4);
  const regions::CommunicationRangeRegion range(dwell::testing::JointRange(2, 2, 1.0));
  const Plant plant(drift, range);
  const std::vector<double> expected =
      LineCircleTimes(MakeVec({3.0, 0.3}), MakeVec({-1.0, 0.0}), MakeVec({0.0, 0.0}), 1.0);
  ASSERT_EQ(expected.size(), 2u);
  Vec x = MakeVec({0.0, 0.0, 3.0, 0.3});
  const std::vector<Crossing> crossings = RunTicks(plant, x, 6.0, 0.01, MakeVec({0.0, 0.0, -1.0, 0.0}), Vec::Zero(4));
  ASSERT_EQ(crossings.size(), 2u);
  EXPECT_TRUE(crossings[0].entering);
  EXPECT_NEAR(crossings[0].time_s, expected[0], kCrossingTimeTol);
  EXPECT_FALSE(crossings[1].entering);
  EXPECT_NEAR(crossings[1].time_s, expected[1], kCrossingTimeTol);
}

// ---------------------------------------------------------------------------
// Input maps: ẋ = f(x, t) + B(x) v + d

/// Pose (x, y, θ) of a unicycle from (0, 0, θ0) at constant (v1, v2), v2 ≠ 0:
/// θ(t) = θ0 + v2 t, x = (v1/v2)(sin θ − sin θ0), y = −(v1/v2)(cos θ − cos θ0) (2-1)-(2-3).
Vec UnicyclePose(double theta0, double v1, double v2, double t) {
  const double theta = theta0 + v2 * t, r = v1 / v2;
  return MakeVec({r * (std::sin(theta) - std::sin(theta0)), -r * (std::cos(theta) - std::cos(theta0)), theta});
}

TEST(PlantUnicycle, ConstantInputsTraceTheAnalyticCircleWithAnUnwrappedHeading) {
  // v = (1, 0.5) from the origin heading along x: a circle of radius 2 about
  // (0, 2); its distance to the origin is 4 |sin(t/4)|, so the unit disc is
  // left at t = 4 asin(1/4), re-entered at t = 4 (π − asin(1/4)) and left again
  // at 4 (π + asin(1/4)). 16 s take the heading to 8 rad, past π and 2π: it
  // must not be wrapped.
  const auto zero = std::make_shared<const models::ZeroDrift>(3);
  const models::Dynamics unicycle(zero, std::make_shared<const models::UnicycleInput>());
  const regions::BallRegion disc(3, {0, 1}, MakeVec({0.0, 0.0}), 1.0);
  const Vec v = MakeVec({1.0, 0.5});
  const double exit_time = 4.0 * std::asin(0.25), entry_time = 4.0 * (std::numbers::pi - std::asin(0.25));
  const double second_exit_time = 4.0 * (std::numbers::pi + std::asin(0.25));
  for (const PlantSettings& settings : {PlantSettings{}, Rk4(4)}) {
    SCOPED_TRACE(ToString(settings.method));
    const Plant plant(unicycle, disc, settings);
    EXPECT_EQ(plant.input_dim(), 2);
    ASSERT_NE(plant.input_map(), nullptr);
    Vec x = MakeVec({0.0, 0.0, 0.0});
    std::vector<Crossing> all;
    CrossingList list;
    for (int k = 0; k < 1600; ++k) {
      list.clear();
      plant.Advance(x, 0.01 * k, 0.01 * (k + 1), v, Vec::Zero(3), list);
      for (std::size_t i = 0; i < list.size; ++i) all.push_back(list.items[i]);
      if (k % 100 == 99) {
        // Dormand–Prince at rtol 1e-8 and RK4 at h = 2.5 ms both stay within 1e-7 m of the circle.
        EXPECT_NEAR((x - UnicyclePose(0.0, 1.0, 0.5, 0.01 * (k + 1))).norm(), 0.0, 1e-7) << "t = " << 0.01 * (k + 1);
      }
    }
    EXPECT_NEAR(x[2], 8.0, 1e-10);  // θ̇ = v2: θ = 8 rad, unwrapped (rounding over 6400 RK4 steps: ~4e-12)
    ASSERT_EQ(all.size(), 3u);
    EXPECT_FALSE(all[0].entering);
    EXPECT_NEAR(all[0].time_s, exit_time, 1e-7);
    EXPECT_TRUE(all[1].entering);
    EXPECT_NEAR(all[1].time_s, entry_time, 1e-7);
    EXPECT_FALSE(all[2].entering);
    EXPECT_NEAR(all[2].time_s, second_exit_time, 1e-7);
  }
}

TEST(PlantUnicycle, DisturbanceEntersTheStateNotTheInput) {
  // v1 = 0, v2 = 0: q̇ = d, a straight line whatever the heading.
  const models::Dynamics unicycle(std::make_shared<const models::ZeroDrift>(3),
                                  std::make_shared<const models::UnicycleInput>());
  const regions::BallRegion disc(3, {0, 1}, MakeVec({0.0, 0.0}), 1.0);
  const Plant plant(unicycle, disc);
  Vec x = MakeVec({0.0, 0.0, 2.0});
  CrossingList list;
  plant.Advance(x, 0.0, 2.0, MakeVec({0.0, 0.0}), MakeVec({0.25, -0.5, 0.1}), list);
  EXPECT_NEAR((x - MakeVec({0.5, -1.0, 2.2})).norm(), 0.0, 1e-12);
  ASSERT_EQ(list.size, 1u);  // leaves the unit disc at ‖(0.25, −0.5)‖ t = 1
  EXPECT_NEAR(list.items[0].time_s, 1.0 / std::hypot(0.25, 0.5), 1e-9);
}

TEST(PlantUnicycle, SkippingTheSearchLosesNoCrossing) {
  // Fast random turns in and out of a disc: the plant that may skip the search
  // (c = L_B ‖v‖ for S(q)) and one that never does (OpaqueDrift: f
  // time-varying as far as the plant knows) report the same crossings.
  const models::ZeroDrift zero(3);
  const auto opaque = std::make_shared<const OpaqueDrift>(zero);
  const auto S = std::make_shared<const models::UnicycleInput>();
  const models::Dynamics skipping_dynamics(std::make_shared<const models::ZeroDrift>(3), S);
  const models::Dynamics searching_dynamics(opaque, S);
  const regions::BallRegion disc(3, {0, 1}, MakeVec({0.3, 0.0}), 0.8);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> speed(0.5, 3.0), turn(-6.0, 6.0);
  for (const PlantSettings& settings : {PlantSettings{}, Rk4()}) {
    SCOPED_TRACE(ToString(settings.method));
    const Plant skipping(skipping_dynamics, disc, settings), searching(searching_dynamics, disc, settings);
    Vec x = MakeVec({0.0, 0.0, 0.0}), y = x;
    std::vector<Crossing> a, b;
    CrossingList list;
    Vec v(2);
    for (int k = 0; k < 4000; ++k) {
      const double t = 0.005 * k;
      if (k % 40 == 0) v << speed(rng), turn(rng);
      // Steer back towards the disc's centre now and then, so the walk keeps crossing.
      const double bearing = std::atan2(-x[1], 0.3 - x[0]) - x[2];
      const Vec command = (k / 40) % 2 == 0 ? v : MakeVec({v[0], 4.0 * std::sin(bearing)});
      list.clear();
      skipping.Advance(x, t, t + 0.005, command, Vec::Zero(3), list);
      a.insert(a.end(), list.items.begin(), list.items.begin() + static_cast<long>(list.size));
      list.clear();
      searching.Advance(y, t, t + 0.005, command, Vec::Zero(3), list);
      b.insert(b.end(), list.items.begin(), list.items.begin() + static_cast<long>(list.size));
    }
    ASSERT_GE(a.size(), 6u);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].entering, b[i].entering);
      EXPECT_NEAR(a[i].time_s, b[i].time_s, 1e-9);
    }
    // Searching steps on the dense output, skipping steps plainly: the paths agree to the tolerances.
    EXPECT_NEAR((x - y).norm(), 0.0, 1e-8);
  }
}

TEST(PlantUnicycle, MayCrossUsesTheCommandForAStateDependentInputMap) {
  const models::Dynamics unicycle(std::make_shared<const models::ZeroDrift>(3),
                                  std::make_shared<const models::UnicycleInput>());
  const regions::BallRegion disc(3, {0, 1}, MakeVec({0.0, 0.0}), 1.0);
  const Plant plant(unicycle, disc);
  const Vec far = MakeVec({10.0, 0.0, 0.0}), slow = MakeVec({0.1, 0.0, 0.2});
  // Without the command no bound on S(x)v is known: conservative.
  EXPECT_TRUE(plant.MayCross(disc.Witness(far), far, slow, 0.01));
  // With it: c = ‖v‖, and 9 m away a 10 ms tick at 0.1 m/s cannot reach ∂F.
  EXPECT_FALSE(plant.MayCross(disc.Witness(far), far, slow, 0.01, MakeVec({0.1, 0.2})));
  EXPECT_TRUE(plant.MayCross(disc.Witness(far), far, slow, 0.01, MakeVec({0.1})));  // wrong size: no bound
  const Vec near = MakeVec({1.0005, 0.0, 0.0});
  EXPECT_TRUE(plant.MayCross(disc.Witness(near), near, slow, 0.01, MakeVec({0.1, 0.2})));
}

/// An input map without a Lipschitz bound: the plant must never skip.
class UnboundedInput final : public models::InputMap {
 public:
  int dim() const override { return 2; }
  int input_dim() const override { return 1; }
  void Apply(const Vec& x, const Vec& u, Vec& out) const override {
    out.resize(2);
    out << u[0] * x[1], u[0];
  }
  void Evaluate(const Vec& x, Mat& B) const override {
    B.resize(2, 1);
    B << x[1], 1.0;
  }
  void ApplyJacobian(const Vec& /*x*/, const Vec& u, Mat& J) const override {
    J.resize(2, 2);
    J << 0.0, u[0], 0.0, 0.0;
  }
  std::string Describe() const override { return "unbounded"; }
};

TEST(PlantInputMap, WithoutALipschitzBoundTheSearchIsNeverSkipped) {
  const models::Dynamics dynamics(std::make_shared<const models::ZeroDrift>(2), std::make_shared<const UnboundedInput>());
  const regions::BallRegion disc(2, {0, 1}, MakeVec({0.0, 0.0}), 1.0);
  const Plant plant(dynamics, disc);
  const Vec far = MakeVec({10.0, 0.0}), still = MakeVec({0.0, 0.0});
  EXPECT_TRUE(plant.MayCross(disc.Witness(far), far, still, 1.0, MakeVec({0.0})));
}

TEST(PlantInputMap, IdentityGivesTheDriftOnlyResultsBitForBit) {
  // B = I through Dynamics (detected: the holonomic code) and through a
  // ConstantInput(I) (the input-map code, f + (B v + d)), against the
  // Drift-only plant: same state bits, same crossings, either integrator.
  Mat A(2, 2);
  A << 0.3, -1.1, 0.9, 0.2;
  const auto drift = std::make_shared<const models::LinearDrift>(A);
  const models::Dynamics holonomic(drift);
  const models::Dynamics constant(drift, std::make_shared<const models::ConstantInput>(Mat::Identity(2, 2)));
  const regions::BallRegion disc(2, {0, 1}, MakeVec({0.3, 0.0}), 0.5);  // the spiral about 0 crosses it
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const PlantSettings& settings : {PlantSettings{}, Rk4(3)}) {
    SCOPED_TRACE(ToString(settings.method));
    const Plant reference(*drift, disc, settings), detected(holonomic, disc, settings), mapped(constant, disc, settings);
    EXPECT_EQ(detected.input_map(), nullptr);
    EXPECT_NE(mapped.input_map(), nullptr);
    Vec x = MakeVec({0.0, 0.5}), y = x, z = x;
    std::size_t crossings = 0;
    for (int k = 0; k < 2000; ++k) {
      const double t = 0.01 * k;
      const Vec v = MakeVec({u(rng) - 0.3 * x[0], u(rng) - 0.3 * x[1]}), d = MakeVec({0.01 * u(rng), 0.01 * u(rng)});
      CrossingList a, b, c;
      reference.Advance(x, t, t + 0.01, v, d, a);
      detected.Advance(y, t, t + 0.01, v, d, b);
      mapped.Advance(z, t, t + 0.01, v, d, c);
      ASSERT_EQ(std::memcmp(x.data(), y.data(), 2 * sizeof(double)), 0) << "tick " << k;
      ASSERT_EQ(std::memcmp(x.data(), z.data(), 2 * sizeof(double)), 0) << "tick " << k;
      ASSERT_EQ(a.size, b.size);
      ASSERT_EQ(a.size, c.size);
      for (std::size_t i = 0; i < a.size; ++i) {
        EXPECT_EQ(a.items[i].time_s, b.items[i].time_s);
        EXPECT_EQ(a.items[i].time_s, c.items[i].time_s);
      }
      crossings += a.size;
    }
    EXPECT_GE(crossings, 2u);  // the walk does cross ∂F, so the crossing bits were compared
  }
}

TEST(PlantInputMap, MismatchedDimensionsThrowOneLine) {
  const models::Dynamics unicycle(std::make_shared<const models::ZeroDrift>(3),
                                  std::make_shared<const models::UnicycleInput>());
  const regions::BallRegion disc2(2, {0, 1}, MakeVec({0.0, 0.0}), 1.0);
  EXPECT_EQ(dwell::testing::MessageOf<std::invalid_argument>([&] { Plant(unicycle, disc2); }).second,
            "plant: drift has dimension 3 but the region lives in dimension 2");
  const regions::BallRegion disc3(3, {0, 1}, MakeVec({0.0, 0.0}), 1.0);
  const Plant plant(unicycle, disc3);
  Vec x = MakeVec({0.0, 0.0, 0.0});
  CrossingList list;
  EXPECT_EQ(dwell::testing::MessageOf<std::invalid_argument>([&] {
              plant.Advance(x, 0.0, 0.1, MakeVec({1.0, 0.0, 0.0}), Vec::Zero(3), list);
            }).second,
            "plant: Advance got x, v, d of dimensions 3, 3, 3; expected 3, 2 (input dimension m), 3 (state dimension n)");
  EXPECT_EQ(x, MakeVec({0.0, 0.0, 0.0}));
}

// ---------------------------------------------------------------------------
// Construction

TEST(PlantConstruction, RejectsMismatchedDimensionsAndBadTolerances) {
  const models::ZeroDrift drift3(3);
  const regions::BallRegion disc2(2, {0, 1}, MakeVec({0.0, 0.0}), 1.0);
  EXPECT_THROW(Plant(drift3, disc2), std::invalid_argument);
  const models::ZeroDrift drift2(2);
  EXPECT_THROW(Plant(drift2, disc2, PlantSettings{.absolute = 0.0}), std::invalid_argument);
  EXPECT_THROW(Plant(drift2, disc2, PlantSettings{.relative = -1.0}), std::invalid_argument);
  EXPECT_THROW(Plant(drift2, disc2, PlantSettings{.samples_per_step = 0}), std::invalid_argument);
  EXPECT_THROW(Plant(drift2, disc2, PlantSettings{.method = PlantMethod::kRungeKutta4, .substeps = 0}),
               std::invalid_argument);
  EXPECT_NO_THROW(Plant(drift2, disc2, PlantSettings{.samples_per_step = 1}));
  try {
    Plant(drift3, disc2);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dimension 3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dwell::sim
