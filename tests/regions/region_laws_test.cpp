// Laws of feedback regions on points from a seeded std::mt19937_64.
//
// Membership laws, over every region (AllMembershipCases: balls, polygons,
// unions, and the membership-only heading sectors, communication range and
// unions with a membership-only member of ../support/membership_regions.hpp,
// the camera fields of view (field_of_view.hpp) and a union of two of them):
//   * Contains(x) ⇔ w(x) <= 0, and the witness sign agrees with an
//     independent membership oracle;
//   * the witness is continuous (no jump along random segments) and
//     |w(x) − w(y)| <= L ‖x − y‖ with L = WitnessLipschitz() on random pairs,
//     far apart and close together;
//   * where the boundary is sampled, the witness is the signed distance to it
//     (brute force);
//   * Describe is one non-empty line; Witness and Contains never allocate.
// Shape laws, over the shaped regions (AllShapedCases):
//   * x_b (§3.5, §4.4) lies on ∂F and no densely sampled boundary point is
//     closer (exact outside unions, everywhere for single regions);
//   * ẋ_b matches central finite differences of x_b along smooth paths x(t),
//     except where x_b is not differentiable (detected: two step sizes disagree);
//   * the cushion x_ε (4-16) lies at least depth inside F, the ball of radius
//     depth around it lies in F, ‖Φ‖ >= depth, and ẋ_ε matches finite
//     differences of the cushion of x_b(t);
//   * Cushions (two depths at once) gives bit for bit the two Cushion calls;
//   * the inscribed ball lies in F and MaxCushionDepth <= its radius;
//   * components a region does not constrain pass through every map;
//   * ProjectToBoundary, Cushion and Cushions never allocate.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "../support/allocation_counter.hpp"
#include "region_cases.hpp"

namespace dwell::regions::testing {
namespace {

using dwell::testing::StartCounting;
using dwell::testing::StopCounting;

class RegionFixture : public ::testing::TestWithParam<RegionCase> {
 protected:
  const RegionCase& Case() const { return GetParam(); }
  const Region& R() const { return *GetParam().region; }
  int n() const { return R().dim(); }

  /// A random state: constrained components in the case's box, the others in [-5, 5].
  Vec RandomState(std::mt19937_64& rng) const {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Vec x(n());
    for (int i = 0; i < n(); ++i) x(i) = 5.0 * u(rng);
    Point y = Case().box_center;
    for (Eigen::Index k = 0; k < y.size(); ++k) y(k) += Case().box_half_width * u(rng);
    return WithConstrained(x, Case().components, y);
  }
  Vec RandomVelocity(std::mt19937_64& rng) const {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Vec v(n());
    for (int i = 0; i < n(); ++i) v(i) = u(rng);
    return v;
  }
  bool IsConstrained(int i) const {
    return std::find(Case().components.begin(), Case().components.end(), i) != Case().components.end();
  }
  /// Distance from y to the nearest boundary sample.
  double SampledBoundaryDistance(const Point& y) const {
    double best = std::numeric_limits<double>::infinity();
    for (const Point& s : Case().Boundary()) best = std::min(best, (s - y).norm());
    return best;
  }
  void ExpectPassThrough(const Vec& in, const Vec& out, const char* what) const {
    ASSERT_EQ(out.size(), in.size()) << what;
    for (int i = 0; i < n(); ++i) {
      if (!IsConstrained(i)) {
        EXPECT_EQ(out(i), in(i)) << what << " component " << i;
      }
    }
  }
};

/// Laws of the membership interface (Region), over every region.
class MembershipLaws : public RegionFixture {};

/// Laws of the planning geometry (ShapedRegion), over the shaped regions.
class ShapeLaws : public RegionFixture {
 protected:
  const ShapedRegion& S() const { return *GetParam().shaped; }
  void SetUp() override { ASSERT_NE(GetParam().shaped, nullptr) << "a shape law on a membership-only region"; }
};

std::uint64_t Seed(const std::string& name) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a: a fixed seed per case
  for (char ch : name) h = (h ^ static_cast<unsigned char>(ch)) * 1099511628211ull;
  return h;
}

TEST_P(MembershipLaws, WitnessSignAgreesWithMembership) {
  std::mt19937_64 rng(Seed(Case().name));
  int inside = 0, outside = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vec x = RandomState(rng);
    const double w = R().Witness(x);
    EXPECT_EQ(R().Contains(x), w <= 0.0);
    if (std::abs(w) < 1e-9) continue;  // on the boundary to rounding
    const bool oracle = Case().inside(Constrained(x, Case().components));
    EXPECT_EQ(w < 0.0, oracle) << "w = " << w;
    (oracle ? inside : outside)++;
  }
  EXPECT_GT(inside, 200);
  EXPECT_GT(outside, 200);
}

TEST_P(MembershipLaws, WitnessIsTheSignedDistance) {
  if (Case().Boundary().empty()) GTEST_SKIP() << "no boundary sampling in this dimension";
  std::mt19937_64 rng(Seed(Case().name) + 1);
  for (int k = 0; k < 2000; ++k) {
    const Vec x = RandomState(rng);
    const double w = R().Witness(x);
    if (w < 0.0 && !Case().nearest_inside) continue;  // overlapping union: a lower bound only (union.hpp)
    const double sampled = SampledBoundaryDistance(Constrained(x, Case().components));
    EXPECT_LE(std::abs(w), sampled + 1e-12);
    EXPECT_GE(std::abs(w), sampled - Case().spacing - 1e-12);
  }
}

TEST_P(MembershipLaws, WitnessIsContinuous) {
  // Without assuming a Lipschitz constant. Along a segment between two random states, take the
  // sub-interval where w changes most and halve it 40 times, keeping the half where w changes
  // more: a continuous w changes by nothing on the last (~1e-15 of the segment), a jump of w
  // stays in the kept half and keeps its size (1e-6 leaves room for a Hölder-continuous w).
  std::mt19937_64 rng(Seed(Case().name) + 7);
  constexpr int kSegments = 300, kSamples = 200;
  for (int k = 0; k < kSegments; ++k) {
    const Vec a = RandomState(rng), b = RandomState(rng);
    const auto w = [&](double s) { return R().Witness(a + s * (b - a)); };
    double lo = 0.0, hi = 1.0 / kSamples, largest = -1.0;
    for (int j = 0; j < kSamples; ++j) {
      const double s0 = static_cast<double>(j) / kSamples, s1 = static_cast<double>(j + 1) / kSamples;
      const double change = std::abs(w(s1) - w(s0));
      ASSERT_TRUE(std::isfinite(change));
      if (change > largest) {
        largest = change;
        lo = s0;
        hi = s1;
      }
    }
    for (int halving = 0; halving < 40; ++halving) {
      const double mid = 0.5 * (lo + hi);
      if (std::abs(w(mid) - w(lo)) >= std::abs(w(hi) - w(mid))) {
        hi = mid;
      } else {
        lo = mid;
      }
    }
    EXPECT_LE(std::abs(w(hi) - w(lo)), 1e-6) << "w jumps near s = " << lo << " on segment " << k;
  }
}

TEST_P(MembershipLaws, WitnessIsLipschitzWithTheStatedConstant) {
  const double L = R().WitnessLipschitz();
  ASSERT_GT(L, 0.0);
  if (std::isinf(L)) GTEST_SKIP() << "no Lipschitz constant stated (+inf): nothing to check";
  std::mt19937_64 rng(Seed(Case().name) + 8);
  std::uniform_real_distribution<double> scale(-8.0, 0.0);
  double tightest = 0.0;  // largest |Δw| / (L ‖Δx‖) seen
  for (int k = 0; k < 20000; ++k) {
    const Vec x = RandomState(rng);
    // Half the pairs far apart, half close (where the bound is tight for a signed distance).
    const Vec y = k % 2 == 0 ? RandomState(rng) : Vec(x + std::pow(10.0, scale(rng)) * RandomVelocity(rng));
    const double distance = (x - y).norm();
    if (distance == 0.0) continue;
    const double change = std::abs(R().Witness(x) - R().Witness(y));
    ASSERT_LE(change, L * distance * (1.0 + 1e-12) + 1e-12) << "‖x − y‖ = " << distance;
    tightest = std::max(tightest, change / (L * distance));
  }
  EXPECT_GT(tightest, 0.5) << "L = " << L << " is far from tight on these samples";
}

TEST_P(ShapeLaws, ProjectionLandsOnTheNearestBoundaryPoint) {
  std::mt19937_64 rng(Seed(Case().name) + 2);
  Vec x_b, x_b_dot;
  for (int k = 0; k < 2000; ++k) {
    const Vec x = RandomState(rng), v = RandomVelocity(rng);
    S().ProjectToBoundary(x, v, x_b, x_b_dot);
    ExpectPassThrough(x, x_b, "x_b");
    ExpectPassThrough(v, x_b_dot, "x_b_dot");
    const bool outside = R().Witness(x) > 0.0;
    if (!outside && !Case().nearest_inside) continue;  // documented limitation, union_test.cpp
    EXPECT_LT(std::abs(R().Witness(x_b)), 1e-12) << "x_b off the boundary";
    if (Case().Boundary().empty()) continue;
    const double distance = (x_b - x).norm();
    EXPECT_LE(distance, SampledBoundaryDistance(Constrained(x, Case().components)) + 1e-12)
        << "a sampled boundary point is closer than x_b";
  }
}

/// Central differences of g along t with steps h and h/10; true when they agree (g is smooth on
/// the stencil), with the finer one in `fd`.
template <class G>
bool CentralDifference(const G& g, double h, Vec& fd) {
  const Vec coarse = (g(h) - g(-h)) / (2.0 * h);
  fd = (g(h / 10.0) - g(-h / 10.0)) / (2.0 * h / 10.0);
  return (coarse - fd).norm() <= 1e-5 * (1.0 + fd.norm());
}

TEST_P(ShapeLaws, ProjectionDerivativeMatchesFiniteDifferences) {
  std::mt19937_64 rng(Seed(Case().name) + 3);
  int checked = 0;
  constexpr int kPaths = 2000;
  for (int k = 0; k < kPaths; ++k) {
    const Vec x0 = RandomState(rng), v = RandomVelocity(rng), a = RandomVelocity(rng);
    const auto path = [&](double t) -> Vec { return x0 + t * v + 0.5 * t * t * a; };  // ẋ(0) = v
    const auto x_b_of = [&](double t) {
      Vec x_b, x_b_dot;
      S().ProjectToBoundary(path(t), v + t * a, x_b, x_b_dot);
      return x_b;
    };
    Vec fd;
    if (!CentralDifference(x_b_of, 1e-4, fd)) continue;  // x_b jumps or kinks near t = 0
    Vec x_b, x_b_dot;
    S().ProjectToBoundary(x0, v, x_b, x_b_dot);
    EXPECT_LE((x_b_dot - fd).norm(), 1e-6 * (1.0 + fd.norm())) << "path " << k;
    ++checked;
  }
  EXPECT_GT(checked, kPaths * 8 / 10);
}

TEST_P(ShapeLaws, CushionIsDeepInsideAndItsBallIsInF) {
  std::mt19937_64 rng(Seed(Case().name) + 4);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double max_depth = S().MaxCushionDepth();
  ASSERT_GT(max_depth, 0.0);
  const int m = static_cast<int>(Case().components.size());
  const std::vector<Point> directions = Directions(m, m == 2 ? 90 : 200);
  Vec x_b, x_b_dot, x_eps, x_eps_dot;
  for (int k = 0; k < 1000; ++k) {
    const Vec x = RandomState(rng), v = RandomVelocity(rng);
    S().ProjectToBoundary(x, v, x_b, x_b_dot);
    const double depth = k % 10 == 0 ? max_depth : max_depth * unit(rng);
    S().Cushion(x_b, x_b_dot, depth, x_eps, x_eps_dot);
    ExpectPassThrough(x_b, x_eps, "x_eps");
    ExpectPassThrough(x_b_dot, x_eps_dot, "x_eps_dot");
    // Depth: with a signed-distance witness, w(x_ε) <= −depth means ball(x_ε, depth) ⊆ F.
    EXPECT_LE(R().Witness(x_eps), -depth + 1e-9) << "depth " << depth;
    // ‖Φ‖ >= depth (4-16), Φ = x_ε − x_b.
    EXPECT_GE((x_eps - x_b).norm(), depth - 1e-9);
    // The ball itself, sampled on its sphere.
    const Point center = Constrained(x_eps, Case().components);
    for (const Point& d : directions) {
      const Vec y = WithConstrained(x_eps, Case().components, center + depth * d);
      ASSERT_LE(R().Witness(y), 1e-9) << "ball of radius " << depth << " pokes out";
    }
  }
}

TEST_P(ShapeLaws, CushionDerivativeMatchesFiniteDifferences) {
  std::mt19937_64 rng(Seed(Case().name) + 5);
  std::uniform_real_distribution<double> unit(0.05, 1.0);
  int checked = 0;
  constexpr int kPaths = 1000;
  for (int k = 0; k < kPaths; ++k) {
    const Vec x0 = RandomState(rng), v = RandomVelocity(rng), a = RandomVelocity(rng);
    const double depth = S().MaxCushionDepth() * unit(rng);
    const auto path = [&](double t) -> Vec { return x0 + t * v + 0.5 * t * t * a; };
    const auto x_eps_of = [&](double t) {
      Vec x_b, x_b_dot, x_eps, x_eps_dot;
      S().ProjectToBoundary(path(t), v + t * a, x_b, x_b_dot);
      S().Cushion(x_b, x_b_dot, depth, x_eps, x_eps_dot);
      return x_eps;
    };
    Vec fd;
    if (!CentralDifference(x_eps_of, 1e-4, fd)) continue;
    Vec x_b, x_b_dot, x_eps, x_eps_dot;
    S().ProjectToBoundary(x0, v, x_b, x_b_dot);
    S().Cushion(x_b, x_b_dot, depth, x_eps, x_eps_dot);
    EXPECT_LE((x_eps_dot - fd).norm(), 1e-6 * (1.0 + fd.norm())) << "path " << k << " depth " << depth;
    ++checked;
  }
  EXPECT_GT(checked, kPaths * 7 / 10);
}

TEST_P(ShapeLaws, CushionsAtTwoDepthsAreTheTwoCushionsBitForBit) {
  std::mt19937_64 rng(Seed(Case().name) + 7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double max_depth = S().MaxCushionDepth();
  Vec x_b, x_b_dot, a, a_dot, b, b_dot, one, one_dot, other, other_dot;
  for (int k = 0; k < 500; ++k) {
    const Vec x = RandomState(rng), v = RandomVelocity(rng);
    S().ProjectToBoundary(x, v, x_b, x_b_dot);
    // Depths inside [0, max], and the clamped ones: 0, beyond the maximum, negative.
    const double depth_a = k % 7 == 0 ? 0.0 : max_depth * unit(rng);
    const double depth_b = k % 5 == 0 ? 2.0 * max_depth : k % 11 == 0 ? -1.0 : max_depth * unit(rng);
    S().Cushions(x_b, x_b_dot, depth_a, a, a_dot, depth_b, b, b_dot);
    S().Cushion(x_b, x_b_dot, depth_a, one, one_dot);
    S().Cushion(x_b, x_b_dot, depth_b, other, other_dot);
    ASSERT_EQ(a.size(), one.size());
    ASSERT_EQ(b.size(), other.size());
    for (int i = 0; i < n(); ++i) {
      // Exact equality: the planner may take either form (goldens are byte-identical).
      EXPECT_EQ(a(i), one(i)) << "point " << k << " component " << i;
      EXPECT_EQ(a_dot(i), one_dot(i)) << "point " << k << " component " << i;
      EXPECT_EQ(b(i), other(i)) << "point " << k << " component " << i;
      EXPECT_EQ(b_dot(i), other_dot(i)) << "point " << k << " component " << i;
    }
  }
}

TEST_P(ShapeLaws, InscribedBallLiesInF) {
  const Ball ball = S().InscribedBall();
  ASSERT_EQ(ball.center.size(), n());
  EXPECT_GT(ball.radius, 0.0);
  for (int i = 0; i < n(); ++i) {
    if (!IsConstrained(i)) {
      EXPECT_EQ(ball.center(i), 0.0);
    }
  }
  EXPECT_LE(R().Witness(ball.center), -ball.radius + 1e-9);
  const int m = static_cast<int>(Case().components.size());
  const Point center = Constrained(ball.center, Case().components);
  for (const Point& d : Directions(m, 500)) {
    EXPECT_LE(R().Witness(WithConstrained(ball.center, Case().components, center + ball.radius * d)), 1e-9);
  }
  EXPECT_LE(S().MaxCushionDepth(), ball.radius + 1e-12);
}

TEST_P(MembershipLaws, DescribeIsOneNonEmptyLine) {
  const std::string text = R().Describe();
  EXPECT_FALSE(text.empty());
  EXPECT_EQ(text.find('\n'), std::string::npos);
}

TEST_P(MembershipLaws, WitnessDoesNotAllocate) {
  if (!kAllocationCountingAvailable) GTEST_SKIP() << "allocation counting needs glibc without ASan";
  std::mt19937_64 rng(Seed(Case().name) + 6);
  std::vector<Vec> xs;
  for (int k = 0; k < 200; ++k) xs.push_back(RandomState(rng));
  double sink = 0.0;
  StartCounting();
  for (const Vec& x : xs) sink += R().Witness(x) + (R().Contains(x) ? 1.0 : 0.0);
  EXPECT_EQ(StopCounting(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST_P(ShapeLaws, RealTimeMapsDoNotAllocate) {
  if (!kAllocationCountingAvailable) GTEST_SKIP() << "allocation counting needs glibc without ASan";
  std::mt19937_64 rng(Seed(Case().name) + 6);
  std::vector<Vec> xs, vs;
  for (int k = 0; k < 200; ++k) {
    xs.push_back(RandomState(rng));
    vs.push_back(RandomVelocity(rng));
  }
  Vec x_b, x_b_dot, x_eps, x_eps_dot, x_h, x_h_dot;
  double sink = 0.0;
  const double depth = 0.5 * S().MaxCushionDepth();
  StartCounting();
  for (std::size_t k = 0; k < xs.size(); ++k) {
    sink += S().Witness(xs[k]) + (S().Contains(xs[k]) ? 1.0 : 0.0);
    S().ProjectToBoundary(xs[k], vs[k], x_b, x_b_dot);
    S().Cushion(x_b, x_b_dot, depth, x_eps, x_eps_dot);
    sink += x_eps.sum() + x_eps_dot.sum();
    S().Cushions(x_b, x_b_dot, depth, x_eps, x_eps_dot, 0.5 * depth, x_h, x_h_dot);
    sink += x_eps.sum() + x_h.sum();
    sink += S().MaxCushionDepth();
  }
  EXPECT_EQ(StopCounting(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

std::string CaseName(const ::testing::TestParamInfo<RegionCase>& param_info) { return param_info.param.name; }

INSTANTIATE_TEST_SUITE_P(AllRegions, MembershipLaws, ::testing::ValuesIn(AllMembershipCases()), CaseName);
INSTANTIATE_TEST_SUITE_P(ShapedRegions, ShapeLaws, ::testing::ValuesIn(AllShapedCases()), CaseName);

/// The two lists agree: every shaped case is also a membership case, and the membership-only cases
/// really are (the laws above would not prove anything about a region without a shape otherwise).
TEST(RegionCases, MembershipCasesIncludeRegionsWithoutAShape) {
  int membership_only = 0;
  for (const RegionCase& c : AllMembershipCases()) {
    const bool shaped = std::dynamic_pointer_cast<const ShapedRegion>(c.region) != nullptr;
    EXPECT_EQ(shaped, c.shaped != nullptr) << c.name;
    if (!shaped) ++membership_only;
  }
  EXPECT_GE(membership_only, 3);
  EXPECT_EQ(AllMembershipCases().size(), AllShapedCases().size() + static_cast<std::size_t>(membership_only));
}

}  // namespace
}  // namespace dwell::regions::testing
