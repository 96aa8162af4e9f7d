// PlanVisibility: the visible and lost intervals of a path through a camera's
// field of view, checked against closed forms (a robot turning in place, the
// landmark on its x-axis: seen iff |θ(t)| <= φ/2) and against an independent
// bearing computation sampled densely (the angle between the camera axis and
// the landmark as atan2(u × d, u · d), no remainder, no witness): a loss that
// starts at t = 0 and one that lasts to the end, a tangency from inside (no
// loss) and a near tangency (a loss far shorter than the grid), a regain
// shorter than the grid, the ±π seam of the bearing and the unwrapped
// heading past +π (§2.4's path), budgets, and the validation messages.

#include "dwell/planning/visibility_plan.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "../support/test_helpers.hpp"
#include "dwell/planning/bezier_path.hpp"
#include "dwell/regions/field_of_view.hpp"

namespace dwell::planning {
namespace {

using dwell::testing::InvalidParameterMessage;
constexpr double kPi = std::numbers::pi;

/// A pose path q(t) = (x, y, θ) from a function (the derivative is not used by the plan).
class PosePath final : public Path {
 public:
  explicit PosePath(std::function<void(double, double&, double&, double&)> pose) : pose_(std::move(pose)) {}
  int dim() const override { return 3; }
  void Evaluate(double t, Vec& g, Vec& g_dot) const override {
    g.resize(3);
    g_dot.setZero(3);
    pose_(t, g[0], g[1], g[2]);
  }
  std::string Describe() const override { return "pose path"; }

 private:
  std::function<void(double, double&, double&, double&)> pose_;
};

regions::FieldOfViewRegion View(double lx, double ly, double full_angle) {
  regions::FieldOfViewConfig c;
  c.landmark_x_m = lx;
  c.landmark_y_m = ly;
  c.viewing_angle_rad = full_angle;
  return regions::FieldOfViewRegion(c);
}

VisibilityPlanOptions Over(double t0, double t1, double step) {
  VisibilityPlanOptions o;
  o.start_s = t0;
  o.end_s = t1;
  o.grid_step_s = step;
  return o;
}

/// Independent of the witness: the signed angle from the camera axis u = (cos θ, sin θ) to d = l − p.
bool SeenIndependently(const Path& path, double lx, double ly, double full_angle, double t) {
  Vec g, g_dot;
  path.Evaluate(t, g, g_dot);
  const double ux = std::cos(g[2]), uy = std::sin(g[2]);
  const double dx = lx - g[0], dy = ly - g[1];
  return std::abs(std::atan2(ux * dy - uy * dx, ux * dx + uy * dy)) <= 0.5 * full_angle;
}

/// The plan's verdict at t: the interval holding t.
bool PlannedVisible(const VisibilityPlan& plan, double t) {
  for (const auto& i : plan.intervals) {
    if (t >= i.start_s && t <= i.end_s) return i.visible;
  }
  ADD_FAILURE() << "t = " << t << " is in no interval";
  return false;
}

/// Intervals alternate, are ordered, join exactly and cover [start, end].
void ExpectWellFormed(const VisibilityPlan& plan) {
  ASSERT_FALSE(plan.intervals.empty());
  EXPECT_EQ(plan.intervals.front().start_s, plan.options.start_s);
  EXPECT_EQ(plan.intervals.back().end_s, plan.options.end_s);
  EXPECT_TRUE(plan.intervals.front().from_start);
  EXPECT_TRUE(plan.intervals.back().to_end);
  for (std::size_t k = 0; k < plan.intervals.size(); ++k) {
    EXPECT_GT(plan.intervals[k].length_s(), 0.0) << k;
    if (k == 0) continue;
    EXPECT_EQ(plan.intervals[k].start_s, plan.intervals[k - 1].end_s) << k;
    EXPECT_NE(plan.intervals[k].visible, plan.intervals[k - 1].visible) << k;
    EXPECT_FALSE(plan.intervals[k].from_start) << k;
    EXPECT_FALSE(plan.intervals[k - 1].to_end) << k;
  }
  EXPECT_EQ(plan.crossings, plan.intervals.size() - 1);
}

/// Dense sampling with the independent bearing agrees with the plan except
/// within `margin` of a planned crossing; and every planned interval holds a
/// sample of its own kind (none is spurious) when it is longer than 2 steps.
void ExpectAgreesWithDenseSampling(const VisibilityPlan& plan, const Path& path, double lx, double ly, double angle,
                                   double step, double margin) {
  const double t0 = plan.options.start_s, t1 = plan.options.end_s;
  const auto n = static_cast<long>(std::ceil((t1 - t0) / step));
  long disagreements = 0;
  for (long k = 0; k <= n; ++k) {
    const double t = std::min(t1, t0 + step * static_cast<double>(k));
    bool near = false;
    for (std::size_t j = 1; j < plan.intervals.size(); ++j) near |= std::abs(t - plan.intervals[j].start_s) < margin;
    if (near) continue;
    if (SeenIndependently(path, lx, ly, angle, t) != PlannedVisible(plan, t)) ++disagreements;
  }
  EXPECT_EQ(disagreements, 0);
  for (const auto& i : plan.intervals) {
    if (i.length_s() < 2.0 * step + 2.0 * margin) continue;
    const double mid = 0.5 * (i.start_s + i.end_s);
    EXPECT_EQ(SeenIndependently(path, lx, ly, angle, mid), i.visible) << i.start_s << " - " << i.end_s;
  }
}

// ---- closed forms: turning in place, landmark on the x-axis ---------------

// GIVEN θ(t) = A sin t at the origin, the landmark at (1, 0), φ = π/3 with
// A = 0.8 > φ/2 WHEN planned over [0, 10] THEN the losses are where
// A |sin t| > φ/2: (s, π − s) + kπ with s = asin(φ/(2A)), to 1e-9.
TEST(VisibilityPlan, TurningInPlaceMatchesTheClosedForm) {
  const double phi = kPi / 3.0, A = 0.8;
  const PosePath path([&](double t, double& x, double& y, double& th) { x = 0.0, y = 0.0, th = A * std::sin(t); });
  const auto view = View(1.0, 0.0, phi);
  const VisibilityPlan plan = PlanVisibility(path, view, 2.0, Over(0.0, 10.0, 0.05));
  ExpectWellFormed(plan);
  const double s = std::asin(0.5 * phi / A);
  std::vector<double> expected;  // crossing times in [0, 10]
  for (int k = 0; k < 4; ++k) {
    for (double c : {k * kPi + s, k * kPi + kPi - s}) {
      if (c < 10.0) expected.push_back(c);
    }
  }
  ASSERT_EQ(plan.intervals.size(), expected.size() + 1);
  for (std::size_t j = 0; j < expected.size(); ++j) EXPECT_NEAR(plan.intervals[j + 1].start_s, expected[j], 1e-9) << j;
  EXPECT_TRUE(plan.intervals[0].visible);
  EXPECT_EQ(plan.LossCount(), 3u);
  for (const auto& i : plan.intervals) {
    if (!i.visible) {
      EXPECT_NEAR(i.length_s(), kPi - 2.0 * s, 1e-9);
    }
  }
  EXPECT_EQ(plan.max_loss_s, 2.0);
  EXPECT_TRUE(plan.AllLossesWithinBudget());  // π − 2s = 1.44 s < 2 s
  EXPECT_EQ(PlanVisibility(path, view, 1.4, Over(0.0, 10.0, 0.05)).LossesOverBudget(), 3u);
  ExpectAgreesWithDenseSampling(plan, path, 1.0, 0.0, phi, 1e-4, 1e-8);
}

// GIVEN A = φ/2 exactly (the camera's edge touches the landmark from inside
// at each peak) THEN no loss (F is closed); GIVEN A = φ/2 (1 + 1e-6) and a
// 0.3 s grid THEN every loss of 2.8 ms is found, to its closed form.
TEST(VisibilityPlan, TangencyIsNoLossAndANearTangencyUnderTheGridIsFound) {
  const double phi = kPi / 3.0;
  const auto view = View(1.0, 0.0, phi);
  for (double A : {0.5 * phi, 0.5 * phi * (1.0 - 1e-9)}) {
    const PosePath touch([&](double t, double& x, double& y, double& th) { x = 0.0, y = 0.0, th = A * std::sin(t); });
    const VisibilityPlan plan = PlanVisibility(touch, view, 1.0, Over(0.0, 10.0, 0.3));
    ExpectWellFormed(plan);
    ASSERT_EQ(plan.intervals.size(), 1u) << A;
    EXPECT_TRUE(plan.intervals[0].visible);
    EXPECT_EQ(plan.LossCount(), 0u);
  }
  const double A = 0.5 * phi * (1.0 + 1e-6);
  const PosePath grazing([&](double t, double& x, double& y, double& th) { x = 0.0, y = 0.0, th = A * std::sin(t); });
  const VisibilityPlan plan = PlanVisibility(grazing, view, 1.0, Over(0.0, 10.0, 0.3));
  ExpectWellFormed(plan);
  const double s = std::asin(0.5 * phi / A);
  ASSERT_EQ(plan.LossCount(), 3u);  // peaks at π/2, 3π/2, 5π/2 (|sin|)
  int k = 0;
  for (const auto& i : plan.intervals) {
    if (i.visible) continue;
    EXPECT_NEAR(i.start_s, k * kPi + s, 1e-9);
    EXPECT_NEAR(i.length_s(), kPi - 2.0 * s, 1e-9);
    EXPECT_LT(i.length_s(), 3e-3);  // two orders under the grid step
    ++k;
  }
}

// GIVEN a robot spinning at 1 rad/s from θ = π/2 (the landmark behind the
// camera's cone at t = 0) over [0, 6] THEN the first loss starts at 0
// (from_start), the landmark is seen for φ around θ = 2π (the unwrapped
// heading past π, 2π), and the last loss lasts to the end (to_end).
TEST(VisibilityPlan, LossAtTheStartAndLossToTheEnd) {
  const double phi = kPi / 3.0;
  const PosePath spin([](double t, double& x, double& y, double& th) { x = 0.0, y = 0.0, th = 0.5 * kPi + t; });
  const auto view = View(1.0, 0.0, phi);
  const VisibilityPlan plan = PlanVisibility(spin, view, 4.5, Over(0.0, 6.0, 0.05));
  ExpectWellFormed(plan);
  ASSERT_EQ(plan.intervals.size(), 3u);
  const auto& first = plan.intervals[0];
  const auto& seen = plan.intervals[1];
  const auto& last = plan.intervals[2];
  EXPECT_FALSE(first.visible);
  EXPECT_TRUE(first.from_start);
  EXPECT_NEAR(first.end_s, 1.5 * kPi - 0.5 * phi, 1e-9);
  EXPECT_TRUE(seen.visible);
  EXPECT_NEAR(seen.length_s(), phi, 1e-9);
  EXPECT_FALSE(last.visible);
  EXPECT_TRUE(last.to_end);
  EXPECT_NEAR(last.length_s(), 6.0 - (1.5 * kPi + 0.5 * phi), 1e-9);
  EXPECT_TRUE(first.within_budget);  // 4.19 s <= 4.5 s
  EXPECT_TRUE(last.within_budget);
  const VisibilityPlan tight = PlanVisibility(spin, view, 1.0, Over(0.0, 6.0, 0.05));
  EXPECT_FALSE(tight.intervals[0].within_budget);
  EXPECT_TRUE(tight.intervals[2].within_budget);  // 0.76 s: within, though it goes on after the run
  EXPECT_EQ(tight.LossesOverBudget(), 1u);
  EXPECT_FALSE(tight.AllLossesWithinBudget());
  ExpectAgreesWithDenseSampling(plan, spin, 1.0, 0.0, phi, 1e-4, 1e-8);
}

// GIVEN a heading that leaves the cone and comes back into it for 0.09 s
// around t = π/2, between two samples of a 0.4 s grid THEN the short regain
// is found and splits the loss in two.
TEST(VisibilityPlan, ARegainShorterThanTheGridIsFound) {
  const double phi = kPi / 3.0, h = 0.5 * phi;
  const PosePath path([&](double t, double& x, double& y, double& th) {
    x = 0.0, y = 0.0, th = h + 0.1 - 0.1001 * std::sin(t);  // <= φ/2 iff sin t >= 0.1/0.1001
  });
  const auto view = View(1.0, 0.0, phi);
  const VisibilityPlan plan = PlanVisibility(path, view, 10.0, Over(0.0, 3.0, 0.4));
  ExpectWellFormed(plan);
  ASSERT_EQ(plan.intervals.size(), 3u);
  EXPECT_FALSE(plan.intervals[0].visible);
  EXPECT_TRUE(plan.intervals[1].visible);
  const double s = std::asin(0.1 / 0.1001);
  EXPECT_NEAR(plan.intervals[1].start_s, s, 1e-9);
  EXPECT_NEAR(plan.intervals[1].end_s, kPi - s, 1e-9);
  EXPECT_LT(plan.intervals[1].length_s(), 0.1);
}

// ---- the ±π seam and the Bézier reference of (2-6) -------------------------

// GIVEN a robot heading about π (its camera looks along −x) that drifts across
// y = 0 with the landmark at (−3, 0): the landmark's bearing atan2(−y, −3 − x)
// jumps from −π to +π at t = 2.5 while the heading wobbles across the cone's
// edge WHEN planned THEN dense sampling of the independent bearing agrees.
TEST(VisibilityPlan, AcrossTheSeamOfTheBearing) {
  const double phi = 0.4;
  const PosePath path([](double t, double& x, double& y, double& th) {
    x = 0.0, y = -1.0 + 0.4 * t, th = kPi + 0.3 * std::sin(2.0 * t);
  });
  const auto view = View(-3.0, 0.0, phi);
  const VisibilityPlan plan = PlanVisibility(path, view, 1.0, Over(0.0, 5.0, 0.05));
  ExpectWellFormed(plan);
  // The seam is crossed: the bearing's principal value changes sign across t = 2.5.
  EXPECT_LT(std::atan2(-(-1.0 + 0.4 * 2.49), -3.0) * std::atan2(-(-1.0 + 0.4 * 2.51), -3.0), 0.0);
  EXPECT_GE(plan.crossings, 4u);
  ExpectAgreesWithDenseSampling(plan, path, -3.0, 0.0, phi, 1e-5, 1e-8);
  // Some crossing happens with the bearing on either side of the seam.
  bool before = false, after = false;
  for (std::size_t j = 1; j < plan.intervals.size(); ++j) {
    (plan.intervals[j].start_s < 2.5 ? before : after) = true;
  }
  EXPECT_TRUE(before && after);
}

// GIVEN §2.4's cubic from (0, 0, 0) to (3, 1), whose unwrapped θ_d arrives at
// +π, and ch2-sim's landmark (1.5, 0.6) with φ = π/3 WHEN planned over the
// path's 10 s and 2 s of hold THEN the plan agrees with dense sampling of the
// independent bearing: seen, lost abreast, seen again on the way back.
TEST(VisibilityPlan, Section24BezierAgreesWithDenseSampling) {
  BezierSegment segment;
  segment.control_points = {{{0.0, 0.0}, {1.5, 0.0}, {4.5, 1.0}, {3.0, 1.0}}};
  segment.duration_s = 10.0;
  BezierPathOptions o;
  o.segments = {segment};
  const BezierPath path(o);
  const auto view = View(1.5, 0.6, kPi / 3.0);
  const VisibilityPlan plan = PlanVisibility(path, view, 1.0, Over(0.0, 12.0, 1e-2));
  ExpectWellFormed(plan);
  ASSERT_EQ(plan.intervals.size(), 3u);
  EXPECT_TRUE(plan.intervals[0].visible);
  EXPECT_FALSE(plan.intervals[1].visible);
  EXPECT_TRUE(plan.intervals[2].visible);
  EXPECT_FALSE(plan.intervals[1].within_budget);
  ExpectAgreesWithDenseSampling(plan, path, 1.5, 0.6, kPi / 3.0, 1e-5, 1e-8);
  // A crossing is a root of the witness to rounding.
  Vec g, g_dot;
  for (std::size_t j = 1; j < plan.intervals.size(); ++j) {
    path.Evaluate(plan.intervals[j].start_s, g, g_dot);
    EXPECT_NEAR(view.Witness(g), 0.0, 1e-12) << j;
  }
}

// ---- validation --------------------------------------------------------------

TEST(VisibilityPlan, BadInputNamesTheParameter) {
  const PosePath path([](double, double& x, double& y, double& th) { x = y = th = 0.0; });
  const auto view = View(1.0, 0.0, 1.0);
  EXPECT_NE(InvalidParameterMessage([&] { PlanVisibility(path, view, 1.0, Over(0.0, 0.0, 0.1)); }, "end_s")
                .find("end_s = 0; expected finite and > start_s = 0"),
            std::string::npos);
  EXPECT_NE(InvalidParameterMessage([&] { PlanVisibility(path, view, 1.0, Over(0.0, 1.0, 0.0)); }, "grid_step_s")
                .find("grid_step_s = 0; expected > 0"),
            std::string::npos);
  EXPECT_NE(InvalidParameterMessage([&] { PlanVisibility(path, view, 1.0, Over(0.0, 1e9, 1.0)); }, "grid_step_s")
                .find("coarser grid"),
            std::string::npos);
  EXPECT_NE(InvalidParameterMessage([&] { PlanVisibility(path, view, -1.0, Over(0.0, 1.0, 0.1)); }, "max_loss_s")
                .find("max_loss_s = -1; expected >= 0"),
            std::string::npos);
  struct Planar final : Path {
    int dim() const override { return 2; }
    void Evaluate(double, Vec& g, Vec& g_dot) const override { g.setZero(2), g_dot.setZero(2); }
    std::string Describe() const override { return "planar"; }
  } two;
  EXPECT_NE(InvalidParameterMessage([&] { PlanVisibility(two, view, 1.0, Over(0.0, 1.0, 0.1)); }, "region")
                .find("the region is over 3 components, the path over 2"),
            std::string::npos);
  EXPECT_NO_THROW(PlanVisibility(path, view, std::numeric_limits<double>::infinity(), Over(0.0, 1.0, 0.1)));
}

}  // namespace
}  // namespace dwell::planning
