// Input maps B(x) of ẋ = f(x, t) + B(x)u + d (models/input_map.hpp):
//  - the unicycle S(q) of (2-3) against hand values, on the default and on
//    permuted components of a larger state, with an unwrapped heading;
//  - ∂(B(x)u)/∂x against central finite differences (every map);
//  - Apply = Evaluate(x) · u (every map);
//  - the Lipschitz bound L_B of each map holds on random pairs (seeded);
//  - IdentityInput returns u bit for bit; bad parameters throw one line.

#include "dwell/models/input_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include "../support/test_helpers.hpp"

namespace dwell::models {
namespace {

using dwell::testing::MakeVec;
using dwell::testing::MessageOf;

std::vector<std::shared_ptr<const InputMap>> Maps() {
  Mat B(4, 2);
  B << 1.0, 0.0, 0.5, -1.0, 0.0, 2.0, 0.25, 0.0;
  return {std::make_shared<const IdentityInput>(3), std::make_shared<const ConstantInput>(B),
          std::make_shared<const UnicycleInput>(), std::make_shared<const UnicycleInput>(5, UnicycleComponents{3, 0, 4})};
}

Vec RandomVec(std::mt19937& rng, int n, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Vec v(n);
  for (int i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

TEST(UnicycleInput, MatchesHandValues) {
  const UnicycleInput S;
  EXPECT_EQ(S.dim(), 3);
  EXPECT_EQ(S.input_dim(), 2);
  Vec out;
  // θ = π/3: cos = 1/2, sin = √3/2; v = (2, −0.7).
  S.Apply(MakeVec({1.0, -2.0, std::numbers::pi / 3.0}), MakeVec({2.0, -0.7}), out);
  ASSERT_EQ(out.size(), 3);
  EXPECT_NEAR(out[0], 1.0, 1e-15);
  EXPECT_NEAR(out[1], std::sqrt(3.0), 1e-15);
  EXPECT_EQ(out[2], -0.7);
  // θ = 0: straight along x; θ = −π/2: along −y.
  S.Apply(MakeVec({0.0, 0.0, 0.0}), MakeVec({1.5, 0.2}), out);
  EXPECT_EQ(out, MakeVec({1.5, 0.0, 0.2}));
  S.Apply(MakeVec({0.0, 0.0, -std::numbers::pi / 2.0}), MakeVec({1.0, 0.0}), out);
  EXPECT_NEAR(out[0], 0.0, 1e-16);
  EXPECT_EQ(out[1], -1.0);
  // An unwrapped heading θ + 2πk moves the pose the same way (only cos/sin are read).
  Vec wrapped;
  S.Apply(MakeVec({0.0, 0.0, 0.4}), MakeVec({1.0, 0.3}), wrapped);
  S.Apply(MakeVec({0.0, 0.0, 0.4 + 6.0 * std::numbers::pi}), MakeVec({1.0, 0.3}), out);
  EXPECT_NEAR((out - wrapped).norm(), 0.0, 1e-14);
  // B(x) itself: the matrix of (2-3).
  Mat B;
  S.Evaluate(MakeVec({5.0, 5.0, std::numbers::pi}), B);
  ASSERT_EQ(B.rows(), 3);
  ASSERT_EQ(B.cols(), 2);
  EXPECT_EQ(B(0, 0), -1.0);
  EXPECT_NEAR(B(1, 0), 0.0, 1e-15);
  EXPECT_EQ(B(2, 0), 0.0);
  EXPECT_EQ(B(0, 1), 0.0);
  EXPECT_EQ(B(1, 1), 0.0);
  EXPECT_EQ(B(2, 1), 1.0);
}

TEST(UnicycleInput, ActsOnTheChosenComponentsOnly) {
  // State (y, spare, spare, x, θ) ordering: components x = 3, y = 0, θ = 4.
  const UnicycleInput S(5, {3, 0, 4});
  Vec out;
  S.Apply(MakeVec({7.0, 8.0, 9.0, 10.0, 0.0}), MakeVec({2.0, 0.5}), out);
  EXPECT_EQ(out, MakeVec({0.0, 0.0, 0.0, 2.0, 0.5}));
}

TEST(InputMap, ApplyIsTheMatrixTimesTheInput) {
  std::mt19937 rng(3);
  for (const auto& map : Maps()) {
    SCOPED_TRACE(map->Describe());
    for (int trial = 0; trial < 50; ++trial) {
      const Vec x = RandomVec(rng, map->dim(), 4.0), u = RandomVec(rng, map->input_dim(), 2.0);
      Vec out;
      Mat B;
      map->Apply(x, u, out);
      map->Evaluate(x, B);
      ASSERT_EQ(B.rows(), map->dim());
      ASSERT_EQ(B.cols(), map->input_dim());
      EXPECT_NEAR((out - B * u).norm(), 0.0, 1e-14 * (1.0 + u.norm()));
    }
  }
}

TEST(InputMap, JacobianMatchesFiniteDifferences) {
  std::mt19937 rng(4);
  constexpr double h = 1e-6;
  for (const auto& map : Maps()) {
    SCOPED_TRACE(map->Describe());
    for (int trial = 0; trial < 50; ++trial) {
      const Vec x = RandomVec(rng, map->dim(), 4.0), u = RandomVec(rng, map->input_dim(), 2.0);
      Mat J;
      map->ApplyJacobian(x, u, J);
      ASSERT_EQ(J.rows(), map->dim());
      ASSERT_EQ(J.cols(), map->dim());
      for (int j = 0; j < map->dim(); ++j) {
        Vec plus = x, minus = x, f_plus, f_minus;
        plus[j] += h;
        minus[j] -= h;
        map->Apply(plus, u, f_plus);
        map->Apply(minus, u, f_minus);
        const Vec column = (f_plus - f_minus) / (2.0 * h);
        EXPECT_NEAR((J.col(j) - column).norm(), 0.0, 1e-8) << "column " << j;
      }
    }
  }
}

TEST(InputMap, LipschitzBoundHolds) {
  std::mt19937 rng(5);
  for (const auto& map : Maps()) {
    SCOPED_TRACE(map->Describe());
    const double l_b = map->LipschitzConstant();
    ASSERT_TRUE(std::isfinite(l_b));
    if (map->StateIndependent()) {
      EXPECT_EQ(l_b, 0.0);
    }
    for (int trial = 0; trial < 500; ++trial) {
      const Vec x = RandomVec(rng, map->dim(), 4.0), y = RandomVec(rng, map->dim(), 4.0);
      const Vec u = RandomVec(rng, map->input_dim(), 3.0);
      Vec bx, by;
      map->Apply(x, u, bx);
      map->Apply(y, u, by);
      EXPECT_LE((bx - by).norm(), l_b * u.norm() * (x - y).norm() + 1e-14);
    }
  }
}

TEST(IdentityInput, ReturnsTheInputBitForBit) {
  const IdentityInput I(3);
  EXPECT_TRUE(I.IsIdentity());
  EXPECT_TRUE(I.StateIndependent());
  const Vec u = MakeVec({0.1 + 0.2, -1e-300, 3.0 / 7.0});
  Vec out;
  I.Apply(MakeVec({1.0, 2.0, 3.0}), u, out);
  EXPECT_EQ(std::memcmp(out.data(), u.data(), 3 * sizeof(double)), 0);
  EXPECT_FALSE(ConstantInput(Mat::Identity(3, 3)).IsIdentity());  // applied as a product: not the holonomic path
  EXPECT_FALSE(UnicycleInput().IsIdentity());
  EXPECT_FALSE(UnicycleInput().StateIndependent());
}

TEST(InputMap, BadParametersThrowOneLine) {
  EXPECT_EQ(MessageOf([] { IdentityInput(0); }).second,
            "IdentityInput: dim = 0 is invalid; expected an integer in 1..6 (kMaxStateDim)");
  EXPECT_EQ(MessageOf([] { UnicycleInput(2); }).second,
            "UnicycleInput: dim = 2 is invalid; expected an integer in 3..6 (kMaxStateDim)");
  EXPECT_EQ(MessageOf([] { UnicycleInput(3, {0, 1, 1}); }).second,
            "UnicycleInput: components = (x 0, y 1, theta 1) is invalid; expected three distinct indices in [0, 3)");
  EXPECT_EQ(MessageOf([] { UnicycleInput(4, {0, 1, 4}); }).second,
            "UnicycleInput: components = (x 0, y 1, theta 4) is invalid; expected three distinct indices in [0, 4)");
  EXPECT_EQ(MessageOf([] { ConstantInput(Mat::Zero(2, 3)); }).second,
            "ConstantInput: B = a 2x3 matrix is invalid; expected n x m with 1 <= m <= n <= 6 (kMaxStateDim)");
  Mat bad = Mat::Identity(2, 2);
  bad(1, 0) = std::nan("");
  EXPECT_EQ(MessageOf([&] { ConstantInput{bad}; }).second,
            "ConstantInput: B = [[1, 0], [nan, 1]] is invalid; expected finite entries");
}

}  // namespace
}  // namespace dwell::models
