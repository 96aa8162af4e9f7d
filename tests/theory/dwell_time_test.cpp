// Dwell-time conditions of the dissertation (dwell_time.hpp):
//  1. each function against values computed by hand from its formula (the
//     arithmetic is in the comment beside each number; the digits were worked
//     out in 40-digit arithmetic, independently of this library);
//  2. limits (rate -> 0 gives Remark 5.1) and the special cases of the text;
//  3. monotonicity laws over many seeded random inputs;
//  4. Theorem 4.1's root: bracketed by Remark 4.1 and the reset-map form, and
//     the FIRST time the error bound reaches e_M;
//  5. the numbers the dissertation reports (Sections 4.6 and 5.5);
//  6. invalid inputs: dwell::InvalidParameter naming the parameter and value;
//  7. Theorem 2.1 against an independent evaluation: (2-39) integrated by
//     Boost.Odeint, the crossing of V_M found by Boost.Math's TOMS 748.
//
// Randomised laws use std::mt19937_64 with fixed seeds (never an unseeded RNG),
// so every run checks the same inputs and a failure is reproducible.

#include "dwell/theory/dwell_time.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <iomanip>
#include <limits>
#include <optional>
#include <ostream>
#include <random>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <array>
#include <boost/math/tools/toms748_solve.hpp>
#include <boost/numeric/odeint.hpp>

#include "dwell/error.hpp"

namespace dwell::theory {
namespace {

constexpr double kRel = 1e-12;  // relative tolerance against hand-computed values
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Absolute tolerance for EXPECT_NEAR that is kRel relative to `expected`.
double Tol(double expected) { return kRel * std::abs(expected); }

/// Seeded random inputs for the law-based tests.
class Inputs {
 public:
  explicit Inputs(std::uint64_t seed) : rng_(seed) {}
  double Uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  /// Log-uniform on [lo, hi], lo > 0: covers several orders of magnitude.
  double LogUniform(double lo, double hi) { return std::exp(Uniform(std::log(lo), std::log(hi))); }

 private:
  std::mt19937_64 rng_;
};

constexpr int kLawSamples = 2000;

// ===========================================================================
// 1. Hand-computed values
// ===========================================================================

TEST(MinDwellExponentialDecay, MatchesHandValue) {
  // ln(0.2025/1e-4)/5 = ln(2025)/5 = 7.6133249795406395/5 = 1.5226649959081279
  EXPECT_NEAR(MinDwellExponentialDecay(5.0, 1e-4, 0.2025), 1.5226649959081279, Tol(1.5226649959081279));
}

TEST(MinDwellExponentialDecay, IsZeroWhenAlreadyBelowThreshold) {
  // min(V_T/V0, 1) = 1 -> -(1/rate) ln 1 = 0, for V0 < V_T, V0 = V_T and V0 = 0.
  EXPECT_EQ(MinDwellExponentialDecay(5.0, 1e-4, 5e-5), 0.0);
  EXPECT_EQ(MinDwellExponentialDecay(5.0, 1e-4, 1e-4), 0.0);
  EXPECT_EQ(MinDwellExponentialDecay(5.0, 1e-4, 0.0), 0.0);
}

TEST(MaxDwellAffineGrowth, MatchesHandValue) {
  // drift/rate = 0.0018/2 = 0.0009; (1/2) ln((0.2025 + 0.0009)/(1e-4 + 0.0009))
  //   = 0.5 ln(0.2034/0.001) = 0.5 ln(203.4) = 0.5 * 5.3151744836144596 = 2.6575872418072298
  EXPECT_NEAR(MaxDwellAffineGrowth(2.0, 0.0018, 0.2025, 1e-4), 2.6575872418072298, Tol(2.6575872418072298));
}

TEST(MaxDwellAffineGrowth, WithoutDriftIsPureExponentialGrowth) {
  // (1/0.5) ln(0.3/0.01) = 2 ln 30 = 2 * 3.401197381662155 = 6.8023947633243108
  EXPECT_NEAR(MaxDwellAffineGrowth(0.5, 0.0, 0.3, 0.01), 6.8023947633243108, Tol(6.8023947633243108));
}

TEST(MaxDwellAffineGrowth, AtZeroRateIsLinear) {
  // (bound - V0)/drift = (0.4 - 0.2)/0.0067 = 29.850746268656716
  EXPECT_NEAR(MaxDwellAffineGrowth(0.0, 0.0067, 0.4, 0.2), 29.850746268656716, Tol(29.850746268656716));
}

TEST(MaxDwellAffineGrowth, SpecialCases) {
  EXPECT_EQ(MaxDwellAffineGrowth(2.0, 0.0018, 0.2025, 0.2025), 0.0);  // starts at the bound
  EXPECT_EQ(MaxDwellAffineGrowth(2.0, 0.0, 0.2025, 0.0), kUnbounded);  // 0 stays 0 without drift
  EXPECT_EQ(MaxDwellAffineGrowth(0.0, 0.0, 0.2025, 0.1), kUnbounded);  // nothing grows
}

TEST(AffineGrowthBound, MatchesHandValue) {
  // (V0 + drift/rate) e^{rate t} - drift/rate = (1e-4 + 0.0009) e^{2} - 0.0009
  //   = 0.001 * 7.38905609893065 - 0.0009 = 0.0064890560989306502
  EXPECT_NEAR(AffineGrowthBound(2.0, 0.0018, 1e-4, 1.0), 0.0064890560989306502, Tol(0.0064890560989306502));
  // rate = 0: V0 + drift t = 0.2 + 0.0067 * 30 = 0.401
  EXPECT_NEAR(AffineGrowthBound(0.0, 0.0067, 0.2, 30.0), 0.401, Tol(0.401));
  // t = 0: V0
  EXPECT_EQ(AffineGrowthBound(2.0, 0.0018, 1e-4, 0.0), 1e-4);
}

TEST(Thm21RatesFromGains, MatchesHandValues) {
  const Thm21Rates r = Thm21RatesFromGains(1.0, 2.0, 3.0, 0.5, 0.06);
  EXPECT_EQ(r.lambda_s, 2.0);                   // 2 min(1, 2, 3) = 2            (2-39)
  EXPECT_EQ(r.lambda_u, 2.0);                   // 2 * 0.5 + 1 = 2               (2-38)
  EXPECT_NEAR(r.epsilon, 0.0018, Tol(0.0018));  // 0.5 * 0.06^2 = 0.0018         (2-38)
  EXPECT_EQ(Thm21RatesFromGains(4.0, 5.0, 0.7, 0.0, 0.0).lambda_s, 1.4);  // 2 min(4, 5, 0.7) = 1.4
}

TEST(Thm21MinVisibilityDwell, MatchesHandValue) {
  // (2-35): -(1/2) ln(min(1e-4/0.2025, 1)) = ln(2025)/2 = 3.8066624897703198
  EXPECT_NEAR(Thm21MinVisibilityDwell(2.0, 1e-4, 0.2025), 3.8066624897703198, Tol(3.8066624897703198));
  EXPECT_EQ(Thm21MinVisibilityDwell(2.0, 1e-4, 1e-5), 0.0);  // entry already below V_T
}

TEST(Thm21MaxLossOfVisibilityDwell, MatchesHandValue) {
  // (2-36): eps/lambda_u = 0.0018/2 = 0.0009; (1/2) ln(0.2034/0.001) = 0.5 ln(203.4) = 2.6575872418072298
  EXPECT_NEAR(Thm21MaxLossOfVisibilityDwell(2.0, 0.0018, 0.2025, 1e-4), 2.6575872418072298, Tol(2.6575872418072298));
}

TEST(Thm21WorstCaseBound, MatchesHandValue) {
  // (2-40): (1e-4 + 0.0009) e^{2 * 1} - 0.0009 = 0.001 * 7.38905609893065 - 0.0009 = 0.0064890560989306502
  EXPECT_NEAR(Thm21WorstCaseBound(2.0, 0.0018, 1e-4, 1.0), 0.0064890560989306502, Tol(0.0064890560989306502));
  EXPECT_EQ(Thm21WorstCaseBound(2.0, 0.0018, 1e-4, 0.0), 1e-4);  // at t_u: V_sigma(t_u)
  // No disturbance: pure exponential growth 0.5 e^{3 * 2} = 0.5 * 403.42879349273511 = 201.71439674636756
  EXPECT_NEAR(Thm21WorstCaseBound(3.0, 0.0, 0.5, 2.0), 201.71439674636756, Tol(201.71439674636756));
}

TEST(Thm21WorstCaseBound, TheTextsSecondTermHasTheRightSign) {
  // (2-40) as printed: V(t_u) e^{lambda_u tau} - (eps/lambda_u)(1 - e^{lambda_u tau}); the derivation from
  // (2-39) gives (V(t_u) + eps/lambda_u) e^{lambda_u tau} - eps/lambda_u. They are one expression: the
  // printed second term is >= 0. Flipping its sign would give a value below the solution of
  // V' = lambda_u V + eps, which is no bound; check both.
  const double lambda_u = 2.4, eps = 0.00125, V0 = 0.005;
  for (double tau : {0.25, 1.0, 1.8779668366051129, 5.0}) {
    const double grow = std::exp(lambda_u * tau);
    const double as_printed = V0 * grow - (eps / lambda_u) * (1.0 - grow);
    const double derived = (V0 + eps / lambda_u) * grow - eps / lambda_u;
    const double flipped = V0 * grow + (eps / lambda_u) * (1.0 - grow);
    const double bound = Thm21WorstCaseBound(lambda_u, eps, V0, tau);
    EXPECT_NEAR(bound, as_printed, 1e-14 * as_printed) << tau;
    EXPECT_NEAR(bound, derived, 1e-14 * derived) << tau;
    EXPECT_LT(flipped, V0 * grow) << tau;     // the flipped term would subtract growth ...
    EXPECT_GT(as_printed, V0 * grow) << tau;  // ... the printed one adds it
  }
}

TEST(Thm21WorstCaseBound, ReachesVMAtTheMaximumDwell) {
  // (2-36) solves (2-40) = V_M for the elapsed time (proof of Theorem 2.1).
  Inputs in(21);
  for (int i = 0; i < kLawSamples; ++i) {
    const double lambda_u = in.LogUniform(1.0, 20.0);  // 2c + 1 >= 1
    const double eps = in.LogUniform(1e-6, 10.0);
    const double V_M = in.LogUniform(1e-3, 1e4);
    const double V_exit = V_M * in.Uniform(0.0, 0.999);
    const double dt_u = Thm21MaxLossOfVisibilityDwell(lambda_u, eps, V_M, V_exit);
    ASSERT_NEAR(Thm21WorstCaseBound(lambda_u, eps, V_exit, dt_u), V_M, 1e-11 * V_M)
        << "lambda_u " << lambda_u << " eps " << eps << " V_exit " << V_exit;
  }
}

TEST(Thm21Limits, NoDwellWhenTheBoundIsAlreadyMet) {
  // (2-35): V_sigma(t_a) <= V_T gives min(V_T/V, 1) = 1, ln 1 = 0.
  EXPECT_EQ(Thm21MinVisibilityDwell(0.4, 0.005, 0.005), 0.0);
  EXPECT_EQ(Thm21MinVisibilityDwell(0.4, 0.005, 0.0), 0.0);
  EXPECT_GT(Thm21MinVisibilityDwell(0.4, 0.005, 0.0050001), 0.0);
  // (2-36): V_sigma(t_u) = V_M leaves no time outside.
  EXPECT_EQ(Thm21MaxLossOfVisibilityDwell(2.4, 0.00125, 0.5, 0.5), 0.0);
  EXPECT_GT(Thm21MaxLossOfVisibilityDwell(2.4, 0.00125, 0.5, 0.4999), 0.0);
  // No disturbance and V_sigma(t_u) = 0: nothing grows.
  EXPECT_EQ(Thm21MaxLossOfVisibilityDwell(2.4, 0.0, 0.5, 0.0), kUnbounded);
}

/// The Theorem 2.1 conditions against an independent evaluation: dV/dt = lambda_u V + eps
/// (2-39) integrated by Boost.Odeint (Dormand-Prince, 1e-13 tolerances) and the time at which
/// it crosses V_M found by Boost.Math's TOMS 748; and the least t with V(t_a) e^{-lambda_s t} <= V_T.
struct Thm21Case {
  const char* name;
  double k1, k2, k3, c, d_bar, V_M, V_T;
};

double IntegrateGrowth(double lambda_u, double eps, double V0, double tau) {
  namespace odeint = boost::numeric::odeint;
  std::array<double, 1> V{V0};
  if (tau == 0.0) return V0;
  odeint::integrate_adaptive(odeint::make_controlled(1e-13, 1e-13, odeint::runge_kutta_dopri5<std::array<double, 1>>()),
                             [&](const std::array<double, 1>& v, std::array<double, 1>& dv, double) {
                               dv[0] = lambda_u * v[0] + eps;  // (2-39), p = u
                             },
                             V, 0.0, tau, tau / 64.0);
  return V[0];
}

TEST(Thm21AgainstIntegration, MaxDwellIsTheCrossingOfVMAndTheBoundIsTheSolution) {
  const std::vector<Thm21Case> cases = {
      {"ch2-sim", 10.0, 10.0, 20.0, 1.0, 1.5 * std::sqrt(3.0), 100.0, 1.0},
      {"ch2-turtlebot", 0.2, 0.8, 1.2, 0.7, 0.1, 1.0, 0.01},
      {"ch2.5-within-thm2.1", 0.2, 0.8, 1.2, 0.7, 0.05, 0.5, 0.005},
      {"no-disturbance", 1.0, 2.0, 3.0, 0.0, 0.0, 2.0, 0.1},
  };
  for (const Thm21Case& c : cases) {
    SCOPED_TRACE(c.name);
    const Thm21Rates r = Thm21RatesFromGains(c.k1, c.k2, c.k3, c.c, c.d_bar);
    for (const double V_exit : {0.0, c.V_T, 0.5 * c.V_M}) {
      if (V_exit == 0.0 && r.epsilon == 0.0) continue;  // nothing grows: unbounded, checked in Thm21Limits
      const double dt_u = Thm21MaxLossOfVisibilityDwell(r.lambda_u, r.epsilon, c.V_M, V_exit);
      // The crossing: bracket by doubling, then TOMS 748 on the integrated value.
      double hi = 1e-3;
      while (IntegrateGrowth(r.lambda_u, r.epsilon, V_exit, hi) < c.V_M) hi *= 2.0;
      const auto slack = [&](double tau) { return IntegrateGrowth(r.lambda_u, r.epsilon, V_exit, tau) - c.V_M; };
      std::uintmax_t iterations = 100;
      const auto [a, b] = boost::math::tools::toms748_solve(slack, 0.0, hi, boost::math::tools::eps_tolerance<double>(45),
                                                            iterations);
      const double crossing = 0.5 * (a + b);
      EXPECT_NEAR(dt_u, crossing, 1e-9 * crossing) << "V_exit " << V_exit;
      for (const double fraction : {0.1, 0.5, 1.0}) {
        const double tau = fraction * dt_u;
        const double integrated = IntegrateGrowth(r.lambda_u, r.epsilon, V_exit, tau);
        EXPECT_NEAR(Thm21WorstCaseBound(r.lambda_u, r.epsilon, V_exit, tau), integrated, 1e-10 * integrated)
            << "V_exit " << V_exit << " tau " << tau;
      }
    }
    // (2-35): at the minimum dwell from V_M the decayed bound is V_T, just before it is above.
    const double dt_a = Thm21MinVisibilityDwell(r.lambda_s, c.V_T, c.V_M);
    EXPECT_NEAR(c.V_M * std::exp(-r.lambda_s * dt_a), c.V_T, 1e-13 * c.V_M);
    EXPECT_GT(c.V_M * std::exp(-r.lambda_s * 0.999 * dt_a), c.V_T);
  }
}

TEST(Thm31RatesFromGains, MatchesHandValues) {
  const Thm31Rates r = Thm31RatesFromGains(3.0, 3.0, 0.5, 0.06);
  EXPECT_EQ(r.lambda_s, 5.0);                 // 2 min(3, 3 - 0.5) = 5   (3-20)
  EXPECT_EQ(r.lambda_u, 2.0);                 // 2 * 0.5 + 1 = 2         (3-19)
  EXPECT_NEAR(r.drift, 0.0018, Tol(0.0018));  // 0.5 * 0.06^2 = 0.0018   (3-19)
  EXPECT_EQ(Thm31RatesFromGains(0.4, 0.6, 0.0, 0.035).lambda_s, 0.8);  // 2 min(0.4, 0.6) = 0.8
}

TEST(RatesFromGains, FiniteGainsWhoseRateOverflowsAreRefusedNamingTheGainAndTheRate) {
  // Before: k1 = k2 = 1e308 gave lambda_s = 2 min(k1, k2 - c) = inf, refused only at the first
  // minimum dwell as "lambda_s = inf is invalid", which names neither gain.
  const auto message_of = [](const std::function<void()>& f, const std::string& parameter) {
    try {
      f();
    } catch (const InvalidParameter& e) {
      EXPECT_EQ(e.parameter(), parameter) << e.what();
      return std::string(e.what());
    }
    ADD_FAILURE() << "no InvalidParameter";
    return std::string();
  };
  std::string m = message_of([] { Thm31RatesFromGains(1e308, 1e308, 0.5, 0.06); }, "k1");
  EXPECT_NE(m.find("Theorem 3.1 rates (3-19), (3-20): k1 = 1e+308 is invalid"), std::string::npos) << m;
  EXPECT_NE(m.find("lambda_s = 2 min(k1, k2 - c) (3-20) is finite"), std::string::npos) << m;
  EXPECT_NE(m.find("give lambda_s = inf"), std::string::npos) << m;
  m = message_of([] { Thm31RatesFromGains(1.7e308, 1e308, 0.0, 0.06); }, "k2");  // k2 - c sets the min
  EXPECT_NE(m.find("k2 = 1e+308 is invalid"), std::string::npos) << m;
  m = message_of([] { Thm21RatesFromGains(1e308, 1.5e308, 1.2e308, 0.1, 0.1); }, "k1");
  EXPECT_NE(m.find("lambda_s = 2 min(k1, k2, k3) (2-39) is finite"), std::string::npos) << m;
  // The largest gains with a finite rate still give it.
  const double largest = std::numeric_limits<double>::max() / 2.0;
  EXPECT_EQ(Thm31RatesFromGains(largest, 1e308, 0.0, 0.06).lambda_s, std::numeric_limits<double>::max());
  EXPECT_EQ(Thm21RatesFromGains(largest, 1e308, 1e308, 0.0, 0.1).lambda_s, std::numeric_limits<double>::max());
}

TEST(Thm31MinFeedbackDwell, MatchesHandValue) {
  // (3-16): ln(0.2025/1e-4)/5 = 7.6133249795406395/5 = 1.5226649959081279
  EXPECT_NEAR(Thm31MinFeedbackDwell(5.0, 1e-4, 0.2025), 1.5226649959081279, Tol(1.5226649959081279));
}

TEST(Thm31MaxLossOfFeedbackDwell, MatchesHandValue) {
  // (3-17): d^2/(2 lambda_u) = 0.0036/4 = 0.0009; 0.5 ln(0.2034/0.001) = 2.6575872418072298
  EXPECT_NEAR(Thm31MaxLossOfFeedbackDwell(2.0, 0.06, 0.2025, 1e-4), 2.6575872418072298, Tol(2.6575872418072298));
}

TEST(Rem31MaxLossOfFeedbackDwell, MatchesHandValue) {
  // Section 3.7 numbers: (sqrt(0.14^2 - 2(0.0098 - 0.405)) - 0.14)/0.035
  //   = (sqrt(0.0196 + 0.7904) - 0.14)/0.035 = (0.9 - 0.14)/0.035 = 21.714285714285714
  EXPECT_NEAR(Rem31MaxLossOfFeedbackDwell(0.035, 0.405, 0.0098, 0.14), 21.714285714285714, Tol(21.714285714285714));
}

TEST(Rem31MaxLossOfFeedbackDwell, SolvesTheQuadraticOfTheRemark) {
  // V(tau) = 1/2 d^2 tau^2 + d ||e2|| tau + V(t_u) reaches V_M at the returned tau.
  Inputs in(31);
  for (int i = 0; i < kLawSamples; ++i) {
    const double d_bar = in.LogUniform(1e-3, 1.0);
    const double V_M = in.LogUniform(1e-3, 10.0);
    const double V = in.Uniform(0.0, 0.99) * V_M;
    const double e2 = in.Uniform(0.0, 1.0) * std::sqrt(2.0 * V);
    const double tau = Rem31MaxLossOfFeedbackDwell(d_bar, V_M, V, e2);
    const double reached = 0.5 * d_bar * d_bar * tau * tau + d_bar * e2 * tau + V;
    ASSERT_NEAR(reached, V_M, 1e-12 * V_M) << "d_bar=" << d_bar << " V_M=" << V_M << " V=" << V << " e2=" << e2;
  }
}

TEST(Rem31MaxLossOfFeedbackDwell, SpecialCases) {
  EXPECT_EQ(Rem31MaxLossOfFeedbackDwell(0.0, 0.405, 0.0098, 0.14), kUnbounded);  // no disturbance: no growth
  EXPECT_EQ(Rem31MaxLossOfFeedbackDwell(0.0, 0.405, 0.405, 0.14), 0.0);          // no headroom
  EXPECT_EQ(Rem31MaxLossOfFeedbackDwell(0.035, 0.405, 0.405, 0.14), 0.0);        // no headroom
  // e2 = 0 (headroom 0): the Remark's root (sqrt(0 - 0) - 0)/d = 0. V_sigma = V_M
  // with e2 = 0 is a valid state (all of V in the tracking error e1).
  EXPECT_EQ(Rem31MaxLossOfFeedbackDwell(0.035, 0.405, 0.405, 0.0), 0.0);
  // e2 = 0 with headroom: sqrt(2 (V_M - V))/d = sqrt(2 * 0.08)/0.04 = 0.4/0.04 = 10
  EXPECT_NEAR(Rem31MaxLossOfFeedbackDwell(0.04, 0.1, 0.02, 0.0), 10.0, Tol(10.0));
}

TEST(Sec45RatesFromGains, MatchesHandValues) {
  // Section 4.6: k = 0.4, k_etilde = 4, c = 0, d_bar = 0.05.
  const Thm41Rates r = Sec45RatesFromGains(0.4, 4.0, 0.0, 0.05);
  EXPECT_EQ(r.lambda_s, 0.4);                   // k
  EXPECT_EQ(r.lambda_etilde, 4.0);              // k_etilde - c = 4 - 0
  EXPECT_EQ(r.lambda_u, 0.5);                   // c + 1/2
  EXPECT_NEAR(r.delta, 0.00125, Tol(0.00125));  // 0.5 * 0.05^2 = 0.00125
  const Thm41Rates r2 = Sec45RatesFromGains(1.0, 3.0, 0.75, 0.1);
  EXPECT_EQ(r2.lambda_etilde, 2.25);  // 3 - 0.75
  EXPECT_EQ(r2.lambda_u, 1.25);       // 0.75 + 0.5
}

TEST(Thm41MinFeedbackDwell, MatchesHandValue) {
  // (4-10): -(1/min(0.4, 4)) ln(0.14/(0.9 + 0.9)) = ln(12.857142857142857)/0.4
  //   = 2.5538995212749518/0.4 = 6.3847488031873794
  EXPECT_NEAR(Thm41MinFeedbackDwell(0.4, 4.0, 0.14, 0.9, 0.9), 6.3847488031873794, Tol(6.3847488031873794));
  // the min picks lambda_etilde when it is smaller: ln(1.8/0.14)/0.2 = 12.769497606374759
  EXPECT_NEAR(Thm41MinFeedbackDwell(4.0, 0.2, 0.14, 0.9, 0.9), 12.769497606374759, Tol(12.769497606374759));
  EXPECT_EQ(Thm41MinFeedbackDwell(0.4, 4.0, 0.14, 0.1, 0.03), 0.0);  // 0.13 < 0.14 already
}

// Rates and exit state for the Chapter 4 hand values: kappa = delta/lambda_u = 0.02/0.5 = 0.04.
constexpr Thm41Rates kRatesA{1.0, 2.0, 0.5, 0.02};
constexpr Thm41ExitState kExitA{1.0, 0.3, 0.1};

TEST(Thm41ErrorBound, MatchesHandValue) {
  // (4-14)+(4-15), kappa = 0.04, tau = 1:
  //   ||etilde||^2 <= 0.01 e^{1} + 0.04 (e^{1} - 1) = 0.05 e - 0.04 = 0.095914091422952262
  //   0.3 e^{-1} + sqrt(0.095914091422952) = 0.110363832351433 + 0.309700002297307 = 0.42006383464874018
  EXPECT_NEAR(Thm41ErrorBound(kRatesA, kExitA, 1.0), 0.42006383464874018, Tol(0.42006383464874018));
  EXPECT_NEAR(Thm41ErrorBound(kRatesA, kExitA, 0.0), 0.4, Tol(0.4));  // 0.3 + 0.1 at the exit
}

TEST(Rem41MaxLossOfFeedbackDwell, MatchesHandValue) {
  // (1/(2 * 0.5)) ln(((1 - 0.3)^2 + 0.04)/(0.1^2 + 0.04)) = ln(0.53/0.05) = ln(10.6) = 2.3608540011180215
  EXPECT_NEAR(Rem41MaxLossOfFeedbackDwell(0.5, 0.02, kExitA), 2.3608540011180215, Tol(2.3608540011180215));
}

TEST(Thm41ResetMapMaxLossOfFeedbackDwell, MatchesHandValue) {
  // (1/(2 * 0.5)) ln((1^2 + 0.04)/(0.1^2 + 0.04)) = ln(1.04/0.05) = ln(20.8) = 3.0349529867072723
  EXPECT_NEAR(Thm41ResetMapMaxLossOfFeedbackDwell(0.5, 0.02, 1.0, 0.1), 3.0349529867072723, Tol(3.0349529867072723));
  // after a reset etilde(t_u) = 0: ln((1 + 0.04)/0.04) = ln(26) = 3.2580965380214821
  EXPECT_NEAR(Thm41ResetMapMaxLossOfFeedbackDwell(0.5, 0.02, 1.0, 0.0), 3.2580965380214821, Tol(3.2580965380214821));
}

TEST(Thm41MaxLossOfFeedbackDwell, MatchesIndependentRoot) {
  // First tau with 0.3 e^{-tau} + sqrt(0.05 e^{tau} - 0.04) = 1, found by scanning
  // and bisecting in 50-digit arithmetic: 3.0062102189302447.
  EXPECT_NEAR(Thm41MaxLossOfFeedbackDwell(kRatesA, kExitA), 3.0062102189302447, Tol(3.0062102189302447));
  // ehat_exit = 0.7 > e_M/2: first tau with 0.7 e^{-tau} + sqrt(0.05 e^{tau} - 0.04) = 1: 2.9643141113595809.
  EXPECT_NEAR(Thm41MaxLossOfFeedbackDwell(kRatesA, {1.0, 0.7, 0.1}), 2.9643141113595809, Tol(2.9643141113595809));
}

TEST(Thm41MaxLossOfFeedbackDwell, EqualsResetMapFormWhenEhatIsZero) {
  // ehat(t_u) = 0: (4-11) reduces to the reset-map closed form, ln(20.8) = 3.0349529867072723.
  EXPECT_NEAR(Thm41MaxLossOfFeedbackDwell(kRatesA, {1.0, 0.0, 0.1}), 3.0349529867072723, Tol(3.0349529867072723));
  Inputs in(410);
  for (int i = 0; i < kLawSamples; ++i) {
    const Thm41Rates rates{in.LogUniform(1e-2, 10.0), 1.0, in.LogUniform(1e-2, 10.0), in.LogUniform(1e-4, 1.0)};
    const double e_M = in.LogUniform(1e-2, 10.0);
    const double etilde = in.Uniform(0.0, 1.0) * e_M;
    const double reset = Thm41ResetMapMaxLossOfFeedbackDwell(rates.lambda_u, rates.delta, e_M, etilde);
    ASSERT_NEAR(Thm41MaxLossOfFeedbackDwell(rates, {e_M, 0.0, etilde}), reset, Tol(reset));
  }
}

TEST(Rem42MaxLossOfFeedbackDwell, MatchesHandValue) {
  // (e_M - ehat - etilde)/d = (0.9 - 0.14 - 0.07)/0.05 = 0.69/0.05 = 13.8
  EXPECT_NEAR(Rem42MaxLossOfFeedbackDwell(0.05, {0.9, 0.14, 0.07}), 13.8, Tol(13.8));
  EXPECT_EQ(Rem42MaxLossOfFeedbackDwell(0.0, {0.9, 0.14, 0.07}), kUnbounded);  // no disturbance
  EXPECT_EQ(Rem42MaxLossOfFeedbackDwell(0.05, {0.9, 0.5, 0.4}), 0.0);          // no headroom
}

TEST(Thm51RelayMaxLossOfFeedbackDwell, MatchesHandValue) {
  // (5-15): (1/0.5) ln((0.02 + 0.01/0.5)/(0.01/0.5)) = 2 ln 2 = 1.3862943611198906
  EXPECT_NEAR(Thm51RelayMaxLossOfFeedbackDwell(0.5, 0.01, 0.02), 1.3862943611198906, Tol(1.3862943611198906));
  // lambda = 0: V_bound/delta = 0.02/0.01 = 2
  EXPECT_NEAR(Thm51RelayMaxLossOfFeedbackDwell(0.0, 0.01, 0.02), 2.0, Tol(2.0));
  EXPECT_EQ(Thm51RelayMaxLossOfFeedbackDwell(0.5, 0.0, 0.02), kUnbounded);  // nothing drives V_r away from 0
}

TEST(Thm52ExplorerMaxTimeBetweenUpdates, MatchesHandValue) {
  // (5-18): delta/lambda = 0.0067/0.1 = 0.067; (1/0.1) ln((0.4 + 0.067)/(0.2 + 0.067))
  //   = 10 ln(0.467/0.267) = 10 * 0.55908059926864778 = 5.5908059926864778
  EXPECT_NEAR(Thm52ExplorerMaxTimeBetweenUpdates(0.1, 0.0067, 0.4, 0.2), 5.5908059926864778, Tol(5.5908059926864778));
}

TEST(Rem51ExplorerMaxTimeBetweenUpdates, MatchesHandValue) {
  // (V_eM - V_rI)/delta = (0.4 - 0.2)/0.0067 = 29.850746268656716
  EXPECT_NEAR(Rem51ExplorerMaxTimeBetweenUpdates(0.0067, 0.4, 0.2), 29.850746268656716, Tol(29.850746268656716));
}

TEST(Thm54MinExplorerGain, MatchesHandValue) {
  // (5-22): -(1/30) ln((0.5 + 0.2 - 0.4)/0.5) = -(1/30) ln(0.6) = 0.51082562376599068/30 = 0.017027520792199689
  EXPECT_NEAR(Thm54MinExplorerGain(30.0, 0.5, 0.2, 0.4), 0.017027520792199689, Tol(0.017027520792199689));
  EXPECT_EQ(Thm54MinExplorerGain(30.0, 0.5, 0.4, 0.4), 0.0);  // V_eM = V_rI: ln(1) = 0, any gain
}

TEST(Thm53LimitOfEstimatedTrackingValue, IsTheFixedPointOfTheCycleWithTheSignCorrected) {
  // §5.5, V = ||.||: (0.4 - 0.2)/(1 - e^{-0.18 * 30}) = 0.2/(1 - 0.0045165809426126675) = 0.200907414600012.
  const double limit = Thm53LimitOfEstimatedTrackingValue(0.18, 30.0, 0.4, 0.2);
  EXPECT_NEAR(limit, 0.200907414600012, 1e-15);
  // The printed (V_rI - V_eM)/(1 - e^{-λΔt}) is its negative: no bound on a norm.
  EXPECT_LT((0.2 - 0.4) / (1.0 - std::exp(-0.18 * 30.0)), 0.0);
  // Iterating the cycle's bound V <- V e^{-λΔt} + V_eM - V_rI (Theorem 5.3's proof) from above
  // and from below lands on it.
  for (double V : {0.0, 5.0}) {
    for (int cycle = 0; cycle < 50; ++cycle) V = V * std::exp(-0.18 * 30.0) + (0.4 - 0.2);
    EXPECT_NEAR(V, limit, 1e-14);
  }
}

TEST(Thm54LeastTrackingBound, Section55NeedsAnEeMOfAtLeast0601) {
  // The text gives no e_e,M. With V = ||.||, lambda_e^a = 0.18 and Delta t_e^u = 30 s, (5-22) holds
  // for e_e,M >= 0.4 + 0.200907 = 0.600907 m, i.e. 0.601 m.
  const double least = Thm54LeastTrackingBound(0.18, 30.0, 0.4, 0.2);
  EXPECT_NEAR(least, 0.601, 5e-4);
  EXPECT_NEAR(least, 0.600907414600012, 1e-15);
  // At that e_e,M the least gain of (5-22) is lambda_e^a itself; above it less is needed, below it more.
  EXPECT_NEAR(Thm54MinExplorerGain(30.0, least - 0.4, 0.2, 0.4), 0.18, 1e-12);
  EXPECT_LT(Thm54MinExplorerGain(30.0, 0.61 - 0.4, 0.2, 0.4), 0.18);
  EXPECT_GT(Thm54MinExplorerGain(30.0, 0.6005 - 0.4, 0.2, 0.4), 0.18);
}

TEST(CheckThm54GainRule, PassesAtOrAboveTheLeastGainAndNamesTheShortfallBelow) {
  EXPECT_EQ(CheckThm54GainRule(0.18, 30.0, 0.21, 0.2, 0.4), "");  // e_e,M = 0.61 m
  EXPECT_EQ(CheckThm54GainRule(0.0171, 30.0, 0.5, 0.2, 0.4), "");  // the least is 0.0170275
  EXPECT_EQ(CheckThm54GainRule(0.18, 30.0, 0.2005, 0.2, 0.4),  // e_e,M = 0.6005 m < 0.6009 m
            "Theorem 5.4 (5-22): lambda_e_a = 0.18 is too small; expected >= 0.19979871424355292 = -(1/30) "
            "ln((0.2005 + 0.2 - 0.4)/0.2005)");
  EXPECT_THROW(CheckThm54GainRule(0.18, 30.0, 0.2, 0.2, 0.4), std::invalid_argument);  // e_e,M = 0.6: W = V_eM - V_rI
  EXPECT_THROW(CheckThm54GainRule(kNaN, 30.0, 0.5, 0.2, 0.4), std::invalid_argument);
}

// ===========================================================================
// 2. Limits
// ===========================================================================

TEST(Limits, MaxDwellAffineGrowthTendsToRemark51AsRateVanishes) {
  // Section 5.5 numbers: delta = 0.0067, V_eM = 0.4, V_rI = 0.2, R = V_eM - V_rI = 0.2.
  const double delta = 0.0067, V_eM = 0.4, V_rI = 0.2;
  const double limit = Rem51ExplorerMaxTimeBetweenUpdates(delta, V_eM, V_rI);
  // rate = 0 is the L'Hopital limit itself, bit for bit.
  EXPECT_EQ(MaxDwellAffineGrowth(0.0, delta, V_eM, V_rI), limit);
  EXPECT_EQ(Thm52ExplorerMaxTimeBetweenUpdates(0.0, delta, V_eM, V_rI), limit);
  // Expanding ln(1 + x)/r, x = r R/(r V0 + delta): f(r) = R/delta - r (R V0 + R^2/2)/delta^2 + O(r^2),
  // so the error shrinks like r with slope (0.2 * 0.2 + 0.02)/0.0067^2 = 0.06/4.489e-5 = 1336.6 s^2.
  const double slope = (0.2 * 0.2 + 0.5 * 0.2 * 0.2) / (delta * delta);
  double previous_error = kInf;
  for (const double rate : {1e-2, 1e-4, 1e-6, 1e-9}) {
    SCOPED_TRACE(rate);
    const double general = MaxDwellAffineGrowth(rate, delta, V_eM, V_rI);
    const double thm52 = Thm52ExplorerMaxTimeBetweenUpdates(rate, delta, V_eM, V_rI);
    EXPECT_EQ(general, thm52);
    const double error = limit - general;
    EXPECT_GT(error, 0.0);  // growth with rate > 0 always leaves less time
    EXPECT_LT(error, previous_error);
    if (rate <= 1e-4) {
      EXPECT_NEAR(error / rate, slope, 0.01 * slope);  // first order in rate
    }
    previous_error = error;
  }
  EXPECT_LT(previous_error, 2e-6);  // rate = 1e-9: within 1336.6 * 1e-9 s of the limit
}

TEST(Limits, AffineGrowthBoundIsContinuousAtZeroRate) {
  const double at_zero = AffineGrowthBound(0.0, 0.0067, 0.2, 30.0);  // 0.401
  double previous_error = kInf;
  for (const double rate : {1e-2, 1e-4, 1e-6, 1e-9}) {
    const double error = AffineGrowthBound(rate, 0.0067, 0.2, 30.0) - at_zero;
    EXPECT_GT(error, 0.0);
    EXPECT_LT(error, previous_error);
    previous_error = error;
  }
  EXPECT_LT(previous_error, 1e-7);
}

TEST(Laws, AffineGrowthBoundInvertsMaxDwell) {
  // The bound started at V0 reaches exactly `bound` after the maximum dwell.
  Inputs in(20);
  for (int i = 0; i < kLawSamples; ++i) {
    const double rate = i % 10 == 0 ? 0.0 : in.LogUniform(1e-4, 10.0);
    const double drift = in.LogUniform(1e-4, 1.0);
    const double bound = in.LogUniform(1e-3, 10.0);
    const double V0 = in.Uniform(0.0, 0.999) * bound;
    const double t = MaxDwellAffineGrowth(rate, drift, bound, V0);
    ASSERT_NEAR(AffineGrowthBound(rate, drift, V0, t), bound, 1e-11 * bound)
        << "rate=" << rate << " drift=" << drift << " bound=" << bound << " V0=" << V0;
  }
}

TEST(Laws, MinDwellReachesTheThreshold) {
  Inputs in(21);
  for (int i = 0; i < kLawSamples; ++i) {
    const double rate = in.LogUniform(1e-3, 100.0);
    const double threshold = in.LogUniform(1e-6, 1.0);
    const double V0 = threshold * in.LogUniform(1.0001, 1e6);
    const double t = MinDwellExponentialDecay(rate, threshold, V0);
    ASSERT_NEAR(V0 * std::exp(-rate * t), threshold, 1e-12 * threshold);
  }
}

// ===========================================================================
// 3. Monotonicity laws
// ===========================================================================

/// A pair a < b drawn log-uniformly in [lo, hi], a <= b (1 + 1e-3) at least apart.
std::pair<double, double> OrderedPair(Inputs& in, double lo, double hi) {
  double a = in.LogUniform(lo, hi), b = in.LogUniform(lo, hi);
  if (a > b) std::swap(a, b);
  if (b < a * 1.001) b = a * 1.001;
  return {a, b};
}

TEST(Monotonicity, MaxDwellGrowsWithTheBoundAndShrinksWithTheExitValue) {
  Inputs in(30);
  for (int i = 0; i < kLawSamples; ++i) {
    const double lambda_u = in.LogUniform(1e-3, 10.0);
    const double drift = in.LogUniform(1e-5, 1.0);
    const double d_bar = std::sqrt(2.0 * drift);
    const auto [V_M_small, V_M_large] = OrderedPair(in, 1e-3, 10.0);
    const double V_exit = in.Uniform(0.0, 0.99) * V_M_small;
    SCOPED_TRACE(testing::Message() << "lambda_u=" << lambda_u << " drift=" << drift << " V_M=" << V_M_small
                                    << "," << V_M_large << " V_exit=" << V_exit);
    // Grows with V_M (strictly: more room to grow into).
    ASSERT_LT(MaxDwellAffineGrowth(lambda_u, drift, V_M_small, V_exit),
              MaxDwellAffineGrowth(lambda_u, drift, V_M_large, V_exit));
    ASSERT_LT(Thm21MaxLossOfVisibilityDwell(lambda_u, drift, V_M_small, V_exit),
              Thm21MaxLossOfVisibilityDwell(lambda_u, drift, V_M_large, V_exit));
    ASSERT_LT(Thm31MaxLossOfFeedbackDwell(lambda_u, d_bar, V_M_small, V_exit),
              Thm31MaxLossOfFeedbackDwell(lambda_u, d_bar, V_M_large, V_exit));
    ASSERT_LT(Thm52ExplorerMaxTimeBetweenUpdates(lambda_u, drift, V_M_small, V_exit),
              Thm52ExplorerMaxTimeBetweenUpdates(lambda_u, drift, V_M_large, V_exit));
    ASSERT_LT(Rem51ExplorerMaxTimeBetweenUpdates(drift, V_M_small, V_exit),
              Rem51ExplorerMaxTimeBetweenUpdates(drift, V_M_large, V_exit));
    ASSERT_LT(Thm51RelayMaxLossOfFeedbackDwell(lambda_u, drift, V_M_small),
              Thm51RelayMaxLossOfFeedbackDwell(lambda_u, drift, V_M_large));
    // Shrinks with the value at exit (strictly: less room left).
    const auto [V_lo, V_hi] = OrderedPair(in, 1e-3 * V_M_small, 0.99 * V_M_small);
    ASSERT_GT(MaxDwellAffineGrowth(lambda_u, drift, V_M_small, V_lo),
              MaxDwellAffineGrowth(lambda_u, drift, V_M_small, V_hi));
    ASSERT_GT(Thm21MaxLossOfVisibilityDwell(lambda_u, drift, V_M_small, V_lo),
              Thm21MaxLossOfVisibilityDwell(lambda_u, drift, V_M_small, V_hi));
    ASSERT_GT(Thm31MaxLossOfFeedbackDwell(lambda_u, d_bar, V_M_small, V_lo),
              Thm31MaxLossOfFeedbackDwell(lambda_u, d_bar, V_M_small, V_hi));
    ASSERT_GT(Thm52ExplorerMaxTimeBetweenUpdates(lambda_u, drift, V_M_small, V_lo),
              Thm52ExplorerMaxTimeBetweenUpdates(lambda_u, drift, V_M_small, V_hi));
    ASSERT_GT(Rem51ExplorerMaxTimeBetweenUpdates(drift, V_M_small, V_lo),
              Rem51ExplorerMaxTimeBetweenUpdates(drift, V_M_small, V_hi));
  }
}

TEST(Monotonicity, Remark31GrowsWithVMAndShrinksWithExitStateAndE2) {
  Inputs in(31);
  for (int i = 0; i < kLawSamples; ++i) {
    const double d_bar = in.LogUniform(1e-3, 1.0);
    const auto [V_M_small, V_M_large] = OrderedPair(in, 1e-3, 10.0);
    const auto [V_lo, V_hi] = OrderedPair(in, 1e-3 * V_M_small, 0.99 * V_M_small);
    const double e2 = in.Uniform(0.0, 1.0) * std::sqrt(2.0 * V_lo);
    const auto [e2_lo, e2_hi] = OrderedPair(in, 1e-4, 1.0);
    SCOPED_TRACE(testing::Message() << "d_bar=" << d_bar << " V_M=" << V_M_small << "," << V_M_large << " V=" << V_lo
                                    << "," << V_hi << " e2=" << e2);
    ASSERT_LT(Rem31MaxLossOfFeedbackDwell(d_bar, V_M_small, V_lo, e2), Rem31MaxLossOfFeedbackDwell(d_bar, V_M_large, V_lo, e2));
    ASSERT_GT(Rem31MaxLossOfFeedbackDwell(d_bar, V_M_small, V_lo, e2), Rem31MaxLossOfFeedbackDwell(d_bar, V_M_small, V_hi, e2));
    ASSERT_GT(Rem31MaxLossOfFeedbackDwell(d_bar, V_M_small, V_lo, e2_lo),
              Rem31MaxLossOfFeedbackDwell(d_bar, V_M_small, V_lo, e2_hi));
  }
}

TEST(Monotonicity, MinDwellGrowsAsTheThresholdShrinks) {
  Inputs in(32);
  for (int i = 0; i < kLawSamples; ++i) {
    const double lambda_s = in.LogUniform(1e-3, 100.0);
    const double V_entry = in.LogUniform(1e-3, 10.0);
    const auto [V_T_small, V_T_large] = OrderedPair(in, 1e-6 * V_entry, 0.99 * V_entry);
    SCOPED_TRACE(testing::Message() << "lambda_s=" << lambda_s << " V_entry=" << V_entry << " V_T=" << V_T_small << ","
                                    << V_T_large);
    ASSERT_GT(MinDwellExponentialDecay(lambda_s, V_T_small, V_entry), MinDwellExponentialDecay(lambda_s, V_T_large, V_entry));
    ASSERT_GT(Thm21MinVisibilityDwell(lambda_s, V_T_small, V_entry), Thm21MinVisibilityDwell(lambda_s, V_T_large, V_entry));
    ASSERT_GT(Thm31MinFeedbackDwell(lambda_s, V_T_small, V_entry), Thm31MinFeedbackDwell(lambda_s, V_T_large, V_entry));
    // (4-10) in ehat_T, with ||e(t_a)|| + ||etilde(t_a)|| = V_entry standing in for the entry error.
    const double lambda_etilde = in.LogUniform(1e-3, 100.0);
    const double e_entry = in.Uniform(0.0, 1.0) * V_entry;
    ASSERT_GT(Thm41MinFeedbackDwell(lambda_s, lambda_etilde, V_T_small, e_entry, V_entry - e_entry),
              Thm41MinFeedbackDwell(lambda_s, lambda_etilde, V_T_large, e_entry, V_entry - e_entry));
    // And never negative, also when the entry is already below the threshold.
    ASSERT_EQ(Thm31MinFeedbackDwell(lambda_s, V_entry * 1.5, V_entry), 0.0);
  }
}

/// Where ehat(t_u) lies relative to e_M/2: the theorem asks e_M >= 2 ehat_T, so
/// ehat(t_u) <= e_M/2 in its regime; larger values are valid inputs as well.
enum class EhatRegime { kAtMostHalf, kAboveHalf };

/// A random Chapter 4 exit state with ehat_exit + etilde_exit < e_M.
Thm41ExitState RandomExit(Inputs& in, EhatRegime regime) {
  const double e_M = in.LogUniform(1e-2, 10.0);
  const double ehat = (regime == EhatRegime::kAboveHalf ? in.Uniform(0.5, 0.98) : in.Uniform(0.0, 0.5)) * e_M;
  const double etilde = in.Uniform(0.0, 0.999) * (e_M - ehat);
  return {e_M, ehat, etilde};
}

Thm41Rates RandomRates41(Inputs& in) {
  return {in.LogUniform(1e-2, 10.0), in.LogUniform(1e-2, 10.0), in.LogUniform(1e-2, 10.0), in.LogUniform(1e-5, 1.0)};
}

testing::Message Describe(const Thm41Rates& r, const Thm41ExitState& x) {
  testing::Message m;
  m << std::setprecision(17) << "rates {" << r.lambda_s << ", " << r.lambda_etilde << ", " << r.lambda_u << ", "
    << r.delta << "} exit {" << x.e_M << ", " << x.ehat_norm_at_exit << ", " << x.etilde_norm_at_exit << "}";
  return m;
}

/// Theorem 4.1's root, or a test failure naming the inputs if it throws.
std::optional<double> Thm41OrFail(const Thm41Rates& r, const Thm41ExitState& x) {
  try {
    return Thm41MaxLossOfFeedbackDwell(r, x);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "valid inputs " << Describe(r, x) << " threw: " << e.what();
    return std::nullopt;
  }
}

TEST(Monotonicity, Chapter4ClosedFormsGrowWithEMAndShrinkWithTheExitErrors) {
  Inputs in(40);
  for (int i = 0; i < kLawSamples; ++i) {
    const Thm41Rates r = RandomRates41(in);
    const Thm41ExitState x = RandomExit(in, i % 2 == 0 ? EhatRegime::kAtMostHalf : EhatRegime::kAboveHalf);
    const double d_bar = std::sqrt(2.0 * r.delta);
    SCOPED_TRACE(Describe(r, x));
    const Thm41ExitState wider{x.e_M * in.Uniform(1.01, 3.0), x.ehat_norm_at_exit, x.etilde_norm_at_exit};
    const double step = 0.5 * (x.e_M - x.ehat_norm_at_exit - x.etilde_norm_at_exit);  // keeps the sum <= e_M
    const Thm41ExitState more_ehat{x.e_M, x.ehat_norm_at_exit + step, x.etilde_norm_at_exit};
    const Thm41ExitState more_etilde{x.e_M, x.ehat_norm_at_exit, x.etilde_norm_at_exit + step};

    ASSERT_LT(Rem41MaxLossOfFeedbackDwell(r.lambda_u, r.delta, x), Rem41MaxLossOfFeedbackDwell(r.lambda_u, r.delta, wider));
    ASSERT_LT(Rem42MaxLossOfFeedbackDwell(d_bar, x), Rem42MaxLossOfFeedbackDwell(d_bar, wider));
    ASSERT_LT(Thm41ResetMapMaxLossOfFeedbackDwell(r.lambda_u, r.delta, x.e_M, x.etilde_norm_at_exit),
              Thm41ResetMapMaxLossOfFeedbackDwell(r.lambda_u, r.delta, wider.e_M, x.etilde_norm_at_exit));

    ASSERT_GT(Rem41MaxLossOfFeedbackDwell(r.lambda_u, r.delta, x), Rem41MaxLossOfFeedbackDwell(r.lambda_u, r.delta, more_ehat));
    ASSERT_GT(Rem42MaxLossOfFeedbackDwell(d_bar, x), Rem42MaxLossOfFeedbackDwell(d_bar, more_ehat));

    ASSERT_GT(Rem41MaxLossOfFeedbackDwell(r.lambda_u, r.delta, x),
              Rem41MaxLossOfFeedbackDwell(r.lambda_u, r.delta, more_etilde));
    ASSERT_GT(Rem42MaxLossOfFeedbackDwell(d_bar, x), Rem42MaxLossOfFeedbackDwell(d_bar, more_etilde));
    ASSERT_GT(Thm41ResetMapMaxLossOfFeedbackDwell(r.lambda_u, r.delta, x.e_M, x.etilde_norm_at_exit),
              Thm41ResetMapMaxLossOfFeedbackDwell(r.lambda_u, r.delta, x.e_M, more_etilde.etilde_norm_at_exit));
  }
}

/// (4-11) grows with e_M and shrinks with ehat(t_u) and etilde(t_u), staying in `regime`.
void ExpectTheorem41Monotone(EhatRegime regime, std::uint64_t seed) {
  Inputs in(seed);
  for (int i = 0; i < kLawSamples; ++i) {
    const Thm41Rates r = RandomRates41(in);
    const Thm41ExitState x = RandomExit(in, regime);
    SCOPED_TRACE(Describe(r, x));
    const Thm41ExitState wider{x.e_M * in.Uniform(1.01, 3.0), x.ehat_norm_at_exit, x.etilde_norm_at_exit};
    double step = 0.5 * (x.e_M - x.ehat_norm_at_exit - x.etilde_norm_at_exit);
    if (regime == EhatRegime::kAtMostHalf) step = std::min(step, 0.5 * (0.5 * x.e_M - x.ehat_norm_at_exit));
    const Thm41ExitState more_ehat{x.e_M, x.ehat_norm_at_exit + step, x.etilde_norm_at_exit};
    const Thm41ExitState more_etilde{x.e_M, x.ehat_norm_at_exit, x.etilde_norm_at_exit + step};
    const auto base = Thm41OrFail(r, x);
    const auto with_wider = Thm41OrFail(r, wider);
    const auto with_more_ehat = Thm41OrFail(r, more_ehat);
    const auto with_more_etilde = Thm41OrFail(r, more_etilde);
    ASSERT_TRUE(base && with_wider && with_more_ehat && with_more_etilde);
    ASSERT_LT(*base, *with_wider);
    ASSERT_GT(*base, *with_more_etilde);
    // ehat's share of the bound decays like e^{-lambda_s tau}; when lambda_s tau is
    // large its effect on the root is below the root's last bits, so here the law
    // allows 8 ulp (strictness in ehat is checked on the closed forms above).
    ASSERT_GE(*base, *with_more_ehat * (1.0 - 8.0 * std::numeric_limits<double>::epsilon()));
  }
}

TEST(Monotonicity, Theorem41GrowsWithEMAndShrinksWithTheExitErrors) {
  ExpectTheorem41Monotone(EhatRegime::kAtMostHalf, 43);
}

TEST(Monotonicity, Theorem41GrowsWithEMAndShrinksWithTheExitErrorsWhenEhatExceedsHalfEM) {
  ExpectTheorem41Monotone(EhatRegime::kAboveHalf, 44);
}

// ===========================================================================
// 4. Theorem 4.1's root: bracketed, and the first crossing of e_M
// ===========================================================================

/// Checks the (4-11) root for one case: Remark 4.1 <= root <= reset-map form,
/// the bound equals e_M at the root and is below e_M at every earlier sample.
/// Returns false (after reporting) on the first failure.
bool ExpectFirstCrossing(const Thm41Rates& r, const Thm41ExitState& x, int samples) {
  SCOPED_TRACE(Describe(r, x));
  const auto root = Thm41OrFail(r, x);
  if (!root) return false;
  const double lower = Rem41MaxLossOfFeedbackDwell(r.lambda_u, r.delta, x);
  const double upper = Thm41ResetMapMaxLossOfFeedbackDwell(r.lambda_u, r.delta, x.e_M, x.etilde_norm_at_exit);
  EXPECT_LE(lower, *root);
  EXPECT_LE(*root, upper);
  EXPECT_NEAR(Thm41ErrorBound(r, x, *root), x.e_M, 1e-9 * x.e_M);
  for (int k = 0; k < samples; ++k) {
    const double t = *root * k / samples;
    const double bound = Thm41ErrorBound(r, x, t);
    if (!(bound < x.e_M)) {
      ADD_FAILURE() << std::setprecision(17) << "the bound reaches e_M = " << x.e_M << " already at t = " << t
                    << " (bound " << bound << "), before the returned root " << *root << "; Remark 4.1 gives " << lower;
      return false;
    }
  }
  return !testing::Test::HasFailure();
}

TEST(Thm41Root, IsTheFirstCrossingWhenEhatAtMostHalfEM) {
  Inputs in(41);
  for (int i = 0; i < 500; ++i) {
    if (!ExpectFirstCrossing(RandomRates41(in), RandomExit(in, EhatRegime::kAtMostHalf), 2000)) return;
  }
}

TEST(Thm41Root, IsTheFirstCrossingWhenEhatExceedsHalfEM) {
  Inputs in(42);
  for (int i = 0; i < 500; ++i) {
    if (!ExpectFirstCrossing(RandomRates41(in), RandomExit(in, EhatRegime::kAboveHalf), 2000)) return;
  }
}

TEST(Thm41Root, IsTheFirstCrossingWhenTheBoundCrossesEMThreeTimes) {
  // Slow ehat decay is outrun at first by the etilde bound, then ehat's decay wins
  // for a while, then etilde wins for good: with lambda_s = 1, lambda_u = 0.01,
  // delta = 0.15 (kappa = 15), e_M = 1, ehat = 0.9, etilde = 0.099, the bound
  //   0.9 e^{-tau} + sqrt(0.009801 e^{0.02 tau} + 15 (e^{0.02 tau} - 1)) - 1
  // is -0.001 at 0, +1.6e-5 at 0.0017, +0.014 at 0.1, -0.053 at 0.5, -0.089 at 2,
  // +0.013 at 3 (50-digit arithmetic). Remark 4.1 gives 6.6e-4 s, the reset-map
  // form 3.195 s, so the bracket holds three roots. The first, by scanning and
  // bisection in 50-digit arithmetic, is 0.0016722804680451886.
  const Thm41Rates r{1.0, 1.0, 0.01, 0.15};
  const Thm41ExitState x{1.0, 0.9, 0.099};
  EXPECT_NEAR(Thm41MaxLossOfFeedbackDwell(r, x), 0.0016722804680451886, Tol(0.0016722804680451886));
  ExpectFirstCrossing(r, x, 20000);
}

// Three inputs found by the random laws above, kept as fixed regressions. Each
// reference is the first crossing found by scanning (1e5 steps up to the
// reset-map time) and bisecting in 50-digit arithmetic on the exact doubles.

TEST(Thm41Root, FirstCrossingFarBeforeALaterOne) {
  // Remark 4.1: 0.051986646665256342 s; reset-map form: 4.8130987197241619 s; the
  // bound first reaches e_M at 0.19213349245857028 s and again near the reset time.
  const Thm41Rates r{0.43153489204554157, 1.0, 0.10327002676114433, 0.25116081335339113};
  const Thm41ExitState x{2.0362135025900656, 1.8673139395627167, 0.047413886306588077};
  const auto root = Thm41OrFail(r, x);
  ASSERT_TRUE(root);
  EXPECT_NEAR(*root, 0.19213349245857028, Tol(0.19213349245857028));
  ExpectFirstCrossing(r, x, 20000);
}

TEST(Thm41Root, FirstCrossingAtTheEndOfTheRaisedBracket) {
  // ehat > e_M/2: raising the lower end by tau <- h2^{-1}(h1(tau)) converges to the
  // first root itself, 0.010274693388656144 s (Remark 4.1: 0.010110971989402064 s,
  // reset-map form 0.068008907767400292 s).
  const Thm41Rates r{0.23695488265878387, 1.0, 9.7472347703048428, 0.016776417912613788};
  const Thm41ExitState x{0.10092858343518361, 0.054771363052375552, 0.037966285312714142};
  const auto root = Thm41OrFail(r, x);
  ASSERT_TRUE(root);
  EXPECT_NEAR(*root, 0.010274693388656144, Tol(0.010274693388656144));
}

TEST(Thm41Root, FirstCrossingAtTheResetMapTimeWhenEhatHasDecayed) {
  // ehat <= e_M/2 with fast ehat decay: lambda_s * 4.998 = 47, so ehat e^{-lambda_s tau}
  // ~ 1e-21 at the reset-map time 4.9982586808264373 s and the first crossing is
  // that time to 1.6e-21 s (Remark 4.1: 4.4130048486923621 s).
  const Thm41Rates r{9.4548970542033697, 1.0, 0.36516946601706973, 0.00014195540827008018};
  const Thm41ExitState x{2.2944161741775209, 0.44153485001212039, 0.36930988667581316};
  const auto root = Thm41OrFail(r, x);
  ASSERT_TRUE(root);
  EXPECT_NEAR(*root, 4.9982586808264373, Tol(4.9982586808264373));
}

// ===========================================================================
// 5. Numbers the dissertation reports
// ===========================================================================

TEST(Dissertation, Section55ExplorerTimeBetweenUpdates) {
  // Section 5.5 prints d_bar_e = 0.0067, e_tilde_e,M = 0.4, e_tilde_r,I = 0.2 with
  // V_e_tilde = ||e_tilde_e|| (Section 5.4.2), so delta_e^u = d_bar_e and Remark 5.1
  // applies: 0.2/0.0067 = 29.850746268656716 s with the printed value ...
  EXPECT_NEAR(Rem51ExplorerMaxTimeBetweenUpdates(0.0067, 0.4, 0.2), 29.850746268656716, Tol(29.850746268656716));
  // ... and 0.2 * 150 = 30.0 s with d_bar_e = 1/150 (0.0067 is 1/150 rounded in
  // print). The dissertation reports Delta t_e^u <= 30.0 s, which matches 1/150.
  EXPECT_NEAR(Rem51ExplorerMaxTimeBetweenUpdates(1.0 / 150.0, 0.4, 0.2), 30.0, Tol(30.0));
}

TEST(Dissertation, Section46ResetMapMaxLossOfFeedbackDwell) {
  // Section 4.6 with the reset map: single integrator (Remark 4.2), d_bar = 0.05,
  // e_M = 0.9, ehat(t_u) = etilde(t_u) = 0: 0.9/0.05 = 18.00 s, as reported.
  EXPECT_NEAR(Rem42MaxLossOfFeedbackDwell(0.05, {0.9, 0.0, 0.0}), 18.0, Tol(18.0));
}

// ===========================================================================
// 6. Invalid inputs
// ===========================================================================

static_assert(std::is_base_of_v<std::invalid_argument, InvalidParameter>);

struct InvalidCase {
  std::string name;                 ///< test-name suffix
  std::function<void()> call;       ///< must throw
  std::string condition;            ///< expected in the message, e.g. "Theorem 3.1"
  std::string parameter;            ///< expected InvalidParameter::parameter()
  std::string shown;                ///< expected "parameter = value" text in the message
};

// Shown by gtest (and in ctest's test names) instead of the struct's bytes.
void PrintTo(const InvalidCase& c, std::ostream* os) { *os << c.name; }

class InvalidInput : public testing::TestWithParam<InvalidCase> {};

TEST_P(InvalidInput, ThrowsInvalidParameterNamingTheParameterAndValue) {
  const InvalidCase& c = GetParam();
  EXPECT_THROW(c.call(), std::invalid_argument);
  try {
    c.call();
  } catch (const InvalidParameter& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.parameter(), c.parameter) << what;
    EXPECT_NE(what.find(c.condition), std::string::npos) << what;
    EXPECT_NE(what.find(c.shown), std::string::npos) << "expected '" << c.shown << "' in: " << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
    return;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw something other than dwell::InvalidParameter: " << e.what();
    return;
  }
  ADD_FAILURE() << "did not throw";
}

const Thm41ExitState kExitOk{1.0, 0.3, 0.1};

std::vector<InvalidCase> InvalidCases() {
  return {
      // General shapes
      {"MinDecay_NegativeRate", [] { MinDwellExponentialDecay(-1.0, 1e-4, 0.2); }, "minimum dwell", "rate", "rate = -1"},
      {"MinDecay_ZeroRate", [] { MinDwellExponentialDecay(0.0, 1e-4, 0.2); }, "minimum dwell", "rate", "rate = 0"},
      {"MinDecay_NaNThreshold", [] { MinDwellExponentialDecay(1.0, kNaN, 0.2); }, "minimum dwell", "threshold", "threshold = nan"},
      {"MinDecay_NegativeStart", [] { MinDwellExponentialDecay(1.0, 1e-4, -0.5); }, "minimum dwell", "start_value", "start_value = -0.5"},
      {"MaxGrowth_NegativeRate", [] { MaxDwellAffineGrowth(-2.0, 0.1, 1.0, 0.5); }, "maximum dwell", "rate", "rate = -2"},
      {"MaxGrowth_InfDrift", [] { MaxDwellAffineGrowth(1.0, kInf, 1.0, 0.5); }, "maximum dwell", "drift", "drift = inf"},
      {"MaxGrowth_ZeroBound", [] { MaxDwellAffineGrowth(1.0, 0.1, 0.0, 0.0); }, "maximum dwell", "bound", "bound = 0"},
      {"MaxGrowth_StartAboveBound", [] { MaxDwellAffineGrowth(1.0, 0.1, 1.0, 2.0); }, "maximum dwell", "start_value", "start_value = 2"},
      {"GrowthBound_NegativeRate", [] { AffineGrowthBound(-1.0, 0.1, 0.5, 1.0); }, "(2-40)", "rate", "rate = -1"},
      {"GrowthBound_NaNStart", [] { AffineGrowthBound(1.0, 0.1, kNaN, 1.0); }, "(2-40)", "start_value", "start_value = nan"},
      {"GrowthBound_NegativeElapsed", [] { AffineGrowthBound(1.0, 0.1, 0.5, -1.0); }, "(2-40)", "elapsed_s", "elapsed_s = -1"},
      // Chapter 2
      {"Thm21Rates_ZeroK1", [] { Thm21RatesFromGains(0.0, 1.0, 1.0, 0.5, 0.1); }, "Theorem 2.1", "k1", "k1 = 0"},
      {"Thm21Rates_NegativeK2", [] { Thm21RatesFromGains(1.0, -0.8, 1.0, 0.5, 0.1); }, "Theorem 2.1", "k2", "k2 = -0.8"},
      {"Thm21Rates_ZeroK3", [] { Thm21RatesFromGains(1.0, 1.0, 0.0, 0.5, 0.1); }, "Theorem 2.1", "k3", "k3 = 0"},
      {"Thm21Bound_ZeroLambdaU", [] { Thm21WorstCaseBound(0.0, 0.1, 0.2, 1.0); }, "Theorem 2.1 (2-40)", "lambda_u", "lambda_u = 0"},
      {"Thm21Bound_NegativeEpsilon", [] { Thm21WorstCaseBound(1.0, -0.1, 0.2, 1.0); }, "Theorem 2.1 (2-40)", "epsilon", "epsilon = -0.1"},
      {"Thm21Bound_NegativeVExit", [] { Thm21WorstCaseBound(1.0, 0.1, -0.2, 1.0); }, "Theorem 2.1 (2-40)", "V_exit", "V_exit = -0.2"},
      {"Thm21Bound_NaNElapsed", [] { Thm21WorstCaseBound(1.0, 0.1, 0.2, kNaN); }, "Theorem 2.1 (2-40)", "elapsed_s", "elapsed_s = nan"},
      {"Thm21Rates_NegativeK3", [] { Thm21RatesFromGains(1.0, 1.0, -2.0, 0.5, 0.1); }, "Theorem 2.1", "k3", "k3 = -2"},
      {"Thm21Rates_NegativeC", [] { Thm21RatesFromGains(1.0, 1.0, 1.0, -1.0, 0.1); }, "Theorem 2.1", "c", "c = -1"},
      {"Thm21Rates_NaNDbar", [] { Thm21RatesFromGains(1.0, 1.0, 1.0, 0.5, kNaN); }, "Theorem 2.1", "d_bar", "d_bar = nan"},
      {"Thm21Min_NegativeRate", [] { Thm21MinVisibilityDwell(-1.0, 1e-4, 0.2); }, "Theorem 2.1 (2-35)", "lambda_s", "lambda_s = -1"},
      {"Thm21Min_ZeroVT", [] { Thm21MinVisibilityDwell(1.0, 0.0, 0.2); }, "Theorem 2.1 (2-35)", "V_T", "V_T = 0"},
      {"Thm21Min_InfVEntry", [] { Thm21MinVisibilityDwell(1.0, 1e-4, kInf); }, "Theorem 2.1 (2-35)", "V_entry", "V_entry = inf"},
      {"Thm21Max_ZeroLambdaU", [] { Thm21MaxLossOfVisibilityDwell(0.0, 0.1, 0.2, 0.1); }, "Theorem 2.1 (2-36)", "lambda_u", "lambda_u = 0"},
      {"Thm21Max_NegativeEpsilon", [] { Thm21MaxLossOfVisibilityDwell(1.0, -0.1, 0.2, 0.1); }, "Theorem 2.1 (2-36)", "epsilon", "epsilon = -0.1"},
      {"Thm21Max_NaNVM", [] { Thm21MaxLossOfVisibilityDwell(1.0, 0.1, kNaN, 0.1); }, "Theorem 2.1 (2-36)", "V_M", "V_M = nan"},
      {"Thm21Max_VExitAboveVM", [] { Thm21MaxLossOfVisibilityDwell(1.0, 0.1, 0.2, 0.3); }, "Theorem 2.1 (2-36)", "V_exit", "V_exit = 0.3"},
      // Chapter 3
      {"Thm31Rates_K2EqualsC", [] { Thm31RatesFromGains(1.0, 0.5, 0.5, 0.1); }, "Theorem 3.1", "k2", "k2 = 0.5"},
      {"Thm31Rates_K2BelowC", [] { Thm31RatesFromGains(1.0, 0.25, 0.5, 0.1); }, "Theorem 3.1", "k2", "k2 = 0.25"},
      {"Thm31Rates_NaNK2", [] { Thm31RatesFromGains(1.0, kNaN, 0.5, 0.1); }, "Theorem 3.1", "k2", "k2 = nan"},
      {"Thm31Rates_NegativeK1", [] { Thm31RatesFromGains(-1.0, 3.0, 0.5, 0.1); }, "Theorem 3.1", "k1", "k1 = -1"},
      {"Thm31Rates_NegativeC", [] { Thm31RatesFromGains(1.0, 3.0, -0.5, 0.1); }, "Theorem 3.1", "c", "c = -0.5"},
      {"Thm31Min_ZeroRate", [] { Thm31MinFeedbackDwell(0.0, 1e-4, 0.2); }, "Theorem 3.1 (3-16)", "lambda_s", "lambda_s = 0"},
      {"Thm31Min_NegativeVT", [] { Thm31MinFeedbackDwell(1.0, -1e-4, 0.2); }, "Theorem 3.1 (3-16)", "V_T", "V_T = -0.0001"},
      {"Thm31Min_NaNVEntry", [] { Thm31MinFeedbackDwell(1.0, 1e-4, kNaN); }, "Theorem 3.1 (3-16)", "V_entry", "V_entry = nan"},
      {"Thm31Max_NegativeLambdaU", [] { Thm31MaxLossOfFeedbackDwell(-2.0, 0.1, 0.2, 0.1); }, "Theorem 3.1 (3-17)", "lambda_u", "lambda_u = -2"},
      {"Thm31Max_NegativeDbar", [] { Thm31MaxLossOfFeedbackDwell(2.0, -0.1, 0.2, 0.1); }, "Theorem 3.1 (3-17)", "d_bar", "d_bar = -0.1"},
      {"Thm31Max_NegativeVM", [] { Thm31MaxLossOfFeedbackDwell(2.0, 0.1, -1.0, 0.1); }, "Theorem 3.1 (3-17)", "V_M", "V_M = -1"},
      {"Thm31Max_VExitAboveVM", [] { Thm31MaxLossOfFeedbackDwell(2.0, 0.1, 0.2, 0.25); }, "Theorem 3.1 (3-17)", "V_exit", "V_exit = 0.25"},
      {"Rem31_NegativeDbar", [] { Rem31MaxLossOfFeedbackDwell(-0.1, 0.4, 0.1, 0.1); }, "Remark 3.1", "d_bar", "d_bar = -0.1"},
      {"Rem31_NegativeVM", [] { Rem31MaxLossOfFeedbackDwell(0.1, -0.4, 0.1, 0.1); }, "Remark 3.1", "V_M", "V_M = -0.4"},
      {"Rem31_VExitAboveVM", [] { Rem31MaxLossOfFeedbackDwell(0.1, 0.4, 0.5, 0.1); }, "Remark 3.1", "V_exit", "V_exit = 0.5"},
      {"Rem31_NegativeE2", [] { Rem31MaxLossOfFeedbackDwell(0.1, 0.4, 0.1, -0.1); }, "Remark 3.1", "e2_exit", "e2_exit = -0.1"},
      {"Rem31_InfE2", [] { Rem31MaxLossOfFeedbackDwell(0.1, 0.4, 0.1, kInf); }, "Remark 3.1", "e2_exit", "e2_exit = inf"},
      // Chapter 4
      {"Sec45_ZeroK", [] { Sec45RatesFromGains(0.0, 4.0, 0.0, 0.05); }, "Section 4.5", "k", "k = 0"},
      {"Sec45_KEtildeEqualsC", [] { Sec45RatesFromGains(0.4, 0.5, 0.5, 0.05); }, "Section 4.5", "k_etilde", "k_etilde = 0.5"},
      {"Sec45_NegativeC", [] { Sec45RatesFromGains(0.4, 4.0, -1.0, 0.05); }, "Section 4.5", "c", "c = -1"},
      {"Sec45_InfDbar", [] { Sec45RatesFromGains(0.4, 4.0, 0.0, kInf); }, "Section 4.5", "d_bar", "d_bar = inf"},
      {"Thm41Min_NegativeLambdaS", [] { Thm41MinFeedbackDwell(-0.4, 4.0, 0.14, 0.9, 0.9); }, "Theorem 4.1 (4-10)", "lambda_s", "lambda_s = -0.4"},
      {"Thm41Min_ZeroLambdaEtilde", [] { Thm41MinFeedbackDwell(0.4, 0.0, 0.14, 0.9, 0.9); }, "Theorem 4.1 (4-10)", "lambda_etilde", "lambda_etilde = 0"},
      {"Thm41Min_ZeroEhatT", [] { Thm41MinFeedbackDwell(0.4, 4.0, 0.0, 0.9, 0.9); }, "Theorem 4.1 (4-10)", "ehat_T", "ehat_T = 0"},
      {"Thm41Min_NegativeEEntry", [] { Thm41MinFeedbackDwell(0.4, 4.0, 0.14, -0.9, 0.9); }, "Theorem 4.1 (4-10)", "e_entry", "e_entry = -0.9"},
      {"Thm41Min_NaNEtildeEntry", [] { Thm41MinFeedbackDwell(0.4, 4.0, 0.14, 0.9, kNaN); }, "Theorem 4.1 (4-10)", "etilde_entry", "etilde_entry = nan"},
      {"Rem41_ZeroLambdaU", [] { Rem41MaxLossOfFeedbackDwell(0.0, 0.02, kExitOk); }, "Remark 4.1", "lambda_u", "lambda_u = 0"},
      {"Rem41_NegativeDelta", [] { Rem41MaxLossOfFeedbackDwell(0.5, -0.02, kExitOk); }, "Remark 4.1", "delta", "delta = -0.02"},
      {"Rem41_ZeroEM", [] { Rem41MaxLossOfFeedbackDwell(0.5, 0.02, {0.0, 0.0, 0.0}); }, "Remark 4.1", "e_M", "e_M = 0"},
      {"Rem41_NegativeEhat", [] { Rem41MaxLossOfFeedbackDwell(0.5, 0.02, {1.0, -0.3, 0.1}); }, "Remark 4.1", "ehat_exit", "ehat_exit = -0.3"},
      {"Rem41_NaNEtilde", [] { Rem41MaxLossOfFeedbackDwell(0.5, 0.02, {1.0, 0.3, kNaN}); }, "Remark 4.1", "etilde_exit", "etilde_exit = nan"},
      {"Rem41_ExitSumAboveEM", [] { Rem41MaxLossOfFeedbackDwell(0.5, 0.02, {1.0, 0.75, 0.5}); }, "Remark 4.1", "ehat_exit + etilde_exit", "ehat_exit + etilde_exit = 1.25"},
      {"Reset_NegativeLambdaU", [] { Thm41ResetMapMaxLossOfFeedbackDwell(-0.5, 0.02, 1.0, 0.1); }, "reset-map", "lambda_u", "lambda_u = -0.5"},
      {"Reset_NegativeEM", [] { Thm41ResetMapMaxLossOfFeedbackDwell(0.5, 0.02, -1.0, 0.1); }, "reset-map", "e_M", "e_M = -1"},
      {"Reset_EtildeAboveEM", [] { Thm41ResetMapMaxLossOfFeedbackDwell(0.5, 0.02, 1.0, 2.0); }, "reset-map", "ehat_exit + etilde_exit", "ehat_exit + etilde_exit = 2"},
      {"Thm41Max_ZeroLambdaS", [] { Thm41MaxLossOfFeedbackDwell({0.0, 2.0, 0.5, 0.02}, kExitOk); }, "Theorem 4.1 (4-11)", "lambda_s", "lambda_s = 0"},
      {"Thm41Max_NegativeLambdaU", [] { Thm41MaxLossOfFeedbackDwell({1.0, 2.0, -0.5, 0.02}, kExitOk); }, "Theorem 4.1 (4-11)", "lambda_u", "lambda_u = -0.5"},
      {"Thm41Max_NaNDelta", [] { Thm41MaxLossOfFeedbackDwell({1.0, 2.0, 0.5, kNaN}, kExitOk); }, "Theorem 4.1 (4-11)", "delta", "delta = nan"},
      {"Thm41Max_InfEM", [] { Thm41MaxLossOfFeedbackDwell(kRatesA, {kInf, 0.3, 0.1}); }, "Theorem 4.1 (4-11)", "e_M", "e_M = inf"},
      {"Thm41Max_ExitSumAboveEM", [] { Thm41MaxLossOfFeedbackDwell(kRatesA, {1.0, 0.75, 0.5}); }, "Theorem 4.1 (4-11)", "ehat_exit + etilde_exit", "ehat_exit + etilde_exit = 1.25"},
      {"Rem42_NegativeDbar", [] { Rem42MaxLossOfFeedbackDwell(-0.05, {0.9, 0.0, 0.0}); }, "Remark 4.2", "d_bar", "d_bar = -0.05"},
      {"Rem42_ExitSumAboveEM", [] { Rem42MaxLossOfFeedbackDwell(0.05, {1.0, 0.75, 0.5}); }, "Remark 4.2", "ehat_exit + etilde_exit", "ehat_exit + etilde_exit = 1.25"},
      {"Rem42_NaNEM", [] { Rem42MaxLossOfFeedbackDwell(0.05, {kNaN, 0.0, 0.0}); }, "Remark 4.2", "e_M", "e_M = nan"},
      // Chapter 5
      {"Thm51_NegativeLambda", [] { Thm51RelayMaxLossOfFeedbackDwell(-0.5, 0.01, 0.02); }, "Theorem 5.1", "lambda_r_u", "lambda_r_u = -0.5"},
      {"Thm51_NaNDelta", [] { Thm51RelayMaxLossOfFeedbackDwell(0.5, kNaN, 0.02); }, "Theorem 5.1", "delta_r_u", "delta_r_u = nan"},
      {"Thm51_ZeroVBound", [] { Thm51RelayMaxLossOfFeedbackDwell(0.5, 0.01, 0.0); }, "Theorem 5.1", "V_bound", "V_bound = 0"},
      {"Thm52_NegativeLambda", [] { Thm52ExplorerMaxTimeBetweenUpdates(-0.1, 0.0067, 0.4, 0.2); }, "Theorem 5.2", "lambda_e_u", "lambda_e_u = -0.1"},
      {"Thm52_NegativeDelta", [] { Thm52ExplorerMaxTimeBetweenUpdates(0.1, -0.0067, 0.4, 0.2); }, "Theorem 5.2", "delta_e_u", "delta_e_u = -0.0067"},
      {"Thm52_ZeroVeM", [] { Thm52ExplorerMaxTimeBetweenUpdates(0.1, 0.0067, 0.0, 0.0); }, "Theorem 5.2", "V_eM", "V_eM = 0"},
      {"Thm52_VrIAboveVeM", [] { Thm52ExplorerMaxTimeBetweenUpdates(0.1, 0.0067, 0.4, 0.5); }, "Theorem 5.2", "V_rI", "V_rI = 0.5"},
      {"Rem51_NegativeDelta", [] { Rem51ExplorerMaxTimeBetweenUpdates(-0.0067, 0.4, 0.2); }, "Remark 5.1", "delta_e_u", "delta_e_u = -0.0067"},
      {"Rem51_NegativeVeM", [] { Rem51ExplorerMaxTimeBetweenUpdates(0.0067, -0.4, 0.2); }, "Remark 5.1", "V_eM", "V_eM = -0.4"},
      {"Rem51_VrIAboveVeM", [] { Rem51ExplorerMaxTimeBetweenUpdates(0.0067, 0.4, 0.5); }, "Remark 5.1", "V_rI", "V_rI = 0.5"},
      {"Rem51_NaNVrI", [] { Rem51ExplorerMaxTimeBetweenUpdates(0.0067, 0.4, kNaN); }, "Remark 5.1", "V_rI", "V_rI = nan"},
      {"Thm54_ZeroDt", [] { Thm54MinExplorerGain(0.0, 0.5, 0.2, 0.4); }, "Theorem 5.4", "dt_e_u", "dt_e_u = 0"},
      {"Thm54_VhatBoundEqualsGap", [] { Thm54MinExplorerGain(30.0, 0.2, 0.2, 0.4); }, "Theorem 5.4", "V_hat_bound", "V_hat_bound = 0.2"},
      {"Thm54_VhatBoundBelowGap", [] { Thm54MinExplorerGain(30.0, 0.1, 0.2, 0.4); }, "Theorem 5.4", "V_hat_bound", "V_hat_bound = 0.1"},
      {"Thm54_VrIAboveVeM", [] { Thm54MinExplorerGain(30.0, 0.5, 0.5, 0.4); }, "Theorem 5.4", "V_rI", "V_rI = 0.5"},
      {"Thm54_NaNVeM", [] { Thm54MinExplorerGain(30.0, 0.5, 0.2, kNaN); }, "Theorem 5.4", "V_eM", "V_eM = nan"},
      {"Thm54_InfVhatBound", [] { Thm54MinExplorerGain(30.0, kInf, 0.2, 0.4); }, "Theorem 5.4", "V_hat_bound", "V_hat_bound = inf"},
  };
}

INSTANTIATE_TEST_SUITE_P(AllConditions, InvalidInput, testing::ValuesIn(InvalidCases()),
                         [](const testing::TestParamInfo<InvalidCase>& param_info) { return param_info.param.name; });

TEST(InvalidInputMessage, Thm54StatesTheRule) {
  try {
    Thm54MinExplorerGain(30.0, 0.1, 0.2, 0.4);
    ADD_FAILURE() << "did not throw";
  } catch (const InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("> V_eM - V_rI = 0.2"), std::string::npos) << e.what();
  }
}

TEST(InvalidInputMessage, Thm31K2RuleNamesC) {
  try {
    Thm31RatesFromGains(1.0, 0.5, 0.5, 0.1);
    ADD_FAILURE() << "did not throw";
  } catch (const InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("> c = 0.5"), std::string::npos) << e.what();
  }
}

TEST(Thm41ErrorBound, RejectsInvalidInputs) {
  // The header promises std::invalid_argument for invalid inputs to every function.
  // Without checks, lambda_u = 0 gives kappa = delta/0 = inf and inf * expm1(0) = NaN.
  EXPECT_THROW(Thm41ErrorBound({1.0, 2.0, 0.0, 0.02}, kExitOk, 1.0), std::invalid_argument);
  EXPECT_THROW(Thm41ErrorBound({1.0, 2.0, -0.5, 0.02}, kExitOk, 1.0), std::invalid_argument);
  EXPECT_THROW(Thm41ErrorBound(kRatesA, kExitOk, -1.0), std::invalid_argument);
  EXPECT_THROW(Thm41ErrorBound(kRatesA, kExitOk, kNaN), std::invalid_argument);
  EXPECT_THROW(Thm41ErrorBound(kRatesA, {1.0, -0.3, 0.1}, 1.0), std::invalid_argument);
  EXPECT_THROW(Thm41ErrorBound(kRatesA, {1.0, 0.3, kNaN}, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace dwell::theory
