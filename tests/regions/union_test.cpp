// UnionRegion: min-witness membership, projection through the nearest member
// outside F, the documented limitation inside overlapping members, cushion
// delegation, inscribed ball and cushion depth, and validation messages.

#include "dwell/regions/union.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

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
  const RegionPtr disc = std::make_shared<BallRegion>(3, std::vector<int>{0, 1}, MakeVec({0.0, 0.0}), 1.0);
  EXPECT_EQ(InvalidParameterMessage([&] { UnionRegion u({disc, nullptr}); }, "members[1]"),
            "UnionRegion: members[1] = null is invalid; expected a region");
  const RegionPtr flat = std::make_shared<BallRegion>(2, std::vector<int>{0, 1}, MakeVec({0.0, 0.0}), 1.0);
  EXPECT_EQ(InvalidParameterMessage([&] { UnionRegion u({disc, flat}); }, "members[1].dim"),
            "UnionRegion: members[1].dim = 2 is invalid; expected 3 (the dim of members[0])");
}

}  // namespace
}  // namespace dwell::regions
