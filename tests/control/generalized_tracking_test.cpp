// (4-17): v(x_p, t) = ẋ_σ − (k + d̄²/ε I)(x_p − x_σ) − f(x_p, t), and the error
// laws it gives with x_p = x (p = a) and x_p = x̂ with the predictor (p = u).
#include "dwell/control/generalized_tracking.hpp"

#include <gtest/gtest.h>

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
using testing::ZeroTestDrift;

constexpr double kOmega = M_PI / 15.0;  // §4.6: x_σ follows x_d at π/15 rad/s
constexpr double kDBar = 0.05;          // §4.6
constexpr double kEpsilon = 0.02;       // §4.6
constexpr double kGain = 0.4;           // §4.6: k = 0.4 I3

Vec XSigma(double t) { return Vec3(1.5 * std::cos(kOmega * t), 1.5 * std::sin(kOmega * t), 1.0); }
Vec XSigmaDot(double t) { return Vec3(-1.5 * kOmega * std::sin(kOmega * t), 1.5 * kOmega * std::cos(kOmega * t), 0.0); }

Mat K() {
  Mat k(3, 3);
  k << 0.6, 0.1, 0.0, 0.1, 0.4, 0.05, 0.0, 0.05, 0.8;
  return k;
}

// ComputeWithDrift with the caller's f(x_p, t) is Compute; a scalar k = k I takes a
// componentwise path with the same values; v may alias the inputs.
TEST(GeneralizedTracking, ScalarGainAndCallersDriftGiveComputesValues) {
  const auto model = std::make_shared<SineDrift>(3, 0.5);
  const Vec x_p = Vec3(1.2, 0.4, 0.9);
  const double t = 2.5;
  Vec f;
  model->Evaluate(x_p, t, f);
  for (const Mat& k : {K(), Mat(Mat::Identity(3, 3) * kGain)}) {
    const GeneralizedTrackingController controller(model, k, kDBar, kEpsilon);
    Vec v, v_shared;
    controller.Compute(t, x_p, XSigma(t), XSigmaDot(t), v);
    controller.ComputeWithDrift(f, x_p, XSigma(t), XSigmaDot(t), v_shared);
    EXPECT_EQ(v_shared, v);
    const Vec expected = XSigmaDot(t) - controller.effective_gain() * (x_p - XSigma(t)) - f;  // (4-17)
    EXPECT_EQ(v, expected);
    Vec aliased = x_p;
    controller.ComputeWithDrift(f, aliased, XSigma(t), XSigmaDot(t), aliased);
    EXPECT_EQ(aliased, v);
  }
}

// GIVEN the true state fed back (p = a) and no disturbance, THEN
// e(t) = exp(−(k + d̄²/ε I) t) e(0), e = x − x_σ (4-1).
TEST(GeneralizedTracking, TrueStateFeedbackDecaysExactly) {
  const auto model = std::make_shared<SineDrift>(3, 0.5);
  const GeneralizedTrackingController controller(model, K(), kDBar, kEpsilon);
  Vec x = Vec3(0.2, -0.3, 0.5);
  const Vec e0 = x - XSigma(0.0);
  const double T = 0.1;
  const Mat step = ExpNegative(controller.effective_gain(), T);
  for (int k = 0; k < 50; ++k) {
    const double t = k * T;
    const Vec e_start = x - XSigma(t);
    IntegrateAccurately(
        [&](const Vec& state, double time, Vec& dxdt) {
          Vec v;
          controller.Compute(time, state, XSigma(time), XSigmaDot(time), v);  // x_p = x
          model->Evaluate(state, time, dxdt);
          dxdt += v;  // plant (3-1) with d = 0
        },
        x, t, t + T);
    ASSERT_LT(((x - XSigma(t + T)) - step * e_start).norm(), 1e-10) << "tick " << k;
  }
  EXPECT_LT(((x - XSigma(5.0)) - ExpNegative(controller.effective_gain(), 5.0) * e0).norm(), 1e-9);
}

// GIVEN the worst disturbance d = d̄ e/‖e‖, THEN, with λ_s = k̲,
//   ‖e(t)‖² <= ‖e(0)‖² e^{−2λ_s t} + (ε/(4λ_s))(1 − e^{−2λ_s t})
// (V̇_e <= −2λ_s V_e − (d̄²/ε)‖e‖² + d̄‖e‖ <= −2λ_s V_e + ε/4), so ‖e‖ ends below
// the ultimate bound √(ε/(4λ_s)) of §4.5.
TEST(GeneralizedTracking, WorstDisturbanceIsUltimatelyBounded) {
  for (bool single_integrator : {true, false}) {
    std::shared_ptr<const models::Drift> model;
    if (single_integrator) {
      model = std::make_shared<ZeroTestDrift>(3);  // §4.6's quadcopter model
    } else {
      model = std::make_shared<SineDrift>(3, 0.5);
    }
    const GeneralizedTrackingController controller(model, kGain, kDBar, kEpsilon);
    const double lambda_s = controller.lambda_s();
    ASSERT_DOUBLE_EQ(lambda_s, kGain);
    ASSERT_DOUBLE_EQ(controller.ultimate_bound(), std::sqrt(kEpsilon / (4.0 * kGain)));
    Vec x = Vec3(0.9, 0.5, 1.4);
    const double e0 = (x - XSigma(0.0)).norm();
    const double T = 0.1;
    for (int k = 0; k < 300; ++k) {
      const double t = k * T;
      IntegrateAccurately(
          [&](const Vec& state, double time, Vec& dxdt) {
            Vec v;
            controller.Compute(time, state, XSigma(time), XSigmaDot(time), v);
            model->Evaluate(state, time, dxdt);
            dxdt += v + testing::Adversarial(state - XSigma(time), kDBar);  // plant (3-1), ‖d‖ = d̄
          },
          x, t, t + T);
      const double decay = std::exp(-2.0 * lambda_s * (t + T));
      const double bound = std::sqrt(e0 * e0 * decay + controller.ultimate_bound() * controller.ultimate_bound() *
                                                            (1.0 - decay));
      ASSERT_LE((x - XSigma(t + T)).norm(), bound * (1.0 + 1e-9)) << "t = " << t + T;
    }
    EXPECT_LE((x - XSigma(30.0)).norm(), controller.ultimate_bound());
    // The continuous robustifying gain cannot reject d: ‖e‖ rests near d̄/(k + d̄²/ε) > 0.
    EXPECT_NEAR((x - XSigma(30.0)).norm(), kDBar / (kGain + kDBar * kDBar / kEpsilon), 0.01);
  }
}

// GIVEN no feedback (x_p = x̂) and the predictor (4-18) p = u, THEN
// ê = x̂ − x_σ (4-2) obeys ê̇ = −(k + d̄²/ε I) ê exactly (4-8).
TEST(GeneralizedTracking, EstimateFeedbackWithThePredictorDecaysExactly) {
  const auto model = std::make_shared<SineDrift>(3, 0.5);
  const GeneralizedTrackingController controller(model, K(), kDBar, kEpsilon);
  Vec x_hat = Vec3(-0.2, 0.3, 0.1);
  const Vec e_hat0 = x_hat - XSigma(0.0);
  IntegrateAccurately(
      [&](const Vec& xh, double time, Vec& dxdt) {
        Vec v;
        controller.Compute(time, xh, XSigma(time), XSigmaDot(time), v);  // x_p = x̂
        model->Evaluate(xh, time, dxdt);
        dxdt += v;  // (4-18) p = u
      },
      x_hat, 0.0, 4.0);
  EXPECT_LT(((x_hat - XSigma(4.0)) - ExpNegative(controller.effective_gain(), 4.0) * e_hat0).norm(), 1e-9);
}

TEST(GeneralizedTracking, ComputesEquation417) {
  const auto model = std::make_shared<SineDrift>(3, 0.5);
  const GeneralizedTrackingController controller(model, K(), kDBar, kEpsilon);
  const double t = 2.0;
  const Vec x_p = Vec3(1.0, 0.2, 0.9);
  Vec f, v;
  model->Evaluate(x_p, t, f);
  controller.Compute(t, x_p, XSigma(t), XSigmaDot(t), v);
  const Mat gain = K() + (kDBar * kDBar / kEpsilon) * Mat::Identity(3, 3);
  EXPECT_LT((v - (XSigmaDot(t) - gain * (x_p - XSigma(t)) - f)).norm(), 1e-15);
  EXPECT_LT((controller.effective_gain() - gain).norm(), 1e-15);
  Vec aliased = x_p;
  controller.Compute(t, aliased, XSigma(t), XSigmaDot(t), aliased);
  EXPECT_EQ(aliased, v);
}

TEST(SelectControllerInput, SwitchesOnlyTheInput) {
  const Vec x_hat = Vec3(1.0, 2.0, 3.0);
  const std::optional<Vec> measured = Vec3(1.1, 2.1, 3.1);
  EXPECT_EQ(&SelectControllerInput(measured, x_hat), &*measured);     // p = a: x_p = x
  EXPECT_EQ(&SelectControllerInput(std::nullopt, x_hat), &x_hat);    // p = u: x_p = x̂
}

using dwell::testing::MessageOf;

TEST(GeneralizedTracking, ValidatesItsConfiguration) {
  const auto model = std::make_shared<ZeroTestDrift>(3);
  EXPECT_EQ(MessageOf([&] { GeneralizedTrackingController(model, 0.4, kDBar, 0.0); }).second,
            "generalized tracking controller (4-17): epsilon = 0 is invalid; expected > 0");
  EXPECT_EQ(MessageOf([&] { GeneralizedTrackingController(model, 0.4, -1.0, kEpsilon); }).second,
            "generalized tracking controller (4-17): d_bar = -1 is invalid; expected >= 0");
  EXPECT_EQ(MessageOf([&] { GeneralizedTrackingController(model, -0.4, kDBar, kEpsilon); }).first, "k");
  Mat asymmetric = K();
  asymmetric(0, 1) = 0.3;
  EXPECT_EQ(MessageOf([&] { GeneralizedTrackingController(model, asymmetric, kDBar, kEpsilon); }).second,
            "generalized tracking controller (4-17): k = [[0.6, 0.3, 0], [0.1, 0.4, 0.05], [0, 0.05, 0.8]] is "
            "invalid; expected a symmetric matrix");
  EXPECT_EQ(MessageOf([&] { GeneralizedTrackingController(nullptr, 0.4, kDBar, kEpsilon); }).first, "model");
}

}  // namespace
}  // namespace dwell::control
