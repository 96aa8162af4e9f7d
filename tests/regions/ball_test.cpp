// BallRegion: the §3.6 / §4.6 disc (1 m about the origin in x, y), values of
// every map, the centre convention, the cushion's closed form and the literal
// A ⊆ F of §3.5/§4.4 for every depth <= r, and validation messages.

#include "dwell/regions/ball.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "dwell/error.hpp"
#include "region_cases.hpp"
#include "../support/test_helpers.hpp"

namespace dwell::regions {
namespace {

using testing::MakeVec;

using dwell::testing::InvalidParameterMessage;

BallRegion Section36Disc() { return BallRegion(3, {0, 1}, MakeVec({0.0, 0.0}), 1.0); }

TEST(BallRegion, Section36DiscValues) {
  const BallRegion disc = Section36Disc();
  EXPECT_EQ(disc.dim(), 3);
  EXPECT_DOUBLE_EQ(disc.Witness(MakeVec({2.0, 0.0, 1.0})), 1.0);  // the desired 2 m circle is 1 m out
  EXPECT_DOUBLE_EQ(disc.Witness(MakeVec({0.0, 0.0, 5.0})), -1.0);
  EXPECT_DOUBLE_EQ(disc.Witness(MakeVec({0.6, 0.8, -3.0})), 0.0);
  EXPECT_TRUE(disc.Contains(MakeVec({0.1, 0.2, 0.0})));  // x(0) of §3.6 (Assumption 3.2)
  EXPECT_FALSE(disc.Contains(MakeVec({1.0, 0.1, 0.0})));
  EXPECT_EQ(disc.MaxCushionDepth(), 1.0);
  EXPECT_EQ(disc.Describe(), "disc r = 1 m at (0, 0) on components [0, 1]");
  const Ball ball = disc.InscribedBall();
  EXPECT_EQ(ball.center, MakeVec({0.0, 0.0, 0.0}));
  EXPECT_EQ(ball.radius, 1.0);
}

TEST(BallRegion, ProjectionOfAPointOnTheDesiredCircle) {
  // x on the 2 m circle moving at π/5 rad/s (§3.6): x_b on the 1 m circle at the same angle,
  // moving at half the speed, heading passed through.
  const BallRegion disc = Section36Disc();
  const double angle = 0.7, omega = std::numbers::pi / 5.0;
  const Vec x = MakeVec({2.0 * std::cos(angle), 2.0 * std::sin(angle), 0.3});
  const Vec x_dot = MakeVec({-2.0 * omega * std::sin(angle), 2.0 * omega * std::cos(angle), 0.1});
  Vec x_b, x_b_dot;
  disc.ProjectToBoundary(x, x_dot, x_b, x_b_dot);
  EXPECT_NEAR(x_b(0), std::cos(angle), 1e-15);
  EXPECT_NEAR(x_b(1), std::sin(angle), 1e-15);
  EXPECT_EQ(x_b(2), 0.3);
  EXPECT_NEAR(x_b_dot(0), -omega * std::sin(angle), 1e-15);
  EXPECT_NEAR(x_b_dot(1), omega * std::cos(angle), 1e-15);
  EXPECT_EQ(x_b_dot(2), 0.1);
  // Radial motion does not move x_b.
  disc.ProjectToBoundary(x, MakeVec({std::cos(angle), std::sin(angle), 0.0}), x_b, x_b_dot);
  EXPECT_NEAR(x_b_dot.head(2).norm(), 0.0, 1e-15);
}

TEST(BallRegion, ProjectionAtTheCentreUsesTheFirstConstrainedAxis) {
  const BallRegion disc(4, {2, 0}, MakeVec({1.0, -1.0}), 0.5);
  const Vec x = MakeVec({-1.0, 7.0, 1.0, 3.0});  // (x₂, x₀) = centre
  Vec x_b, x_b_dot;
  disc.ProjectToBoundary(x, MakeVec({1.0, 2.0, 3.0, 4.0}), x_b, x_b_dot);
  EXPECT_EQ(x_b, MakeVec({-1.0, 7.0, 1.5, 3.0}));  // c + r e(component 2)
  EXPECT_EQ(x_b_dot, MakeVec({0.0, 2.0, 0.0, 4.0}));
}

TEST(BallRegion, CushionIsDepthAlongTheInwardNormal) {
  const BallRegion disc = Section36Disc();
  const double angle = -2.0, depth = 0.45;
  const Vec x_b = MakeVec({std::cos(angle), std::sin(angle), 9.0});
  const Vec x_b_dot = MakeVec({-0.3 * std::sin(angle), 0.3 * std::cos(angle), 1.0});  // tangential, 0.3 rad/s
  Vec x_eps, x_eps_dot;
  disc.Cushion(x_b, x_b_dot, depth, x_eps, x_eps_dot);
  // (4-16): x_ε = x_b + Φ, Φ = −depth (cos, sin): the point at radius r − depth.
  EXPECT_NEAR(x_eps(0), (1.0 - depth) * std::cos(angle), 1e-15);
  EXPECT_NEAR(x_eps(1), (1.0 - depth) * std::sin(angle), 1e-15);
  EXPECT_EQ(x_eps(2), 9.0);
  EXPECT_NEAR((x_eps - x_b).norm(), depth, 1e-15);
  // The cushion point turns with x_b at radius r − depth: ẋ_ε = (1 − depth/r) ẋ_b.
  EXPECT_NEAR(x_eps_dot(0), (1.0 - depth) * x_b_dot(0), 1e-15);
  EXPECT_NEAR(x_eps_dot(1), (1.0 - depth) * x_b_dot(1), 1e-15);
  EXPECT_EQ(x_eps_dot(2), 1.0);
}

TEST(BallRegion, LiteralSetAIsInFForEveryDepthUpToTheRadius) {
  // A = {y : ‖y − x_ε‖ <= ‖Φ‖} (§3.5, §4.4): farthest point from c at (r − depth) + depth = r.
  const BallRegion disc(2, {0, 1}, MakeVec({0.3, -0.2}), 1.7);
  std::mt19937_64 rng(355);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * std::numbers::pi), unit(0.0, 1.0);
  Vec x_b, x_b_dot, x_eps, x_eps_dot;
  for (int k = 0; k < 500; ++k) {
    const double a = angle(rng);
    disc.ProjectToBoundary(MakeVec({0.3 + 5.0 * std::cos(a), -0.2 + 5.0 * std::sin(a)}), Vec::Zero(2), x_b, x_b_dot);
    const double depth = k == 0 ? disc.MaxCushionDepth() : disc.MaxCushionDepth() * unit(rng);
    disc.Cushion(x_b, x_b_dot, depth, x_eps, x_eps_dot);
    const double phi = (x_eps - x_b).norm();
    EXPECT_NEAR(phi, depth, 1e-14);
    for (const auto& d : testing::Directions(2, 360)) {
      EXPECT_LE(disc.Witness(x_eps + phi * Vec(d)), 1e-12);
    }
  }
  // At depth = r the cushion is the centre and A = F.
  disc.Cushion(MakeVec({2.0, -0.2}), Vec::Zero(2), 1.7, x_eps, x_eps_dot);
  EXPECT_NEAR((x_eps - MakeVec({0.3, -0.2})).norm(), 0.0, 1e-15);
}

TEST(BallRegion, CushionDepthIsClampedToTheRadius) {
  const BallRegion disc = Section36Disc();
  const Vec x_b = MakeVec({0.0, 1.0, 0.0});
  Vec at_max, too_deep, negative, nan, x_eps_dot;
  disc.Cushion(x_b, Vec::Zero(3), 1.0, at_max, x_eps_dot);
  disc.Cushion(x_b, Vec::Zero(3), 3.0, too_deep, x_eps_dot);
  disc.Cushion(x_b, Vec::Zero(3), -1.0, negative, x_eps_dot);
  disc.Cushion(x_b, Vec::Zero(3), std::numeric_limits<double>::quiet_NaN(), nan, x_eps_dot);
  EXPECT_EQ(at_max, too_deep);
  EXPECT_EQ(negative, x_b);
  EXPECT_EQ(nan, x_b);
}

TEST(BallRegion, IntervalAndBall) {
  const BallRegion interval(1, {0}, MakeVec({2.0}), 0.5);
  EXPECT_EQ(interval.Describe(), "interval r = 0.5 m at (2) on components [0]");
  Vec x_b, x_b_dot;
  interval.ProjectToBoundary(MakeVec({0.0}), MakeVec({1.0}), x_b, x_b_dot);
  EXPECT_EQ(x_b(0), 1.5);
  EXPECT_EQ(x_b_dot(0), 0.0);  // an interval's boundary points do not slide
  const BallRegion ball(6, {5, 0, 3}, MakeVec({0.0, 1.0, 2.0}), 1.0);
  EXPECT_EQ(ball.Describe(), "ball r = 1 m at (0, 1, 2) on components [5, 0, 3]");
  EXPECT_DOUBLE_EQ(ball.Witness(MakeVec({1.0, 0.0, 0.0, 2.0, 0.0, 0.0})), -1.0);  // the centre
  EXPECT_DOUBLE_EQ(ball.Witness(MakeVec({1.0, 0.0, 0.0, 2.0, 0.0, 1.0})), 0.0);
  EXPECT_EQ(ball.InscribedBall().center, MakeVec({1.0, 0.0, 0.0, 2.0, 0.0, 0.0}));
}

TEST(BallRegion, RejectsBadParameters) {
  const Vec c2 = MakeVec({0.0, 0.0});
  EXPECT_EQ(InvalidParameterMessage([&] { BallRegion r(0, {0}, c2, 1.0); }, "dim"),
            "BallRegion: dim = 0 is invalid; expected an integer in 1..6 (kMaxStateDim)");
  EXPECT_EQ(InvalidParameterMessage([&] { BallRegion r(7, {0, 1}, c2, 1.0); }, "dim"),
            "BallRegion: dim = 7 is invalid; expected an integer in 1..6 (kMaxStateDim)");
  EXPECT_EQ(InvalidParameterMessage([&] { BallRegion r(3, {}, c2, 1.0); }, "components"),
            "BallRegion: components = [] is invalid; expected 1 to 3 (dim) distinct indices");
  EXPECT_EQ(InvalidParameterMessage([&] { BallRegion r(3, {0, 3}, c2, 1.0); }, "components"),
            "BallRegion: components = [0, 3] is invalid; expected indices in [0, 3)");
  EXPECT_EQ(InvalidParameterMessage([&] { BallRegion r(3, {1, 1}, c2, 1.0); }, "components"),
            "BallRegion: components = [1, 1] is invalid; expected distinct indices");
  EXPECT_EQ(InvalidParameterMessage([&] { BallRegion r(3, {0, -1}, c2, 1.0); }, "components"),
            "BallRegion: components = [0, -1] is invalid; expected indices in [0, 3)");
  EXPECT_EQ(InvalidParameterMessage([&] { BallRegion r(2, {0, 1}, MakeVec({1.0, 2.0, 3.0}), 1.0); }, "center"),
            "BallRegion: center = (1, 2, 3) is invalid; expected 2 entries, one per constrained component");
  EXPECT_EQ(InvalidParameterMessage(
                [&] { BallRegion r(2, {0, 1}, MakeVec({1.0, std::numeric_limits<double>::infinity()}), 1.0); },
                "center"),
            "BallRegion: center = (1, inf) is invalid; expected finite entries");
  for (double radius : {0.0, -1.0}) {
    EXPECT_NE(InvalidParameterMessage([&] { BallRegion r(2, {0, 1}, c2, radius); }, "radius")
                  .find("expected a finite number > 0"),
              std::string::npos);
  }
  EXPECT_EQ(InvalidParameterMessage(
                [&] { BallRegion r(2, {0, 1}, c2, std::numeric_limits<double>::quiet_NaN()); }, "radius"),
            "BallRegion: radius = nan is invalid; expected a finite number > 0");
  EXPECT_THROW(BallRegion(2, {0, 1}, c2, std::numeric_limits<double>::infinity()), std::invalid_argument);
}

}  // namespace
}  // namespace dwell::regions
