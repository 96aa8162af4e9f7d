// PolygonRegion: witness, projection and inscribed circle against hand values
// (3-4-5 triangle: inradius 1 at (1, 1); 2 x 1 rectangle; regular hexagon),
// orientation handling, the cushion's behaviour along edges and at corners
// (eroded polygon, see polygon.hpp), continuity of x_ε around the boundary,
// and one-line validation messages.

#include "dwell/regions/polygon.hpp"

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
using testing::P2;

using dwell::testing::InvalidParameterMessage;

PolygonRegion Triangle() { return PolygonRegion(2, {0, 1}, {P2(0, 0), P2(4, 0), P2(0, 3)}); }
PolygonRegion Square2() { return PolygonRegion(3, {0, 1}, {P2(0, 0), P2(2, 0), P2(2, 2), P2(0, 2)}); }

TEST(PolygonRegion, WitnessIsTheSignedDistance) {
  const PolygonRegion t = Triangle();
  EXPECT_DOUBLE_EQ(t.Witness(MakeVec({1.0, 1.0})), -1.0);  // the incentre
  EXPECT_DOUBLE_EQ(t.Witness(MakeVec({2.0, -1.0})), 1.0);  // below the bottom edge
  EXPECT_DOUBLE_EQ(t.Witness(MakeVec({5.0, 0.0})), 1.0);   // beyond vertex (4, 0)
  EXPECT_DOUBLE_EQ(t.Witness(MakeVec({-3.0, -4.0})), 5.0); // beyond vertex (0, 0)
  EXPECT_DOUBLE_EQ(t.Witness(MakeVec({2.0, 1.5})), 0.0);   // on the hypotenuse
  EXPECT_NEAR(t.Witness(MakeVec({4.0, 3.0})), 2.4, 1e-15); // (12/5) from the hypotenuse 3x + 4y = 12
}

TEST(PolygonRegion, InscribedCircles) {
  const Ball t = Triangle().InscribedBall();  // inradius (a + b − c)/2 = (3 + 4 − 5)/2
  EXPECT_NEAR(t.radius, 1.0, 1e-14);
  EXPECT_NEAR((t.center - MakeVec({1.0, 1.0})).norm(), 0.0, 1e-14);
  EXPECT_NEAR(Triangle().MaxCushionDepth(), 1.0, 1e-14);

  // A 2 x 1 rectangle: the optimum is the segment y = 0.5, x in [0.5, 1.5]; its mean is the centre.
  const PolygonRegion rectangle(4, {3, 1}, {P2(0, 0), P2(2, 0), P2(2, 1), P2(0, 1)});
  const Ball r = rectangle.InscribedBall();
  EXPECT_NEAR(r.radius, 0.5, 1e-15);
  EXPECT_NEAR((r.center - MakeVec({0.0, 0.5, 0.0, 1.0})).norm(), 0.0, 1e-15);

  const PolygonRegion hexagon(2, {0, 1}, testing::RegularPolygon(6, 1.5, P2(1, 1), 0.3));
  const Ball h = hexagon.InscribedBall();
  EXPECT_NEAR(h.radius, 1.5 * std::cos(std::numbers::pi / 6.0), 1e-14);
  EXPECT_NEAR((h.center - MakeVec({1.0, 1.0})).norm(), 0.0, 1e-13);
}

TEST(PolygonRegion, ChebyshevRadiusIsTheLargestDepthAnywhere) {
  // max over F of −w = inradius, by dense random search (w is the signed distance).
  const PolygonRegion quad(2, {0, 1}, {P2(0, 0), P2(5, 0), P2(5.2, 0.6), P2(0.5, 0.8)});
  std::mt19937_64 rng(4444);
  std::uniform_real_distribution<double> x(0.0, 5.2), y(0.0, 0.8);
  double deepest = 0.0;
  for (int k = 0; k < 200000; ++k) deepest = std::max(deepest, -quad.Witness(MakeVec({x(rng), y(rng)})));
  EXPECT_LE(deepest, quad.InscribedBall().radius + 1e-12);
  EXPECT_GE(deepest, quad.InscribedBall().radius - 1e-3);
}

TEST(PolygonRegion, ClockwiseInputIsStoredCounterClockwise) {
  const PolygonRegion cw(2, {0, 1}, {P2(0, 0), P2(0, 3), P2(4, 0)});
  const PolygonRegion ccw = Triangle();
  ASSERT_EQ(cw.vertices().size(), 3u);
  double twice_area = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& a = cw.vertices()[i];
    const auto& b = cw.vertices()[(i + 1) % 3];
    twice_area += a.x() * b.y() - a.y() * b.x();
  }
  EXPECT_GT(twice_area, 0.0);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-2.0, 6.0);
  for (int k = 0; k < 1000; ++k) {
    const Vec x = MakeVec({u(rng), u(rng)});
    EXPECT_EQ(cw.Witness(x), ccw.Witness(x));
  }
  // Reversed keeping the caller's first vertex first.
  EXPECT_EQ(cw.Describe(), "convex polygon (0, 0), (4, 0), (0, 3) on components [0, 1]");
}

TEST(PolygonRegion, ProjectionOnEdgesAndVertices) {
  const PolygonRegion sq = Square2();
  Vec x_b, x_b_dot;
  // Outside an edge: the foot of the perpendicular, sliding with the tangential velocity.
  sq.ProjectToBoundary(MakeVec({0.5, -1.0, 4.0}), MakeVec({0.3, 0.7, 1.0}), x_b, x_b_dot);
  EXPECT_EQ(x_b, MakeVec({0.5, 0.0, 4.0}));
  EXPECT_EQ(x_b_dot, MakeVec({0.3, 0.0, 1.0}));
  // In a vertex's normal cone: the vertex, fixed.
  sq.ProjectToBoundary(MakeVec({3.0, 2.5, 4.0}), MakeVec({0.3, 0.7, 1.0}), x_b, x_b_dot);
  EXPECT_EQ(x_b, MakeVec({2.0, 2.0, 4.0}));
  EXPECT_EQ(x_b_dot, MakeVec({0.0, 0.0, 1.0}));
  // Inside: the nearest edge.
  sq.ProjectToBoundary(MakeVec({1.2, 1.7, 4.0}), MakeVec({0.3, 0.7, 1.0}), x_b, x_b_dot);
  EXPECT_NEAR((x_b - MakeVec({1.2, 2.0, 4.0})).norm(), 0.0, 1e-15);
  EXPECT_EQ(x_b_dot, MakeVec({0.3, 0.0, 1.0}));
}

TEST(PolygonRegion, CushionAlongAnEdgeIsDepthTimesTheInwardNormal) {
  const PolygonRegion sq = Square2();
  Vec x_eps, x_eps_dot;
  // At least depth · cot(α/2) = depth from both corners (α = π/2): the literal rule of (4-16).
  sq.Cushion(MakeVec({1.0, 0.0, 5.0}), MakeVec({0.4, 0.0, 1.0}), 0.3, x_eps, x_eps_dot);
  EXPECT_NEAR((x_eps - MakeVec({1.0, 0.3, 5.0})).norm(), 0.0, 1e-15);
  EXPECT_NEAR((x_eps_dot - MakeVec({0.4, 0.0, 1.0})).norm(), 0.0, 1e-15);
  sq.Cushion(MakeVec({2.0, 1.2, 5.0}), MakeVec({0.0, -0.2, 0.0}), 0.5, x_eps, x_eps_dot);
  EXPECT_NEAR((x_eps - MakeVec({1.5, 1.2, 5.0})).norm(), 0.0, 1e-15);
  EXPECT_NEAR((x_eps_dot - MakeVec({0.0, -0.2, 0.0})).norm(), 0.0, 1e-15);
}

TEST(PolygonRegion, CushionAtACornerLiesOnTheBisector) {
  Vec x_eps, x_eps_dot;
  // Square corner (α = π/2): x_ε = v + depth/sin(π/4) along the bisector = (depth, depth).
  const PolygonRegion sq = Square2();
  sq.Cushion(MakeVec({0.0, 0.0, 0.0}), Vec::Zero(3), 0.3, x_eps, x_eps_dot);
  EXPECT_NEAR((x_eps - MakeVec({0.3, 0.3, 0.0})).norm(), 0.0, 1e-15);
  EXPECT_NEAR(x_eps.head(2).norm(), 0.3 / std::sin(std::numbers::pi / 4.0), 1e-15);
  // Near the corner, closer than depth · cot(α/2): still the eroded corner, not x_b + depth n.
  sq.Cushion(MakeVec({0.1, 0.0, 0.0}), MakeVec({1.0, 0.0, 0.0}), 0.3, x_eps, x_eps_dot);
  EXPECT_NEAR((x_eps - MakeVec({0.3, 0.3, 0.0})).norm(), 0.0, 1e-15);
  EXPECT_EQ(x_eps_dot, Vec::Zero(3));  // the eroded corner does not move
  EXPECT_GT((x_eps - MakeVec({0.1, 0.0, 0.0})).norm(), 0.3);  // ‖Φ‖ > depth near corners

  // The acute corner (4, 0) of the 3-4-5 triangle: α = atan(3/4).
  const PolygonRegion t = Triangle();
  const double alpha = std::atan2(3.0, 4.0), depth = 0.2;
  const Eigen::Vector2d bisector(-std::cos(alpha / 2.0), std::sin(alpha / 2.0));
  t.Cushion(MakeVec({4.0, 0.0}), Vec::Zero(2), depth, x_eps, x_eps_dot);
  const Eigen::Vector2d expected = Eigen::Vector2d(4.0, 0.0) + depth / std::sin(alpha / 2.0) * bisector;
  EXPECT_NEAR(x_eps(0), expected.x(), 1e-13);
  EXPECT_NEAR(x_eps(1), expected.y(), 1e-13);
  EXPECT_NEAR(t.Witness(x_eps), -depth, 1e-13);  // touches both edges' offset lines
}

TEST(PolygonRegion, LiteralNormalCushionWouldPokeOutAtCorners) {
  // Why polygon.hpp erodes instead of using x_b + depth · (bisector) at a vertex: that point is
  // only depth · sin(α/2) from the edges, so its ball of radius depth leaves F for every depth > 0.
  const PolygonRegion sq = Square2();
  for (double depth : {1e-3, 0.1, 0.5, 1.0}) {
    const Vec literal = MakeVec({depth / std::sqrt(2.0), depth / std::sqrt(2.0), 0.0});
    EXPECT_GT(sq.Witness(literal), -depth + 1e-6 * depth) << depth;
  }
}

TEST(PolygonRegion, LiteralSetAHoldsWhereThePhiNormEqualsTheDepth) {
  // A = {y : ‖y − x_ε‖ <= ‖Φ‖} ⊆ F on edge points at least depth · cot(α/2) from the corners.
  const PolygonRegion t = Triangle();
  const double depth = 0.4;
  Vec x_eps, x_eps_dot;
  int literal = 0;
  for (int k = 0; k <= 400; ++k) {
    const double s = 4.0 * k / 400.0;  // along the bottom edge (0, 0) -> (4, 0)
    t.Cushion(MakeVec({s, 0.0}), Vec::Zero(2), depth, x_eps, x_eps_dot);
    const double phi = (x_eps - MakeVec({s, 0.0})).norm();
    EXPECT_GE(phi, depth - 1e-12);
    if (std::abs(phi - depth) < 1e-12) {
      ++literal;
      EXPECT_NEAR(x_eps(0), s, 1e-12);
      for (const auto& d : testing::Directions(2, 180)) EXPECT_LE(t.Witness(x_eps + phi * Vec(d)), 1e-12);
    }
  }
  // cot(π/4) = 1 at (0, 0), cot(atan(3/4)/2) = 3 at (4, 0): s in [0.4, 2.8] is literal.
  EXPECT_NEAR(literal, 1 + (2.8 - 0.4) / 0.01, 2);
}

TEST(PolygonRegion, CushionIsContinuousAroundTheBoundary) {
  // Projection onto the convex set F_h is 1-Lipschitz: x_ε never jumps, corners included.
  const PolygonRegion quad(2, {0, 1}, {P2(0, 0), P2(5, 0), P2(5.2, 0.6), P2(0.5, 0.8)});
  const double depth = 0.9 * quad.MaxCushionDepth();
  Vec x_b, x_b_dot, x_eps, x_eps_dot, previous;
  const auto& v = quad.vertices();
  for (std::size_t i = 0; i < v.size(); ++i) {
    for (int k = 0; k < 2000; ++k) {
      const Eigen::Vector2d p = v[i] + (v[(i + 1) % v.size()] - v[i]) * (k / 2000.0);
      const Vec point = MakeVec({p.x(), p.y()});
      quad.Cushion(point, Vec::Zero(2), depth, x_eps, x_eps_dot);
      if (previous.size() > 0) {
        EXPECT_LE((x_eps - previous).norm(), (v[(i + 1) % v.size()] - v[i]).norm() / 2000.0 + 1e-12);
      }
      previous = x_eps;
    }
  }
}

TEST(PolygonRegion, CushionAtTheInradiusIsTheChebyshevCentre) {
  const PolygonRegion t = Triangle();
  Vec x_eps, x_eps_dot;
  for (const Vec& x_b : {MakeVec({2.0, 0.0}), MakeVec({0.0, 0.0}), MakeVec({2.0, 1.5}), MakeVec({0.0, 2.9})}) {
    for (double depth : {t.MaxCushionDepth(), 5.0}) {  // 5 is clamped to the inradius
      t.Cushion(x_b, MakeVec({0.1, 0.1}), depth, x_eps, x_eps_dot);
      EXPECT_NEAR((x_eps - MakeVec({1.0, 1.0})).norm(), 0.0, 1e-6);
      EXPECT_LE(x_eps_dot.norm(), 0.15);
    }
  }
  // A rectangle's F_h at the inradius is the centre segment.
  const PolygonRegion rectangle(2, {0, 1}, {P2(0, 0), P2(2, 0), P2(2, 1), P2(0, 1)});
  rectangle.Cushion(MakeVec({1.8, 0.0}), MakeVec({1.0, 0.0}), 0.5, x_eps, x_eps_dot);
  EXPECT_NEAR((x_eps - MakeVec({1.5, 0.5})).norm(), 0.0, 1e-9);
  rectangle.Cushion(MakeVec({1.0, 1.0}), MakeVec({1.0, 0.0}), 0.5, x_eps, x_eps_dot);
  EXPECT_NEAR((x_eps - MakeVec({1.0, 0.5})).norm(), 0.0, 1e-9);
}

TEST(PolygonRegion, CushionOfAPointAlreadyDeepEnoughIsThePointItself) {
  const PolygonRegion sq = Square2();
  Vec x_eps, x_eps_dot;
  sq.Cushion(MakeVec({1.0, 1.0, 2.0}), MakeVec({0.1, 0.2, 0.3}), 0.5, x_eps, x_eps_dot);
  EXPECT_EQ(x_eps, MakeVec({1.0, 1.0, 2.0}));
  EXPECT_EQ(x_eps_dot, MakeVec({0.1, 0.2, 0.3}));
  sq.Cushion(MakeVec({0.0, 1.0, 2.0}), MakeVec({0.1, 0.2, 0.3}), 0.0, x_eps, x_eps_dot);
  EXPECT_EQ(x_eps, MakeVec({0.0, 1.0, 2.0}));
  EXPECT_EQ(x_eps_dot, MakeVec({0.1, 0.2, 0.3}));
}

TEST(PolygonRegion, ManyVertices) {
  const PolygonRegion big(2, {0, 1}, testing::RegularPolygon(PolygonRegion::kMaxVertices, 2.0, P2(0, 0), 0.0));
  EXPECT_NEAR(big.MaxCushionDepth(), 2.0 * std::cos(std::numbers::pi / PolygonRegion::kMaxVertices), 1e-12);
  Vec x_b, x_b_dot, x_eps, x_eps_dot;
  big.ProjectToBoundary(MakeVec({3.0, 0.4}), MakeVec({0.0, 1.0}), x_b, x_b_dot);
  big.Cushion(x_b, x_b_dot, 0.5, x_eps, x_eps_dot);
  EXPECT_LE(big.Witness(x_eps), -0.5 + 1e-12);
}

TEST(PolygonRegion, RejectsBadParameters) {
  const auto make = [](int dim, std::array<int, 2> components, std::vector<Eigen::Vector2d> v) {
    return [=] { PolygonRegion p(dim, components, v); };
  };
  const std::vector<Eigen::Vector2d> tri = {P2(0, 0), P2(1, 0), P2(0, 1)};
  EXPECT_EQ(InvalidParameterMessage(make(1, {0, 1}, tri), "dim"),
            "PolygonRegion: dim = 1 is invalid; expected an integer in 2..6 (kMaxStateDim)");
  EXPECT_EQ(InvalidParameterMessage(make(3, {2, 2}, tri), "components"),
            "PolygonRegion: components = [2, 2] is invalid; expected distinct indices");
  EXPECT_EQ(InvalidParameterMessage(make(3, {0, 3}, tri), "components"),
            "PolygonRegion: components = [0, 3] is invalid; expected indices in [0, 3)");
  EXPECT_EQ(InvalidParameterMessage(make(2, {0, 1}, {P2(0, 0), P2(1, 0)}), "vertices"),
            "PolygonRegion: vertices = (0, 0), (1, 0) is invalid; expected 3 to 64 vertices (got 2)");
  EXPECT_NE(InvalidParameterMessage(make(2, {0, 1}, testing::RegularPolygon(65, 1.0, P2(0, 0), 0.0)), "vertices")
                .find("expected 3 to 64 vertices (got 65)"),
            std::string::npos);
  EXPECT_EQ(InvalidParameterMessage(make(2, {0, 1}, {P2(0, 0), P2(std::nan(""), 0), P2(0, 1)}), "vertices"),
            "PolygonRegion: vertices = (0, 0), (nan, 0), (0, 1) is invalid; expected finite coordinates");
  EXPECT_EQ(InvalidParameterMessage(make(2, {0, 1}, {P2(0, 0), P2(1, 0), P2(1, 0), P2(0, 1)}), "vertices"),
            "PolygonRegion: vertices = (0, 0), (1, 0), (1, 0), (0, 1) is invalid; expected a strictly convex "
            "polygon (vertices 1 and 2 coincide)");
  EXPECT_EQ(InvalidParameterMessage(make(2, {0, 1}, {P2(0, 0), P2(1, 1), P2(2, 2)}), "vertices"),
            "PolygonRegion: vertices = (0, 0), (1, 1), (2, 2) is invalid; expected a strictly convex polygon "
            "(it has zero area)");
  EXPECT_EQ(InvalidParameterMessage(make(2, {0, 1}, {P2(0, 0), P2(1, 0), P2(2, 0), P2(1, 1)}), "vertices"),
            "PolygonRegion: vertices = (0, 0), (1, 0), (2, 0), (1, 1) is invalid; expected a strictly convex "
            "polygon (vertex 1 is collinear with its neighbours)");
  EXPECT_EQ(InvalidParameterMessage(make(2, {0, 1}, {P2(0, 0), P2(2, 0), P2(1, 0.5), P2(1, 2)}), "vertices"),
            "PolygonRegion: vertices = (0, 0), (2, 0), (1, 0.5), (1, 2) is invalid; expected a strictly convex "
            "polygon (it is not convex at vertex 2)");
  // A pentagram turns the same way at every vertex but winds twice.
  std::vector<Eigen::Vector2d> star;
  const auto pentagon = testing::RegularPolygon(5, 1.0, P2(0, 0), 0.0);
  for (int k = 0; k < 5; ++k) star.push_back(pentagon[(2 * k) % 5]);
  EXPECT_NE(InvalidParameterMessage(make(2, {0, 1}, star), "vertices").find("winds 2 times"), std::string::npos);
}

}  // namespace
}  // namespace dwell::regions
