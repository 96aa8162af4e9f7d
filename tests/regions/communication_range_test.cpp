// The communication range of chapter 5 (Assumption 5.4) over the joint state
// [x_r; x_e]: values against hand computations, the joint-state layout, the
// √2 Lipschitz constant attained, one-line validation messages (R_com <= 0
// among them), and the allocation-free per-tick calls. The membership laws run
// on it in region_laws_test.cpp (RangeCases in region_cases.hpp).

#include "dwell/regions/communication_range.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "../support/allocation_counter.hpp"
#include "../support/test_helpers.hpp"
#include "dwell/error.hpp"

namespace dwell::regions {
namespace {

using dwell::testing::MakeVec;

CommunicationRangeConfig Section55() {
  CommunicationRangeConfig c;  // relay (x, y, yaw), explorer (x, y, θ), R_com = 0.6 m (§5.5)
  return c;
}

TEST(CommunicationRange, WitnessIsThePlanarSeparationMinusTheRange) {
  const CommunicationRangeRegion range(Section55());
  ASSERT_EQ(range.dim(), 6);
  // Relay at (0.3, 0.4) with yaw 2; explorer at (0.6, 0.8) heading −1: 0.5 m apart, yaw and θ
  // ignored (the text's norm over (x, y, yaw) would add |−1 − 2| = 3 rad to metres).
  const Vec joint = MakeVec({0.3, 0.4, 2.0, 0.6, 0.8, -1.0});
  EXPECT_NEAR(range.Witness(joint), 0.5 - 0.6, 1e-15);
  EXPECT_TRUE(range.Contains(joint));
  Vec turned = joint;
  turned(2) = -40.0;
  turned(5) = 17.0;
  EXPECT_EQ(range.Witness(turned), range.Witness(joint));
  // 0.6 m exactly: on the boundary, and F is closed.
  EXPECT_TRUE(range.Contains(MakeVec({0.0, 0.0, 0.0, 0.36, 0.48, 0.0})));
  EXPECT_FALSE(range.Contains(MakeVec({0.0, 0.0, 0.0, 0.36, 0.4801, 0.0})));
}

TEST(CommunicationRange, StacksTheRelayBlockFirst) {
  CommunicationRangeConfig c = Section55();
  c.relay_dim = 2;  // a planar relay beside a (θ, x, y) explorer
  c.explorer_x = 1;
  c.explorer_y = 2;
  const CommunicationRangeRegion range(c);
  ASSERT_EQ(range.dim(), 5);
  const Vec x_r = MakeVec({1.0, -1.0});
  const Vec x_e = MakeVec({0.7, 1.3, -0.6});  // θ = 0.7, (x, y) = (1.3, −0.6)
  Vec joint;
  range.StackJointState(x_r, x_e, joint);
  EXPECT_EQ(joint, MakeVec({1.0, -1.0, 0.7, 1.3, -0.6}));
  const double distance = std::hypot(0.3, 0.4);
  EXPECT_NEAR(range.PlanarDistance(x_r, x_e), distance, 1e-15);
  EXPECT_NEAR(range.Witness(joint), distance - 0.6, 1e-15);
}

TEST(CommunicationRange, LipschitzConstantIsSqrtTwoAndAttained) {
  const CommunicationRangeRegion range(Section55());
  EXPECT_DOUBLE_EQ(range.WitnessLipschitz(), std::numbers::sqrt2);
  // Both agents move apart along their separation by h: Δw = 2h, ‖Δx‖ = √2 h.
  const Vec a = MakeVec({0.0, 0.0, 0.0, 1.0, 0.0, 0.0});
  const double h = 0.1;
  const Vec b = MakeVec({-h, 0.0, 0.0, 1.0 + h, 0.0, 0.0});
  EXPECT_NEAR(std::abs(range.Witness(b) - range.Witness(a)) / (b - a).norm(), std::numbers::sqrt2, 1e-12);
}

TEST(CommunicationRange, DescribeNamesTheRangeAndTheJointComponents) {
  const CommunicationRangeRegion range(Section55());
  EXPECT_EQ(range.Describe(),
            "communication range R_com = 0.6 m between relay (x, y) = components [0, 1] and explorer (x, y) = "
            "components [3, 4] of the joint state [x_r (3); x_e (3)]");
}

void ExpectRejected(const CommunicationRangeConfig& c, const std::string& message) {
  try {
    const CommunicationRangeRegion range(c);
    ADD_FAILURE() << "accepted; expected: " << message;
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(std::string(e.what()), message);
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
  std::string error;
  EXPECT_FALSE(c.IsValid(&error));
  EXPECT_EQ(error, message);
}

TEST(CommunicationRange, RefusesBadConfigurationsOnOneLine) {
  CommunicationRangeConfig c = Section55();
  c.range_m = 0.0;
  ExpectRejected(c, "CommunicationRangeRegion: range_m = 0 is invalid; expected a finite number > 0 (R_com of "
                    "Assumption 5.4)");
  c.range_m = -0.6;
  ExpectRejected(c, "CommunicationRangeRegion: range_m = -0.6 is invalid; expected a finite number > 0 (R_com of "
                    "Assumption 5.4)");
  c.range_m = std::numeric_limits<double>::infinity();
  ExpectRejected(c, "CommunicationRangeRegion: range_m = inf is invalid; expected a finite number > 0 (R_com of "
                    "Assumption 5.4)");
  c = Section55();
  c.explorer_dim = 4;
  ExpectRejected(c, "CommunicationRangeRegion: explorer_dim = 4 is invalid; expected <= 6 − relay_dim = 3: the joint "
                    "state [x_r; x_e] holds at most 6 components");
  c = Section55();
  c.relay_dim = 1;
  ExpectRejected(c, "CommunicationRangeRegion: relay_dim = 1 is invalid; expected >= 2 (the relay's x and y)");
  c = Section55();
  c.explorer_y = 3;
  ExpectRejected(c, "CommunicationRangeRegion: explorer_y = 3 is invalid; expected a component of the explorer block, "
                    "in [0, 3) (explorer_dim)");
  c = Section55();
  c.relay_y = 0;
  ExpectRejected(c, "CommunicationRangeRegion: relay_y = 0 is invalid; expected != relay_x = 0");
  std::string error;
  EXPECT_TRUE(Section55().IsValid(&error));
  EXPECT_TRUE(error.empty());
}

TEST(CommunicationRange, PerTickCallsDoNotAllocate) {
  if (!kAllocationCountingAvailable) GTEST_SKIP() << "allocation counting needs glibc without ASan";
  const CommunicationRangeRegion range(Section55());
  const Vec x_r = MakeVec({0.1, 0.2, 0.3});
  const Vec x_e = MakeVec({0.4, -0.2, 1.0});
  Vec joint = Vec::Zero(6);
  double sink = 0.0;
  dwell::testing::StartCounting();
  for (int k = 0; k < 100; ++k) {
    range.StackJointState(x_r, x_e, joint);
    sink += range.Witness(joint) + range.PlanarDistance(x_r, x_e) + (range.Contains(joint) ? 1.0 : 0.0);
  }
  EXPECT_EQ(dwell::testing::StopCounting(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace dwell::regions
