// Switching / auxiliary trajectory (3-24), (4-20), (4-21): continuity and
// smoothness across every partition boundary, analytic ẋ_σ against central
// finite differences (seeded), the cushion reached exactly when the budget
// ends, g during u2, partition durations p_k Δt_u (and Table 3-2), the reset
// design, the intermediate point of §3.7, the hold point inside F and its
// derived margin, validation, no allocation.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <limits>
#include <memory>
#include <numbers>
#include <ostream>
#include <random>
#include <vector>

#include "dwell/error.hpp"
#include "dwell/planning/circle_path.hpp"
#include "dwell/planning/polyline_path.hpp"
#include "dwell/planning/switching_trajectory.hpp"
#include "dwell/regions/ball.hpp"

// Counts heap use inside Evaluate / Begin* (tests/support; off under ASan).
#include "../support/allocation_counter.hpp"

using dwell::testing::StartCounting;
using dwell::testing::StopCounting;

namespace dwell::planning {
namespace {

constexpr double kPi = std::numbers::pi;

/// A disc ‖(x_0, x_1) − c‖ <= r in an n-state (the regions layer's BallRegion).
std::shared_ptr<const regions::BallRegion> Disc(int dim, double center_x, double center_y, double radius) {
  return std::make_shared<regions::BallRegion>(dim, std::vector<int>{0, 1}, Vec{{center_x, center_y}}, radius);
}

// §3.6: F = unit disc, x_d = circle r = 2 m at π/5 rad/s, state (x, y, ψ),
// cushion 2√V_M = 2√0.2025 = 0.9 m, weights (0, 0.3, 0.4, 0.3).
std::shared_ptr<const regions::BallRegion> Section36Region() { return Disc(3, 0.0, 0.0, 1.0); }

std::shared_ptr<const CirclePath> Section36Path() {
  CirclePathOptions o;
  o.radius_m = 2.0;
  o.angular_rate_rad_s = kPi / 5.0;
  o.initial_phase_rad = 0.4;
  o.embedding.dim = 3;
  o.embedding.heading_component = 2;
  return std::make_shared<CirclePath>(o);
}

SwitchingTrajectoryOptions Section36Options(BlendKind blend) {
  SwitchingTrajectoryOptions o;
  o.cushion_depth_m = 2.0 * std::sqrt(0.2025);
  o.partition_weights = {0.0, 0.3, 0.4, 0.3};
  o.blend = blend;
  return o;
}

/// A variety of configurations for the law-based tests.
struct Config {
  std::string name;
  BlendKind blend;
  double scale = 1.0;
  double p0 = 0.0;
  bool off_centre_region = false;
  double hold_margin = -1.0;  ///< >= 0: HoldPoint::kInside at this depth; < 0: kBoundary
};

void PrintTo(const Config& c, std::ostream* os) { *os << c.name; }

std::vector<Config> AllConfigs() {
  std::vector<Config> configs;
  for (BlendKind blend : {BlendKind::kSmootherStep, BlendKind::kLinear}) {
    const std::string b(ToString(blend));
    configs.push_back({b + "_plain", blend});
    configs.push_back({b + "_intermediate", blend, 0.7});
    configs.push_back({b + "_p0", blend, 1.0, 0.1});
    configs.push_back({b + "_offcentre", blend, 0.8, 0.05, true});
    configs.push_back({b + "_hold_inside", blend, 1.0, 0.0, false, 0.0234});
    configs.push_back({b + "_hold_inside_offcentre", blend, 0.7, 0.05, true, 0.05});
  }
  return configs;
}

SwitchingTrajectory MakeTrajectory(const Config& c) {
  regions::ShapedRegionPtr region = c.off_centre_region ? Disc(3, 0.2, -0.1, 1.2)
                                                        : regions::ShapedRegionPtr(Section36Region());
  SwitchingTrajectoryOptions o = Section36Options(c.blend);
  o.intermediate_scale = c.scale;
  if (c.scale < 1.0) o.intermediate_components = {0, 1};
  o.partition_weights = {c.p0, 0.3 - c.p0 / 2, 0.4, 0.3 - c.p0 / 2};
  if (c.hold_margin >= 0.0) {
    o.hold_point = HoldPoint::kInside;
    o.hold_margin_m = c.hold_margin;
  }
  return SwitchingTrajectory(region, Section36Path(), o);
}

/// One observer-design cycle as a supervisor drives it: inside from t_a,
/// wait, excursion from t_u with budget Δt_u, hold at the cushion, inside again.
struct Cycle {
  double t_a = 0.5, dt_a = 0.26, t_u = 0.9, dt_u = 2.16, t_a2 = 3.4;
  SwitchingSchedule inside, excursion, inside2;

  explicit Cycle(const SwitchingTrajectory& trajectory)
      : inside(trajectory.MakeSchedule()), excursion(trajectory.MakeSchedule()), inside2(trajectory.MakeSchedule()) {
    EXPECT_EQ(trajectory.BeginInside(t_a, dt_a, inside), ScheduleStatus::kOk);
    excursion = inside;
    EXPECT_EQ(trajectory.BeginExcursion(t_u, dt_u, excursion), ScheduleStatus::kOk);
    inside2 = excursion;
    EXPECT_EQ(trajectory.BeginInside(t_a2, dt_a, inside2), ScheduleStatus::kOk);
  }
  const SwitchingSchedule& At(double t) const { return t < t_u ? inside : (t < t_a2 ? excursion : inside2); }
  /// Every time where x_σ changes formula.
  std::vector<double> Boundaries() const {
    std::vector<double> b = {t_a + dt_a, t_u};
    for (std::size_t j = 1; j < 5; ++j) b.push_back(excursion.partition_bounds_s[j]);
    b.push_back(t_a2);
    b.push_back(t_a2 + dt_a);
    return b;
  }
};

SwitchingSample Eval(const SwitchingTrajectory& tr, const Cycle& cycle, double t, Vec& x, Vec& x_dot) {
  return tr.Evaluate(t, cycle.At(t), x, x_dot);
}

// ---- partitions -------------------------------------------------------------------

TEST(SwitchingTrajectory, PartitionDurationsArePkTimesBudget) {
  SwitchingTrajectoryOptions o = Section36Options(BlendKind::kSmootherStep);
  o.partition_weights = {0.1, 0.25, 0.4, 0.25};
  const SwitchingTrajectory tr(Section36Region(), Section36Path(), o);
  SwitchingSchedule s = tr.MakeSchedule();
  const double t_u = 12.3, dt_u = 2.16;
  ASSERT_EQ(tr.BeginExcursion(t_u, dt_u, s), ScheduleStatus::kOk);
  const auto& b = s.partition_bounds_s;
  EXPECT_DOUBLE_EQ(b[0], t_u);
  EXPECT_DOUBLE_EQ(b[4], t_u + dt_u);
  for (std::size_t k = 0; k < 4; ++k) EXPECT_NEAR(b[k + 1] - b[k], o.partition_weights[k] * dt_u, 1e-12) << k;

  // Phases switch exactly at the bounds, and time left + elapsed = duration.
  const SwitchingPhase phases[] = {SwitchingPhase::kU0, SwitchingPhase::kU1, SwitchingPhase::kU2,
                                   SwitchingPhase::kU3};
  Vec x, x_dot;
  for (std::size_t k = 0; k < 4; ++k) {
    const double duration = b[k + 1] - b[k];
    for (double f : {0.0, 0.2, 0.5, 0.999}) {
      const double t = b[k] + f * duration;
      const SwitchingSample sample = tr.Evaluate(t, s, x, x_dot);
      EXPECT_EQ(sample.phase, phases[k]) << k << " " << f;
      EXPECT_NEAR(sample.phase_time_left_s, duration - (t - b[k]), 1e-12);
      EXPECT_NEAR(sample.rho, f, 1e-9);
    }
  }
  EXPECT_EQ(tr.Evaluate(b[4], s, x, x_dot).phase, SwitchingPhase::kAtCushion);
  EXPECT_EQ(tr.Evaluate(b[4] + 100.0, s, x, x_dot).phase, SwitchingPhase::kAtCushion);
  // A time before t_u is treated as t_u.
  EXPECT_EQ(tr.Evaluate(t_u - 1.0, s, x, x_dot).phase, SwitchingPhase::kU0);
}

TEST(SwitchingTrajectory, EmptyPartitionsAreSkipped) {
  SwitchingTrajectoryOptions o = Section36Options(BlendKind::kSmootherStep);
  o.partition_weights = {0.0, 0.5, 0.0, 0.5};  // no path following
  const SwitchingTrajectory tr(Section36Region(), Section36Path(), o);
  SwitchingSchedule s = tr.MakeSchedule();
  ASSERT_EQ(tr.BeginExcursion(1.0, 2.0, s), ScheduleStatus::kOk);
  Vec x, x_dot;
  EXPECT_EQ(tr.Evaluate(1.0, s, x, x_dot).phase, SwitchingPhase::kU1);
  EXPECT_EQ(tr.Evaluate(1.999, s, x, x_dot).phase, SwitchingPhase::kU1);
  EXPECT_EQ(tr.Evaluate(2.0, s, x, x_dot).phase, SwitchingPhase::kU3);
  // At the u1/u3 seam x_σ = g (u1 ends on g, u3 starts from g).
  ReferencePoints p;
  tr.EvaluateReferencePoints(2.0, p);
  EXPECT_LT((x - p.g).norm(), 1e-15);
}

// Table 3-2 (§3.7): weights 0.4, 0.2, 0.4 of the maximum dwell of Table 3-1.
TEST(SwitchingTrajectory, ReproducesTable32PartitionDurations) {
  SwitchingTrajectoryOptions o = Section36Options(BlendKind::kSmootherStep);
  o.partition_weights = {0.0, 0.4, 0.2, 0.4};
  o.intermediate_scale = 0.7;
  o.intermediate_components = {0, 1};
  const SwitchingTrajectory tr(Section36Region(), Section36Path(), o);
  struct Row {
    double max_dwell, part1, part2, part3;
  };
  const Row table[] = {{19.12, 7.65, 3.82, 7.65}, {19.38, 7.75, 3.88, 7.75}, {19.25, 7.70, 3.85, 7.70},
                       {19.72, 7.89, 3.94, 7.89}, {20.21, 8.08, 4.04, 8.08}, {19.08, 7.63, 3.82, 7.63},
                       {19.65, 7.86, 3.93, 7.86}, {22.35, 8.94, 4.47, 8.94}};
  SwitchingSchedule s = tr.MakeSchedule();
  for (const Row& row : table) {
    ASSERT_EQ(tr.BeginExcursion(0.0, row.max_dwell, s), ScheduleStatus::kOk);
    const auto& b = s.partition_bounds_s;
    // The table prints two decimals.
    EXPECT_NEAR(b[2] - b[1], row.part1, 0.005 + 1e-9) << row.max_dwell;
    EXPECT_NEAR(b[3] - b[2], row.part2, 0.005 + 1e-9) << row.max_dwell;
    EXPECT_NEAR(b[4] - b[3], row.part3, 0.005 + 1e-9) << row.max_dwell;
  }
}

// ---- continuity and smoothness -------------------------------------------------------

class SwitchingLaws : public ::testing::TestWithParam<Config> {};

TEST_P(SwitchingLaws, ContinuousAcrossEveryBoundary) {
  const SwitchingTrajectory tr = MakeTrajectory(GetParam());
  const Cycle cycle(tr);
  const double h = 1e-9;
  for (double b : cycle.Boundaries()) {
    Vec left, right, left_dot, right_dot, at, at_dot;
    Eval(tr, cycle, b - h, left, left_dot);
    Eval(tr, cycle, b + h, right, right_dot);
    Eval(tr, cycle, b, at, at_dot);
    // Speeds are a few m/s at most: 2h · 10 m/s bounds any continuous change.
    EXPECT_LT((left - right).norm(), 1e-7) << GetParam().name << " boundary " << b;
    EXPECT_LT((left - at).norm(), 1e-7) << GetParam().name << " boundary " << b;
  }
}

TEST_P(SwitchingLaws, VelocityContinuousWithSmootherStepOnly) {
  const Config& c = GetParam();
  const SwitchingTrajectory tr = MakeTrajectory(c);
  const Cycle cycle(tr);
  const double h = 1e-9;
  double largest_jump = 0.0;
  for (double b : cycle.Boundaries()) {
    Vec left, right, left_dot, right_dot;
    Eval(tr, cycle, b - h, left, left_dot);
    Eval(tr, cycle, b + h, right, right_dot);
    const double jump = (left_dot - right_dot).norm();
    largest_jump = std::max(largest_jump, jump);
    if (c.blend == BlendKind::kSmootherStep) {
      EXPECT_LT(jump, 1e-6) << c.name << " boundary " << b;
    }
  }
  if (c.blend == BlendKind::kLinear) {
    EXPECT_GT(largest_jump, 0.1) << "the linear blend of (4-20)/(4-21) is only C0";
  }
}

TEST_P(SwitchingLaws, VelocityMatchesCentralFiniteDifferences) {
  const Config& c = GetParam();
  const SwitchingTrajectory tr = MakeTrajectory(c);
  const Cycle cycle(tr);
  const std::vector<double> boundaries = cycle.Boundaries();
  const double h = 1e-6;
  std::mt19937_64 rng(3124);
  std::uniform_real_distribution<double> time(cycle.t_a - 0.2, cycle.t_a2 + 1.0);
  int checked = 0;
  for (int i = 0; i < 3000; ++i) {
    const double t = time(rng);
    bool near = std::abs(t - cycle.t_a) < 2 * h;
    for (double b : boundaries) near = near || std::abs(t - b) < 2 * h;
    if (near) continue;
    // Finite differences with one schedule (the one in force at t).
    const SwitchingSchedule& s = cycle.At(t);
    Vec x, x_dot, x_plus, x_minus, unused;
    tr.Evaluate(t, s, x, x_dot);
    tr.Evaluate(t + h, s, x_plus, unused);
    tr.Evaluate(t - h, s, x_minus, unused);
    const Vec fd = (x_plus - x_minus) / (2.0 * h);
    EXPECT_LT((fd - x_dot).norm(), 1e-6 * std::max(1.0, x_dot.norm())) << c.name << " t " << t;
    ++checked;
  }
  EXPECT_GT(checked, 2900);
}

TEST_P(SwitchingLaws, ReachesTheCushionExactlyWhenTheBudgetEnds) {
  const SwitchingTrajectory tr = MakeTrajectory(GetParam());
  const Cycle cycle(tr);
  const double t_end = cycle.t_u + cycle.dt_u;
  Vec x, x_dot;
  ReferencePoints p;
  tr.EvaluateReferencePoints(t_end, p);
  EXPECT_EQ(tr.Evaluate(t_end, cycle.excursion, x, x_dot).phase, SwitchingPhase::kAtCushion);
  EXPECT_EQ(x, p.x_eps);
  const SwitchingSample before = tr.Evaluate(std::nextafter(t_end, 0.0), cycle.excursion, x, x_dot);
  EXPECT_EQ(before.phase, SwitchingPhase::kU3);
  EXPECT_LT((x - p.x_eps).norm(), 1e-12);
  // The cushion lies depth-deep inside F (4-16).
  EXPECT_NEAR(tr.region().Witness(p.x_eps), -tr.options().cushion_depth_m, 1e-12);
  // Then it holds at the (moving) cushion.
  for (double t : {t_end + 0.1, t_end + 0.4}) {
    tr.Evaluate(t, cycle.excursion, x, x_dot);
    tr.EvaluateReferencePoints(t, p);
    EXPECT_EQ(x, p.x_eps);
    EXPECT_EQ(x_dot, p.x_eps_dot);
  }
}

TEST_P(SwitchingLaws, EqualsThePathDuringU2) {
  const SwitchingTrajectory tr = MakeTrajectory(GetParam());
  const Cycle cycle(tr);
  const auto& b = cycle.excursion.partition_bounds_s;
  Vec x, x_dot;
  ReferencePoints p;
  for (int i = 0; i < 50; ++i) {
    const double t = b[2] + (b[3] - b[2]) * i / 50.0;
    EXPECT_EQ(tr.Evaluate(t, cycle.excursion, x, x_dot).phase, SwitchingPhase::kU2);
    tr.EvaluateReferencePoints(t, p);
    EXPECT_EQ(x, p.g);
    EXPECT_EQ(x_dot, p.g_dot);
  }
}

TEST_P(SwitchingLaws, InsidePhaseRunsFromCushionToIntermediatePoint) {
  const SwitchingTrajectory tr = MakeTrajectory(GetParam());
  const Cycle cycle(tr);
  Vec x, x_dot;
  ReferencePoints p;
  tr.EvaluateReferencePoints(cycle.t_a, p);
  EXPECT_EQ(tr.Evaluate(cycle.t_a, cycle.inside, x, x_dot).phase, SwitchingPhase::kInside);
  EXPECT_LT((x - p.x_eps).norm(), 1e-15);
  const double t_end = cycle.t_a + cycle.dt_a;
  tr.EvaluateReferencePoints(t_end, p);
  EXPECT_EQ(tr.Evaluate(t_end, cycle.inside, x, x_dot).phase, SwitchingPhase::kAwaitingExit);
  EXPECT_EQ(x, p.x_int);
  // The excursion starts where the inside phase ended.
  tr.EvaluateReferencePoints(cycle.t_u, p);
  Vec y, y_dot;
  tr.Evaluate(cycle.t_u, cycle.excursion, y, y_dot);
  EXPECT_LT((y - p.x_int).norm(), 1e-15);
}

INSTANTIATE_TEST_SUITE_P(Configs, SwitchingLaws, ::testing::ValuesIn(AllConfigs()),
                         [](const ::testing::TestParamInfo<Config>& param_info) { return param_info.param.name; });

// ---- reset design (4-21) ------------------------------------------------------------

TEST(SwitchingTrajectory, ResetDesignStartsAtTheFrozenAnchor) {
  for (BlendKind blend : {BlendKind::kSmootherStep, BlendKind::kLinear}) {
    SwitchingTrajectoryOptions o = Section36Options(blend);
    o.partition_weights = {0.0, 0.4, 0.3, 0.3};  // §4.6
    const SwitchingTrajectory tr(Section36Region(), Section36Path(), o);
    SwitchingSchedule s = tr.MakeSchedule();
    const Vec anchor{{0.62, -0.35, 0.2}};  // x(t_a) measured at entry
    const double t_a = 4.0, dt_u = 18.0;
    ASSERT_EQ(tr.BeginReset(t_a, anchor, dt_u, s), ScheduleStatus::kOk);
    EXPECT_EQ(s.mode, ScheduleMode::kResetExcursion);
    Vec x, x_dot;
    EXPECT_EQ(tr.Evaluate(t_a, s, x, x_dot).phase, SwitchingPhase::kU1);
    EXPECT_EQ(x, anchor);
    ReferencePoints p;
    tr.EvaluateReferencePoints(t_a, p);
    if (blend == BlendKind::kSmootherStep) {
      EXPECT_LT(x_dot.norm(), 1e-15);  // S(0) = S'(0) = 0 and the anchor is frozen
    } else {
      EXPECT_LT((x_dot - (p.g - anchor) / (0.4 * dt_u)).norm(), 1e-12);
    }
    // The anchor does not follow the path: halfway through u1 x_σ is the blend of it and g.
    const double t_half = t_a + 0.2 * dt_u;
    tr.Evaluate(t_half, s, x, x_dot);
    tr.EvaluateReferencePoints(t_half, p);
    EXPECT_LT((x - (0.5 * p.g + 0.5 * anchor)).norm(), 1e-12);  // S(½) = ½ for both blends
    // Ends at the cushion when the budget runs out.
    tr.Evaluate(t_a + dt_u, s, x, x_dot);
    tr.EvaluateReferencePoints(t_a + dt_u, p);
    EXPECT_EQ(x, p.x_eps);
    // The next entry restarts from the new measurement.
    const Vec anchor2{{-0.1, 0.7, 3.0}};
    ASSERT_EQ(tr.BeginReset(t_a + dt_u + 1.0, anchor2, dt_u, s), ScheduleStatus::kOk);
    tr.Evaluate(t_a + dt_u + 1.0, s, x, x_dot);
    EXPECT_EQ(x, anchor2);
  }
}

TEST(SwitchingTrajectory, ResetDesignWithP0HoldsAtTheAnchor) {
  SwitchingTrajectoryOptions o = Section36Options(BlendKind::kSmootherStep);
  o.partition_weights = {0.1, 0.3, 0.3, 0.3};
  const SwitchingTrajectory tr(Section36Region(), Section36Path(), o);
  SwitchingSchedule s = tr.MakeSchedule();
  const Vec anchor{{0.5, 0.5, 0.0}};
  ASSERT_EQ(tr.BeginReset(0.0, anchor, 10.0, s), ScheduleStatus::kOk);
  Vec x, x_dot;
  for (double t : {0.0, 0.5, 0.999}) {
    EXPECT_EQ(tr.Evaluate(t, s, x, x_dot).phase, SwitchingPhase::kU0);
    EXPECT_EQ(x, anchor);
    EXPECT_EQ(x_dot.norm(), 0.0);
  }
}

// ---- intermediate point (§3.7) ------------------------------------------------------

TEST(SwitchingTrajectory, IntermediatePointIsScaledTowardTheInscribedCentre) {
  SwitchingTrajectoryOptions o = Section36Options(BlendKind::kSmootherStep);
  o.partition_weights = {0.0, 0.4, 0.2, 0.4};
  o.intermediate_scale = 0.7;
  o.intermediate_components = {0, 1};
  const SwitchingTrajectory tr(Section36Region(), Section36Path(), o);
  ReferencePoints p;
  for (double t : {0.0, 1.7, 5.2}) {
    tr.EvaluateReferencePoints(t, p);
    EXPECT_NEAR(p.x_int[0], 0.7 * p.x_b[0], 1e-15);  // x_int = 0.7 x_b (§3.7), c = origin
    EXPECT_NEAR(p.x_int[1], 0.7 * p.x_b[1], 1e-15);
    EXPECT_EQ(p.x_int[2], p.x_b[2]);  // the heading is not scaled
    EXPECT_EQ(p.x_b[2], p.g[2]);
    EXPECT_NEAR(p.x_int_dot[0], 0.7 * p.x_b_dot[0], 1e-15);
    EXPECT_NEAR(tr.region().Witness(p.x_int), -0.3, 1e-12);
  }
  // Off-centre region: scaled about the inscribed centre, not the origin.
  const auto region = Disc(3, 0.2, -0.1, 1.2);
  const SwitchingTrajectory off(region, Section36Path(), o);
  off.EvaluateReferencePoints(2.0, p);
  EXPECT_NEAR(p.x_int[0], 0.2 + 0.7 * (p.x_b[0] - 0.2), 1e-15);
  EXPECT_NEAR(p.x_int[1], -0.1 + 0.7 * (p.x_b[1] + 0.1), 1e-15);
  EXPECT_NEAR(region->Witness(p.x_int), -0.3 * 1.2, 1e-12);
}

// ---- the hold point ---------------------------------------------------------------------

// GIVEN §3.6's disc and hold_point inside at depth m WHEN the reference points
// are evaluated THEN x_int = x_b + Φ, ‖Φ‖ = m along the inward normal (the
// ball of radius m around it lies in F), moving with x_b; with §3.7's scale
// it is c + s (x_b + Φ − c); the boundary option keeps x_int = x_b exactly.
TEST(SwitchingTrajectory, InsideHoldPointIsTheMarginDeepOnTheInwardNormal) {
  constexpr double m = 0.0234;
  SwitchingTrajectoryOptions o = Section36Options(BlendKind::kSmootherStep);
  const SwitchingTrajectory boundary(Section36Region(), Section36Path(), o);
  o.hold_point = HoldPoint::kInside;
  o.hold_margin_m = m;
  const SwitchingTrajectory inside(Section36Region(), Section36Path(), o);
  o.intermediate_scale = 0.7;
  o.intermediate_components = {0, 1};
  const SwitchingTrajectory scaled(Section36Region(), Section36Path(), o);
  ReferencePoints p, q, r;
  for (double t : {0.0, 1.7, 5.2}) {
    boundary.EvaluateReferencePoints(t, p);
    EXPECT_EQ(p.x_int, p.x_b);
    EXPECT_EQ(p.x_int_dot, p.x_b_dot);
    inside.EvaluateReferencePoints(t, q);
    EXPECT_EQ(q.x_b, p.x_b);  // x_b itself stays on ∂F
    for (int i : {0, 1}) {
      EXPECT_NEAR(q.x_int[i], (1.0 - m) * q.x_b[i], 1e-15);  // unit disc about the origin
      EXPECT_NEAR(q.x_int_dot[i], (1.0 - m) * q.x_b_dot[i], 1e-15);
    }
    EXPECT_EQ(q.x_int[2], q.x_b[2]);  // the heading is not constrained by F
    EXPECT_NEAR(inside.region().Witness(q.x_int), -m, 1e-12);
    scaled.EvaluateReferencePoints(t, r);
    EXPECT_NEAR(r.x_int[0], 0.7 * (1.0 - m) * r.x_b[0], 1e-15);
    EXPECT_NEAR(scaled.region().Witness(r.x_int), -(1.0 - 0.7 * (1.0 - m)), 1e-12);
  }
  // Held after the inside phase: at x_int, m inside F.
  SwitchingSchedule s = inside.MakeSchedule();
  ASSERT_EQ(inside.BeginInside(0.5, 0.26, s), ScheduleStatus::kOk);
  Vec x, x_dot;
  EXPECT_EQ(inside.Evaluate(0.9, s, x, x_dot).phase, SwitchingPhase::kAwaitingExit);
  EXPECT_NEAR(inside.region().Witness(x), -m, 1e-12);
  EXPECT_NE(inside.Describe().find("hold point 0.0234 m inside F"), std::string::npos) << inside.Describe();
  EXPECT_EQ(boundary.Describe().find("hold point"), std::string::npos) << boundary.Describe();
}

/// S(ρ) of a blend, written out again (3-23).
double S(BlendKind blend, double rho) {
  return blend == BlendKind::kLinear ? rho : rho * rho * rho * (10.0 + rho * (-15.0 + 6.0 * rho));
}

// GIVEN the bounds of §3.6 (2√V_M = 0.9 m, 2√V_T = 0.02 m, cushion 0.9 m) and
// others WHEN the hold margin m is derived THEN m >= E_T, the depth S m +
// (1 − S) D never falls below the error bound E_M^{1−ρ} E_T^ρ on a dense
// grid of ρ, and 0.999 m does fall below it somewhere (m is the least such).
TEST(DeriveHoldMargin, IsTheLeastDepthThatCoversTheDecayingBound) {
  struct Case {
    double e_m, e_t, d;
    BlendKind blend;
  };
  for (const Case& c : {Case{0.9, 0.02, 0.9, BlendKind::kSmootherStep}, Case{0.9, 2.0 * std::sqrt(3e-8), 0.9, BlendKind::kSmootherStep},
                        Case{0.9, 0.14, 0.9, BlendKind::kSmootherStep}, Case{0.9, 0.14, 0.9, BlendKind::kLinear},
                        Case{0.5, 0.05, 0.8, BlendKind::kSmootherStep}, Case{0.9, 0.02, 0.6, BlendKind::kSmootherStep}}) {
    const double m = DeriveHoldMargin(c.e_m, c.e_t, c.d, c.blend);
    EXPECT_GE(m, c.e_t);
    const double d = c.d, e0 = std::min(c.e_m, c.d);  // a thinner cushion bounds the start
    double worst = std::numeric_limits<double>::infinity();  // min over ρ of depth − bound with 0.999 m
    for (int k = 1; k <= 200000; ++k) {
      const double rho = k / 200000.0, s = S(c.blend, rho);
      const double bound = std::pow(e0, 1.0 - rho) * std::pow(c.e_t, rho);
      EXPECT_GE(s * m + (1.0 - s) * d, bound - 1e-12 * c.e_m) << rho;
      worst = std::min(worst, s * 0.999 * m + (1.0 - s) * d - bound);
    }
    EXPECT_LT(worst, 0.0) << "m = " << m << " is not the least";
  }
  // §3.6: a little above 2√V_T = 0.02 m; the smootherstep's flat end makes it larger than E_T.
  EXPECT_NEAR(DeriveHoldMargin(0.9, 0.02, 0.9, BlendKind::kSmootherStep), 0.023436, 1e-6);
  // A linear blend is steep at ρ = 1: the hold itself decides, m = E_T.
  EXPECT_DOUBLE_EQ(DeriveHoldMargin(0.9, 0.14, 0.9, BlendKind::kLinear), 0.14);
}

TEST(DeriveHoldMargin, RejectsBoundsThatDoNotDecay) {
  const auto expect_invalid = [](double e_m, double e_t, double d, const std::string& parameter) {
    try {
      (void)DeriveHoldMargin(e_m, e_t, d, BlendKind::kSmootherStep);
      ADD_FAILURE() << "no exception for " << parameter;
    } catch (const InvalidParameter& e) {
      EXPECT_EQ(e.parameter(), parameter) << e.what();
    }
  };
  expect_invalid(0.0, 0.0, 0.9, "entry_bound_m");
  expect_invalid(0.9, 0.9, 0.9, "exit_bound_m");
  expect_invalid(0.9, -0.1, 0.9, "exit_bound_m");
  expect_invalid(0.9, std::nan(""), 0.9, "exit_bound_m");
  expect_invalid(0.9, 0.02, 0.0, "cushion_depth_m");
  EXPECT_NEAR(DeriveHoldMargin(0.9, 0.0, 0.9, BlendKind::kSmootherStep), 0.0, 1e-12);  // E_T = 0: the bound reaches 0
}

// ---- inside phase, α, idle ----------------------------------------------------------

TEST(SwitchingTrajectory, InsideDurationIsLowerBoundedByAlpha) {
  SwitchingTrajectoryOptions o = Section36Options(BlendKind::kSmootherStep);
  o.min_inside_duration_s = 0.25;
  const SwitchingTrajectory tr(Section36Region(), Section36Path(), o);
  SwitchingSchedule s = tr.MakeSchedule();
  ASSERT_EQ(tr.BeginInside(1.0, 0.0, s), ScheduleStatus::kOk);  // no minimum dwell needed
  EXPECT_DOUBLE_EQ(s.inside_duration_s, 0.25);                   // Remark 3.3
  Vec x, x_dot;
  const SwitchingSample mid = tr.Evaluate(1.1, s, x, x_dot);
  EXPECT_EQ(mid.phase, SwitchingPhase::kInside);
  EXPECT_NEAR(mid.phase_time_left_s, 0.15, 1e-12);
  EXPECT_NEAR(mid.rho, 0.4, 1e-12);
  EXPECT_EQ(tr.Evaluate(1.25, s, x, x_dot).phase, SwitchingPhase::kAwaitingExit);
  ASSERT_EQ(tr.BeginInside(1.0, 3.31, s), ScheduleStatus::kOk);
  EXPECT_DOUBLE_EQ(s.inside_duration_s, 3.31);
}

TEST(SwitchingTrajectory, IdleScheduleHoldsAtTheCushion) {
  const SwitchingTrajectory tr(Section36Region(), Section36Path(), Section36Options(BlendKind::kSmootherStep));
  const SwitchingSchedule s = tr.MakeSchedule();
  Vec x, x_dot;
  ReferencePoints p;
  tr.EvaluateReferencePoints(0.3, p);
  const SwitchingSample sample = tr.Evaluate(0.3, s, x, x_dot);
  EXPECT_EQ(sample.phase, SwitchingPhase::kIdle);
  EXPECT_EQ(x, p.x_eps);
  EXPECT_EQ(x_dot, p.x_eps_dot);
  EXPECT_TRUE(tr.region().Contains(x));
}

TEST(SwitchingTrajectory, EarlyBeginInsideRestartsAtTheCushion) {
  // Documented behaviour: beginning the inside phase before u3 reached x_ε jumps to x_ε.
  const SwitchingTrajectory tr(Section36Region(), Section36Path(), Section36Options(BlendKind::kSmootherStep));
  SwitchingSchedule s = tr.MakeSchedule();
  ASSERT_EQ(tr.BeginExcursion(0.0, 2.0, s), ScheduleStatus::kOk);
  ASSERT_EQ(tr.BeginInside(1.9, 0.5, s), ScheduleStatus::kOk);
  Vec x, x_dot;
  ReferencePoints p;
  tr.Evaluate(1.9, s, x, x_dot);
  tr.EvaluateReferencePoints(1.9, p);
  EXPECT_EQ(x, p.x_eps);
}

TEST(SwitchingTrajectory, WorksOnAPolylinePath) {
  PolylinePathOptions po;
  po.waypoints = {{1.5, -1.5}, {1.5, 1.5}, {-1.5, 1.5}, {-1.5, -1.5}};
  po.closed = true;
  po.speed_mps = 0.3;
  const auto path = std::make_shared<PolylinePath>(po);
  const auto region = Disc(2, 0.0, 0.0, 1.0);
  SwitchingTrajectoryOptions o;
  o.cushion_depth_m = 0.5;
  const SwitchingTrajectory tr(region, path, o);
  SwitchingSchedule s = tr.MakeSchedule();
  ASSERT_EQ(tr.BeginExcursion(0.0, 10.0, s), ScheduleStatus::kOk);
  Vec x, x_dot;
  tr.Evaluate(0.0, s, x, x_dot);
  EXPECT_NEAR(region->Witness(x), 0.0, 1e-12);  // starts on ∂F
  tr.Evaluate(10.0, s, x, x_dot);
  EXPECT_NEAR(region->Witness(x), -0.5, 1e-12);  // ends at the cushion
}

// ---- validation -----------------------------------------------------------------------

void ExpectInvalid(const SwitchingTrajectoryOptions& o, const std::string& parameter, const std::string& hint,
                   regions::ShapedRegionPtr region = Section36Region(), PathPtr path = Section36Path()) {
  try {
    SwitchingTrajectory tr(std::move(region), std::move(path), o);
    ADD_FAILURE() << "no exception for " << parameter;
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), parameter) << e.what();
    EXPECT_NE(std::string(e.what()).find(hint), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("SwitchingTrajectory: "), std::string::npos) << e.what();
  }
}

TEST(SwitchingTrajectory, RejectsInvalidWeights) {
  SwitchingTrajectoryOptions o = Section36Options(BlendKind::kSmootherStep);
  o.partition_weights = {0.0, 0.3, 0.3, 0.3};
  ExpectInvalid(o, "partition_weights", "p0 + p1 + p2 + p3 = 1");
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("sum 0.9"), std::string::npos) << error;
  o.partition_weights = {0.0, 0.0, 0.7, 0.3};
  ExpectInvalid(o, "partition_weights[1]", "in (0, 1)");
  o.partition_weights = {0.0, 0.5, 0.5, 0.0};
  ExpectInvalid(o, "partition_weights[3]", "in (0, 1)");
  o.partition_weights = {-0.1, 0.4, 0.4, 0.3};
  ExpectInvalid(o, "partition_weights[0]", "in [0, 1)");
  o.partition_weights = {0.0, 0.3, std::nan(""), 0.3};
  ExpectInvalid(o, "partition_weights[2]", "finite");
  o.partition_weights = {0.0, 0.3, 0.4, 0.3 + 5e-10};  // within 1e-9 of 1: accepted
  EXPECT_TRUE(o.IsValid(&error)) << error;
  EXPECT_NO_THROW(SwitchingTrajectory(Section36Region(), Section36Path(), o));
}

TEST(SwitchingTrajectory, RejectsInvalidDepthScaleAlphaAndShapes) {
  SwitchingTrajectoryOptions o = Section36Options(BlendKind::kSmootherStep);
  o.cushion_depth_m = 1.2;  // unit disc: at most 1
  ExpectInvalid(o, "cushion_depth_m", "<= region.MaxCushionDepth() = 1");
  o.cushion_depth_m = 0.0;
  ExpectInvalid(o, "cushion_depth_m", "> 0");
  o = Section36Options(BlendKind::kSmootherStep);
  o.min_inside_duration_s = 0.0;
  ExpectInvalid(o, "min_inside_duration_s", "> 0");
  o.min_inside_duration_s = -1.0;
  ExpectInvalid(o, "min_inside_duration_s", "> 0");
  o = Section36Options(BlendKind::kSmootherStep);
  o.intermediate_scale = 0.0;
  ExpectInvalid(o, "intermediate_scale", "in (0, 1]");
  o.intermediate_scale = 1.5;
  ExpectInvalid(o, "intermediate_scale", "in (0, 1]");
  o.intermediate_scale = 0.7;
  ExpectInvalid(o, "intermediate_components", "when intermediate_scale < 1");
  o.intermediate_components = {0, 3};
  ExpectInvalid(o, "intermediate_components[1]", "< dim = 3");
  o.intermediate_components = {1, 1};
  ExpectInvalid(o, "intermediate_components[1]", "not listed before");
  o = Section36Options(BlendKind::kSmootherStep);
  ExpectInvalid(o, "path.dim", "region.dim() = 2", Disc(2, 0.0, 0.0, 1.0));
  ExpectInvalid(o, "region", "a feedback region", nullptr);
  ExpectInvalid(o, "path", "a desired path", Section36Region(), nullptr);
}

TEST(SwitchingTrajectory, RejectsAHoldMarginOutsideF) {
  SwitchingTrajectoryOptions o = Section36Options(BlendKind::kSmootherStep);
  o.hold_margin_m = -0.1;
  ExpectInvalid(o, "hold_margin_m", ">= 0");
  o.hold_margin_m = std::nan("");
  ExpectInvalid(o, "hold_margin_m", "finite");
  o.hold_margin_m = 1.5;  // unused on the boundary
  EXPECT_NO_THROW(SwitchingTrajectory(Section36Region(), Section36Path(), o));
  o.hold_point = HoldPoint::kInside;
  ExpectInvalid(o, "hold_margin_m", "<= region.MaxCushionDepth() = 1");
}

TEST(SwitchingTrajectory, BeginRejectsBadInputsAndKeepsTheSchedule) {
  const SwitchingTrajectory tr(Section36Region(), Section36Path(), Section36Options(BlendKind::kSmootherStep));
  SwitchingSchedule s = tr.MakeSchedule();
  ASSERT_EQ(tr.BeginExcursion(1.0, 2.0, s), ScheduleStatus::kOk);
  const SwitchingSchedule before = s;
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::nan("");
  EXPECT_EQ(tr.BeginInside(nan, 1.0, s), ScheduleStatus::kInvalidTime);
  EXPECT_EQ(tr.BeginInside(0.0, -1.0, s), ScheduleStatus::kInvalidDuration);
  EXPECT_EQ(tr.BeginInside(0.0, inf, s), ScheduleStatus::kInvalidDuration);
  EXPECT_EQ(tr.BeginExcursion(inf, 1.0, s), ScheduleStatus::kInvalidTime);
  EXPECT_EQ(tr.BeginExcursion(0.0, 0.0, s), ScheduleStatus::kInvalidDuration);
  EXPECT_EQ(tr.BeginExcursion(0.0, inf, s), ScheduleStatus::kInvalidDuration);  // an unbounded budget must be capped
  EXPECT_EQ(tr.BeginExcursion(0.0, nan, s), ScheduleStatus::kInvalidDuration);
  EXPECT_EQ(tr.BeginExcursion(1e308, 1.7e308, s), ScheduleStatus::kInvalidDuration);  // end overflows
  EXPECT_EQ(tr.BeginReset(0.0, Vec{{1.0, 2.0}}, 1.0, s), ScheduleStatus::kInvalidAnchor);
  EXPECT_EQ(tr.BeginReset(0.0, Vec{{1.0, nan, 0.0}}, 1.0, s), ScheduleStatus::kInvalidAnchor);
  EXPECT_EQ(tr.BeginReset(0.0, Vec{{1.0, 0.0, 0.0}}, -2.0, s), ScheduleStatus::kInvalidDuration);
  EXPECT_EQ(s.mode, before.mode);
  EXPECT_EQ(s.partition_bounds_s, before.partition_bounds_s);
  EXPECT_EQ(s.excursion_budget_s, before.excursion_budget_s);
  EXPECT_EQ(s.inside_duration_s, before.inside_duration_s);
}

// ---- strings, allocation ----------------------------------------------------------------

TEST(SwitchingTrajectory, EnumsRoundTripToStrings) {
  for (BlendKind kind : {BlendKind::kSmootherStep, BlendKind::kLinear}) {
    EXPECT_EQ(ParseBlendKind(ToString(kind)), kind);
  }
  EXPECT_FALSE(ParseBlendKind("cubic").has_value());
  for (HoldPoint point : {HoldPoint::kInside, HoldPoint::kBoundary}) EXPECT_EQ(ParseHoldPoint(ToString(point)), point);
  EXPECT_FALSE(ParseHoldPoint("centre").has_value());
  EXPECT_EQ(ToString(SwitchingPhase::kAtCushion), "at_cushion");
  EXPECT_EQ(ToString(SwitchingPhase::kU2), "u2");
  EXPECT_EQ(ToString(ScheduleStatus::kInvalidAnchor), "invalid_anchor");
  const SwitchingTrajectory tr(Section36Region(), Section36Path(), Section36Options(BlendKind::kLinear));
  EXPECT_NE(tr.Describe().find("blend linear"), std::string::npos) << tr.Describe();
}

TEST(SwitchingTrajectory, BeginAndEvaluateDoNotAllocate) {
  if (!kAllocationCountingAvailable) GTEST_SKIP() << "allocation counting needs glibc without ASan";
  for (const std::size_t config : {std::size_t{1}, std::size_t{5}}) {  // §3.7's scale; the hold point inside
    const SwitchingTrajectory tr = MakeTrajectory(AllConfigs()[config]);
    SwitchingSchedule s = tr.MakeSchedule();
    Vec x, x_dot;
    const Vec anchor{{0.1, 0.2, 0.0}};
    ReferencePoints p;
    // The counter sees a real allocation.
    StartCounting();
    void* volatile probe = std::malloc(64);
    const long probe_count = StopCounting();
    std::free(probe);
    ASSERT_EQ(probe_count, 1);

    StartCounting();
    double sum = 0.0;
    ScheduleStatus status = tr.BeginInside(0.0, 0.3, s);
    for (int i = 0; i < 100; ++i) sum += tr.Evaluate(0.01 * i, s, x, x_dot).rho;
    status = tr.BeginExcursion(0.5, 2.0, s);
    for (int i = 0; i < 300; ++i) sum += tr.Evaluate(0.5 + 0.01 * i, s, x, x_dot).rho;
    status = tr.BeginReset(3.0, anchor, 2.0, s);
    for (int i = 0; i < 300; ++i) sum += tr.Evaluate(3.0 + 0.01 * i, s, x, x_dot).rho;
    tr.EvaluateReferencePoints(1.0, p);
    const long count = StopCounting();
    EXPECT_EQ(status, ScheduleStatus::kOk);
    EXPECT_GT(sum, 0.0);
    EXPECT_EQ(count, 0);
  }
}

}  // namespace
}  // namespace dwell::planning
