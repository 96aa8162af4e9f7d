#include "dwell/estimation/robustifying_term.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "dwell/error.hpp"
#include "../support/test_helpers.hpp"

namespace dwell::estimation {
namespace {

using dwell::testing::MessageOf;
constexpr auto V = dwell::testing::MakeVec;

TEST(Sgn, IsComponentwiseWithZeroAtZero) {
  Vec out;
  Sgn(V({2.5, -0.1, 0.0, -0.0, 1e-300, -std::numeric_limits<double>::infinity()}), out);
  EXPECT_EQ(out, V({1.0, -1.0, 0.0, 0.0, 1.0, -1.0}));
}

TEST(Sgn, MayAliasItsInput) {
  Vec x = V({-3.0, 0.0, 4.0});
  Sgn(x, x);
  EXPECT_EQ(x, V({-1.0, 0.0, 1.0}));
}

TEST(RobustifyingTerm, SlidingModeIsGainTimesErrorPlusDBarSgn) {
  Mat K(2, 2);
  K << 3.0, 0.5, 0.5, 2.0;
  const auto term = RobustifyingTerm::SlidingMode(K, 0.05);
  Vec v_r;
  const Vec e = V({0.2, -0.4});
  term.Compute(e, v_r);
  // (3-6)/(4-19): K ẽ + d̄ sgn(ẽ)
  EXPECT_DOUBLE_EQ(v_r[0], 3.0 * 0.2 + 0.5 * -0.4 + 0.05);
  EXPECT_DOUBLE_EQ(v_r[1], 0.5 * 0.2 + 2.0 * -0.4 - 0.05);
  EXPECT_EQ(term.form(), RobustifyingForm::kSlidingMode);
  EXPECT_EQ(term.effective_gain(), K);
  EXPECT_DOUBLE_EQ(term.epsilon(), 0.0);
  EXPECT_NEAR(term.min_gain_eigenvalue(), 2.5 - std::sqrt(0.5), 1e-12);  // eigenvalues 2.5 ± √0.5
  EXPECT_NEAR(term.max_effective_gain_eigenvalue(), 2.5 + std::sqrt(0.5), 1e-12);
}

// A scalar gain K = k I takes a componentwise path: the same values as K ẽ.
TEST(RobustifyingTerm, ScalarGainGivesTheMatrixProductsValues) {
  const Vec e = V({0.2, -0.4, 0.0});
  Vec v_r;
  RobustifyingTerm::SlidingMode(3, 3.0, 0.05).Compute(e, v_r);
  EXPECT_EQ(v_r, V({3.0 * 0.2 + 0.05, 3.0 * -0.4 - 0.05, 0.0}));  // (3-6)/(4-19)
  RobustifyingTerm::HighGain(3, 3.0, 0.1, 0.5).Compute(e, v_r);
  const double k = 3.0 + 0.1 * 0.1 / 0.5;  // footnote 1, ch. 3: K + d̄²/ε I
  EXPECT_EQ(v_r, V({k * 0.2, k * -0.4, 0.0}));
  Vec aliased = e;
  RobustifyingTerm::SlidingMode(3, 3.0, 0.05).Compute(aliased, aliased);
  EXPECT_EQ(aliased, V({3.0 * 0.2 + 0.05, 3.0 * -0.4 - 0.05, 0.0}));
}

TEST(RobustifyingTerm, SlidingModeVanishesOnlyAtZeroError) {
  const auto term = RobustifyingTerm::SlidingMode(3, 2.0, 0.1);
  Vec v_r;
  term.Compute(Vec::Zero(3), v_r);
  EXPECT_EQ(v_r, Vec::Zero(3));
  // Any nonzero component gets at least d̄ in its own direction (the sgn term).
  term.Compute(V({1e-12, 0.0, -1e-12}), v_r);
  EXPECT_NEAR(v_r[0], 0.1, 1e-11);
  EXPECT_EQ(v_r[1], 0.0);
  EXPECT_NEAR(v_r[2], -0.1, 1e-11);
}

TEST(RobustifyingTerm, HighGainIsContinuousAndLinear) {
  const auto term = RobustifyingTerm::HighGain(3, 0.4, 0.05, 0.02);
  Vec v_r;
  const Vec e = V({0.1, -0.2, 0.0});
  term.Compute(e, v_r);
  const double gain = 0.4 + 0.05 * 0.05 / 0.02;  // footnote 1, ch. 3: k + d̄²/ε
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(v_r[i], gain * e[i], 1e-15);
  EXPECT_NEAR(term.effective_gain()(0, 0), gain, 1e-15);
  EXPECT_EQ(term.effective_gain()(0, 1), 0.0);
  EXPECT_DOUBLE_EQ(term.min_gain_eigenvalue(), 0.4);
  EXPECT_NEAR(term.max_effective_gain_eigenvalue(), gain, 1e-15);
  term.Compute(V({1e-12, 0.0, 0.0}), v_r);
  EXPECT_NEAR(v_r[0], gain * 1e-12, 1e-25);  // no jump at zero
}

TEST(RobustifyingTerm, ComputeMayAliasTheError) {
  Mat K(2, 2);
  K << 2.0, 1.0, 1.0, 2.0;
  const auto term = RobustifyingTerm::SlidingMode(K, 0.5);
  Vec e = V({1.0, -2.0});
  Vec expected;
  term.Compute(e, expected);
  term.Compute(e, e);
  EXPECT_EQ(e, expected);
}

TEST(RobustifyingTerm, RejectsNonSymmetricGain) {
  Mat K(2, 2);
  K << 1.0, 0.5, 0.0, 1.0;
  const auto [key, message] = MessageOf([&] { (void)RobustifyingTerm::SlidingMode(K, 0.1); });
  EXPECT_EQ(key, "gain");
  EXPECT_EQ(message,
            "observer robustifying term, sliding mode (3-6)/(4-19): gain = [[1, 0.5], [0, 1]] is invalid; expected a "
            "symmetric matrix");
}

TEST(RobustifyingTerm, RejectsIndefiniteGain) {
  Mat K(2, 2);
  K << 1.0, 0.0, 0.0, -2.0;
  const auto [key, message] = MessageOf([&] { (void)RobustifyingTerm::HighGain(K, 0.1, 0.02); });
  EXPECT_EQ(key, "gain");
  EXPECT_NE(message.find("high gain (footnote 1, ch. 3): gain = [[1, 0], [0, -2]] is invalid; expected symmetric "
                         "positive definite (min eigenvalue -2)"),
            std::string::npos)
      << message;
}

TEST(RobustifyingTerm, RejectsBadScalarsAndShapes) {
  EXPECT_EQ(MessageOf([] { (void)RobustifyingTerm::SlidingMode(3, -1.0, 0.1); }).second,
            "observer robustifying term, sliding mode (3-6)/(4-19): gain = -1 is invalid; expected > 0");
  EXPECT_EQ(MessageOf([] { (void)RobustifyingTerm::SlidingMode(3, 1.0, -0.1); }).second,
            "observer robustifying term, sliding mode (3-6)/(4-19): d_bar = -0.1 is invalid; expected >= 0");
  EXPECT_EQ(MessageOf([] { (void)RobustifyingTerm::HighGain(3, 1.0, 0.1, 0.0); }).first, "epsilon");
  EXPECT_EQ(MessageOf([] { (void)RobustifyingTerm::HighGain(3, 1.0, std::nan(""), 0.1); }).second,
            "observer robustifying term, high gain (footnote 1, ch. 3): d_bar = nan is invalid; expected a finite "
            "number");
  EXPECT_EQ(MessageOf([] { (void)RobustifyingTerm::SlidingMode(7, 1.0, 0.1); }).second,
            "observer robustifying term, sliding mode (3-6)/(4-19): dim = 7 is invalid; expected 1 <= dim <= "
            "kMaxStateDim = 6");
  Mat rectangular(2, 3);
  rectangular.setZero();
  EXPECT_EQ(MessageOf([&] { (void)RobustifyingTerm::SlidingMode(rectangular, 0.1); }).second,
            "observer robustifying term, sliding mode (3-6)/(4-19): gain = a 2x3 matrix is invalid; expected a "
            "non-empty square matrix");
  Mat with_nan = Mat::Identity(2, 2);
  with_nan(1, 1) = std::nan("");
  EXPECT_EQ(MessageOf([&] { (void)RobustifyingTerm::SlidingMode(with_nan, 0.1); }).second,
            "observer robustifying term, sliding mode (3-6)/(4-19): gain = [[1, 0], [0, nan]] is invalid; expected "
            "finite entries");
}

TEST(RobustifyingTerm, ErrorsAreStdInvalidArgument) {
  EXPECT_THROW((void)RobustifyingTerm::SlidingMode(3, 0.0, 0.1), std::invalid_argument);
}

TEST(RobustifyingForm, RoundTripsThroughStrings) {
  for (auto form : {RobustifyingForm::kSlidingMode, RobustifyingForm::kHighGain}) {
    RobustifyingForm parsed{};
    ASSERT_TRUE(ParseRobustifyingForm(ToString(form), &parsed));
    EXPECT_EQ(parsed, form);
  }
  RobustifyingForm untouched = RobustifyingForm::kHighGain;
  EXPECT_FALSE(ParseRobustifyingForm("sliding", &untouched));
  EXPECT_EQ(untouched, RobustifyingForm::kHighGain);
}

}  // namespace
}  // namespace dwell::estimation
