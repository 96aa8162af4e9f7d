// The relay's budgets (theory/relay_budget.hpp): the printed fit of §5.5's 6.97 s / 17.56 s,
// (5-46) and (5-15), the bound on ‖W̃‖ with Γ, and thm5.1's online form in the registry.
#include <gtest/gtest.h>

#include <cmath>

#include "dwell/theory/budget.hpp"
#include "dwell/theory/relay_budget.hpp"

namespace dwell::theory {
namespace {

TEST(RelayBudget, OnePrintedPairFitsBothBudgets) {
  const RelayRates r = PrintedRelayRates(6.97, 17.56, 0.2, 0.6);
  EXPECT_NEAR(r.lambda_r_u, 0.0310, 5e-4);
  EXPECT_NEAR(r.delta_r_u, 0.0257, 5e-4);
  const RelayBudgets b = RelayBudgetsAtExit(r, 0.2, 0.6, 0.0);  // V = ‖ẽ_r‖ (5-37), 0 after the reset
  EXPECT_NEAR(b.to_target_s, 6.97, 1e-9);
  EXPECT_NEAR(b.in_F_by_s, 17.56, 1e-9);
  EXPECT_NEAR(RelayWorstCase(r, 0.0, 17.56), 0.6, 1e-9);  // (5-17) at the budget is the bound
}

TEST(RelayBudget, PrintedFitRefusesARatioNoRatesGive) {
  EXPECT_THROW(PrintedRelayRates(5.0, 17.56, 0.2, 0.6), std::exception);  // 5/17.56 < 0.2/0.6
  EXPECT_THROW(PrintedRelayRates(17.56, 6.97, 0.2, 0.6), std::exception);
}

TEST(RelayBudget, BudgetsGrowAsTheWeightErrorBoundShrinks) {
  const RelayConstants c = RelayConstantsOf(2.0, 1.5, 3.0);
  EXPECT_DOUBLE_EQ(c.c1, 3.0);  // ‖W‖ Lip σ (5-40)
  double last = 0.0;
  for (double w : {2.0, 1.0, 0.5, 0.1, 0.0}) {
    const RelayRates r = RelayRatesAtExit(c, w, 0.05, 0.0, 0.01);
    EXPECT_DOUBLE_EQ(r.delta_r_u, w * (1.5 * 0.05 + 3.0) + 0.01);  // (5-46)
    const double budget = RelayMaxDwell(r, 0.6, 0.0);
    EXPECT_GT(budget, last);
    last = budget;
  }
  EXPECT_EQ(RelayMaxDwell({1.0, 1.0}, 0.6, 0.6), 0.0);  // the exit already at the bound
}

TEST(RelayBudget, WeightErrorBoundDecaysAtHalfTheLyapunovRate) {
  const RelayWeightErrorBound b{2.0, 4.0, 4.0, 0.7};
  const double u0 = b.InitialLyapunovRoot();
  EXPECT_NEAR(b.WeightErrorBound(u0), 2.0, 1e-12);  // Γ = 4 I: √(2·4) · 2/√8 = W̄
  const double u1 = b.Step(u0, 0.5, 0.0, 0.0, 1.0);
  EXPECT_NEAR(u1, u0 * std::exp(-0.7 * 0.5 * 4.0), 1e-12);  // V at 2 k_CL λ_min λ_min(Γ), u at half
  const double floor = b.Step(0.0, 0.5, 0.2, 0.0, 1e6);  // u_∞ = b/a
  EXPECT_NEAR(floor, 0.5 * std::sqrt(8.0) * 0.7 * 0.2 / (0.7 * 0.5 * 4.0), 1e-9);
}

TEST(RelayBudget, Thm51IsAnOnlineConditionOfTheRelay) {
  const BudgetCondition& c = FindOnlineCondition("thm5.1");
  ASSERT_NE(c.online, nullptr);
  EXPECT_EQ(c.online->id, DwellCondition::kThm51);
  EXPECT_EQ(c.online->design, "chapter5-relay");
  EXPECT_TRUE(c.online->reset_map);
  OnlineConstants k;
  k.upper_bound = 0.6;
  ErrorNorms at_exit;
  at_exit.relay_lambda_u = 0.0310;
  at_exit.relay_delta_u = 0.0257;
  EXPECT_NEAR(c.online->max_dwell(k, at_exit), RelayMaxDwell({0.0310, 0.0257}, 0.6, 0.0), 1e-12);
  at_exit.e_tilde = 0.3;
  EXPECT_EQ(c.online->BoundedValue(at_exit), 0.3);  // V_r̃ = ‖ẽ_r‖ (5-37)
}

}  // namespace
}  // namespace dwell::theory
