// An experiment, kept as a test: how stiff is chapter 2's loop run as printed?
//
// §2.4's setup: gains k1 = k2 = 10, k3 = 20, α0 = 2, α1 = 1, ε1 = 0.01;
// q(0) = 0, q̂(0) = (0, 0.3, 0); z_d(0) = §2.4's direction rescaled to δ_d(0)
// (the default of UnicycleTrackingConfig); d per component N(0, 0.5)
// truncated at ±1.5 (sim::Disturbance), redrawn every 1 ms whatever the
// control rate, so every rate sees the same disturbance; d̄ = 1.5 in the
// sgn term (the per-component bound). The landmark is visible throughout
// (the observer (2-7)/(2-28) runs every tick). Reference: a straight line
// q_d(t) = (0.3 t, 0, 0), v_d = (0.3, 0). Plant q̇ = S(q) v + d by
// Boost.Odeint RK4, 8 steps per tick, v and d held; estimator RK4, 4 steps.
// Nothing is saturated.
//
// For control rates 1, 10 and 100 kHz over 10 s it prints max |ω_zd| (the
// angular rate of z_d in (2-22)) and max |ω_zd| h (angle per tick), max |v1|,
// max |v2|, and V1 (2-30), |w|, ‖z̃‖, ‖e2‖ (max over the last second); then the same
// without the disturbance and/or with d̄ = 0 (the sgn term off), to separate
// what the 1/δ_d² of (2-21)-(2-23) does alone from what the chattering sgn
// term adds through f (2-14).
#include <gtest/gtest.h>

#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "dwell/control/unicycle_tracking.hpp"
#include "dwell/estimation/estimator.hpp"
#include "dwell/math/odeint_algebra.hpp"
#include "dwell/models/dynamics.hpp"
#include "dwell/models/input_map.hpp"
#include "dwell/sim/disturbance.hpp"

namespace dwell::control {
namespace {

struct Result {
  double rate_hz = 0.0;
  bool finite = true;
  double max_angle_rate = 0.0;  ///< max |ω_zd|, rad/s
  double max_v1 = 0.0, max_v2 = 0.0;
  double last_V1 = 0.0, last_w = 0.0, last_z_tilde = 0.0, last_e2 = 0.0;  ///< max over the last second
  double first_V1 = 0.0;
  double diverged_at_s = -1.0;  ///< time of the first non-finite value; −1 if none
};

Result RunLoop(double rate_hz, bool disturbed, double d_bar) {
  constexpr double kDuration = 10.0, kLast = 1.0;
  const double h = 1.0 / rate_hz;
  const long ticks = std::lround(kDuration * rate_hz);
  const auto S = std::make_shared<const models::UnicycleInput>();
  const models::Dynamics unicycle(std::make_shared<const models::ZeroDrift>(3), S);
  const estimation::Estimator estimator(unicycle, {estimation::CorrectionMode::kObserver, 4},
                                        estimation::RobustifyingTerm::SlidingMode(3, 20.0, d_bar));
  const UnicycleTrackingController controller{UnicycleTrackingConfig{}};  // §2.4's gains and z_d(0), rescaled
  sim::DisturbanceConfig dc;
  dc.kind = disturbed ? sim::DisturbanceKind::kTruncatedNormal : sim::DisturbanceKind::kNone;
  dc.sigma = std::sqrt(0.5);
  dc.bound = 1.5;
  dc.period_s = 1e-3;
  sim::Disturbance disturbance(dc, 3, 2018);

  Vec q = Vec::Zero(3);
  Vec q_hat0(3);
  q_hat0 << 0.0, 0.3, 0.0;
  estimation::EstimatorState est = estimator.MakeState(0.0, q_hat0);
  UnicycleTrackingState ctl = controller.MakeState(0.0);
  UnicycleReference ref{Vec::Zero(3), Vec::Zero(2), Vec::Zero(2)};
  ref.v_d[0] = 0.3;
  UnicycleTrackingOutput out;
  Result r;
  r.rate_hz = rate_hz;
  boost::numeric::odeint::runge_kutta4<Vec, double, Vec, double, math::VecLoopAlgebra> rk4;
  for (long k = 0; k < ticks; ++k) {
    const double t = static_cast<double>(k) * h;
    ref.q_d[0] = 0.3 * t;  // (2-6): a straight line along x
    (void)estimator.CorrectWith(est, t, &q);  // the landmark is always seen: R of (2-28)
    if (!controller.Compute(ctl, t, est.x_hat, ref, est.v_r, out).ok() || !AllFiniteEntries(out.v)) {
      r.finite = false;
      r.diverged_at_s = t;
      break;
    }
    if (k == 0) r.first_V1 = out.V1;
    r.max_angle_rate = std::max(r.max_angle_rate, std::abs(out.z_d_angle_rate));
    r.max_v1 = std::max(r.max_v1, std::abs(out.v[0]));
    r.max_v2 = std::max(r.max_v2, std::abs(out.v[1]));
    if (t >= kDuration - kLast) {
      r.last_V1 = std::max(r.last_V1, out.V1);
      r.last_w = std::max(r.last_w, std::abs(out.w));
      r.last_z_tilde = std::max(r.last_z_tilde, out.z_tilde.norm());
      r.last_e2 = std::max(r.last_e2, (q - est.x_hat).norm());
    }
    const Vec d = disturbance.At(t);
    const Vec v = out.v;
    (void)estimator.PropagateWith(est, h, v, nullptr, nullptr);
    auto plant = [&](const Vec& x, Vec& dxdt, double /*time*/) {
      S->Apply(x, v, dxdt);
      ForEachEntry(3, [&](Eigen::Index i) { dxdt[i] += d[i]; });  // (2-1): S(q) v + d
    };
    boost::numeric::odeint::integrate_n_steps(rk4, plant, q, t, h / 8.0, 8);
    if (!controller.Advance(ctl, h, out).ok() || !AllFiniteEntries(q) || !AllFiniteEntries(est.x_hat)) {
      r.finite = false;
      r.diverged_at_s = t;
      break;
    }
  }
  return r;
}

void Print(const char* title, const std::vector<Result>& results) {
  std::printf("%s\n", title);
  std::printf("%9s %9s %12s %10s %11s %11s %11s %10s %10s %10s\n", "rate_Hz", "diverged", "max|w_zd|", "max|w_zd|h",
              "max|v1|", "max|v2|", "V1_last1s", "|w|_last", "|zt|_last", "|e2|_last");
  for (const Result& r : results) {
    std::printf("%9.0f %9.4g %12.4g %10.4g %11.4g %11.4g %11.4g %10.4g %10.4g %10.4g\n", r.rate_hz,
                r.diverged_at_s, r.max_angle_rate, r.max_angle_rate / r.rate_hz, r.max_v1, r.max_v2,
                r.last_V1, r.last_w, r.last_z_tilde, r.last_e2);
  }
}

// The two variants that are only printed (the sgn term alone, the disturbance
// without it) are half the test's run time; under AddressSanitizer, where the
// test checks memory safety of the same loop and not its numbers, they are not
// run. What is asserted below runs in every build.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kRunPrintedOnlyVariants = false;
#else
constexpr bool kRunPrintedOnlyVariants = true;
#endif

TEST(UnicycleStiffness, Section2_4AsPrintedAt1To100kHz) {
  std::vector<Result> printed, calm, sgn_only, d_only;
  for (const double rate : {1e3, 1e4, 1e5}) {
    printed.push_back(RunLoop(rate, true, 1.5));
    calm.push_back(RunLoop(rate, false, 0.0));
    if (kRunPrintedOnlyVariants) {
      sgn_only.push_back(RunLoop(rate, false, 1.5));
      d_only.push_back(RunLoop(rate, true, 0.0));
    }
  }
  Print("§2.4 as printed (d truncated normal, d̄ = 1.5 in the sgn term); diverged: time of the first non-finite value:",
        printed);
  Print("no disturbance, d̄ = 0 (sgn term off):", calm);
  if (kRunPrintedOnlyVariants) {
    Print("no disturbance, d̄ = 1.5 (the sgn term alone):", sgn_only);
    Print("disturbance, d̄ = 0 (the observer without its sgn term):", d_only);
  }
  for (const Result& r : printed) RecordProperty("max_angle_rate_" + std::to_string(int(r.rate_hz)), std::to_string(r.max_angle_rate));
  // The stiffness itself: once δ_d nears ε1 the z_d rate reaches 10³ rad/s and more.
  EXPECT_GT(printed.back().max_angle_rate, 1e3);
  // At 1 kHz the printed loop overflows (nothing saturates it); it must not look calm.
  EXPECT_FALSE(printed.front().finite);
  // At 100 kHz the printed loop is resolved (< 1 rad of z_d rotation per tick) and converges.
  EXPECT_TRUE(printed.back().finite);
  EXPECT_LT(printed.back().max_angle_rate / printed.back().rate_hz, 1.0);
  // Without the sgn chattering in f the loop is calm at every rate.
  for (const Result& r : calm) {
    EXPECT_TRUE(r.finite);
    EXPECT_LT(r.last_V1, 1e-3 * r.first_V1) << r.rate_hz;
  }
}

}  // namespace
}  // namespace dwell::control
