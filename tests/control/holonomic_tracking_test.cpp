// (3-10) and its closed-loop law (3-11): ė1 = −k1 e1 for all p.
#include "dwell/control/holonomic_tracking.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <memory>
#include <string>

#include "../estimation/test_support.hpp"
#include "dwell/error.hpp"
#include "../support/test_helpers.hpp"

namespace dwell::control {
namespace {

using testing::ExpNegative;
using testing::IntegrateAccurately;
using testing::SineDrift;
using testing::Vec3;

constexpr double kOmega = M_PI / 5.0;  // §3.6: x̄_d follows x_d at π/5 rad/s

/// A smooth switching trajectory x̄_d(t) and its derivative.
Vec XBarD(double t) { return Vec3(2.0 * std::cos(kOmega * t), 2.0 * std::sin(kOmega * t), 0.3 * std::sin(t)); }
Vec XBarDDot(double t) {
  return Vec3(-2.0 * kOmega * std::sin(kOmega * t), 2.0 * kOmega * std::cos(kOmega * t), 0.3 * std::cos(t));
}

Mat K1() {
  Mat k1(3, 3);
  k1 << 3.0, 0.5, 0.0, 0.5, 2.0, 0.2, 0.0, 0.2, 4.0;
  return k1;
}

// ComputeWithDrift with the caller's f(x̂, t) is Compute; a scalar k1 = k I takes a
// componentwise path with the same values; v may alias the inputs.
TEST(HolonomicTrackingController, ScalarGainAndCallersDriftGiveComputesValues) {
  const auto model = std::make_shared<SineDrift>(3, 0.5);
  const Vec x_hat = Vec3(0.5, -0.4, 0.3), v_r = Vec3(0.01, -0.02, 0.0);
  const double t = 1.5;
  Vec f;
  model->Evaluate(x_hat, t, f);
  for (const Mat& k1 : {K1(), Mat(Mat::Identity(3, 3) * 3.0)}) {
    const HolonomicTrackingController controller(model, k1);
    Vec v, v_shared;
    controller.Compute(t, x_hat, XBarD(t), XBarDDot(t), &v_r, v);
    controller.ComputeWithDrift(f, x_hat, XBarD(t), XBarDDot(t), &v_r, v_shared);
    EXPECT_EQ(v_shared, v);
    const Vec expected = XBarDDot(t) - f - k1 * (x_hat - XBarD(t)) - v_r;  // (3-10), p = a
    EXPECT_EQ(v, expected);
    Vec aliased = x_hat;
    controller.ComputeWithDrift(f, aliased, XBarD(t), XBarDDot(t), &v_r, aliased);
    EXPECT_EQ(aliased, v);
  }
}

class ClosedLoop : public ::testing::Test {
 protected:
  std::shared_ptr<const models::Drift> model_ = std::make_shared<SineDrift>(3, 0.5);  // nonlinear, time-varying f
  HolonomicTrackingController controller_{model_, K1()};

  /// x̂' = f(x̂, t) + v(x̂, t) + v_r over [t0, t1], v by (3-10) evaluated continuously,
  /// v_r (the observer's term, p = a) held, or absent (p = u).
  void Integrate(Vec& x_hat, double t0, double t1, const Vec* v_r) const {
    IntegrateAccurately(
        [&](const Vec& xh, double t, Vec& dxdt) {
          Vec v;
          controller_.Compute(t, xh, XBarD(t), XBarDDot(t), v_r, v);
          model_->Evaluate(xh, t, dxdt);
          dxdt += v;                        // (3-7) p = u
          if (v_r != nullptr) dxdt += *v_r;  // (3-5) p = a
        },
        x_hat, t0, t1);
  }
};

// GIVEN a perfect estimate propagated by the predictor (3-7) (p = u), THEN over
// every tick e1(t + T) = exp(−k1 T) e1(t) (3-11), to integration accuracy.
TEST_F(ClosedLoop, PredictorPhaseGivesE1DotEqualsMinusK1E1) {
  const double T = 0.05;
  Vec x_hat = Vec3(0.5, -0.4, 0.3);
  const Mat step = ExpNegative(K1(), T);
  for (int k = 0; k < 60; ++k) {
    const double t = k * T;
    const Vec e1_start = x_hat - XBarD(t);  // (3-3)
    Integrate(x_hat, t, t + T, nullptr);
    const Vec e1_end = x_hat - XBarD(t + T);
    ASSERT_LT((e1_end - step * e1_start).norm(), 1e-10 * (1.0 + e1_start.norm())) << "tick " << k;
  }
  // The same law over the whole run: e1(3 s) = exp(−3 k1) e1(0).
  const Vec e1_0 = Vec3(0.5, -0.4, 0.3) - XBarD(0.0);
  EXPECT_LT(((x_hat - XBarD(3.0)) - ExpNegative(K1(), 3.0) * e1_0).norm(), 1e-9);
}

// GIVEN the observer phase (p = a) with an imperfect estimate, so v_r != 0, THEN
// (3-10) cancels exactly the v_r that (3-5) adds and (3-11) still holds.
TEST_F(ClosedLoop, ObserverPhaseCancelsTheRobustifyingTerm) {
  const double T = 0.05;
  const Vec v_r = Vec3(0.4, -0.2, 0.1);
  Vec x_hat = Vec3(1.5, 0.4, -0.2);
  const Mat step = ExpNegative(K1(), T);
  for (int k = 0; k < 40; ++k) {
    const double t = k * T;
    const Vec e1_start = x_hat - XBarD(t);
    Integrate(x_hat, t, t + T, &v_r);
    ASSERT_LT((x_hat - XBarD(t + T) - step * e1_start).norm(), 1e-10 * (1.0 + e1_start.norm())) << "tick " << k;
  }
}

// On a robot v is held over the tick (zero-order hold). Then (3-11) holds to
// first order: the one-tick defect ‖e1(t+T) − exp(−k1 T) e1(t)‖ is O(T²), so
// halving T divides it by about 4.
TEST_F(ClosedLoop, HeldCommandMatchesTheLawToSecondOrderPerTick) {
  const Vec x_hat0 = Vec3(0.5, -0.4, 0.3);
  const double t0 = 1.0;
  auto defect = [&](double T) {
    Vec v;
    controller_.Compute(t0, x_hat0, XBarD(t0), XBarDDot(t0), nullptr, v);
    Vec x_hat = x_hat0;
    IntegrateAccurately(
        [&](const Vec& xh, double t, Vec& dxdt) {
          model_->Evaluate(xh, t, dxdt);
          dxdt += v;
        },
        x_hat, t0, t0 + T);
    return ((x_hat - XBarD(t0 + T)) - ExpNegative(K1(), T) * (x_hat0 - XBarD(t0))).norm();
  };
  const double d1 = defect(0.02), d2 = defect(0.01), d3 = defect(0.005);
  EXPECT_NEAR(d1 / d2, 4.0, 0.4);
  EXPECT_NEAR(d2 / d3, 4.0, 0.4);
  EXPECT_LT(d2, 1e-3);
}

TEST(HolonomicTrackingController, ComputesEquation310) {
  const auto model = std::make_shared<SineDrift>(3, 0.5);
  const HolonomicTrackingController controller(model, K1());
  const double t = 0.7;
  const Vec x_hat = Vec3(0.3, -0.1, 0.2), xd = XBarD(t), xd_dot = XBarDDot(t), v_r = Vec3(0.01, 0.02, -0.03);
  Vec f, v_u, v_a;
  model->Evaluate(x_hat, t, f);
  controller.Compute(t, x_hat, xd, xd_dot, nullptr, v_u);
  controller.Compute(t, x_hat, xd, xd_dot, &v_r, v_a);
  const Vec expected_u = xd_dot - f - K1() * (x_hat - xd);
  EXPECT_LT((v_u - expected_u).norm(), 1e-15);
  EXPECT_LT((v_a - (expected_u - v_r)).norm(), 1e-15);
  // The output may alias an input.
  Vec aliased = xd_dot;
  controller.Compute(t, x_hat, xd, aliased, &v_r, aliased);
  EXPECT_EQ(aliased, v_a);
  EXPECT_EQ(controller.dim(), 3);
  EXPECT_NEAR(controller.k1_min_eigenvalue(), Eigen::SelfAdjointEigenSolver<Mat>(K1()).eigenvalues().minCoeff(),
              1e-14);
}

TEST(EstimateTrackingError, IsXHatMinusXBarD) {
  Vec e1;
  EstimateTrackingError(Vec3(1.0, 2.0, 3.0), Vec3(0.5, 2.5, 3.0), e1);  // (3-3)
  EXPECT_EQ(e1, Vec3(0.5, -0.5, 0.0));
}

using dwell::testing::MessageOf;

TEST(HolonomicTrackingController, ValidatesItsConfiguration) {
  const auto model = std::make_shared<SineDrift>(3, 0.5);
  Mat indefinite = K1();
  indefinite(2, 2) = -1.0;
  const auto [key, message] = MessageOf([&] { HolonomicTrackingController(model, indefinite); });
  EXPECT_EQ(key, "k1");
  EXPECT_NE(message.find("holonomic tracking controller (3-10): k1 = [[3, 0.5, 0], [0.5, 2, 0.2], [0, 0.2, -1]] is "
                         "invalid; expected symmetric positive definite"),
            std::string::npos)
      << message;
  EXPECT_EQ(MessageOf([&] { HolonomicTrackingController(model, Mat::Identity(2, 2)); }).second,
            "holonomic tracking controller (3-10): k1 = a 2x2 matrix is invalid; expected 3x3 (the state dimension)");
  EXPECT_EQ(MessageOf([&] { HolonomicTrackingController(model, 0.0); }).second,
            "holonomic tracking controller (3-10): k1 = 0 is invalid; expected > 0");
  EXPECT_EQ(MessageOf([&] { HolonomicTrackingController(nullptr, 1.0); }).second,
            "holonomic tracking controller (3-10): model = null is invalid; expected a drift model");
  EXPECT_THROW(HolonomicTrackingController(nullptr, K1()), std::invalid_argument);
}

}  // namespace
}  // namespace dwell::control
