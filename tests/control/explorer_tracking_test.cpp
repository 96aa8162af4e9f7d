// The chapter 5 explorer's tracking controller (explorer_tracking.hpp) on the
// reference vehicle (5-48) of §5.5's circle (planning::CirclePath with a
// heading component):
//   * the law against a hand computation, and the rate λ_e^a = min(c1, σ)
//     against the eigenvalues of A (Eigen) and §5.5's 0.18;
//   * GIVEN the closed loop q̇ = S(q) v(q, t) (5-47) without disturbance,
//     integrated by Boost.Odeint's RK4, WHEN it starts from several errors
//     (ahead, behind, outside, inside the circle, backwards, a turn off),
//     THEN ‖e(t)‖ e^{λ_e^a t} stays bounded (no slower rate shows), and the
//     same check with a rate 0.03 above λ_e^a fails (the check can fail);
//   * bad gains and bad inputs.

#include "dwell/control/explorer_tracking.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
// odeint's Eigen adaptors (resizing of the stage vectors) need the odeint core declared first.
#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "../support/allocation_counter.hpp"
#include "../support/test_helpers.hpp"
#include "dwell/error.hpp"
#include "dwell/math/odeint_algebra.hpp"
#include "dwell/planning/circle_path.hpp"

namespace dwell::control {
namespace {

using dwell::testing::MakeVec;

/// §5.5: the explorer's circle, radius 1.8 m about F's centre, at 0.3 rad/s (the relay
/// scenarios' path), with the tangent heading as component 2.
planning::CirclePath Section55Circle(double omega = 0.3) {
  planning::CirclePathOptions o;
  o.radius_m = 1.8;
  o.angular_rate_rad_s = omega;
  o.embedding.dim = 3;
  o.embedding.heading_component = 2;
  return planning::CirclePath(o);
}

TEST(ExplorerTracking, CommandMatchesAHandComputation) {
  ExplorerTrackingConfig c;
  c.c1 = 0.7;
  c.c2 = 0.4;
  c.c3 = 0.5;
  const ExplorerTrackingController law(c);
  const Vec q_hat = MakeVec({1.0, 0.5, 0.3});
  const Vec q_d = MakeVec({1.2, 0.9, 0.6});
  const Vec q_d_dot = MakeVec({0.5 * std::cos(0.6), 0.5 * std::sin(0.6), 0.25});  // v_ref = 0.5, ω_ref = 0.25
  ExplorerTrackingOutput out;
  ASSERT_TRUE(law.Compute(q_hat, q_d, q_d_dot, out));
  const double x_e = std::cos(0.3) * 0.2 + std::sin(0.3) * 0.4;
  const double y_e = -std::sin(0.3) * 0.2 + std::cos(0.3) * 0.4;
  EXPECT_NEAR(out.x_e, x_e, 1e-15);
  EXPECT_NEAR(out.y_e, y_e, 1e-15);
  EXPECT_NEAR(out.theta_e, 0.3, 1e-15);
  EXPECT_NEAR(out.v_ref, 0.5, 1e-15);
  EXPECT_EQ(out.omega_ref, 0.25);
  EXPECT_NEAR(out.v[0], 0.5 * std::cos(0.3) + 0.4 * x_e - 0.5 * 0.25 * y_e, 1e-15);
  EXPECT_NEAR(out.v[1], 0.25 + 0.7 * 0.3, 1e-15);
  // On the reference: the reference's own input (5-48).
  ASSERT_TRUE(law.Compute(q_d, q_d, q_d_dot, out));
  EXPECT_NEAR(out.v[0], 0.5, 1e-15);
  EXPECT_NEAR(out.v[1], 0.25, 1e-15);
}

/// −max Re λ(A) by Eigen, A = [[−c2, (1 + c3) ω], [−ω, 0]].
double EigenRate(const ExplorerTrackingConfig& c, double omega) {
  Eigen::Matrix2d A;
  A << -c.c2, (1.0 + c.c3) * omega, -omega, 0.0;
  return -A.eigenvalues().real().maxCoeff();
}

TEST(ExplorerTracking, RateIsTheSlowerOfTheHeadingAndThePositionSubsystem) {
  for (double c2 : {0.1, 0.36, 0.6, 1.0, 3.0}) {
    for (double c3 : {-0.5, 0.0, 2.0}) {
      for (double omega : {-0.3, 0.05, 0.3, 1.2}) {
        ExplorerTrackingConfig c;
        c.c1 = 0.25;
        c.c2 = c2;
        c.c3 = c3;
        const ExplorerTrackingController law(c);
        EXPECT_NEAR(law.PositionRate(omega), EigenRate(c, omega), 1e-12) << c2 << " " << c3 << " " << omega;
        EXPECT_EQ(law.ConvergenceRate(omega), std::min(0.25, law.PositionRate(omega)));
      }
    }
  }
  // §5.5: λ_e^a = 0.18 from the defaults on the 0.3 rad/s circle (c2/2, complex eigenvalues).
  const ExplorerTrackingController section55{ExplorerTrackingConfig{}};
  EXPECT_NEAR(section55.ConvergenceRate(0.3), 0.18, 1e-15);
  EXPECT_EQ(section55.ConvergenceRate(0.0), 0.0);  // a straight line: not exponential
}

/// q̇ = S(q) v(q, t) (5-47) with d = 0 and the law on the true pose (q̂ = q: between updates
/// the estimate obeys exactly this loop, (5-49)).
struct ClosedLoop {
  const ExplorerTrackingController* law;
  const planning::CirclePath* path;
  void operator()(const Vec& q, Vec& q_dot, double t) const {
    Vec q_d, q_d_dot;
    path->Evaluate(t, q_d, q_d_dot);
    ExplorerTrackingOutput out;
    q_dot.resize(3);
    if (!law->Compute(q, q_d, q_d_dot, out)) {
      q_dot.setConstant(std::nan(""));  // shows as a failed convergence
      return;
    }
    q_dot[0] = std::cos(q[2]) * out.v[0];
    q_dot[1] = std::sin(q[2]) * out.v[0];
    q_dot[2] = out.v[1];
  }
};

/// ‖q(t) − q_d(t)‖ every 0.1 s over [0, 90] s from q(0) = q_d(0) + offset.
std::vector<double> ErrorNorms(const ExplorerTrackingController& law, const planning::CirclePath& path,
                               const Vec& offset) {
  Vec q_d, q_d_dot;
  path.Evaluate(0.0, q_d, q_d_dot);
  Vec q = q_d + offset;
  const ClosedLoop loop{&law, &path};
  boost::numeric::odeint::runge_kutta4<Vec, double, Vec, double, math::VecLoopAlgebra> rk4;
  std::vector<double> norms;
  for (int k = 0; k <= 900; ++k) {
    const double t = 0.1 * k;
    path.Evaluate(t, q_d, q_d_dot);
    norms.push_back((q - q_d).norm());
    boost::numeric::odeint::integrate_n_steps(rk4, loop, q, t, 0.01, 10);
  }
  return norms;
}

/// max of ‖e(t)‖ e^{rate t} over t ∈ [45, 90] s against its max over [15, 45] s: <= 1.3 when
/// the error decays at `rate` or faster; a slower true rate r < rate grows it by e^{(rate − r) 45}.
bool DecaysAtLeastAt(const std::vector<double>& norms, double rate, double* growth) {
  double early = 0.0, late = 0.0;
  for (std::size_t k = 150; k < norms.size(); ++k) {
    const double scaled = norms[k] * std::exp(rate * 0.1 * static_cast<double>(k));
    (k < 450 ? early : late) = std::max(k < 450 ? early : late, scaled);
  }
  *growth = late / early;
  return *growth <= 1.3;
}

TEST(ExplorerTracking, ConvergesExponentiallyAtNoLessThanLambdaFromSeveralErrors) {
  // GIVEN the §5.5 circle and gains (λ_e^a = 0.18), and a second gain set where the heading
  // is the slower part (c1 = 0.12 < σ).
  const planning::CirclePath circle = Section55Circle();
  ExplorerTrackingConfig heading_slow;
  heading_slow.c1 = 0.12;
  heading_slow.c2 = 0.5;
  for (const ExplorerTrackingConfig& gains : {ExplorerTrackingConfig{}, heading_slow}) {
    const ExplorerTrackingController law(gains);
    const double lambda = law.ConvergenceRate(0.3);
    ASSERT_GT(lambda, 0.1);
    // WHEN the closed loop starts ahead, behind, outside, inside, a turn off and facing backwards
    for (const Vec& offset : {MakeVec({0.5, 0.0, 0.0}), MakeVec({-0.3, 0.6, 0.0}), MakeVec({0.0, 0.0, 1.0}),
                              MakeVec({1.0, -1.0, -0.5}), MakeVec({0.0, 0.0, std::numbers::pi}),
                              MakeVec({-2.0, 1.5, 2.0 * std::numbers::pi + 0.4})}) {
      const std::vector<double> norms = ErrorNorms(law, circle, offset);
      // THEN it converges, at λ_e^a or faster, and not at λ_e^a + 0.03 where the slower mode
      // is excited (with c1 the slower part, only a heading error excites it: θ_e(0) = 0
      // stays 0 and the position decays at σ).
      EXPECT_LT(norms.back(), 1e-3 * norms.front()) << offset.transpose();
      double growth = 0.0;
      EXPECT_TRUE(DecaysAtLeastAt(norms, lambda, &growth)) << offset.transpose() << ": growth " << growth;
      if (lambda == gains.c1 && offset[2] == 0.0) continue;
      EXPECT_FALSE(DecaysAtLeastAt(norms, lambda + 0.03, &growth)) << offset.transpose() << ": growth " << growth;
    }
  }
}

TEST(ExplorerTracking, RefusesBadGainsOnOneLine) {
  const auto message = [](ExplorerTrackingConfig c) {
    std::string error;
    EXPECT_FALSE(c.IsValid(&error));
    EXPECT_THROW(ExplorerTrackingController{c}, InvalidParameter);
    return error;
  };
  ExplorerTrackingConfig c;
  c.c1 = 0.0;
  EXPECT_EQ(message(c), "explorer tracking controller (Panteley et al. 1998, on (5-48)): c1 = 0 is invalid; expected > 0");
  c = {};
  c.c2 = -0.36;
  EXPECT_EQ(message(c),
            "explorer tracking controller (Panteley et al. 1998, on (5-48)): c2 = -0.36 is invalid; expected > 0");
  c = {};
  c.c3 = -1.0;
  EXPECT_EQ(message(c), "explorer tracking controller (Panteley et al. 1998, on (5-48)): c3 = -1 is invalid; expected "
                        "> -1 (A = [[-c2, (1 + c3) omega_ref], [-omega_ref, 0]] Hurwitz)");
}

TEST(ExplorerTracking, RefusesBadInputsAndDoesNotAllocate) {
  const ExplorerTrackingController law{ExplorerTrackingConfig{}};
  ExplorerTrackingOutput out;
  const Vec ok = MakeVec({0.0, 0.0, 0.0});
  EXPECT_FALSE(law.Compute(MakeVec({0.0, 0.0}), ok, ok, out));
  EXPECT_FALSE(law.Compute(ok, MakeVec({0.0, std::nan(""), 0.0}), ok, out));
  EXPECT_FALSE(law.Compute(ok, ok, MakeVec({0.0, 0.0, INFINITY}), out));
  ASSERT_TRUE(law.Compute(ok, ok, ok, out));  // sizes out.v once
  if (!kAllocationCountingAvailable) GTEST_SKIP() << "allocation counting needs glibc without ASan";
  const Vec q_hat = MakeVec({0.1, 0.2, 0.3}), q_d = MakeVec({1.0, 1.0, 1.0}), q_d_dot = MakeVec({0.1, 0.2, 0.3});
  double sink = 0.0;
  dwell::testing::StartCounting();
  for (int k = 0; k < 100; ++k) {
    law.Compute(q_hat, q_d, q_d_dot, out);
    sink += out.v[0] + out.v[1];
  }
  EXPECT_EQ(dwell::testing::StopCounting(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace dwell::control
