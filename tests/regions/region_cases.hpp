#pragma once
// The regions the laws in region_laws_test.cpp run over, each with an
// independent membership oracle and, for shaped regions, a dense sampling of
// its boundary (both in the constrained components), plus small helpers
// shared by the region tests. AllShapedCases() are the shaped regions (ball,
// polygon, union); AllMembershipCases() adds membership-only regions
// (../support/membership_regions.hpp, the camera field of view of
// field_of_view.hpp, and unions of them).

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "dwell/math/vector.hpp"
#include "dwell/regions/ball.hpp"
#include "dwell/regions/communication_range.hpp"
#include "dwell/regions/field_of_view.hpp"
#include "dwell/regions/polygon.hpp"
#include "dwell/regions/region.hpp"
#include "dwell/regions/union.hpp"
#include "../support/membership_regions.hpp"
#include "../support/test_helpers.hpp"

namespace dwell::regions::testing {

using Point = Eigen::VectorXd;  // a point in the constrained components (tests may allocate)

inline Point Constrained(const Vec& x, const std::vector<int>& components) {
  Point y(static_cast<Eigen::Index>(components.size()));
  for (std::size_t k = 0; k < components.size(); ++k) y(static_cast<Eigen::Index>(k)) = x(components[k]);
  return y;
}

/// x with its constrained components replaced by y.
inline Vec WithConstrained(Vec x, const std::vector<int>& components, const Point& y) {
  for (std::size_t k = 0; k < components.size(); ++k) x(components[k]) = y(static_cast<Eigen::Index>(k));
  return x;
}

using dwell::testing::MakeVec;

/// Roughly uniform unit directions in R^m: both signs for m = 1, a regular polygon for m = 2, a
/// Fibonacci sphere for m = 3, seeded Gaussian directions above.
inline std::vector<Point> Directions(int m, int count, std::uint64_t seed = 1) {
  std::vector<Point> out;
  if (m == 1) {
    out.push_back(Point::Constant(1, 1.0));
    out.push_back(Point::Constant(1, -1.0));
  } else if (m == 2) {
    for (int k = 0; k < count; ++k) {
      const double angle = 2.0 * std::numbers::pi * k / count;
      Point d(2);
      d << std::cos(angle), std::sin(angle);
      out.push_back(d);
    }
  } else if (m == 3) {
    const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
    for (int k = 0; k < count; ++k) {
      const double z = 1.0 - 2.0 * (k + 0.5) / count;
      const double r = std::sqrt(1.0 - z * z);
      Point d(3);
      d << r * std::cos(golden * k), r * std::sin(golden * k), z;
      out.push_back(d);
    }
  } else {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> normal;
    for (int k = 0; k < count; ++k) {
      Point d(m);
      for (int i = 0; i < m; ++i) d(i) = normal(rng);
      out.push_back(d.normalized());
    }
  }
  return out;
}

struct RegionCase {
  std::string name;
  RegionPtr region;                                 ///< membership
  ShapedRegionPtr shaped;                           ///< the same region when it is shaped, else null
  std::vector<int> components;                      ///< constrained components (shared by union members)
  std::function<bool(const Point&)> inside;         ///< independent membership oracle
  /// Dense samples of ∂F, built on first use (each test process needs one case); empty: skip the
  /// brute-force laws.
  std::function<std::vector<Point>()> make_boundary = [] { return std::vector<Point>{}; };
  std::shared_ptr<std::vector<Point>> boundary_cache = std::make_shared<std::vector<Point>>();
  std::shared_ptr<bool> boundary_built = std::make_shared<bool>(false);
  const std::vector<Point>& Boundary() const {
    if (!*boundary_built) {
      *boundary_cache = make_boundary();
      *boundary_built = true;
    }
    return *boundary_cache;
  }
  double spacing = 0.0;                             ///< largest gap between neighbouring boundary samples
  Point box_center;                                 ///< random points: box_center ± box_half_width
  double box_half_width = 1.0;
  bool nearest_inside = true;  ///< x_b is the nearest ∂F point for x inside F too (false: overlapping union)
};

// --- builders ---------------------------------------------------------------

inline RegionCase BallCase(std::string name, int dim, std::vector<int> components, const Point& center,
                           double radius, int samples) {
  RegionCase c;
  c.name = std::move(name);
  Vec center_vec(center.size());
  for (Eigen::Index i = 0; i < center.size(); ++i) center_vec(i) = center(i);
  c.region = c.shaped = std::make_shared<BallRegion>(dim, components, center_vec, radius);
  c.components = components;
  c.inside = [center, radius](const Point& y) { return (y - center).squaredNorm() <= radius * radius; };
  const int m = static_cast<int>(components.size());
  if (m <= 3) {
    c.make_boundary = [m, samples, center, radius] {
      std::vector<Point> out;
      for (const Point& d : Directions(m, samples)) out.push_back(center + radius * d);
      return out;
    };
    c.spacing = m == 1 ? 0.0 : m == 2 ? 2.0 * std::numbers::pi * radius / samples
                                      : radius * std::sqrt(4.0 * std::numbers::pi / samples) * 1.5;
  }
  c.box_center = center;
  c.box_half_width = (m <= 2 ? 2.5 : m == 3 ? 1.8 : 1.2) * radius;  // enough points inside and outside
  return c;
}

inline std::vector<Point> PolygonBoundary(const std::vector<Eigen::Vector2d>& vertices, int per_edge,
                                          double& spacing) {
  std::vector<Point> out;
  spacing = 0.0;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const Eigen::Vector2d a = vertices[i], b = vertices[(i + 1) % vertices.size()];
    spacing = std::max(spacing, (b - a).norm() / per_edge);
    for (int k = 0; k < per_edge; ++k) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / per_edge);
      out.push_back(Point(p));
    }
  }
  return out;
}

/// Half-plane membership, independent of PolygonRegion (orientation from the shoelace sum).
inline bool InsideConvex(const std::vector<Eigen::Vector2d>& v, const Point& y) {
  double area = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const auto& a = v[i];
    const auto& b = v[(i + 1) % v.size()];
    area += a.x() * b.y() - a.y() * b.x();
  }
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Eigen::Vector2d a = v[i], b = v[(i + 1) % v.size()];
    const double cross = (b.x() - a.x()) * (y(1) - a.y()) - (b.y() - a.y()) * (y(0) - a.x());
    if ((area > 0.0 ? cross : -cross) < 0.0) return false;
  }
  return true;
}

inline RegionCase PolygonCase(std::string name, int dim, std::array<int, 2> components,
                              std::vector<Eigen::Vector2d> vertices) {
  RegionCase c;
  c.name = std::move(name);
  c.region = c.shaped = std::make_shared<PolygonRegion>(dim, components, vertices);
  c.components = {components[0], components[1]};
  c.inside = [vertices](const Point& y) { return InsideConvex(vertices, y); };
  PolygonBoundary(vertices, 1, c.spacing);
  c.spacing /= 4000.0;
  c.make_boundary = [vertices] {
    double spacing = 0.0;
    return PolygonBoundary(vertices, 4000, spacing);
  };
  Eigen::Vector2d lo = vertices[0], hi = vertices[0];
  for (const auto& v : vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  c.box_center = Point(0.5 * (lo + hi));
  c.box_half_width = 0.9 * (hi - lo).maxCoeff() + 0.5;
  return c;
}

/// Union of cases over the same components: the boundary is the members' samples not strictly
/// inside another member.
inline RegionCase UnionCase(std::string name, const std::vector<RegionCase>& members, bool overlapping) {
  RegionCase c;
  c.name = std::move(name);
  std::vector<ShapedRegionPtr> regions;
  for (const auto& m : members) regions.push_back(m.shaped);
  c.region = c.shaped = std::make_shared<UnionRegion>(regions);
  c.components = members[0].components;
  std::vector<std::function<bool(const Point&)>> oracles;
  for (const auto& m : members) oracles.push_back(m.inside);
  c.inside = [oracles](const Point& y) {
    for (const auto& inside : oracles) {
      if (inside(y)) return true;
    }
    return false;
  };
  Point lo = members[0].box_center.array() - members[0].box_half_width;
  Point hi = members[0].box_center.array() + members[0].box_half_width;
  for (std::size_t k = 0; k < members.size(); ++k) {
    c.spacing = std::max(c.spacing, members[k].spacing);
    lo = lo.cwiseMin(Point(members[k].box_center.array() - members[k].box_half_width));
    hi = hi.cwiseMax(Point(members[k].box_center.array() + members[k].box_half_width));
  }
  const int dim = c.region->dim();
  const std::vector<int> components = c.components;
  c.make_boundary = [members, dim, components] {
    std::vector<Point> out;
    for (std::size_t k = 0; k < members.size(); ++k) {
      for (const Point& s : members[k].Boundary()) {
        bool interior_to_other = false;
        for (std::size_t j = 0; j < members.size(); ++j) {
          if (j == k) continue;
          if (members[j].region->Witness(WithConstrained(Vec::Zero(dim), components, s)) < -1e-12) {
            interior_to_other = true;
          }
        }
        if (!interior_to_other) out.push_back(s);
      }
    }
    return out;
  };
  c.box_center = 0.5 * (lo + hi);
  c.box_half_width = 0.5 * (hi - lo).maxCoeff();
  c.nearest_inside = !overlapping;
  return c;
}

/// gtest prints a case by its name.
inline void PrintTo(const RegionCase& c, std::ostream* os) { *os << c.name; }

inline Eigen::Vector2d P2(double x, double y) { return {x, y}; }

inline std::vector<Eigen::Vector2d> RegularPolygon(int sides, double circumradius, Eigen::Vector2d center,
                                                   double phase) {
  std::vector<Eigen::Vector2d> v;
  for (int k = 0; k < sides; ++k) {
    const double a = phase + 2.0 * std::numbers::pi * k / sides;
    v.push_back(center + circumradius * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return v;
}

inline std::vector<RegionCase> AllShapedCases() {
  std::vector<RegionCase> cases;
  Point c2(2);
  c2 << 0.0, 0.0;
  cases.push_back(BallCase("Disc_Section3_6", 3, {0, 1}, c2, 1.0, 20000));
  Point off(2);
  off << 0.5, -1.2;
  cases.push_back(BallCase("Disc_Components_3_1_Of5", 5, {3, 1}, off, 2.5, 20000));
  cases.push_back(BallCase("Interval", 2, {1}, Point::Constant(1, 0.3), 0.7, 2));
  Point c3(3);
  c3 << 1.0, -0.5, 0.2;
  cases.push_back(BallCase("Ball3_In4", 4, {0, 1, 2}, c3, 1.3, 60000));
  Point c6 = Point::LinSpaced(6, -1.0, 1.0);
  cases.push_back(BallCase("Ball6_Full", 6, {0, 1, 2, 3, 4, 5}, c6, 2.0, 0));

  cases.push_back(PolygonCase("Triangle345", 3, {0, 1}, {P2(0, 0), P2(4, 0), P2(0, 3)}));
  cases.push_back(PolygonCase("RectangleClockwise_Components_2_0", 4, {2, 0},
                              {P2(-1, -0.5), P2(-1, 0.5), P2(1, 0.5), P2(1, -0.5)}));
  cases.push_back(PolygonCase("Hexagon", 2, {0, 1}, RegularPolygon(6, 1.5, P2(1, 1), 0.3)));
  cases.push_back(PolygonCase("SkinnyQuad", 3, {1, 2}, {P2(0, 0), P2(5, 0), P2(5.2, 0.6), P2(0.5, 0.8)}));

  Point a(2), b(2);
  a << 0.0, 0.0;
  b << 1.2, 0.3;
  cases.push_back(UnionCase("UnionTwoDiscs", {BallCase("a", 3, {0, 1}, a, 1.0, 20000), BallCase("b", 3, {0, 1}, b, 0.6, 20000)},
                            true));
  cases.push_back(UnionCase("UnionLShape",
                            {PolygonCase("a", 3, {0, 1}, {P2(0, 0), P2(2, 0), P2(2, 1), P2(0, 1)}),
                             PolygonCase("b", 3, {0, 1}, {P2(0, 0), P2(1, 0), P2(1, 2), P2(0, 2)})},
                            true));
  cases.push_back(UnionCase("UnionDiscAndSquareApart",
                            {BallCase("a", 3, {0, 1}, a, 1.0, 20000),
                             PolygonCase("b", 3, {0, 1}, {P2(2, -0.5), P2(3, -0.5), P2(3, 0.5), P2(2, 0.5)})},
                            false));
  return cases;
}


// --- membership-only regions ------------------------------------------------

/// d(θ, θ₀) <= α on the circle, computed independently of HeadingSector: some
/// representative θ − θ₀ − 2πk lies in [−α, α].
inline bool InsideSector(double theta, double center, double half_width) {
  const double turns = std::floor((theta - center) / (2.0 * std::numbers::pi));
  for (double k = turns - 1.0; k <= turns + 2.0; k += 1.0) {
    if (std::abs(theta - center - 2.0 * std::numbers::pi * k) <= half_width) return true;
  }
  return false;
}

/// A heading sector on component `heading` of a dim-state, sampled over several turns.
inline RegionCase SectorCase(std::string name, int dim, int heading, double center, double half_width) {
  RegionCase c;
  c.name = std::move(name);
  c.region = std::make_shared<dwell::testing::HeadingSector>(dim, heading, center, half_width);
  c.components = {heading};
  c.inside = [center, half_width](const Point& y) { return InsideSector(y(0), center, half_width); };
  c.box_center = Point::Constant(1, center);
  c.box_half_width = 3.0 * std::numbers::pi;  // across the ±π seam several times
  return c;
}

/// The chapter 5 communication range (communication_range.hpp) over the joint state
/// [x_r (relay_dim); x_e (explorer_dim)], R on the planar difference; the oracle compares the
/// constrained components in the order relay x, relay y, explorer x, explorer y.
inline RegionCase RangeCase(std::string name, const CommunicationRangeConfig& config) {
  RegionCase c;
  c.name = std::move(name);
  c.region = std::make_shared<CommunicationRangeRegion>(config);
  const int e0 = config.relay_dim;
  c.components = {config.relay_x, config.relay_y, e0 + config.explorer_x, e0 + config.explorer_y};
  const double range_m = config.range_m;
  c.inside = [range_m](const Point& y) {
    const double dx = y(0) - y(2), dy = y(1) - y(3);
    return dx * dx + dy * dy <= range_m * range_m;
  };
  c.box_center = Point::Zero(4);
  c.box_half_width = 1.5 * range_m;
  return c;
}

/// [relay x, y, yaw; explorer x, y, θ] (dim 6, §5.4), and a relay of (yaw, x, y) beside an
/// explorer of (θ, y, x): the planar components anywhere in their blocks.
inline std::vector<RegionCase> RangeCases() {
  std::vector<RegionCase> cases;
  cases.push_back(RangeCase("CommunicationRange_Joint6", dwell::testing::JointRange(3, 3, 1.5)));
  CommunicationRangeConfig shuffled = dwell::testing::JointRange(3, 3, 0.6);
  shuffled.relay_x = 1;
  shuffled.relay_y = 2;
  shuffled.explorer_x = 2;
  shuffled.explorer_y = 1;
  cases.push_back(RangeCase("CommunicationRange_Shuffled", shuffled));
  cases.push_back(RangeCase("CommunicationRange_Planar2And2", dwell::testing::JointRange(2, 2, 0.6)));
  return cases;
}

/// Two landmarks seen by heading alone, and a disc united with a sector: unions with a
/// membership-only member are MembershipUnions (MakeUnion).
inline RegionCase TwoSectorsCase() {
  RegionCase a = SectorCase("a", 3, 2, 0.0, 0.4), b = SectorCase("b", 3, 2, 3.0, 0.3);
  RegionCase c;
  c.name = "MembershipUnionTwoSectors";
  c.region = MakeUnion({a.region, b.region});
  c.components = {2};
  c.inside = [a, b](const Point& y) { return a.inside(y) || b.inside(y); };
  c.box_center = Point::Constant(1, 1.5);
  c.box_half_width = 3.0 * std::numbers::pi;
  return c;
}

inline RegionCase DiscOrSectorCase() {
  RegionCase c;
  c.name = "MembershipUnionDiscOrSector";
  c.region = MakeUnion({std::make_shared<BallRegion>(3, std::vector<int>{0, 1}, MakeVec({0.5, 0.0}), 1.0),
                        std::make_shared<dwell::testing::HeadingSector>(3, 2, -1.0, 0.5)});
  c.components = {0, 1, 2};
  c.inside = [](const Point& y) {
    return (y(0) - 0.5) * (y(0) - 0.5) + y(1) * y(1) <= 1.0 || InsideSector(y(2), -1.0, 0.5);
  };
  Point center(3);
  center << 0.5, 0.0, -1.0;
  c.box_center = center;
  c.box_half_width = 2.5;
  return c;
}

/// Whether the landmark is in the field of view, independently of FieldOfViewRegion: rotate l − p
/// into the camera frame (axis θ + θ_cam) with cos/sin and compare the cosine of the angle from
/// the axis with cos(φ/2) (no atan2, no remainder), then the range.
inline bool InsideFieldOfView(const FieldOfViewConfig& c, double x, double y, double theta) {
  const double dx = c.landmark_x_m - x, dy = c.landmark_y_m - y;
  const double axis = theta + c.camera_offset_rad;
  const double forward = std::cos(axis) * dx + std::sin(axis) * dy;  // along the camera axis
  const double range = std::sqrt(dx * dx + dy * dy);
  if (!(forward >= range * std::cos(0.5 * c.viewing_angle_rad))) return false;
  if (c.min_range_m > 0.0 && range < c.min_range_m) return false;
  if (c.max_range_m > 0.0 && range > c.max_range_m) return false;
  return true;
}

/// A field of view over the pose (x, y, θ); random poses in (l_x, l_y, heading_center) ± half_width.
inline RegionCase FieldOfViewCase(std::string name, const FieldOfViewConfig& config, double heading_center,
                                  double half_width) {
  RegionCase c;
  c.name = std::move(name);
  c.region = std::make_shared<FieldOfViewRegion>(config);
  c.components = {0, 1, 2};
  c.inside = [config](const Point& y) { return InsideFieldOfView(config, y(0), y(1), y(2)); };
  Point center(3);
  center << config.landmark_x_m, config.landmark_y_m, heading_center;
  c.box_center = center;
  c.box_half_width = half_width;
  return c;
}

inline FieldOfViewConfig FieldOfView(double lx, double ly, double offset, double angle, double r_min, double r_max) {
  FieldOfViewConfig c;
  c.landmark_x_m = lx;
  c.landmark_y_m = ly;
  c.camera_offset_rad = offset;
  c.viewing_angle_rad = angle;
  c.min_range_m = r_min;
  c.max_range_m = r_max;
  return c;
}

/// The §2.4 camera (full angle π/3 about the x-axis, no range limits), a ranged camera looking
/// sideways with the heading unwrapped three turns, a wide (φ > π) camera with a minimum range,
/// and two landmarks (MakeUnion gives a MembershipUnion).
inline std::vector<RegionCase> FieldOfViewCases() {
  std::vector<RegionCase> cases;
  cases.push_back(FieldOfViewCase("FieldOfView_Section2_4", FieldOfView(1.5, 2.0, 0.0, std::numbers::pi / 3.0, 0.0, 0.0),
                                  0.0, 2.0 * std::numbers::pi));
  cases.push_back(FieldOfViewCase("FieldOfView_Ranged_Unwrapped", FieldOfView(0.5, -1.0, 0.7, 2.0, 0.5, 2.5),
                                  6.0 * std::numbers::pi, 2.0));
  cases.push_back(FieldOfViewCase("FieldOfView_Wide_MinRange", FieldOfView(-1.0, 0.0, -0.3, 5.5, 0.3, 0.0), -2.0, 1.5));
  const FieldOfViewConfig a = FieldOfView(0.0, 0.0, 0.0, 1.0, 0.4, 3.0), b = FieldOfView(1.0, 0.5, 0.0, 1.0, 0.4, 3.0);
  RegionCase two;
  two.name = "MembershipUnionTwoLandmarks";
  two.region = MakeUnion({std::make_shared<FieldOfViewRegion>(a), std::make_shared<FieldOfViewRegion>(b)});
  two.components = {0, 1, 2};
  two.inside = [a, b](const Point& y) {
    return InsideFieldOfView(a, y(0), y(1), y(2)) || InsideFieldOfView(b, y(0), y(1), y(2));
  };
  Point center(3);
  center << 0.5, 0.25, std::numbers::pi;
  two.box_center = center;
  two.box_half_width = 2.0;
  cases.push_back(two);
  return cases;
}

/// Every region: the shaped ones and the membership-only ones.
inline std::vector<RegionCase> AllMembershipCases() {
  std::vector<RegionCase> cases = AllShapedCases();
  cases.push_back(SectorCase("HeadingSector_Pose", 3, 2, 0.5, 0.6));
  cases.push_back(SectorCase("HeadingSector_AcrossPi", 4, 1, std::numbers::pi, 1.0));
  for (RegionCase& c : RangeCases()) cases.push_back(std::move(c));
  cases.push_back(TwoSectorsCase());
  cases.push_back(DiscOrSectorCase());
  for (RegionCase& c : FieldOfViewCases()) cases.push_back(std::move(c));
  return cases;
}

}  // namespace dwell::regions::testing
