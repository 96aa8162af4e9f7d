// The online dwell-time policy (dwell_policy.hpp) against the theory layer:
//  1. each condition's MinDwell / MaxDwell IS the theory-layer function of its
//     theorem or remark (dwell/theory/dwell_time.hpp) evaluated with the rates
//     mapped from the gains ((3-19)/(3-20) or §4.5), over seeded random error
//     norms: exact equality, the same formula on the same inputs;
//  2. the worst-case bound the supervisor propagates while feedback is denied
//     reaches the limit (V_M or e_M) exactly when the maximum dwell runs out,
//     and stays below it before: the budget and the bound tell one story;
//  3. Validate names the rule a configuration breaks.
//
// Seeded std::mt19937_64 inputs; 1e-13 relative is the tolerance of (2): the
// maximum dwell is a closed form (or, for Theorem 4.1, a TOMS 748 root to a
// few ulp in τ), so the bound evaluated there equals the limit to ~1e-15
// (worst measured over these samples: 1.2e-15); 1e-13 leaves two orders of
// magnitude for the conditioning of the exponentials.

#include "dwell/supervisor/dwell_policy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "dwell/theory/dwell_time.hpp"
#include "../support/test_helpers.hpp"

namespace dwell::supervisor {
namespace {

constexpr int kSamples = 500;
constexpr double kRel = 1e-13;

/// §3.6: k1 = k2 = 3, f = 0.5 x (c = 0.5), d ~ U[0, 0.06]³ (d̄ = 0.06√3), V_M = 0.2025, V_T = 1e-4.
DwellPolicyConfig Chapter3(DwellCondition condition) {
  DwellPolicyConfig c;
  c.condition = condition;
  c.tracking_gain = 3.0;
  c.observer_gain = 3.0;
  c.lipschitz = condition == DwellCondition::kRem31 ? 0.0 : 0.5;  // Remark 3.1: single integrator
  c.d_bar = 0.06 * std::sqrt(3.0);
  c.V_M = 0.2025;
  c.V_T = 1e-4;
  return c;
}

/// §4.6: k = 0.4, k_ẽ = 4, d̄ = 0.05, e_M = 0.9, ê_T = 0.14; c = 0.3 for the
/// conditions that allow drift (Theorem 4.1, Remark 4.1), 0 for Remark 4.2.
DwellPolicyConfig Chapter4(DwellCondition condition) {
  DwellPolicyConfig c;
  c.condition = condition;
  c.tracking_gain = 0.4;
  c.observer_gain = UsesResetMap(condition) ? 0.0 : 4.0;  // unused with reset maps
  const bool single_integrator = condition == DwellCondition::kRem42 || condition == DwellCondition::kRem42Reset;
  c.lipschitz = single_integrator ? 0.0 : 0.3;
  c.d_bar = 0.05;
  c.e_M = 0.9;
  c.ehat_T = UsesResetMap(condition) ? 0.0 : 0.14;
  return c;
}

DwellPolicyConfig ConfigFor(DwellCondition condition) {
  return BoundsLyapunovValue(condition) ? Chapter3(condition) : Chapter4(condition);
}

const std::vector<DwellCondition>& AllConditions() {
  static const std::vector<DwellCondition> all = {
      DwellCondition::kThm31,      DwellCondition::kRem31, DwellCondition::kThm41,      DwellCondition::kRem41,
      DwellCondition::kRem42,      DwellCondition::kThm41Reset, DwellCondition::kRem42Reset};
  return all;
}

/// Error norms at an entry or exit, spread over the interesting range (some
/// beyond the bound, where the maximum dwell is 0).
class ErrorSampler {
 public:
  explicit ErrorSampler(std::uint64_t seed) : rng_(seed) {}
  ErrorNorms Next(double scale) {
    std::uniform_real_distribution<double> u(0.0, scale);
    ErrorNorms e;
    e.e_hat = u(rng_);
    e.e_tilde = u(rng_);
    e.e = u(rng_);
    return e;
  }

 private:
  std::mt19937_64 rng_;
};

// ---------------------------------------------------------------------------
// 1. The theory layer, with the mapped rates

TEST(DwellPolicyRates, AreTheTheoryLayersMappingOfTheGains) {
  {
    const DwellPolicy p(Chapter3(DwellCondition::kThm31));
    const theory::Thm31Rates r = theory::Thm31RatesFromGains(3.0, 3.0, 0.5, 0.06 * std::sqrt(3.0));
    EXPECT_EQ(p.rates().lambda_s, r.lambda_s);  // 2 min(k1, k2 − c) = 5 (3-20)
    EXPECT_EQ(p.rates().lambda_u, r.lambda_u);  // 2c + 1 = 2 (3-19)
    EXPECT_EQ(p.rates().delta, r.drift);        // ½ d̄² (3-19)
    EXPECT_DOUBLE_EQ(p.rates().lambda_s, 5.0);
    EXPECT_DOUBLE_EQ(p.rates().lambda_u, 2.0);
  }
  {
    const DwellPolicy p(Chapter4(DwellCondition::kThm41));
    const theory::Thm41Rates r = theory::Sec45RatesFromGains(0.4, 4.0, 0.3, 0.05);
    EXPECT_EQ(p.rates().lambda_s, r.lambda_s);            // k
    EXPECT_EQ(p.rates().lambda_etilde, r.lambda_etilde);  // k_ẽ − c
    EXPECT_EQ(p.rates().lambda_u, r.lambda_u);            // c + ½
    EXPECT_EQ(p.rates().delta, r.delta);                  // ½ d̄²
  }
  {
    // Reset maps use only λ_u and δ, which do not involve the observer gain.
    const DwellPolicy p(Chapter4(DwellCondition::kThm41Reset));
    EXPECT_DOUBLE_EQ(p.rates().lambda_u, 0.3 + 0.5);
    EXPECT_DOUBLE_EQ(p.rates().delta, 0.5 * 0.05 * 0.05);
  }
}

TEST(DwellPolicyConditions, MinAndMaxDwellAreTheTheoryFunctions) {
  for (DwellCondition condition : AllConditions()) {
    SCOPED_TRACE(ToString(condition));
    const DwellPolicyConfig c = ConfigFor(condition);
    const DwellPolicy p(c);
    const auto& rates = p.rates();
    ErrorSampler sample(static_cast<std::uint64_t>(condition) + 100);
    const double scale = BoundsLyapunovValue(condition) ? 0.7 : 1.0;  // reaches past V_M, e_M
    int zero_max = 0, positive_max = 0;
    for (int k = 0; k < kSamples; ++k) {
      const ErrorNorms x = sample.Next(scale);
      const double V = x.LyapunovValue();
      double expected_min = 0.0, expected_max = 0.0;
      switch (condition) {
        case DwellCondition::kThm31:
          expected_min = theory::Thm31MinFeedbackDwell(rates.lambda_s, c.V_T, V);  // (3-16)
          expected_max = V >= c.V_M ? 0.0 : theory::Thm31MaxLossOfFeedbackDwell(rates.lambda_u, c.d_bar, c.V_M, V);
          break;
        case DwellCondition::kRem31:
          expected_min = theory::Thm31MinFeedbackDwell(rates.lambda_s, c.V_T, V);
          expected_max = V >= c.V_M ? 0.0 : theory::Rem31MaxLossOfFeedbackDwell(c.d_bar, c.V_M, V, x.e_tilde);
          break;
        case DwellCondition::kThm41:
        case DwellCondition::kRem41:
        case DwellCondition::kRem42: {
          expected_min = theory::Thm41MinFeedbackDwell(rates.lambda_s, rates.lambda_etilde, c.ehat_T, x.e, x.e_tilde);
          const theory::Thm41ExitState exit{c.e_M, x.e_hat, x.e_tilde};
          if (x.e_hat + x.e_tilde >= c.e_M) {
            expected_max = 0.0;
          } else if (condition == DwellCondition::kThm41) {
            expected_max = theory::Thm41MaxLossOfFeedbackDwell(rates, exit);  // (4-11)
          } else if (condition == DwellCondition::kRem41) {
            expected_max = theory::Rem41MaxLossOfFeedbackDwell(rates.lambda_u, rates.delta, exit);
          } else {
            expected_max = theory::Rem42MaxLossOfFeedbackDwell(c.d_bar, exit);
          }
          break;
        }
        case DwellCondition::kThm41Reset:
          expected_min = 0.0;  // §4.3: Δt_a >= 0
          expected_max = x.e_tilde >= c.e_M
                             ? 0.0
                             : theory::Thm41ResetMapMaxLossOfFeedbackDwell(rates.lambda_u, rates.delta, c.e_M, x.e_tilde);
          break;
        case DwellCondition::kRem42Reset:
          expected_min = 0.0;
          expected_max =
              x.e_tilde >= c.e_M ? 0.0 : theory::Rem42MaxLossOfFeedbackDwell(c.d_bar, {c.e_M, 0.0, x.e_tilde});
          break;
        case DwellCondition::kThm21:  // not a holonomic condition: tests/theory/online_condition_test.cpp
          FAIL() << "thm2.1 is not in this test's list of holonomic conditions";
        case DwellCondition::kThm51:  // the relay's: tests/theory/relay_budget_test.cpp
          FAIL() << "thm5.1 is not in this test's list of holonomic conditions";
        case DwellCondition::kThm52:  // the explorer's: tests/theory/online_condition_test.cpp
        case DwellCondition::kRem51:
          FAIL() << "the explorer's conditions are not in this test's list of holonomic conditions";
      }
      EXPECT_EQ(p.MinDwell(x), expected_min) << "e = " << x.e << ", ê = " << x.e_hat << ", ẽ = " << x.e_tilde;
      EXPECT_EQ(p.MaxDwell(x), expected_max) << "e = " << x.e << ", ê = " << x.e_hat << ", ẽ = " << x.e_tilde;
      (expected_max > 0.0 ? positive_max : zero_max)++;
    }
    // Both regimes were sampled: inside the bound (a budget) and beyond it (none).
    EXPECT_GT(positive_max, kSamples / 10);
    EXPECT_GT(zero_max, 0);
  }
}

TEST(DwellPolicyConditions, ResetMapsIgnoreTheEstimateTrackingErrorAtExit) {
  // With x̂ <- x on entry, ê(t_u) = 0 by construction (§4.3): the maximum dwell
  // depends on ‖ẽ(t_u)‖ only.
  for (DwellCondition condition : {DwellCondition::kThm41Reset, DwellCondition::kRem42Reset}) {
    const DwellPolicy p(Chapter4(condition));
    EXPECT_EQ(p.MaxDwell({0.0, 0.0, 0.2}), p.MaxDwell({0.5, 0.6, 0.2}));
    EXPECT_EQ(p.MinDwell({0.5, 0.6, 0.2}), 0.0);
  }
  // Remark 4.2, reset: (e_M − ‖ẽ‖)/d̄ = (0.9 − 0.2)/0.05 = 14 s; at ẽ = 0, 18 s (§4.6 reports 18.00).
  const DwellPolicy rem42_reset(Chapter4(DwellCondition::kRem42Reset));
  EXPECT_NEAR(rem42_reset.MaxDwell({0.0, 0.0, 0.2}), 14.0, 1e-12);
  EXPECT_NEAR(rem42_reset.MaxDwell({}), 18.0, 1e-12);
}

TEST(DwellPolicyConditions, ExitBeyondTheBoundLeavesNoBudget) {
  const DwellPolicy thm31(Chapter3(DwellCondition::kThm31));
  ErrorNorms at_bound;
  at_bound.e_hat = std::sqrt(0.2025);  // V = ½ ê² + ½ ẽ² = V_M
  at_bound.e_tilde = std::sqrt(0.2025);
  EXPECT_EQ(thm31.MaxDwell(at_bound), 0.0);
  const DwellPolicy thm41(Chapter4(DwellCondition::kThm41));
  EXPECT_EQ(thm41.MaxDwell({0.0, 0.5, 0.4}), 0.0);  // ê + ẽ = e_M
  EXPECT_GT(thm41.MaxDwell({0.0, 0.5, 0.39}), 0.0);
}

// ---------------------------------------------------------------------------
// 2. The propagated bound reaches the limit exactly when the budget runs out

void ExpectBoundReachesLimitAtMaxDwell(DwellCondition condition, bool exactly) {
  SCOPED_TRACE(ToString(condition));
  const DwellPolicy p(ConfigFor(condition));
  const double limit = p.UpperBound();
  ErrorSampler sample(static_cast<std::uint64_t>(condition) + 200);
  // Exit states a supervisor produces: ê at or below the threshold it checked
  // (ch. 4: ê_T; ch. 3: V <= V_T-ish, scaled up to exercise the formulas),
  // ẽ up to a third of the bound.
  const double ehat_scale = BoundsLyapunovValue(condition) ? 0.2 : 0.14;
  for (int k = 0; k < kSamples / 5; ++k) {
    ErrorNorms exit = sample.Next(1.0);
    exit.e_hat *= ehat_scale;
    exit.e_tilde *= BoundsLyapunovValue(condition) ? 0.2 : 0.3;
    if (UsesResetMap(condition)) exit.e_hat = 0.0;  // what the supervisor passes after a reset
    const double max_dwell = p.MaxDwell(exit);
    ASSERT_GT(max_dwell, 0.0);
    ASSERT_TRUE(std::isfinite(max_dwell));
    const double at_end = p.WorstCaseBound(exit, max_dwell);
    if (exactly) {
      EXPECT_NEAR(at_end, limit, kRel * limit) << "ê = " << exit.e_hat << ", ẽ = " << exit.e_tilde
                                               << ", Δt_u = " << max_dwell;
    } else {
      EXPECT_LE(at_end, limit * (1.0 + kRel)) << "ê = " << exit.e_hat << ", ẽ = " << exit.e_tilde;
    }
    // Below the limit before the budget runs out (the maximum dwell is the
    // FIRST time the bound reaches the limit), and at the start it is the
    // exit value itself.
    for (int j = 0; j < 50; ++j) {
      const double tau = max_dwell * j / 50.0;
      EXPECT_LT(p.WorstCaseBound(exit, tau), limit) << "τ = " << tau << " of " << max_dwell;
    }
    const double at_start = BoundsLyapunovValue(condition) ? exit.LyapunovValue() : exit.e_hat + exit.e_tilde;
    EXPECT_NEAR(p.WorstCaseBound(exit, 0.0), at_start, 1e-15);
    if (::testing::Test::HasFailure()) return;  // one failing exit state is enough to read
  }
}

TEST(DwellPolicyBound, Thm31ReachesVMWhenTheBudgetRunsOut) { ExpectBoundReachesLimitAtMaxDwell(DwellCondition::kThm31, true); }
TEST(DwellPolicyBound, Rem31ReachesVMWhenTheBudgetRunsOut) { ExpectBoundReachesLimitAtMaxDwell(DwellCondition::kRem31, true); }
TEST(DwellPolicyBound, Thm41ReachesEMWhenTheBudgetRunsOut) { ExpectBoundReachesLimitAtMaxDwell(DwellCondition::kThm41, true); }
// Remark 4.2 solves ‖ê(t_u)‖ + ‖ẽ(t_u)‖ + d̄ Δt_u <= e_M (it bounds the decaying
// ‖ê(t_u)‖ e^{-λ_s τ} by ‖ê(t_u)‖ first); the bound propagated while denied
// must be the one the budget was solved from, or the supervisor's status
// shows a bound that never reaches e_M when the budget runs out.
TEST(DwellPolicyBound, Rem42ReachesEMWhenTheBudgetRunsOut) { ExpectBoundReachesLimitAtMaxDwell(DwellCondition::kRem42, true); }
TEST(DwellPolicyBound, Thm41ResetReachesEMWhenTheBudgetRunsOut) {
  ExpectBoundReachesLimitAtMaxDwell(DwellCondition::kThm41Reset, true);
}
TEST(DwellPolicyBound, Rem42ResetReachesEMWhenTheBudgetRunsOut) {
  ExpectBoundReachesLimitAtMaxDwell(DwellCondition::kRem42Reset, true);
}
TEST(DwellPolicyBound, Rem41IsConservativeItsBudgetEndsAtOrBelowEM) {
  // Remark 4.1 bounds ‖ê‖ by ‖ê(t_u)‖ to get a closed form: its budget ends
  // before Theorem 4.1's bound (which WorstCaseBound propagates) reaches e_M.
  ExpectBoundReachesLimitAtMaxDwell(DwellCondition::kRem41, false);
}

TEST(DwellPolicyBound, BoundedValueAndLimitsFollowTheChapter) {
  const ErrorNorms x{0.3, 0.1, 0.2};
  const DwellPolicy ch3(Chapter3(DwellCondition::kThm31));
  EXPECT_DOUBLE_EQ(ch3.BoundedValue(x), 0.5 * (0.1 * 0.1 + 0.2 * 0.2));  // V_σ (3-13)-(3-15)
  EXPECT_EQ(ch3.UpperBound(), 0.2025);
  EXPECT_EQ(ch3.Threshold(), 1e-4);
  const DwellPolicy ch4(Chapter4(DwellCondition::kRem42));
  EXPECT_EQ(ch4.BoundedValue(x), 0.3);  // ‖e‖ (4-1)
  EXPECT_EQ(ch4.UpperBound(), 0.9);
  EXPECT_EQ(ch4.Threshold(), 0.14);
}

// ---------------------------------------------------------------------------
// 3. Validation and names

/// A failure names the case: the caller's line (EXPECT_INVALID) and the field it expects.
void ExpectInvalidAt(const DwellPolicyConfig& c, const std::string& field, const char* file, int line) {
  const ::testing::ScopedTrace trace(file, line, ToString(c.condition) + ": " + field);
  const std::string error = c.Validate();
  EXPECT_NE(error.find(field), std::string::npos) << "'" << error << "' should name " << field;
  EXPECT_EQ(error.find('\n'), std::string::npos);
  EXPECT_THROW(DwellPolicy{c}, std::invalid_argument);
}
#define EXPECT_INVALID(config, field) ExpectInvalidAt(config, field, __FILE__, __LINE__)

TEST(DwellPolicyValidate, NamesTheBrokenRule) {
  for (DwellCondition condition : AllConditions()) EXPECT_EQ(ConfigFor(condition).Validate(), "") << ToString(condition);

  DwellPolicyConfig c = Chapter3(DwellCondition::kThm31);
  c.V_T = c.V_M;  // V_T >= V_M
  EXPECT_INVALID(c, "V_T");
  c.V_T = 2.0 * c.V_M;
  EXPECT_INVALID(c, "V_T");
  c = Chapter3(DwellCondition::kThm31);
  c.observer_gain = c.lipschitz;  // k2 > c needed (Theorem 3.1)
  EXPECT_INVALID(c, "observer_gain");
  c = Chapter3(DwellCondition::kRem31);
  c.tracking_gain = 0.0;
  EXPECT_INVALID(c, "tracking_gain");
  c = Chapter3(DwellCondition::kThm31);
  c.V_M = -1.0;
  EXPECT_INVALID(c, "V_M");

  c = Chapter4(DwellCondition::kThm41);
  c.observer_gain = 0.2;  // <= c = 0.3
  EXPECT_INVALID(c, "observer_gain");
  c = Chapter4(DwellCondition::kRem42);
  c.ehat_T = 0.5;  // e_M = 0.9 < 2 ê_T = 1.0 (§4.3)
  EXPECT_INVALID(c, "e_M");
  c.ehat_T = 0.45;  // e_M = 2 ê_T exactly is allowed
  EXPECT_EQ(c.Validate(), "");
  c = Chapter4(DwellCondition::kRem41);
  c.e_M = 0.0;
  EXPECT_INVALID(c, "e_M");
  c = Chapter4(DwellCondition::kThm41);
  c.d_bar = -0.01;
  EXPECT_INVALID(c, "d_bar");
  c = Chapter4(DwellCondition::kThm41);
  c.lipschitz = std::nan("");
  EXPECT_INVALID(c, "lipschitz");

  // Reset maps need neither an observer gain nor ê_T.
  c = Chapter4(DwellCondition::kThm41Reset);
  c.observer_gain = 0.0;
  c.ehat_T = 0.0;
  EXPECT_EQ(c.Validate(), "");
  c.e_M = -1.0;
  EXPECT_INVALID(c, "e_M");
}

TEST(DwellConditionNames, RoundTripAndClassify) {
  for (DwellCondition condition : AllConditions()) EXPECT_EQ(ParseDwellCondition(ToString(condition)), condition);
  EXPECT_EQ(ToString(DwellCondition::kThm41Reset), "thm4.1-reset");
  EXPECT_TRUE(UsesResetMap(DwellCondition::kRem42Reset));
  EXPECT_FALSE(UsesResetMap(DwellCondition::kRem42));
  EXPECT_TRUE(BoundsLyapunovValue(DwellCondition::kRem31));
  EXPECT_FALSE(BoundsLyapunovValue(DwellCondition::kThm41));
  const std::string message =
      dwell::testing::MessageOf<std::invalid_argument>([] { ParseDwellCondition("thm9.9"); }).second;
  EXPECT_NE(message.find("thm9.9"), std::string::npos) << message;
  EXPECT_NE(message.find("rem4.2-reset"), std::string::npos) << message;  // lists the names
}

}  // namespace
}  // namespace dwell::supervisor
