// Bracketed root finding (TOMS 748 through Boost.Math): known roots to a few
// ulp, decreasing and increasing functions, roots at an end of the bracket,
// the evaluation budget, and the errors for a bracket without a sign change.

#include "dwell/math/roots.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

namespace dwell::math {
namespace {

/// |a − b| within `ulps` units in the last place of b.
void ExpectWithinUlps(double a, double b, double ulps) {
  EXPECT_LE(std::abs(a - b), ulps * std::numeric_limits<double>::epsilon() * std::max(std::abs(b), 1e-300))
      << a << " vs " << b;
}

TEST(FindRootBracketed, SquareRootOfTwo) {
  const RootResult r = FindRootBracketed([](double x) { return x * x - 2.0; }, 0.0, 2.0);
  ExpectWithinUlps(r.root, std::numbers::sqrt2, 16.0);
  EXPECT_LE(r.lower, std::numbers::sqrt2);
  EXPECT_GE(r.upper, std::numbers::sqrt2);
  EXPECT_LE(r.lower, r.root);
  EXPECT_LE(r.root, r.upper);
  EXPECT_LE(r.evaluations, 102u);
  EXPECT_GT(r.evaluations, 2u);
}

TEST(FindRootBracketed, DecreasingFunction) {
  const RootResult r = FindRootBracketed([](double x) { return std::cos(x); }, 0.0, 3.0);
  ExpectWithinUlps(r.root, std::numbers::pi / 2.0, 16.0);
}

TEST(FindRootBracketed, BracketBracketsTheRoot) {
  // f changes sign on the final bracket.
  const auto f = [](double x) { return std::exp(x) - 3.0; };
  const RootResult r = FindRootBracketed(f, -5.0, 5.0);
  EXPECT_LE(f(r.lower) * f(r.upper), 0.0);
  ExpectWithinUlps(r.root, std::log(3.0), 16.0);
}

TEST(FindRootBracketed, RandomCubicsWithOneRealRoot) {
  std::mt19937_64 rng(20180101);
  std::uniform_real_distribution<double> root(-10.0, 10.0);
  std::uniform_real_distribution<double> width(0.01, 20.0);
  for (int i = 0; i < 500; ++i) {
    const double x0 = root(rng);
    // (x − x0)(x² + 1): one real root at x0.
    const auto f = [x0](double x) { return (x - x0) * (x * x + 1.0); };
    const double lo = x0 - width(rng), hi = x0 + width(rng);
    const RootResult r = FindRootBracketed(f, lo, hi);
    EXPECT_NEAR(r.root, x0, 1e-12 * std::max(1.0, std::abs(x0))) << "seeded case " << i;
    EXPECT_LE(r.evaluations, 102u);
  }
}

TEST(FindRootBracketed, RootAtAnEndOfTheBracket) {
  const RootResult at_lo = FindRootBracketed([](double x) { return x - 1.0; }, 1.0, 3.0);
  EXPECT_EQ(at_lo.root, 1.0);
  EXPECT_EQ(at_lo.lower, 1.0);
  EXPECT_EQ(at_lo.upper, 1.0);
  const RootResult at_hi = FindRootBracketed([](double x) { return x - 3.0; }, 1.0, 3.0);
  EXPECT_EQ(at_hi.root, 3.0);
  EXPECT_EQ(at_hi.evaluations, 2u);
}

TEST(FindRootBracketed, RespectsTheEvaluationBudget) {
  std::uintmax_t calls = 0;
  const RootResult r = FindRootBracketed(
      [&calls](double x) {
        ++calls;
        return std::tanh(50.0 * (x - 0.3)) + 1e-3;
      },
      -1.0, 1.0, 5);
  EXPECT_EQ(r.evaluations, calls);
  EXPECT_LE(r.evaluations, 5u + 2u);
  EXPECT_LE(r.lower, r.upper);
}

TEST(FindRootBracketed, RejectsABracketWithoutSignChange) {
  const auto f = [](double x) { return x * x + 1.0; };
  EXPECT_THROW(FindRootBracketed(f, -1.0, 1.0), std::invalid_argument);
  try {
    FindRootBracketed(f, -1.0, 1.0);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("does not bracket a sign change"), std::string::npos) << e.what();
  }
}

TEST(FindRootBracketed, RejectsAnInvertedBracket) {
  EXPECT_THROW(FindRootBracketed([](double x) { return x; }, 1.0, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace dwell::math
