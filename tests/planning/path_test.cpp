// Paths g(x_d, t): closed forms, analytic ġ against central finite
// differences (seeded), heading option, polyline wrap/clamp, validation.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "dwell/error.hpp"
#include "dwell/planning/circle_path.hpp"
#include "dwell/planning/polyline_path.hpp"

namespace dwell::planning {
namespace {

constexpr double kPi = std::numbers::pi;

/// Central difference of g at t, step h.
Vec CentralDifference(const Path& path, double t, double h) {
  Vec g_plus, g_minus, unused;
  path.Evaluate(t + h, g_plus, unused);
  path.Evaluate(t - h, g_minus, unused);
  return (g_plus - g_minus) / (2.0 * h);
}

CirclePathOptions Section36Circle() {
  CirclePathOptions o;  // r = 2 m, π/5 rad/s (§3.6)
  o.embedding.dim = 3;
  o.embedding.heading_component = 2;
  return o;
}

// ---- circle ---------------------------------------------------------------------

TEST(CirclePath, ClosedFormAndConstantRadius) {
  CirclePathOptions o;
  o.center_x_m = 0.5;
  o.center_y_m = -1.0;
  o.radius_m = 1.5;
  o.angular_rate_rad_s = kPi / 15.0;
  o.initial_phase_rad = 0.3;
  const CirclePath path(o);
  ASSERT_EQ(path.dim(), 2);
  Vec g, g_dot;
  path.Evaluate(0.0, g, g_dot);
  EXPECT_NEAR(g[0], 0.5 + 1.5 * std::cos(0.3), 1e-15);
  EXPECT_NEAR(g[1], -1.0 + 1.5 * std::sin(0.3), 1e-15);
  for (double t = -10.0; t <= 40.0; t += 0.37) {
    path.Evaluate(t, g, g_dot);
    EXPECT_NEAR(std::hypot(g[0] - 0.5, g[1] + 1.0), 1.5, 1e-12);
    EXPECT_NEAR(g_dot.norm(), 1.5 * kPi / 15.0, 1e-12);  // speed r |ω|
    EXPECT_NEAR((g[0] - 0.5) * g_dot[0] + (g[1] + 1.0) * g_dot[1], 0.0, 1e-12);  // tangent
  }
  // One period brings it back.
  Vec g_later, unused;
  path.Evaluate(30.0, g_later, unused);
  path.Evaluate(0.0, g, unused);
  EXPECT_NEAR((g_later - g).norm(), 0.0, 1e-12);
}

TEST(CirclePath, DerivativeMatchesFiniteDifferences) {
  std::mt19937_64 rng(20180501);
  std::uniform_real_distribution<double> time(-20.0, 60.0);
  for (double omega : {kPi / 5.0, -kPi / 15.0, 0.0}) {
    CirclePathOptions o = Section36Circle();
    o.angular_rate_rad_s = omega;
    o.initial_phase_rad = 1.1;
    const CirclePath path(o);
    for (int i = 0; i < 200; ++i) {
      const double t = time(rng);
      Vec g, g_dot;
      path.Evaluate(t, g, g_dot);
      const Vec fd = CentralDifference(path, t, 1e-5);
      EXPECT_LT((fd - g_dot).norm(), 1e-8) << "omega " << omega << " t " << t;
    }
  }
}

TEST(CirclePath, HeadingIsTheUnwrappedTangentDirection) {
  for (double omega : {kPi / 5.0, -kPi / 5.0}) {
    CirclePathOptions o = Section36Circle();
    o.angular_rate_rad_s = omega;
    const CirclePath path(o);
    Vec g, g_dot;
    double previous = 0.0;
    for (int i = 0; i <= 400; ++i) {
      const double t = 0.05 * i;
      path.Evaluate(t, g, g_dot);
      const double tangent = std::atan2(g_dot[1], g_dot[0]);
      EXPECT_NEAR(std::remainder(g[2] - tangent, 2.0 * kPi), 0.0, 1e-12);
      EXPECT_DOUBLE_EQ(g_dot[2], omega);
      if (i > 0) {
        EXPECT_LT(std::abs(g[2] - previous), 0.1);  // continuous: no 2π wrap
      }
      previous = g[2];
    }
    // A lap (10 s at π/5) adds ±2π.
    Vec g0, g1, unused;
    path.Evaluate(0.0, g0, unused);
    path.Evaluate(10.0, g1, unused);
    EXPECT_NEAR(g1[2] - g0[2], omega > 0 ? 2.0 * kPi : -2.0 * kPi, 1e-12);
  }
}

TEST(CirclePath, OtherComponentsHoldConstantValues) {
  CirclePathOptions o;
  o.embedding.dim = 4;  // (x, y, z, yaw) as §3.7
  o.embedding.x_component = 0;
  o.embedding.y_component = 1;
  o.embedding.constant_values = Vec{{9.0, 9.0, 1.2, 0.25}};
  const CirclePath path(o);
  Vec g, g_dot;
  path.Evaluate(3.3, g, g_dot);
  ASSERT_EQ(g.size(), 4);
  EXPECT_DOUBLE_EQ(g[2], 1.2);
  EXPECT_DOUBLE_EQ(g[3], 0.25);
  EXPECT_DOUBLE_EQ(g_dot[2], 0.0);
  EXPECT_DOUBLE_EQ(g_dot[3], 0.0);
  EXPECT_NEAR(std::hypot(g[0], g[1]), 2.0, 1e-12);

  // Components in a non-default place: the curve on (1, 3) of a 4-state.
  o.embedding.x_component = 3;
  o.embedding.y_component = 1;
  o.embedding.constant_values = Vec();
  const CirclePath moved(o);
  moved.Evaluate(0.0, g, g_dot);
  EXPECT_DOUBLE_EQ(g[3], 2.0);
  EXPECT_DOUBLE_EQ(g[1], 0.0);
  EXPECT_DOUBLE_EQ(g[0], 0.0);
}

TEST(CirclePath, RejectsInvalidOptions) {
  const auto expect_invalid = [](CirclePathOptions o, const std::string& parameter) {
    std::string error;
    EXPECT_FALSE(o.IsValid(&error));
    EXPECT_NE(error.find(parameter), std::string::npos) << error;
    try {
      CirclePath path(o);
      ADD_FAILURE() << "no exception for " << parameter;
    } catch (const InvalidParameter& e) {
      EXPECT_EQ(e.parameter(), parameter) << e.what();
    }
  };
  CirclePathOptions o;
  o.radius_m = 0.0;
  expect_invalid(o, "radius_m");
  o = {};
  o.angular_rate_rad_s = std::nan("");
  expect_invalid(o, "angular_rate_rad_s");
  o = {};
  o.embedding.y_component = 0;
  expect_invalid(o, "y_component");
  o = {};
  o.embedding.dim = 7;
  expect_invalid(o, "dim");
  o = {};
  o.embedding.dim = 3;
  o.embedding.heading_component = 1;
  expect_invalid(o, "heading_component");
  o = {};
  o.embedding.heading_component = 2;  // dim 2
  expect_invalid(o, "heading_component");
  o = {};
  o.embedding.constant_values = Vec{{1.0, 2.0, 3.0}};
  expect_invalid(o, "constant_values.size");
  std::string error;
  EXPECT_TRUE(CirclePathOptions{}.IsValid(&error));
  EXPECT_TRUE(error.empty());
}

// ---- polyline -------------------------------------------------------------------

PolylinePathOptions UnitSquare(bool closed) {
  PolylinePathOptions o;
  o.waypoints = {{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}};
  o.speed_mps = 0.5;
  o.closed = closed;
  return o;
}

TEST(PolylinePath, VisitsWaypointsAtConstantSpeed) {
  const PolylinePath path(UnitSquare(true));
  EXPECT_DOUBLE_EQ(path.length_m(), 4.0);
  Vec g, g_dot;
  const double expected[][2] = {{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}, {0.0, 0.0}};
  for (int k = 0; k <= 4; ++k) {
    path.Evaluate(2.0 * k, g, g_dot);  // 1 m per 2 s
    EXPECT_NEAR(g[0], expected[k][0], 1e-12) << k;
    EXPECT_NEAR(g[1], expected[k][1], 1e-12) << k;
  }
  path.Evaluate(1.0, g, g_dot);  // mid first edge
  EXPECT_NEAR(g[0], 0.5, 1e-15);
  EXPECT_NEAR(g_dot[0], 0.5, 1e-15);
  EXPECT_NEAR(g_dot[1], 0.0, 1e-15);
  // Right derivative at a vertex: the next segment's direction.
  path.Evaluate(2.0, g, g_dot);
  EXPECT_NEAR(g_dot[0], 0.0, 1e-15);
  EXPECT_NEAR(g_dot[1], 0.5, 1e-15);
  for (double t = -7.0; t < 20.0; t += 0.173) {
    path.Evaluate(t, g, g_dot);
    EXPECT_NEAR(g_dot.norm(), 0.5, 1e-12);
  }
}

TEST(PolylinePath, ClosedIsPeriodicAndOpenHoldsAtItsEnds) {
  const PolylinePath closed(UnitSquare(true));
  Vec a, b, a_dot, b_dot;
  for (double t = -5.0; t < 10.0; t += 0.61) {
    closed.Evaluate(t, a, a_dot);
    closed.Evaluate(t + 8.0, b, b_dot);  // one lap: 4 m at 0.5 m/s
    EXPECT_NEAR((a - b).norm(), 0.0, 1e-12) << t;
    EXPECT_NEAR((a_dot - b_dot).norm(), 0.0, 1e-12) << t;
  }
  const PolylinePath open(UnitSquare(false));
  EXPECT_DOUBLE_EQ(open.length_m(), 3.0);
  open.Evaluate(-1.0, a, a_dot);
  EXPECT_DOUBLE_EQ(a[0], 0.0);
  EXPECT_DOUBLE_EQ(a[1], 0.0);
  EXPECT_DOUBLE_EQ(a_dot.norm(), 0.0);
  open.Evaluate(100.0, a, a_dot);
  EXPECT_DOUBLE_EQ(a[0], 0.0);
  EXPECT_DOUBLE_EQ(a[1], 1.0);
  EXPECT_DOUBLE_EQ(a_dot.norm(), 0.0);
  open.Evaluate(5.0, a, a_dot);  // 2.5 m: middle of the last edge
  EXPECT_NEAR(a[0], 0.5, 1e-15);
  EXPECT_NEAR(a[1], 1.0, 1e-15);
  EXPECT_NEAR(a_dot[0], -0.5, 1e-15);
}

TEST(PolylinePath, InitialArcLengthShiftsTime) {
  PolylinePathOptions o = UnitSquare(true);
  o.initial_arc_length_m = 1.5;
  const PolylinePath shifted(o);
  const PolylinePath plain(UnitSquare(true));
  Vec a, b, unused;
  shifted.Evaluate(0.0, a, unused);
  plain.Evaluate(3.0, b, unused);
  EXPECT_NEAR((a - b).norm(), 0.0, 1e-15);
}

TEST(PolylinePath, DerivativeMatchesFiniteDifferencesAwayFromVertices) {
  PolylinePathOptions o;
  o.waypoints = {{0.0, 0.0}, {2.0, 0.5}, {1.5, 2.0}, {-1.0, 1.0}, {-0.5, -1.5}};
  o.speed_mps = 0.7;
  o.closed = true;
  o.embedding.dim = 3;
  o.embedding.heading_component = 2;
  const PolylinePath path(o);
  const double h = 1e-6;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> time(-30.0, 30.0);
  int checked = 0;
  for (int i = 0; i < 500; ++i) {
    const double t = time(rng);
    // Skip samples within 2h of a vertex (ġ jumps there).
    const double lap = path.length_m();
    double s = std::fmod(0.7 * t, lap);
    if (s < 0) s += lap;
    bool near_vertex = s < 2 * h * 0.7 || lap - s < 2 * h * 0.7;
    double acc = 0.0;
    for (std::size_t k = 0; k < o.waypoints.size(); ++k) {
      const auto& p = o.waypoints[k];
      const auto& q = o.waypoints[(k + 1) % o.waypoints.size()];
      acc += std::hypot(q[0] - p[0], q[1] - p[1]);
      if (std::abs(s - acc) < 4 * h) near_vertex = true;
    }
    if (near_vertex) continue;
    Vec g, g_dot;
    path.Evaluate(t, g, g_dot);
    const Vec fd = CentralDifference(path, t, h);
    EXPECT_LT((fd - g_dot).norm(), 1e-7) << t;
    EXPECT_NEAR(std::remainder(g[2] - std::atan2(g_dot[1], g_dot[0]), 2.0 * kPi), 0.0, 1e-12);
    ++checked;
  }
  EXPECT_GT(checked, 450);
}

TEST(PolylinePath, HeadingUnwrapsAcrossLaps) {
  PolylinePathOptions o = UnitSquare(true);  // counter-clockwise
  o.embedding.dim = 3;
  o.embedding.heading_component = 2;
  const PolylinePath path(o);
  Vec g, unused;
  const double expected[] = {0.0, kPi / 2, kPi, 3 * kPi / 2, 2 * kPi, 5 * kPi / 2};
  for (int k = 0; k < 6; ++k) {
    path.Evaluate(2.0 * k + 1.0, g, unused);  // mid-edge k
    EXPECT_NEAR(g[2], expected[k], 1e-12) << k;
  }
  path.Evaluate(-1.0, g, unused);  // last edge of the previous lap
  EXPECT_NEAR(g[2], -kPi / 2, 1e-12);
}

TEST(PolylinePath, RejectsInvalidOptions) {
  const auto expect_invalid = [](const PolylinePathOptions& o, const std::string& parameter,
                                 const std::string& hint = "") {
    try {
      PolylinePath path(o);
      ADD_FAILURE() << "no exception for " << parameter;
    } catch (const InvalidParameter& e) {
      EXPECT_EQ(e.parameter(), parameter) << e.what();
      EXPECT_NE(std::string(e.what()).find(hint), std::string::npos) << e.what();
    }
  };
  PolylinePathOptions o;
  o.waypoints = {{0.0, 0.0}};
  expect_invalid(o, "waypoints.size");
  o.waypoints = {{0.0, 0.0}, {1.0, 0.0}, {1.0, 0.0}};
  expect_invalid(o, "waypoints[2]", "different from waypoints[1]");
  o = UnitSquare(true);
  o.waypoints.push_back({0.0, 0.0});
  expect_invalid(o, "waypoints[0]", "do not repeat the first waypoint");
  o = UnitSquare(false);
  o.waypoints.push_back({0.0, 0.0});  // an open polyline may end where it began
  EXPECT_NO_THROW(PolylinePath{o});
  o = UnitSquare(true);
  o.speed_mps = 0.0;
  expect_invalid(o, "speed_mps");
  o = UnitSquare(true);
  o.waypoints[1][1] = std::nan("");
  expect_invalid(o, "waypoints[1].y");
}

}  // namespace
}  // namespace dwell::planning
