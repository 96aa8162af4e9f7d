// The control-affine dynamics ẋ = f(x, t) + B(x)u + d (models/dynamics.hpp):
//  - a Drift alone is holonomic, and its Evaluate gives f + u and f + (u + d),
//    the holonomic code's values bit for bit;
//  - the unicycle (2-1): f = 0, B = S(q), with and without d;
//  - LipschitzConstant(u) = c + L_B ‖u‖ (c alone for a state-independent B);
//  - dimension mismatches and null parts throw one line.

#include "dwell/models/dynamics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <numbers>

#include "../support/test_helpers.hpp"

namespace dwell::models {
namespace {

using dwell::testing::MakeVec;
using dwell::testing::MessageOf;

bool SameBits(const Vec& a, const Vec& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), static_cast<std::size_t>(a.size()) * sizeof(double)) == 0;
}

TEST(Dynamics, ADriftAloneIsHolonomicWithTheSameArithmetic) {
  Mat A(3, 3);
  A << 0.5, 0.1, 0.0, -0.2, 0.3, 0.7, 0.0, 0.0, -1.1;
  const auto drift = std::make_shared<const LinearDrift>(A);
  const Dynamics dynamics(drift);
  EXPECT_TRUE(dynamics.holonomic());
  EXPECT_TRUE(dynamics.input_state_independent());
  EXPECT_EQ(dynamics.dim(), 3);
  EXPECT_EQ(dynamics.input_dim(), 3);
  const Vec x = MakeVec({0.3, -1.7, 2.9}), v = MakeVec({0.1, 0.2 / 3.0, -0.7}), d = MakeVec({1e-3, -2e-3, 0.3});
  Vec f, expected, got;
  drift->Evaluate(x, 0.0, f);
  expected = f;
  for (int i = 0; i < 3; ++i) expected[i] += v[i];  // f + v, as the estimator's (3-7)
  dynamics.Evaluate(x, 0.0, v, got);
  EXPECT_TRUE(SameBits(got, expected));
  expected = f;
  for (int i = 0; i < 3; ++i) expected[i] += v[i] + d[i];  // f + (v + d), as the plant's (3-1)
  dynamics.Evaluate(x, 0.0, v, d, got);
  EXPECT_TRUE(SameBits(got, expected));
  EXPECT_EQ(dynamics.LipschitzConstant(v), drift->LipschitzConstant());
}

TEST(Dynamics, UnicycleIsTheKinematicsOf2_1) {
  const Dynamics unicycle(std::make_shared<const ZeroDrift>(3), std::make_shared<const UnicycleInput>());
  EXPECT_FALSE(unicycle.holonomic());
  EXPECT_FALSE(unicycle.input_state_independent());
  EXPECT_TRUE(unicycle.TimeInvariant());
  EXPECT_EQ(unicycle.input_dim(), 2);
  const double theta = 3.0 * std::numbers::pi / 4.0 + 2.0 * std::numbers::pi;  // unwrapped
  Vec qdot;
  unicycle.Evaluate(MakeVec({1.0, 1.0, theta}), 0.0, MakeVec({std::sqrt(2.0), 0.4}), qdot);
  EXPECT_NEAR(qdot[0], -1.0, 1e-14);
  EXPECT_NEAR(qdot[1], 1.0, 1e-14);
  EXPECT_EQ(qdot[2], 0.4);
  unicycle.Evaluate(MakeVec({1.0, 1.0, theta}), 0.0, MakeVec({std::sqrt(2.0), 0.4}), MakeVec({0.5, 0.25, -0.4}), qdot);
  EXPECT_NEAR(qdot[0], -0.5, 1e-14);
  EXPECT_NEAR(qdot[1], 1.25, 1e-14);
  EXPECT_EQ(qdot[2], 0.0);
  // c_f + L_B ‖u‖ = 0 + 1 · 5.
  EXPECT_EQ(unicycle.LipschitzConstant(MakeVec({3.0, 4.0})), 5.0);
  EXPECT_NE(unicycle.Describe().find("unicycle"), std::string::npos);
}

TEST(Dynamics, StateIndependentInputAddsNothingToTheLipschitzConstant) {
  Mat B(2, 1);
  B << 1.0, 2.0;
  const Dynamics dynamics(std::make_shared<const LinearDrift>(Mat::Identity(2, 2) * 0.5),
                          std::make_shared<const ConstantInput>(B));
  EXPECT_FALSE(dynamics.holonomic());
  EXPECT_EQ(dynamics.LipschitzConstant(MakeVec({100.0})), 0.5);
}

TEST(Dynamics, MismatchesThrowOneLine) {
  EXPECT_EQ(MessageOf([] { Dynamics(std::make_shared<const ZeroDrift>(2), std::make_shared<const UnicycleInput>()); })
                .second,
            "Dynamics: input_map.dim = 3 is invalid; expected 2 (the drift's state dimension n)");
  EXPECT_EQ(MessageOf([] { Dynamics(nullptr); }).second, "Dynamics: drift = null is invalid; expected a drift f(x, t)");
  EXPECT_EQ(MessageOf([] { Dynamics(std::make_shared<const ZeroDrift>(3), nullptr); }).second,
            "Dynamics: input_map = null is invalid; expected an input map B(x)");
  const auto [key, message] =
      MessageOf([] { Dynamics(std::make_shared<const ZeroDrift>(4), std::make_shared<const IdentityInput>(3)); });
  EXPECT_EQ(key, "input_map.dim");
}

}  // namespace
}  // namespace dwell::models
