// Smoother-step S(ρ) = 6ρ⁵ − 15ρ⁴ + 10ρ³ (3-23): end values, flat ends (the
// reason (3-24) uses it: x̄_d and its derivative are continuous across the
// partitions), derivative against finite differences, monotonicity, symmetry
// and clamping. Random points come from a seeded std::mt19937_64.

#include "dwell/math/smoothstep.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace dwell::math {
namespace {

TEST(SmootherStep, EndValues) {
  EXPECT_EQ(SmootherStep(0.0), 0.0);
  EXPECT_EQ(SmootherStep(1.0), 1.0);
  EXPECT_DOUBLE_EQ(SmootherStep(0.5), 0.5);
  // 6/32 − 15/16 + 10/8 at ρ = 1/2 is 1/2; at ρ = 1/4: 6/1024 − 15/256 + 10/64 = 106/1024.
  EXPECT_DOUBLE_EQ(SmootherStep(0.25), 106.0 / 1024.0);
}

TEST(SmootherStep, IsUsableInConstantExpressions) {
  static_assert(SmootherStep(0.0) == 0.0);
  static_assert(SmootherStep(1.0) == 1.0);
  static_assert(SmootherStepDerivative(0.5) == 30.0 / 16.0);
  SUCCEED();
}

TEST(SmootherStep, FlatAtBothEnds) {
  EXPECT_EQ(SmootherStepDerivative(0.0), 0.0);
  EXPECT_EQ(SmootherStepDerivative(1.0), 0.0);
  // S'' = 60ρ(2ρ² − 3ρ + 1) also vanishes at the ends: S' = O(ρ²) near 0 and O((1 − ρ)²) near 1.
  for (double eps : {1e-2, 1e-3, 1e-4}) {
    EXPECT_NEAR(SmootherStepDerivative(eps) / (eps * eps), 30.0, 30.0 * 2.5 * eps);
    EXPECT_NEAR(SmootherStepDerivative(1.0 - eps) / (eps * eps), 30.0, 30.0 * 2.5 * eps);
  }
}

TEST(SmootherStep, DerivativeMatchesCentralDifferences) {
  std::mt19937_64 rng(0x5e3d1);
  std::uniform_real_distribution<double> rho(1e-3, 1.0 - 1e-3);
  constexpr double h = 1e-6;
  for (int i = 0; i < 1000; ++i) {
    const double r = rho(rng);
    const double fd = (SmootherStep(r + h) - SmootherStep(r - h)) / (2.0 * h);
    EXPECT_NEAR(SmootherStepDerivative(r), fd, 1e-8) << "rho = " << r;
  }
}

TEST(SmootherStep, MonotoneOnTheUnitInterval) {
  double previous = SmootherStep(0.0);
  for (int i = 1; i <= 10000; ++i) {
    const double value = SmootherStep(i / 10000.0);
    EXPECT_GE(value, previous) << "rho = " << i / 10000.0;
    previous = value;
  }
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> rho(0.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const double r = rho(rng);
    EXPECT_GE(SmootherStepDerivative(r), 0.0);
    EXPECT_GE(SmootherStep(r), 0.0);
    EXPECT_LE(SmootherStep(r), 1.0);
  }
}

TEST(SmootherStep, SymmetricAboutOneHalf) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> rho(0.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const double r = rho(rng);
    EXPECT_NEAR(SmootherStep(r) + SmootherStep(1.0 - r), 1.0, 1e-14);
    EXPECT_NEAR(SmootherStepDerivative(r), SmootherStepDerivative(1.0 - r), 1e-12);
  }
}

TEST(SmootherStep, ClampsOutsideTheUnitInterval) {
  for (double r : {-1e9, -1.0, -1e-12}) {
    EXPECT_EQ(SmootherStep(r), 0.0);
    EXPECT_EQ(SmootherStepDerivative(r), 0.0);
  }
  for (double r : {1.0 + 1e-12, 2.0, 1e9}) {
    EXPECT_EQ(SmootherStep(r), 1.0);
    EXPECT_EQ(SmootherStepDerivative(r), 0.0);
  }
}

}  // namespace
}  // namespace dwell::math
