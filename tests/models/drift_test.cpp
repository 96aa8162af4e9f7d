// Drifts f(x, t) of (3-1): values, the Lipschitz constant c of (3-19)/(4-9)
// bounds ‖f(x) − f(y)‖ <= c ‖x − y‖ on seeded random pairs and is tight,
// Evaluate never allocates, and bad parameters give one-line errors that name
// the parameter, its value and the rule.

#include "dwell/models/drift.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "../support/allocation_counter.hpp"
#include "dwell/error.hpp"
#include "../support/test_helpers.hpp"

namespace dwell::models {
namespace {

using dwell::testing::StartCounting;
using dwell::testing::StopCounting;

Vec RandomVec(std::mt19937_64& rng, int n, double scale = 10.0) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Vec v(n);
  for (int i = 0; i < n; ++i) v(i) = u(rng);
  return v;
}

Mat RandomMat(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  Mat A(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) A(i, j) = u(rng);
  return A;
}

using dwell::testing::InvalidParameterMessage;

void ExpectLipschitz(const Drift& drift, std::mt19937_64& rng, int pairs) {
  const int n = drift.dim();
  const double c = drift.LipschitzConstant();
  Vec fx, fy;
  for (int k = 0; k < pairs; ++k) {
    const Vec x = RandomVec(rng, n), y = RandomVec(rng, n);
    drift.Evaluate(x, 0.0, fx);
    drift.Evaluate(y, 0.0, fy);
    EXPECT_LE((fx - fy).norm(), c * (x - y).norm() * (1.0 + 1e-12) + 1e-12) << drift.Describe();
  }
}

// --- ZeroDrift ---------------------------------------------------------------

TEST(ZeroDrift, EvaluatesToZeroOfTheStateDimension) {
  for (int n = 1; n <= kMaxStateDim; ++n) {
    const ZeroDrift drift(n);
    Vec f;
    drift.Evaluate(Vec::Constant(n, 3.0), 1.5, f);
    ASSERT_EQ(f.size(), n);
    EXPECT_TRUE(f.isZero(0.0));
    EXPECT_EQ(drift.dim(), n);
    EXPECT_EQ(drift.LipschitzConstant(), 0.0);
  }
  EXPECT_EQ(ZeroDrift(3).Describe(), "zero drift (single integrator), n = 3");
}

TEST(ZeroDrift, RejectsBadDimension) {
  for (int n : {0, -1, kMaxStateDim + 1}) {
    const std::string message = InvalidParameterMessage([n] { ZeroDrift drift(n); }, "dim");
    EXPECT_EQ(message, "ZeroDrift: dim = " + std::to_string(n) +
                           " is invalid; expected an integer in 1..6 (kMaxStateDim)");
  }
}

// --- LinearDrift -------------------------------------------------------------

TEST(LinearDrift, EvaluatesAx) {
  Mat A(2, 2);
  A << 1.0, 2.0, -3.0, 0.5;
  const LinearDrift drift(A);
  Vec x(2);
  x << 2.0, -1.0;
  Vec f;
  drift.Evaluate(x, 7.0, f);
  ASSERT_EQ(f.size(), 2);
  EXPECT_DOUBLE_EQ(f(0), 0.0);
  EXPECT_DOUBLE_EQ(f(1), -6.5);
  EXPECT_EQ(drift.dim(), 2);
  EXPECT_EQ(drift.A(), A);
}

TEST(LinearDrift, DiagonalAndFullMatricesBothEvaluateAxIncludingInPlace) {
  // Evaluate has a diagonal fast path; both paths must equal Eigen's product,
  // also when f aliases x (the estimator evaluates in place).
  std::mt19937_64 rng(0x5eed);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 1 + trial % kMaxStateDim;
    const Mat full = RandomMat(rng, n);
    const Mat diagonal = full.diagonal().asDiagonal();
    for (const Mat& A : {full, diagonal}) {
      const LinearDrift drift(A);
      const Vec x = RandomVec(rng, n);
      const Vec expected = A * x;
      Vec f;
      drift.Evaluate(x, 0.0, f);
      ASSERT_EQ(f.size(), n);
      EXPECT_LE((f - expected).norm(), 1e-14 * (1.0 + expected.norm()));
      Vec in_place = x;
      drift.Evaluate(in_place, 0.0, in_place);
      EXPECT_LE((in_place - expected).norm(), 1e-14 * (1.0 + expected.norm()));
    }
  }
}

TEST(Drift, LinearAndZeroDriftsAreTimeInvariantAndUserDriftsAreNotAssumedSo) {
  EXPECT_TRUE(LinearDrift(Mat::Identity(2, 2)).TimeInvariant());
  EXPECT_TRUE(ZeroDrift(3).TimeInvariant());
  const FunctionDrift user(1, [](const Vec& x, double t, Vec& f) { f = x * t; }, 1.0, "");
  EXPECT_FALSE(user.TimeInvariant());
}

TEST(LinearDrift, SectionThreeSixDriftHasLipschitzConstantOneHalf) {
  // §3.6: f(x) = A x, A = 0.5 I₃. ‖A‖₂ = 0.5, and the bound is attained for every pair.
  const LinearDrift drift(0.5 * Mat::Identity(3, 3));
  EXPECT_DOUBLE_EQ(drift.LipschitzConstant(), 0.5);
  EXPECT_EQ(drift.Describe(), "linear A = 0.5 I3");
  std::mt19937_64 rng(36);
  Vec fx, fy;
  for (int k = 0; k < 100; ++k) {
    const Vec x = RandomVec(rng, 3), y = RandomVec(rng, 3);
    drift.Evaluate(x, 0.0, fx);
    drift.Evaluate(y, 0.0, fy);
    EXPECT_NEAR((fx - fy).norm(), 0.5 * (x - y).norm(), 1e-12 * (x - y).norm());
  }
}

TEST(LinearDrift, LipschitzConstantIsTheSpectralNorm) {
  Mat A(2, 2);
  A << 3.0, 0.0, 4.0, 5.0;  // AᵀA = [[25, 20], [20, 25]]: eigenvalues 45, 5 -> ‖A‖₂ = √45
  EXPECT_NEAR(LinearDrift(A).LipschitzConstant(), std::sqrt(45.0), 1e-13);
  Mat rotation(2, 2);
  rotation << 0.0, -2.0, 2.0, 0.0;  // 2 × a rotation: ‖·‖₂ = 2 (the max row sum would also say 2)
  EXPECT_NEAR(LinearDrift(rotation).LipschitzConstant(), 2.0, 1e-14);
  EXPECT_EQ(LinearDrift(Mat::Zero(4, 4)).LipschitzConstant(), 0.0);
  EXPECT_EQ(LinearDrift(rotation).Describe(), "linear A = [[0, -2], [2, 0]]");
}

TEST(LinearDrift, LipschitzConstantBoundsRandomPairsAndIsTight) {
  std::mt19937_64 rng(0xd21f7);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 1 + trial % kMaxStateDim;
    const Mat A = RandomMat(rng, n);
    const LinearDrift drift(A);
    ExpectLipschitz(drift, rng, 200);
    // Tight: along the top right singular vector ‖A v‖ = ‖A‖₂ ‖v‖.
    const Eigen::JacobiSVD<Mat> svd(A, Eigen::ComputeFullV);
    const Vec v = svd.matrixV().col(0);
    Vec f;
    drift.Evaluate(v, 0.0, f);
    EXPECT_NEAR(f.norm(), drift.LipschitzConstant(), 1e-12 * std::max(1.0, drift.LipschitzConstant()));
  }
}

TEST(LinearDrift, RejectsNonSquareEmptyOrNonFiniteMatrices) {
  EXPECT_EQ(InvalidParameterMessage([] { LinearDrift drift(Mat::Zero(2, 3)); }, "A"),
            "LinearDrift: A = 2x3 is invalid; expected a square matrix with 1 to 6 (kMaxStateDim) rows");
  EXPECT_EQ(InvalidParameterMessage([] { LinearDrift drift(Mat(0, 0)); }, "A"),
            "LinearDrift: A = 0x0 is invalid; expected a square matrix with 1 to 6 (kMaxStateDim) rows");
  Mat bad = Mat::Identity(2, 2);
  bad(1, 0) = std::numeric_limits<double>::quiet_NaN();
  const std::string message = InvalidParameterMessage([&bad] { LinearDrift drift(bad); }, "A");
  EXPECT_NE(message.find("expected finite entries"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos);
}

// --- FunctionDrift -----------------------------------------------------------

TEST(FunctionDrift, EvaluatesTheSuppliedFunction) {
  // f(x, t) = (sin x₁, t cos x₀): Lipschitz with c = max(1, |t|) for |t| <= 1.
  const FunctionDrift drift(
      2,
      [](const Vec& x, double t, Vec& f) {
        f(0) = std::sin(x(1));
        f(1) = t * std::cos(x(0));
      },
      1.0, "pendulum-like");
  Vec x(2);
  x << 0.0, std::acos(-1.0) / 2.0;
  Vec f;
  drift.Evaluate(x, 0.25, f);
  ASSERT_EQ(f.size(), 2);
  EXPECT_DOUBLE_EQ(f(0), 1.0);
  EXPECT_DOUBLE_EQ(f(1), 0.25);
  EXPECT_EQ(drift.Describe(), "pendulum-like");
  EXPECT_EQ(drift.LipschitzConstant(), 1.0);
  std::mt19937_64 rng(99);
  ExpectLipschitz(drift, rng, 500);
}

TEST(FunctionDrift, DefaultDescription) {
  const FunctionDrift drift(1, [](const Vec& x, double, Vec& f) { f(0) = -x(0); }, 1.0, "");
  EXPECT_EQ(drift.Describe(), "user drift, n = 1, c = 1");
}

TEST(FunctionDrift, RejectsBadParameters) {
  const auto f = [](const Vec&, double, Vec& out) { out.setZero(); };
  EXPECT_EQ(InvalidParameterMessage([&] { FunctionDrift d(7, f, 1.0, "x"); }, "dim"),
            "FunctionDrift: dim = 7 is invalid; expected an integer in 1..6 (kMaxStateDim)");
  EXPECT_EQ(InvalidParameterMessage([] { FunctionDrift d(2, nullptr, 1.0, "x"); }, "f"),
            "FunctionDrift: f = empty is invalid; expected a callable");
  EXPECT_EQ(InvalidParameterMessage([&] { FunctionDrift d(2, f, -0.5, "x"); }, "lipschitz_constant"),
            "FunctionDrift: lipschitz_constant = -0.5 is invalid; expected a finite number >= 0");
  EXPECT_EQ(InvalidParameterMessage(
                [&] { FunctionDrift d(2, f, std::numeric_limits<double>::infinity(), "x"); }, "lipschitz_constant"),
            "FunctionDrift: lipschitz_constant = inf is invalid; expected a finite number >= 0");
  // InvalidParameter is a std::invalid_argument.
  EXPECT_THROW(FunctionDrift(2, f, std::numeric_limits<double>::quiet_NaN(), "x"), std::invalid_argument);
}

// --- Real-time contract --------------------------------------------------------

TEST(Drift, EvaluateDoesNotAllocate) {
  if (!kAllocationCountingAvailable) GTEST_SKIP() << "allocation counting needs glibc without ASan";
  const ZeroDrift zero(6);
  const LinearDrift linear(0.5 * Mat::Identity(6, 6));
  const FunctionDrift function(6, [](const Vec& x, double t, Vec& f) { f = -t * x; }, 1.0, "decay");
  const Drift* drifts[] = {&zero, &linear, &function};
  const Vec x = Vec::Constant(6, 1.5);
  Vec f;
  for (const Drift* drift : drifts) {
    StartCounting();
    for (int k = 0; k < 100; ++k) drift->Evaluate(x, 0.1 * k, f);
    EXPECT_EQ(StopCounting(), 0) << drift->Describe();
    EXPECT_EQ(f.size(), 6);
  }
  // In place (f aliases x) is allowed and still allocation-free.
  Vec y = x;
  StartCounting();
  linear.Evaluate(y, 0.0, y);
  EXPECT_EQ(StopCounting(), 0);
  EXPECT_EQ(y, 0.5 * x);
  // The counter itself works: a std::string of 100 characters allocates.
  StartCounting();
  const std::string long_string(100, 'x');
  EXPECT_GT(StopCounting(), 0);
  EXPECT_EQ(long_string.size(), 100u);
}

}  // namespace
}  // namespace dwell::models
