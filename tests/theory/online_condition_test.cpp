// Online forms of the dwell conditions (online_condition.hpp), chapter 2's in
// particular: Theorem 2.1 bounds V_sigma = V1 + 1/2 |e2|^2 (2-32) with the
// design's V1 (2-30), carried by ErrorNorms::tracking_lyapunov, which the
// chapter 3 and 4 forms never read. The policy a supervisor builds from the
// thm2.1 form (supervisor/dwell_policy.hpp) validates Theorem 2.1's rules and
// evaluates (2-35), (2-36), (2-40) through it.

#include "dwell/theory/online_condition.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "dwell/supervisor/dwell_policy.hpp"
#include "dwell/theory/budget.hpp"
#include "dwell/theory/dwell_time.hpp"

namespace dwell::theory {
namespace {

const OnlineForm& Thm21() { return OnlineFormOf(DwellCondition::kThm21); }

/// The Section 2.5 robot within Theorem 2.1: its gains, c = v_max = 0.7 m/s, d_bar = 0.05, V_M = 0.5, V_T = 0.005.
OnlineConstants CertifiedConstants() {
  OnlineConstants k;
  k.rates = Thm21().rates({0.2, 1.2, 0.7, 0.05, 0.8});  // k1, k3, c, d_bar, k2
  k.d_bar = 0.05;
  k.upper_bound = 0.5;
  k.threshold = 0.005;
  return k;
}

TEST(Thm21OnlineForm, DescribesChapter2) {
  const OnlineForm& f = Thm21();
  EXPECT_EQ(f.id, DwellCondition::kThm21);
  EXPECT_EQ(f.bounded, BoundedQuantity::kDesignLyapunovValue);
  EXPECT_EQ(f.threshold_quantity, ThresholdQuantity::kDesignLyapunovValue);
  EXPECT_EQ(f.bounded_symbol, "V_sigma");
  EXPECT_EQ(f.upper_bound_name, "V_M");
  EXPECT_EQ(f.threshold_name, "V_T");
  EXPECT_FALSE(f.reset_map);
  EXPECT_EQ(f.design, "chapter2");
}

TEST(Thm21OnlineForm, RatesComeFromTheThreeGains) {
  // lambda_s = 2 min(k1, k2, k3) (2-39): k2 = 0.1 is the least, so it must be read.
  const Thm41Rates r = Thm21().rates({0.2, 1.2, 0.7, 0.05, 0.1});
  EXPECT_EQ(r.lambda_s, 0.2);       // 2 * 0.1
  EXPECT_EQ(r.lambda_etilde, 0.2);  // stored as chapter 3 does
  EXPECT_NEAR(r.lambda_u, 2.4, 1e-15);  // 2 * 0.7 + 1 (2-38)
  EXPECT_NEAR(r.delta, 0.00125, 1e-18);  // 1/2 * 0.05^2 (2-38)
}

TEST(Thm21OnlineForm, BoundedValueIsTheDesignsV1PlusV2) {
  ErrorNorms x;
  x.e = 9.0;      // read by no chapter 2 quantity
  x.e_hat = 3.0;  // ‖e1‖: not V1's argument in chapter 2
  x.e_tilde = 0.2;
  x.tracking_lyapunov = 0.07;  // ½w² + ½‖z̃‖² (2-30)
  EXPECT_NEAR(Thm21().BoundedValue(x), 0.07 + 0.02, 1e-16);  // (2-32): V1 + ½ 0.2²
  EXPECT_NEAR(Thm21().ThresholdValue(x), 0.09, 1e-16);
  EXPECT_EQ(x.DesignLyapunovValue(), Thm21().BoundedValue(x));
}

TEST(OnlineForms, Chapter3And4NeverReadTheDesignsV1) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 0.4);
  for (DwellCondition id : {DwellCondition::kThm31, DwellCondition::kRem31, DwellCondition::kThm41,
                            DwellCondition::kRem41, DwellCondition::kRem42, DwellCondition::kThm41Reset,
                            DwellCondition::kRem42Reset}) {
    const OnlineForm& f = OnlineFormOf(id);
    EXPECT_NE(f.bounded, BoundedQuantity::kDesignLyapunovValue);
    for (int i = 0; i < 200; ++i) {
      ErrorNorms x{u(rng), u(rng), u(rng)};
      ErrorNorms with_v1 = x;
      with_v1.tracking_lyapunov = 1e3 * u(rng);
      // Same bits: the chapter 3/4 quantities are those of the norms alone.
      EXPECT_EQ(f.BoundedValue(with_v1), f.BoundedValue(x));
      EXPECT_EQ(f.ThresholdValue(with_v1), f.ThresholdValue(x));
      EXPECT_EQ(f.BoundedValue(x), f.bounded == BoundedQuantity::kLyapunovValue ? x.LyapunovValue() : x.e);
    }
  }
}

TEST(Thm21OnlineForm, DwellsAndBoundFollowTheTheorem) {
  const OnlineConstants k = CertifiedConstants();
  ErrorNorms at_entry;
  at_entry.tracking_lyapunov = 0.3;
  at_entry.e_tilde = std::sqrt(0.4);  // V2 = 0.2: V_sigma(t_a) = 0.5
  // (2-35): ln(0.5/0.005)/0.4 = 11.512925464970228
  EXPECT_NEAR(Thm21().min_dwell(k, at_entry), 11.512925464970228, 1e-12);
  ErrorNorms at_exit;
  at_exit.tracking_lyapunov = 0.003;
  at_exit.e_tilde = 0.02;  // V2 = 0.0002: V_sigma(t_u) = 0.0032
  const double eps_over_lambda = 0.00125 / 2.4;
  // (2-36): ln((0.5 + eps/lambda_u)/(0.0032 + eps/lambda_u))/2.4
  const double expected_max = std::log((0.5 + eps_over_lambda) / (0.0032 + eps_over_lambda)) / 2.4;
  EXPECT_NEAR(Thm21().max_dwell(k, at_exit), expected_max, 1e-12 * expected_max);
  EXPECT_EQ(Thm21().max_dwell(k, at_exit), Thm21MaxLossOfVisibilityDwell(2.4, k.rates.delta, 0.5, 0.0032));
  // (2-40) from the exit, and V_M exactly when the budget runs out.
  EXPECT_EQ(Thm21().worst_case(k, at_exit, 0.0), 0.0032);
  EXPECT_EQ(Thm21().worst_case(k, at_exit, 1.0), Thm21WorstCaseBound(2.4, k.rates.delta, 0.0032, 1.0));
  EXPECT_NEAR(Thm21().worst_case(k, at_exit, expected_max), 0.5, 1e-13);
}

TEST(Thm21OnlineForm, LimitsOfTheText) {
  const OnlineConstants k = CertifiedConstants();
  // V_sigma(t_a) <= V_T: no minimum dwell (2-35).
  ErrorNorms low;
  low.tracking_lyapunov = 0.004;
  low.e_tilde = std::sqrt(0.002);  // V_sigma = 0.005 = V_T
  EXPECT_EQ(Thm21().min_dwell(k, low), 0.0);
  // V_sigma(t_u) >= V_M: no time outside (2-36), and never an error from the online form.
  ErrorNorms high;
  high.tracking_lyapunov = 0.5;
  EXPECT_EQ(Thm21().max_dwell(k, high), 0.0);
  high.tracking_lyapunov = 0.8;
  EXPECT_EQ(Thm21().max_dwell(k, high), 0.0);
  // The budget depends on V_sigma only, however it splits into V1 and V2.
  ErrorNorms all_v1, all_v2;
  all_v1.tracking_lyapunov = 0.02;
  all_v2.e_tilde = 0.2;  // ½ 0.04 = 0.02
  EXPECT_NEAR(Thm21().max_dwell(k, all_v1), Thm21().max_dwell(k, all_v2), 1e-15);
}

// ---- the policy a chapter 2 design builds from the form ----------------------

supervisor::DwellPolicyConfig CertifiedPolicy() {
  supervisor::DwellPolicyConfig c;
  c.condition = DwellCondition::kThm21;
  c.tracking_gain = 0.2;         // k1
  c.second_tracking_gain = 0.8;  // k2
  c.observer_gain = 1.2;         // k3
  c.lipschitz = 0.7;             // c = v_max
  c.d_bar = 0.05;
  c.V_M = 0.5;
  c.V_T = 0.005;
  return c;
}

TEST(Thm21Policy, EvaluatesTheFormWithTheBoundsOnVsigma) {
  const supervisor::DwellPolicy policy(CertifiedPolicy());
  EXPECT_EQ(policy.UpperBound(), 0.5);
  EXPECT_EQ(policy.Threshold(), 0.005);
  EXPECT_EQ(policy.rates().lambda_s, 0.4);
  EXPECT_EQ(policy.condition().name, "thm2.1");
  EXPECT_EQ(supervisor::ParseDwellCondition("thm2.1"), DwellCondition::kThm21);
  EXPECT_EQ(supervisor::ToString(DwellCondition::kThm21), "thm2.1");
  EXPECT_FALSE(supervisor::BoundsLyapunovValue(DwellCondition::kThm21));  // not a chapter 3 condition
  ErrorNorms exit;
  exit.tracking_lyapunov = 0.004;
  exit.e_tilde = std::sqrt(0.002);
  EXPECT_NEAR(policy.MaxDwell(exit), 1.8779668366051129, 1e-12);  // from V_sigma(t_u) = V_T, as ch2-certified
  EXPECT_NEAR(policy.WorstCaseBound(exit, policy.MaxDwell(exit)), 0.5, 1e-13);
  EXPECT_EQ(policy.BoundedValue(exit), exit.DesignLyapunovValue());
}

TEST(Thm21Policy, ValidatesTheoremTwoOnesRulesInOneLine) {
  struct Case {
    const char* field;
    double value;
    std::string expected;
  };
  for (const Case& c : {Case{"tracking_gain", 0.0, "tracking_gain = 0; expected > 0"},
                        Case{"second_tracking_gain", -0.8, "second_tracking_gain = -0.8; expected > 0"},
                        Case{"observer_gain", 0.0, "observer_gain = 0; expected > 0"},
                        Case{"lipschitz", -0.7, "lipschitz = -0.7; expected >= 0"},
                        Case{"V_T", 0.5, "V_T = 0.5; expected < V_M = 0.5"},
                        Case{"V_T", 0.7, "V_T = 0.7; expected < V_M = 0.5"}}) {
    supervisor::DwellPolicyConfig config = CertifiedPolicy();
    const std::string field = c.field;
    if (field == "tracking_gain") config.tracking_gain = c.value;
    if (field == "second_tracking_gain") config.second_tracking_gain = c.value;
    if (field == "observer_gain") config.observer_gain = c.value;
    if (field == "lipschitz") config.lipschitz = c.value;
    if (field == "V_T") config.V_T = c.value;
    EXPECT_EQ(config.Validate(), c.expected);
    EXPECT_THROW(supervisor::DwellPolicy{config}, std::invalid_argument);
  }
  // k3 need not exceed c (Theorem 2.1 has no k2 > c rule of Theorem 3.1).
  supervisor::DwellPolicyConfig slow_observer = CertifiedPolicy();
  slow_observer.observer_gain = 0.1;
  EXPECT_EQ(slow_observer.Validate(), "");
}

// The explorer's Theorem 5.2 and Remark 5.1 (§5.3.2, §5.4.2): V_e_tilde = |e_tilde_e| bounded by
// e_tilde_e,M from the actual reset error at each update, not only the worst case V_r_tilde,I.

supervisor::DwellPolicy ExplorerPolicy(DwellCondition condition, double lambda_e_u) {
  supervisor::DwellPolicyConfig c;
  c.condition = condition;
  c.lipschitz = lambda_e_u;
  c.d_bar = 0.0067;  // §5.5
  c.e_M = 0.4;
  return supervisor::DwellPolicy(c);
}

TEST(ExplorerOnlineForms, DescribeTheExplorer) {
  for (DwellCondition id : {DwellCondition::kThm52, DwellCondition::kRem51}) {
    const OnlineForm& f = OnlineFormOf(id);
    EXPECT_EQ(f.id, id);
    EXPECT_EQ(f.bounded, BoundedQuantity::kEstimationError);
    EXPECT_EQ(f.threshold_quantity, ThresholdQuantity::kNone);
    EXPECT_EQ(f.bounded_symbol, "|e_tilde_e|");
    EXPECT_TRUE(f.reset_map);
    EXPECT_EQ(f.design, "chapter5-explorer");
    EXPECT_EQ(f.threshold_name, "");                // no exit threshold (Remark 5.1, Theorem 5.2)
    EXPECT_EQ(f.reset_bound_name, "etilde_r_I");    // the worst-case reset error, named apart
    EXPECT_EQ(ConditionOf(id).online, &f);
  }
  // The relay (thm5.1) names the same bound, ẽ_r,I at its target, and has no threshold either.
  const OnlineForm& relay = OnlineFormOf(DwellCondition::kThm51);
  EXPECT_EQ(relay.threshold_name, "");
  EXPECT_EQ(relay.threshold_quantity, ThresholdQuantity::kNone);
  EXPECT_EQ(relay.reset_bound_name, "etilde_r_I");
  // No other condition names a reset bound.
  for (const BudgetCondition* c : OnlineConditions()) {
    if (c->online->design != "chapter5-explorer" && c->online->design != "chapter5-relay") {
      EXPECT_EQ(c->online->reset_bound_name, "") << c->name;
    }
  }
  EXPECT_EQ(ConditionOf(DwellCondition::kThm52).name, "thm5.2");
  EXPECT_EQ(ConditionOf(DwellCondition::kRem51).name, "rem5.1");
  EXPECT_EQ(supervisor::ParseDwellCondition("rem5.1"), DwellCondition::kRem51);
  EXPECT_EQ(FindBudgetCondition("thm5.3").online, nullptr);  // a bound on |e_e|, not a dwell
  EXPECT_EQ(FindBudgetCondition("thm5.4").online, nullptr);  // a gain rule
}

TEST(ExplorerOnlineForms, MaxDwellIsRemark51FromTheActualResetError) {
  const supervisor::DwellPolicy rem51 = ExplorerPolicy(DwellCondition::kRem51, 0.0);
  ErrorNorms at_update;
  at_update.e_tilde = 0.2;  // the worst case V_r_tilde,I: §5.5's 29.85 s
  EXPECT_EQ(rem51.MaxDwell(at_update), Rem51ExplorerMaxTimeBetweenUpdates(0.0067, 0.4, 0.2));
  EXPECT_NEAR(rem51.MaxDwell(at_update), 29.850746268656716, 1e-12);
  at_update.e_tilde = 0.05;  // a relay that knew itself to 5 cm at contact: (0.4 - 0.05)/0.0067
  EXPECT_NEAR(rem51.MaxDwell(at_update), 0.35 / 0.0067, 1e-12);
  at_update.e_tilde = 0.4;  // nothing left
  EXPECT_EQ(rem51.MaxDwell(at_update), 0.0);
  at_update.e_tilde = std::nan("");
  EXPECT_EQ(rem51.MaxDwell(at_update), 0.0);
  // Worst case (5-19) at lambda_e^u = 0: |e_tilde_e(t_a)| + d_bar_e tau, reaching e_tilde_e,M at the budget.
  at_update.e_tilde = 0.05;
  EXPECT_NEAR(rem51.WorstCaseBound(at_update, 10.0), 0.05 + 0.067, 1e-15);
  EXPECT_NEAR(rem51.WorstCaseBound(at_update, rem51.MaxDwell(at_update)), 0.4, 1e-14);
  EXPECT_EQ(rem51.MinDwell(at_update), 0.0);
  EXPECT_EQ(rem51.BoundedValue(at_update), 0.05);
}

TEST(ExplorerOnlineForms, Thm52IsTheGeneralFormAndRemark51ItsLimit) {
  ErrorNorms at_update;
  for (double e : {0.0, 0.1, 0.2, 0.35}) {
    at_update.e_tilde = e;
    const supervisor::DwellPolicy thm52 = ExplorerPolicy(DwellCondition::kThm52, 0.1);
    EXPECT_NEAR(thm52.MaxDwell(at_update), Thm52ExplorerMaxTimeBetweenUpdates(0.1, 0.0067, 0.4, e), 1e-12) << e;
    EXPECT_NEAR(thm52.WorstCaseBound(at_update, thm52.MaxDwell(at_update)), 0.4, 1e-12) << e;
    const supervisor::DwellPolicy no_drift = ExplorerPolicy(DwellCondition::kThm52, 0.0);
    EXPECT_EQ(no_drift.MaxDwell(at_update), ExplorerPolicy(DwellCondition::kRem51, 0.5).MaxDwell(at_update)) << e;
  }
}

}  // namespace
}  // namespace dwell::theory

