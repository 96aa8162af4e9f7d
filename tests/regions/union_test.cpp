// UnionRegion: min-witness membership, projection through the nearest member
// outside F, the documented limitation inside overlapping members, cushion
// delegation, inscribed ball and cushion depth, and validation messages.
// MembershipUnion (members without a shape) and MakeUnion, which is shaped
// exactly when every member is.

#include "dwell/regions/union.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "dwell/error.hpp"
#include "region_cases.hpp"
#include "../support/test_helpers.hpp"

namespace dwell::regions {
namespace {

using testing::MakeVec;
using testing::P2;

using dwell::testing::InvalidParameterMessage;

/// Two overlapping discs on x, y of a 3-state: r = 1 at the origin, r = 0.5 at (1.2, 0).
UnionRegion TwoDiscs() {
  return UnionRegion({std::make_shared<BallRegion>(3, std::vector<int>{0, 1}, MakeVec({0.0, 0.0}), 1.0),
                      std::make_shared<BallRegion>(3, std::vector<int>{0, 1}, MakeVec({1.2, 0.0}), 0.5)});
}

TEST(UnionRegion, WitnessIsTheMinimumOverMembers) {
  const UnionRegion u = TwoDiscs();
  EXPECT_DOUBLE_EQ(u.Witness(MakeVec({2.0, 0.0, 0.0})), 0.3);    // 0.3 from the small disc
  EXPECT_DOUBLE_EQ(u.Witness(MakeVec({-2.0, 0.0, 0.0})), 1.0);   // 1 from the large disc
  EXPECT_DOUBLE_EQ(u.Witness(MakeVec({1.5, 0.0, 0.0})), -0.2);   // only in the small one
  EXPECT_TRUE(u.Contains(MakeVec({1.5, 0.0, 0.0})));
  EXPECT_FALSE(u.Contains(MakeVec({0.0, 1.2, 0.0})));
  EXPECT_EQ(u.DeepestMember(MakeVec({1.5, 0.0, 0.0})), 1);
  EXPECT_EQ(u.DeepestMember(MakeVec({0.0, 0.0, 0.0})), 0);
}

TEST(UnionRegion, OutsideProjectionIsThroughTheNearestMember) {
  const UnionRegion u = TwoDiscs();
  Vec x_b, x_b_dot;
  u.ProjectToBoundary(MakeVec({2.0, 0.0, 7.0}), MakeVec({0.0, 1.0, 1.0}), x_b, x_b_dot);
  EXPECT_NEAR((x_b - MakeVec({1.7, 0.0, 7.0})).norm(), 0.0, 1e-15);
  EXPECT_NEAR((x_b_dot - MakeVec({0.0, 0.5 / 0.8, 1.0})).norm(), 0.0, 1e-15);  // (r/‖u‖) u̇_tangential
  u.ProjectToBoundary(MakeVec({-3.0, 0.0, 7.0}), MakeVec({0.0, 1.0, 1.0}), x_b, x_b_dot);
  EXPECT_NEAR((x_b - MakeVec({-1.0, 0.0, 7.0})).norm(), 0.0, 1e-15);
}

TEST(UnionRegion, InsideOverlapProjectionMayLandInsideAnotherMember) {
  // The documented limitation: (0.9, 0) is deepest in the small disc (w = −0.2 vs −0.1), whose
  // nearest boundary point (0.7, 0) lies inside the large disc, so it is not on ∂F.
  const UnionRegion u = TwoDiscs();
  Vec x_b, x_b_dot;
  u.ProjectToBoundary(MakeVec({0.9, 0.0, 0.0}), MakeVec({0.0, 0.0, 0.0}), x_b, x_b_dot);
  EXPECT_NEAR((x_b - MakeVec({0.7, 0.0, 0.0})).norm(), 0.0, 1e-15);
  EXPECT_LT(u.Witness(x_b), -0.1);
  EXPECT_NEAR(u.members()[1]->Witness(x_b), 0.0, 1e-15);
  // Its cushion is still inside F (it is inside the member it came from).
  Vec x_eps, x_eps_dot;
  u.Cushion(x_b, x_b_dot, 0.4, x_eps, x_eps_dot);
  EXPECT_LE(u.members()[1]->Witness(x_eps), -0.4 + 1e-15);
}

TEST(UnionRegion, CushionDelegatesToTheMemberOwningTheBoundaryPoint) {
  const UnionRegion u = TwoDiscs();
  Vec x_eps, x_eps_dot;
  // (1.7, 0) is on the small disc only: its cushion moves toward (1.2, 0).
  u.Cushion(MakeVec({1.7, 0.0, 3.0}), MakeVec({0.0, 0.1, 0.0}), 0.3, x_eps, x_eps_dot);
  EXPECT_NEAR((x_eps - MakeVec({1.4, 0.0, 3.0})).norm(), 0.0, 1e-15);
  // (−1, 0) is on the large disc.
  u.Cushion(MakeVec({-1.0, 0.0, 3.0}), MakeVec({0.0, 0.1, 0.0}), 0.3, x_eps, x_eps_dot);
  EXPECT_NEAR((x_eps - MakeVec({-0.7, 0.0, 3.0})).norm(), 0.0, 1e-15);
  // Depth is capped at the smallest member's MaxCushionDepth (0.5).
  EXPECT_EQ(u.MaxCushionDepth(), 0.5);
  u.Cushion(MakeVec({-1.0, 0.0, 3.0}), MakeVec({0.0, 0.0, 0.0}), 0.9, x_eps, x_eps_dot);
  EXPECT_NEAR((x_eps - MakeVec({-0.5, 0.0, 3.0})).norm(), 0.0, 1e-15);
}

TEST(UnionRegion, InscribedBallIsTheLargestMembers) {
  const UnionRegion u = TwoDiscs();
  EXPECT_EQ(u.InscribedBall().radius, 1.0);
  EXPECT_EQ(u.InscribedBall().center, MakeVec({0.0, 0.0, 0.0}));
  const UnionRegion l({std::make_shared<PolygonRegion>(2, std::array<int, 2>{0, 1},
                                                       std::vector<Eigen::Vector2d>{P2(0, 0), P2(2, 0), P2(2, 1), P2(0, 1)}),
                       std::make_shared<PolygonRegion>(2, std::array<int, 2>{0, 1},
                                                       std::vector<Eigen::Vector2d>{P2(5, 0), P2(8, 0), P2(5, 3)})});
  // The triangle's inradius (3 + 3 − 3√2)/2 ≈ 0.879 beats the rectangle's 0.5.
  EXPECT_NEAR(l.InscribedBall().radius, (6.0 - 3.0 * std::sqrt(2.0)) / 2.0, 1e-14);
  EXPECT_NEAR(l.MaxCushionDepth(), 0.5, 1e-15);
}

TEST(UnionRegion, MembersMayConstrainDifferentComponents) {
  // A disc in (x, y) or a slab |z − 2| <= 0.5: pass-through is per member.
  const UnionRegion u({std::make_shared<BallRegion>(3, std::vector<int>{0, 1}, MakeVec({0.0, 0.0}), 1.0),
                       std::make_shared<BallRegion>(3, std::vector<int>{2}, MakeVec({2.0}), 0.5)});
  EXPECT_TRUE(u.Contains(MakeVec({5.0, 5.0, 2.2})));
  EXPECT_TRUE(u.Contains(MakeVec({0.1, 0.1, -9.0})));
  Vec x_b, x_b_dot;
  u.ProjectToBoundary(MakeVec({5.0, 0.0, 2.9}), MakeVec({1.0, 1.0, 1.0}), x_b, x_b_dot);  // slab is nearer
  EXPECT_EQ(x_b, MakeVec({5.0, 0.0, 2.5}));
  EXPECT_EQ(x_b_dot, MakeVec({1.0, 1.0, 0.0}));
}

TEST(UnionRegion, Describe) {
  EXPECT_EQ(TwoDiscs().Describe(),
            "union of {disc r = 1 m at (0, 0) on components [0, 1]; disc r = 0.5 m at (1.2, 0) on components [0, 1]}");
}

TEST(UnionRegion, RejectsBadParameters) {
  EXPECT_EQ(InvalidParameterMessage([] { UnionRegion u({}); }, "members"),
            "UnionRegion: members = [] is invalid; expected at least one region");
  const ShapedRegionPtr disc = std::make_shared<BallRegion>(3, std::vector<int>{0, 1}, MakeVec({0.0, 0.0}), 1.0);
  EXPECT_EQ(InvalidParameterMessage([&] { UnionRegion u({disc, nullptr}); }, "members[1]"),
            "UnionRegion: members[1] = null is invalid; expected a region");
  const ShapedRegionPtr flat = std::make_shared<BallRegion>(2, std::vector<int>{0, 1}, MakeVec({0.0, 0.0}), 1.0);
  EXPECT_EQ(InvalidParameterMessage([&] { UnionRegion u({disc, flat}); }, "members[1].dim"),
            "UnionRegion: members[1].dim = 2 is invalid; expected 3 (the dim of members[0])");
}

// --- unions with membership-only members ----------------------------------------

using dwell::testing::HeadingSector;

TEST(MembershipUnion, WitnessIsTheMinimumOverAnyRegions) {
  // Two landmarks seen by heading alone (x, y, θ): θ within 0.4 of 0, or within 0.3 of 3.
  const MembershipUnion u({std::make_shared<HeadingSector>(3, 2, 0.0, 0.4), std::make_shared<HeadingSector>(3, 2, 3.0, 0.3)});
  EXPECT_EQ(u.dim(), 3);
  EXPECT_DOUBLE_EQ(u.Witness(MakeVec({5.0, -2.0, 0.1})), -0.3);  // inside the first: 0.1 − 0.4
  EXPECT_DOUBLE_EQ(u.Witness(MakeVec({0.0, 0.0, 2.9})), -0.2);   // inside the second
  EXPECT_EQ(u.DeepestMember(MakeVec({0.0, 0.0, 2.9})), 1);
  EXPECT_NEAR(u.Witness(MakeVec({0.0, 0.0, 1.5})), 1.1, 1e-15);  // nearer the first: 1.5 − 0.4
  EXPECT_TRUE(u.Contains(MakeVec({0.0, 0.0, 3.0 - 2.0 * std::numbers::pi})));  // on the circle
  EXPECT_EQ(u.WitnessLipschitz(), 1.0);
  EXPECT_EQ(u.Describe(),
            "union of {heading sector |theta - 0| <= 0.4 rad on component 2; heading sector |theta - 3| <= 0.3 rad on "
            "component 2}");
}

TEST(MembershipUnion, RejectsBadParameters) {
  EXPECT_EQ(InvalidParameterMessage([] { MembershipUnion u({}); }, "members"),
            "MembershipUnion: members = [] is invalid; expected at least one region");
  const RegionPtr sector = std::make_shared<HeadingSector>(3, 2, 0.0, 0.4);
  EXPECT_EQ(InvalidParameterMessage([&] { MembershipUnion u({sector, nullptr}); }, "members[1]"),
            "MembershipUnion: members[1] = null is invalid; expected a region");
  const RegionPtr flat = std::make_shared<HeadingSector>(2, 1, 0.0, 0.4);
  EXPECT_EQ(InvalidParameterMessage([&] { MembershipUnion u({sector, flat}); }, "members[1].dim"),
            "MembershipUnion: members[1].dim = 2 is invalid; expected 3 (the dim of members[0])");
}

TEST(MakeUnion, IsShapedExactlyWhenEveryMemberIs) {
  const RegionPtr disc = std::make_shared<BallRegion>(3, std::vector<int>{0, 1}, MakeVec({0.0, 0.0}), 1.0);
  const RegionPtr square = std::make_shared<PolygonRegion>(3, std::array<int, 2>{0, 1},
                                                           std::vector<Eigen::Vector2d>{P2(2, -0.5), P2(3, -0.5), P2(3, 0.5), P2(2, 0.5)});
  const RegionPtr sector = std::make_shared<HeadingSector>(3, 2, 0.0, 0.4);

  const RegionPtr shaped = MakeUnion({disc, square});
  ASSERT_NE(std::dynamic_pointer_cast<const UnionRegion>(shaped), nullptr);
  EXPECT_EQ(std::dynamic_pointer_cast<const ShapedRegion>(shaped)->MaxCushionDepth(), 0.5);
  // The same maps as a UnionRegion built directly.
  const UnionRegion direct({std::dynamic_pointer_cast<const ShapedRegion>(disc), std::dynamic_pointer_cast<const ShapedRegion>(square)});
  const Vec x = MakeVec({1.6, 0.2, 0.3});
  EXPECT_EQ(shaped->Witness(x), direct.Witness(x));

  const RegionPtr mixed = MakeUnion({disc, sector});
  EXPECT_EQ(std::dynamic_pointer_cast<const ShapedRegion>(mixed), nullptr);
  ASSERT_NE(std::dynamic_pointer_cast<const MembershipUnion>(mixed), nullptr);
  EXPECT_TRUE(mixed->Contains(MakeVec({5.0, 5.0, 0.2})));   // outside the disc, inside the sector
  EXPECT_TRUE(mixed->Contains(MakeVec({0.5, 0.0, 2.0})));   // inside the disc only
  EXPECT_FALSE(mixed->Contains(MakeVec({5.0, 5.0, 2.0})));  // neither
  EXPECT_DOUBLE_EQ(mixed->Witness(MakeVec({0.5, 0.0, 0.1})), -0.5);  // min(−0.5, −0.3)

  // A union of unions keeps the shape only if it is there all the way down.
  EXPECT_NE(std::dynamic_pointer_cast<const ShapedRegion>(MakeUnion({shaped, disc})), nullptr);
  EXPECT_EQ(std::dynamic_pointer_cast<const ShapedRegion>(MakeUnion({shaped, mixed})), nullptr);
  EXPECT_EQ(InvalidParameterMessage([] { MakeUnion({}); }, "members"),
            "UnionRegion: members = [] is invalid; expected at least one region");
}

}  // namespace
}  // namespace dwell::regions
