#include "dwell/estimation/update_laws.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "dwell/models/dynamics.hpp"
#include "dwell/models/input_map.hpp"

#include "test_support.hpp"

namespace dwell::estimation {
namespace {

using testing::LinearTestDrift;
using testing::SineDrift;
using testing::Vec3;
using testing::ZeroTestDrift;

/// x' = a x + u with u held: x(T) = e^{aT} x0 + (e^{aT} − 1)/a u.
Vec ExactLinear(double a, double T, const Vec& x0, const Vec& u) {
  const double growth = std::exp(a * T);
  return growth * x0 + ((growth - 1.0) / a) * u;
}

TEST(PropagateThroughModel, MatchesTheExactSolutionToRungeKutta4Accuracy) {
  const double a = 0.5, T = 0.1;
  const LinearTestDrift model(Mat::Identity(3, 3) * a);
  const Vec x0 = Vec3(0.1, -0.2, 0.3), u = Vec3(1.0, 0.0, -2.0);
  const Vec exact = ExactLinear(a, T, x0, u);

  double previous_error = 0.0;
  for (int substeps : {1, 2, 4, 8}) {
    Vec x = x0;
    PropagateThroughModel(model, 0.0, T, u, substeps, x);
    const double error = (x - exact).norm();
    EXPECT_LT(error, 2e-8 / std::pow(substeps, 4)) << substeps;  // ~ (aT)^5/120 ‖x0 + u/a‖ / substeps^4
    if (substeps > 1 && previous_error > 1e-15) {
      // Fourth order: halving the step divides the error by about 16.
      EXPECT_NEAR(previous_error / error, 16.0, 2.0) << substeps;
    }
    previous_error = error;
  }
}

// GIVEN f(x̂, t) already evaluated by the caller (the controller (3-10) does), WHEN it
// is passed as the first RK4 stage, THEN the result is the same, to the last bit.
TEST(PropagateThroughModel, ACallersDriftAtTheStartGivesTheSameResult) {
  const SineDrift model(3, 0.7);  // nonlinear and time-varying: every stage differs
  const Vec x0 = Vec3(0.1, -0.2, 0.3), u = Vec3(1.0, 0.0, -2.0);
  for (int substeps : {1, 3}) {
    Vec plain = x0, reused = x0, f;
    model.Evaluate(x0, 2.0, f);
    PropagateThroughModel(model, 2.0, 0.05, u, substeps, plain);
    PropagateThroughModel(model, 2.0, 0.05, u, substeps, reused, &f);
    EXPECT_EQ(reused, plain) << substeps;
  }
}

TEST(PropagateThroughModel, PassesTheTimeToTheModel) {
  // f_i = c sin(x_i + t) with x frozen would integrate to −c cos; check with a
  // reference integration instead, from t0 = 3 s, to see t is not taken from 0.
  const SineDrift model(2, 0.8);
  Vec x(2);
  x << 0.3, -0.1;
  Vec reference = x;
  const Vec u = Vec::Zero(2);
  PropagateThroughModel(model, 3.0, 0.05, u, 16, x);
  testing::IntegrateAccurately([&](const Vec& s, double t, Vec& dxdt) { model.Evaluate(s, t, dxdt); }, reference,
                               3.0, 3.05);
  EXPECT_LT((x - reference).norm(), 1e-12);
}

TEST(PropagateThroughModel, ZeroStepChangesNothingAndSubstepsBelowOneMeanOne) {
  const LinearTestDrift model(Mat::Identity(3, 3) * 0.5);
  Vec x = Vec3(1.0, 2.0, 3.0);
  PropagateThroughModel(model, 0.0, 0.0, Vec3(1.0, 1.0, 1.0), 4, x);
  EXPECT_EQ(x, Vec3(1.0, 2.0, 3.0));
  Vec y = x, z = x;
  PropagateThroughModel(model, 0.0, 0.1, Vec3(1.0, 1.0, 1.0), 0, y);
  PropagateThroughModel(model, 0.0, 0.1, Vec3(1.0, 1.0, 1.0), 1, z);
  EXPECT_EQ(y, z);
}

TEST(ObserverUpdate, HoldsVPlusVrOverTheTick) {
  // f = 0: the estimate moves by exactly T (v + v_r) with v_r = K ẽ + d̄ sgn(ẽ) from the tick start.
  const ZeroTestDrift model(3);
  const auto term = RobustifyingTerm::SlidingMode(3, 2.0, 0.05);
  const Vec x = Vec3(1.0, 0.0, -1.0), v = Vec3(0.1, 0.2, 0.3);
  Vec x_hat = Vec3(0.5, 0.0, -1.5), e_tilde, v_r;
  ObserverUpdate(model, term, 0.0, 0.01, x, v, 4, x_hat, e_tilde, v_r);
  EXPECT_EQ(e_tilde, Vec3(0.5, 0.0, 0.5));
  EXPECT_EQ(v_r, Vec3(1.05, 0.0, 1.05));  // (3-6)
  const Vec expected = Vec3(0.5, 0.0, -1.5) + 0.01 * (v + Vec3(1.05, 0.0, 1.05));
  EXPECT_LT((x_hat - expected).norm(), 1e-14);
}

TEST(PredictorUpdate, IsTheModelDrivenByTheCommand) {
  const double a = -0.7, T = 0.02;
  const LinearTestDrift model(Mat::Identity(3, 3) * a);
  const Vec x0 = Vec3(1.0, -1.0, 0.5), v = Vec3(0.3, 0.0, -0.3);
  Vec x_hat = x0;
  PredictorUpdate(model, 0.0, T, v, 4, x_hat);  // (3-7)
  EXPECT_LT((x_hat - ExactLinear(a, T, x0, v)).norm(), 1e-13);
}

TEST(PredictorUpdateWithOdometry, IntegratesTheMeasuredVelocityExactly) {
  Vec x_hat = Vec3(1.0, 2.0, 3.0);
  PredictorUpdateWithOdometry(0.25, Vec3(4.0, -8.0, 0.0), x_hat);
  EXPECT_EQ(x_hat, Vec3(2.0, 0.0, 3.0));
}

TEST(ApplyResetMap, LandsTheEstimateExactlyOnTheMeasurement) {
  Vec x_hat = Vec3(0.2, 0.3, M_PI / 6);
  const Vec x = Vec3(0.1 + 1e-17, 0.2, -0.0);
  ApplyResetMap(x, x_hat);  // §4.3
  for (int i = 0; i < 3; ++i) EXPECT_EQ(std::signbit(x_hat[i]), std::signbit(x[i]));
  EXPECT_EQ(x_hat, x);
}

TEST(PropagateThroughDynamics, TheCallersDriftAtTheStartChangesNoBit) {
  // f(x̂, t_s) handed in by the caller is the first RK4 stage's f: the same
  // result with one model call fewer, with B = S(q) (2-3) and with B = I.
  const auto drift = std::make_shared<const SineDrift>(3, 0.7);
  const models::Dynamics unicycle(drift, std::make_shared<const models::UnicycleInput>());
  const models::Dynamics holonomic(drift);
  const Vec x0 = Vec3(0.4, -0.3, 2.9), v_r = Vec3(0.01, -0.02, 0.03);
  for (const models::Dynamics* dynamics : {&unicycle, &holonomic}) {
    SCOPED_TRACE(dynamics->Describe());
    const Vec command = dynamics->holonomic() ? Vec3(0.2, 0.1, -0.3) : Vec(Vec3(0.2, 0.1, 0.0).head(2));
    for (const Vec* state_input : {static_cast<const Vec*>(nullptr), &v_r}) {
      Vec f;
      drift->Evaluate(x0, 0.25, f);
      Vec a = x0, b = x0;
      PropagateThroughDynamics(*dynamics, 0.25, 0.01, command, state_input, 4, a, nullptr);
      PropagateThroughDynamics(*dynamics, 0.25, 0.01, command, state_input, 4, b, &f);
      EXPECT_EQ(a, b);
      EXPECT_NE(a, x0);
    }
  }
  // B = I: the holonomic law with input v (+ v_r), bit for bit.
  Vec a = x0, b = x0;
  PropagateThroughDynamics(holonomic, 0.25, 0.01, Vec3(0.2, 0.1, -0.3), &v_r, 4, a, nullptr);
  PropagateThroughModel(*drift, 0.25, 0.01, Vec(Vec3(0.2, 0.1, -0.3) + v_r), 4, b);
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace dwell::estimation
