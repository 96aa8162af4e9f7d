// Dwell-time budgets (budget.hpp): every named condition computes from plausible
// inputs (the dissertation's experiments where it gives them) to the values
// worked out by hand; defaults are applied and reported; unknown, missing and
// invalid parameters give one-line errors naming the parameter.

#include "dwell/theory/budget.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "dwell/error.hpp"
#include "dwell/theory/dwell_time.hpp"

namespace dwell::theory {
namespace {

constexpr double kRel = 1e-12;
double Tol(double expected) { return kRel * std::abs(expected); }

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

const NamedValue* FindValue(const std::vector<NamedValue>& values, const std::string& name) {
  const auto it = std::find_if(values.begin(), values.end(), [&](const NamedValue& v) { return v.name == name; });
  return it == values.end() ? nullptr : &*it;
}

/// The message of the std::invalid_argument `call` throws; a test failure if none.
template <class F>
std::string InvalidArgumentMessage(F&& call) {
  try {
    call();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected std::invalid_argument";
  return {};
}

/// The InvalidParameter `call` throws; a test failure (and an empty result) if it throws anything else.
template <class F>
std::optional<InvalidParameter> InvalidParameterThrown(F&& call) {
  try {
    call();
  } catch (const InvalidParameter& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected dwell::InvalidParameter, got: " << e.what();
    return std::nullopt;
  }
  ADD_FAILURE() << "expected dwell::InvalidParameter, nothing thrown";
  return std::nullopt;
}

TEST(BudgetConditions, ListsEveryConditionInTheDissertationsOrder) {
  std::vector<std::string> names;
  for (const auto& c : BudgetConditions()) names.push_back(c.name);
  EXPECT_EQ(names, (std::vector<std::string>{"thm2.1", "thm3.1", "rem3.1", "thm4.1", "rem4.1", "rem4.2", "thm4.1-reset",
                                             "rem4.2-reset", "thm5.1", "thm5.2", "rem5.1", "thm5.3",
                                             "thm5.4"}));
}

TEST(BudgetConditions, ParametersAreDocumentedAndDefaultsResolve) {
  for (const auto& c : BudgetConditions()) {
    SCOPED_TRACE(c.name);
    EXPECT_FALSE(c.title.empty());
    EXPECT_FALSE(c.citation.empty());
    EXPECT_NE(c.compute, nullptr);
    for (const auto& p : c.parameters) {
      SCOPED_TRACE(p.name);
      EXPECT_FALSE(p.meaning.empty());
      EXPECT_FALSE(p.default_value && !p.default_from.empty()) << "a default is a number or a reference, not both";
      if (!p.default_from.empty() && !p.default_from.starts_with("rule:")) {
        const bool known = std::any_of(c.parameters.begin(), c.parameters.end(),
                                       [&](const BudgetParameter& q) { return q.name == p.default_from; });
        EXPECT_TRUE(known) << "defaults from unknown parameter " << p.default_from;
      }
    }
  }
}

TEST(FindBudgetCondition, FindsEachByName) {
  for (const auto& c : BudgetConditions()) EXPECT_EQ(&FindBudgetCondition(c.name), &c);
}

TEST(FindBudgetCondition, UnknownNameListsTheKnownNames) {
  const std::string message = InvalidArgumentMessage([] { FindBudgetCondition("nope"); });
  EXPECT_TRUE(Contains(message, "'nope'")) << message;
  for (const auto& c : BudgetConditions()) EXPECT_TRUE(Contains(message, c.name)) << message;
  EXPECT_FALSE(Contains(message, "\n")) << message;
}

// ---------------------------------------------------------------------------
// Every condition computes
// ---------------------------------------------------------------------------

struct BudgetCase {
  std::string condition;
  ParameterValues given;
  std::optional<double> min_inside_s;
  std::optional<double> max_outside_s;
  std::vector<std::pair<std::string, double>> derived;
};

// Shown by gtest (and in ctest's test names) instead of the struct's bytes.
void PrintTo(const BudgetCase& c, std::ostream* os) { *os << c.condition; }

class EveryCondition : public testing::TestWithParam<BudgetCase> {};

TEST_P(EveryCondition, ComputesTheHandValues) {
  const BudgetCase& c = GetParam();
  const BudgetCondition& condition = FindBudgetCondition(c.condition);
  const Budget b = ComputeBudget(condition, c.given);
  EXPECT_EQ(b.condition, c.condition);
  EXPECT_EQ(b.citation, condition.citation);
  ASSERT_EQ(b.min_inside_s.has_value(), c.min_inside_s.has_value());
  if (c.min_inside_s) {
    EXPECT_NEAR(*b.min_inside_s, *c.min_inside_s, Tol(*c.min_inside_s));
  }
  ASSERT_EQ(b.max_outside_s.has_value(), c.max_outside_s.has_value());
  if (c.max_outside_s) {
    EXPECT_NEAR(*b.max_outside_s, *c.max_outside_s, Tol(*c.max_outside_s));
  }
  ASSERT_EQ(b.derived.size(), c.derived.size());
  for (const auto& [name, value] : c.derived) {
    const NamedValue* d = FindValue(b.derived, name);
    ASSERT_NE(d, nullptr) << name;
    EXPECT_NEAR(d->value, value, Tol(value)) << name;
    EXPECT_FALSE(d->meaning.empty()) << name;
  }
  // Every given value is reported back as given, not defaulted.
  for (const auto& [name, value] : c.given) {
    const NamedValue* used = FindValue(b.inputs, name);
    ASSERT_NE(used, nullptr) << name;
    EXPECT_EQ(used->value, value) << name;
    EXPECT_FALSE(used->defaulted) << name;
  }
  // Inputs come in the condition's parameter order.
  std::size_t next = 0;
  for (const auto& used : b.inputs) {
    while (next < condition.parameters.size() && condition.parameters[next].name != used.name) ++next;
    EXPECT_LT(next, condition.parameters.size()) << used.name << " out of order";
  }
}

std::vector<BudgetCase> Cases() {
  return {
      // Theorem 2.1: lambda_s = 2 min(1, 2, 3) = 2, lambda_u = 2 * 0.5 + 1 = 2, eps = 0.5 * 0.06^2 = 0.0018.
      // min (V_entry = V_M): ln(0.2025/1e-4)/2 = 3.8066624897703198
      // max (V_exit = V_T):  0.5 ln((0.2025 + 0.0009)/(1e-4 + 0.0009)) = 0.5 ln(203.4) = 2.6575872418072298
      {"thm2.1",
       {{"k1", 1.0}, {"k2", 2.0}, {"k3", 3.0}, {"c", 0.5}, {"d_bar", 0.06}, {"V_M", 0.2025}, {"V_T", 1e-4}},
       3.8066624897703198,
       2.6575872418072298,
       {{"lambda_s", 2.0}, {"lambda_u", 2.0}, {"epsilon", 0.0018}, {"eps_over_lambda", 0.0009}}},
      // Theorem 3.1: lambda_s = 2 min(3, 3 - 0.5) = 5, lambda_u = 2, drift = 0.0018.
      // min: ln(2025)/5 = 1.5226649959081279; max: 0.5 ln(203.4) = 2.6575872418072298
      {"thm3.1",
       {{"k1", 3.0}, {"k2", 3.0}, {"c", 0.5}, {"d_bar", 0.06}, {"V_M", 0.2025}, {"V_T", 1e-4}},
       1.5226649959081279,
       2.6575872418072298,
       {{"lambda_s", 5.0}, {"lambda_u", 2.0}, {"drift", 0.0018}}},
      // Remark 3.1, Section 3.7 numbers: lambda_s = 2 min(0.4, 0.6) = 0.8;
      // min: ln(0.405/0.0098)/0.8 = 3.7215046814300129/0.8 = 4.6518808517875161
      // max (e2_exit = sqrt(2 * 0.0098) = 0.14): (sqrt(0.0196 + 0.7904) - 0.14)/0.035 = 0.76/0.035 = 21.714285714285714
      {"rem3.1",
       {{"k1", 0.4}, {"k2", 0.6}, {"c", 0.0}, {"d_bar", 0.035}, {"V_M", 0.405}, {"V_T", 0.0098}},
       4.6518808517875161,
       21.714285714285714,
       {{"lambda_s", 0.8}}},
      // Theorem 4.1, Section 4.6 gains: min = ln((0.9 + 0.9)/0.14)/min(0.4, 4) = 6.3847488031873794;
      // etilde_exit = 0.9 e^{-4 * 6.38475} = 7.29118e-12; kappa = 0.00125/0.5 = 0.0025;
      // max: first tau with 0.14 e^{-0.4 tau} + sqrt(etilde^2 e^{tau} + 0.0025 (e^{tau} - 1)) = 0.9,
      // scanning and bisecting in 50-digit arithmetic: 5.7525178098051236.
      {"thm4.1",
       {{"lambda_s", 0.4}, {"lambda_etilde", 4.0}, {"lambda_u", 0.5}, {"delta", 0.00125}, {"e_M", 0.9}, {"ehat_T", 0.14}},
       6.3847488031873794,
       5.7525178098051236,
       {{"kappa", 0.0025}}},
      // Remark 4.1, same inputs: ln(((0.9 - 0.14)^2 + 0.0025)/(7.29118e-12^2 + 0.0025)) = ln(232.04) = 5.4469097705978636
      {"rem4.1",
       {{"lambda_s", 0.4}, {"lambda_etilde", 4.0}, {"lambda_u", 0.5}, {"delta", 0.00125}, {"e_M", 0.9}, {"ehat_T", 0.14}},
       6.3847488031873794,
       5.4469097705978636,
       {{"kappa", 0.0025}}},
      // Remark 4.2, Section 4.6 with the observer: (0.9 - 0.14 - 7.29118e-12)/0.05 = 15.199999999854176
      {"rem4.2",
       {{"lambda_s", 0.4}, {"lambda_etilde", 4.0}, {"d_bar", 0.05}, {"e_M", 0.9}, {"ehat_T", 0.14}},
       6.3847488031873794,
       15.199999999854176,
       {}},
      // Reset map: (1/(2 * 0.5)) ln((0.81 + 0.0025)/(0 + 0.0025)) = ln(325) = 5.7838251823297375; no minimum dwell.
      {"thm4.1-reset", {{"lambda_u", 0.5}, {"delta", 0.00125}, {"e_M", 0.9}}, 0.0, 5.7838251823297375, {}},
      // Section 4.6 with the reset map: 0.9/0.05 = 18 s.
      {"rem4.2-reset", {{"d_bar", 0.05}, {"e_M", 0.9}}, 0.0, 18.0, {}},
      // (5-15): 2 ln((0.02 + 0.02)/0.02) = 2 ln 2 = 1.3862943611198906
      {"thm5.1", {{"lambda_r_u", 0.5}, {"delta_r_u", 0.01}, {"V_bound", 0.02}}, 0.0, 1.3862943611198906, {}},
      // (5-18): 10 ln(0.467/0.267) = 5.5908059926864778
      {"thm5.2",
       {{"lambda_e_u", 0.1}, {"delta_e_u", 0.0067}, {"V_eM", 0.4}, {"V_rI", 0.2}},
       std::nullopt,
       5.5908059926864778,
       {}},
      // Remark 5.1, Section 5.5: 0.2/0.0067 = 29.850746268656716
      {"rem5.1", {{"delta_e_u", 0.0067}, {"V_eM", 0.4}, {"V_rI", 0.2}}, std::nullopt, 29.850746268656716, {}},
      // Theorem 5.3, §5.5 with V = ||.||: 0.2/(1 - exp(-0.18 * 30)) = 0.200907414600012; + 0.4 = 0.6009 m
      {"thm5.3",
       {{"lambda_e_a", 0.18}, {"dt_e_u", 30.0}, {"V_eM", 0.4}, {"V_rI", 0.2}},
       std::nullopt,
       std::nullopt,
       {{"V_hat_limit", 0.200907414600012}, {"e_eM_least", 0.600907414600012}}},
      // (5-22): -(1/30) ln((0.5 + 0.2 - 0.4)/0.5) = 0.017027520792199689
      {"thm5.4",
       {{"dt_e_u", 30.0}, {"V_hat_bound", 0.5}, {"V_rI", 0.2}, {"V_eM", 0.4}},
       std::nullopt,
       std::nullopt,
       {{"lambda_e_a_min", 0.017027520792199689}}},
  };
}

INSTANTIATE_TEST_SUITE_P(Budgets, EveryCondition, testing::ValuesIn(Cases()),
                         [](const testing::TestParamInfo<BudgetCase>& param_info) {
                           std::string name = param_info.param.condition;
                           std::replace_if(name.begin(), name.end(), [](char ch) { return ch == '.' || ch == '-'; }, '_');
                           return name;
                         });

TEST(EveryCondition, CasesCoverEveryCondition) {
  std::vector<std::string> covered;
  for (const auto& c : Cases()) covered.push_back(c.condition);
  for (const auto& c : BudgetConditions()) {
    EXPECT_NE(std::find(covered.begin(), covered.end(), c.name), covered.end()) << c.name << " has no test case";
  }
}

// ---------------------------------------------------------------------------
// Theorem 2.1
// ---------------------------------------------------------------------------

/// The Section 2.5 gains within Theorem 2.1, c = v_max = 0.7 m/s, d_bar = 0.05, V_M = 0.5, V_T = 0.005.
const ParameterValues kThm21{{"k1", 0.2},     {"k2", 0.8},  {"k3", 1.2},   {"c", 0.7},
                             {"d_bar", 0.05}, {"V_M", 0.5}, {"V_T", 0.005}};

TEST(Thm21Budget, CertifiedRobotWorstCaseEntryAndExit) {
  const Budget b = ComputeBudget(FindBudgetCondition("thm2.1"), kThm21);
  // lambda_s = 2 min(0.2, 0.8, 1.2) = 0.4 (2-39); lambda_u = 2 * 0.7 + 1 = 2.4, eps = 0.5 * 0.05^2 = 0.00125 (2-38).
  // min (V_entry = V_M): ln(0.5/0.005)/0.4 = ln(100)/0.4 = 11.512925464970228
  // max (V_exit = V_T): ln((0.5 + 0.00125/2.4)/(0.005 + 0.00125/2.4))/2.4 = 1.8779668366051129
  EXPECT_NEAR(*b.min_inside_s, 11.512925464970228, Tol(11.512925464970228));
  EXPECT_NEAR(*b.max_outside_s, 1.8779668366051129, Tol(1.8779668366051129));
  EXPECT_TRUE(FindValue(b.inputs, "V_entry")->defaulted);
  EXPECT_EQ(FindValue(b.inputs, "V_entry")->value, 0.5);
  EXPECT_EQ(FindValue(b.inputs, "V_exit")->value, 0.005);
  // The budget's maximum dwell is where the worst case (2-40) reaches V_M.
  EXPECT_NEAR(Thm21WorstCaseBound(2.4, 0.00125, 0.005, *b.max_outside_s), 0.5, 1e-13);
}

TEST(Thm21Budget, HasTheChapter2OnlineForm) {
  const BudgetCondition& c = FindBudgetCondition("thm2.1");
  ASSERT_NE(c.online, nullptr);
  EXPECT_EQ(c.online->id, DwellCondition::kThm21);
  EXPECT_EQ(c.online->design, "chapter2");
  EXPECT_EQ(c.online->bounded, BoundedQuantity::kDesignLyapunovValue);
  EXPECT_EQ(&ConditionOf(DwellCondition::kThm21), &c);
  EXPECT_EQ(&FindOnlineCondition("thm2.1"), &c);
  EXPECT_TRUE(Contains(c.citation, "(2-40)")) << c.citation;
}

// ---------------------------------------------------------------------------
// Defaults
// ---------------------------------------------------------------------------

TEST(BudgetDefaults, WorstCaseEntryAndExitAreAppliedAndReported) {
  const Budget b = ComputeBudget(FindBudgetCondition("thm3.1"),
                                 {{"k1", 3.0}, {"k2", 3.0}, {"d_bar", 0.06}, {"V_M", 0.2025}, {"V_T", 1e-4}});
  std::vector<std::string> order;
  for (const auto& v : b.inputs) order.push_back(v.name);
  EXPECT_EQ(order, (std::vector<std::string>{"k1", "k2", "c", "d_bar", "V_M", "V_T", "V_entry", "V_exit"}));
  const NamedValue* c = FindValue(b.inputs, "c");
  const NamedValue* V_entry = FindValue(b.inputs, "V_entry");
  const NamedValue* V_exit = FindValue(b.inputs, "V_exit");
  ASSERT_TRUE(c && V_entry && V_exit);
  EXPECT_TRUE(c->defaulted);
  EXPECT_EQ(c->value, 0.0);
  EXPECT_TRUE(V_entry->defaulted);
  EXPECT_EQ(V_entry->value, 0.2025);  // = V_M
  EXPECT_TRUE(V_exit->defaulted);
  EXPECT_EQ(V_exit->value, 1e-4);  // = V_T
  EXPECT_FALSE(FindValue(b.inputs, "k1")->defaulted);
  // c = 0: lambda_s = 2 min(3, 3) = 6, lambda_u = 1, drift = 0.0018.
  // min: ln(0.2025/1e-4)/6 = 7.6133249795406395/6 = 1.2688874965901066
  // max: ln((0.2025 + 0.0018)/(1e-4 + 0.0018)) = ln(0.2043/0.0019) = ln(107.52631578947368) = 4.6777356156511816
  EXPECT_NEAR(*b.min_inside_s, 1.2688874965901066, Tol(1.2688874965901066));
  EXPECT_NEAR(*b.max_outside_s, 4.6777356156511816, Tol(4.6777356156511816));
}

TEST(BudgetDefaults, GivenValuesOverrideDefaults) {
  const Budget b = ComputeBudget(FindBudgetCondition("thm3.1"), {{"k1", 3.0},
                                                                  {"k2", 3.0},
                                                                  {"c", 0.5},
                                                                  {"d_bar", 0.06},
                                                                  {"V_M", 0.2025},
                                                                  {"V_T", 1e-4},
                                                                  {"V_entry", 0.1},
                                                                  {"V_exit", 0.0}});
  EXPECT_FALSE(FindValue(b.inputs, "V_entry")->defaulted);
  EXPECT_FALSE(FindValue(b.inputs, "V_exit")->defaulted);
  // min: ln(0.1/1e-4)/5 = ln(1000)/5 = 1.3815510557964274
  // max: 0.5 ln((0.2025 + 0.0009)/(0 + 0.0009)) = 0.5 ln(226) = 2.7102674996361429
  EXPECT_NEAR(*b.min_inside_s, 1.3815510557964274, Tol(1.3815510557964274));
  EXPECT_NEAR(*b.max_outside_s, 2.7102674996361429, Tol(2.7102674996361429));
}

TEST(BudgetDefaults, Remark31E2DefaultsToItsLargestValue) {
  const ParameterValues given{{"k1", 0.4}, {"k2", 0.6}, {"d_bar", 0.035}, {"V_M", 0.405}, {"V_T", 0.0098}};
  const Budget b = ComputeBudget(FindBudgetCondition("rem3.1"), given);
  const NamedValue* e2 = FindValue(b.inputs, "e2_exit");
  ASSERT_NE(e2, nullptr);
  EXPECT_TRUE(e2->defaulted);
  EXPECT_NEAR(e2->value, 0.14, Tol(0.14));  // sqrt(2 * 0.0098) = sqrt(0.0196) = 0.14
  ParameterValues with_e2 = given;
  with_e2["e2_exit"] = 0.0;
  const Budget b0 = ComputeBudget(FindBudgetCondition("rem3.1"), with_e2);
  EXPECT_FALSE(FindValue(b0.inputs, "e2_exit")->defaulted);
  // sqrt(2 (0.405 - 0.0098))/0.035 = sqrt(0.7904)/0.035 = 0.88904443083571476/0.035 = 25.401269452448993
  EXPECT_NEAR(*b0.max_outside_s, 25.401269452448993, Tol(25.401269452448993));
}

TEST(BudgetDefaults, Chapter4ExitStateFollowsTheTheorem) {
  const ParameterValues given{{"lambda_s", 0.4}, {"lambda_etilde", 4.0}, {"d_bar", 0.05}, {"e_M", 0.9}, {"ehat_T", 0.14}};
  const Budget b = ComputeBudget(FindBudgetCondition("rem4.2"), given);
  for (const char* name : {"e_entry", "etilde_entry", "ehat_exit", "etilde_exit"}) {
    const NamedValue* v = FindValue(b.inputs, name);
    ASSERT_NE(v, nullptr) << name;
    EXPECT_TRUE(v->defaulted) << name;
  }
  EXPECT_EQ(FindValue(b.inputs, "e_entry")->value, 0.9);       // = e_M
  EXPECT_EQ(FindValue(b.inputs, "etilde_entry")->value, 0.9);  // = e_M
  EXPECT_EQ(FindValue(b.inputs, "ehat_exit")->value, 0.14);    // = ehat_T
  // (4-13) at the minimum dwell: 0.9 e^{-4 * 6.3847488031873794} = 0.9 (0.14/1.8)^{10} = 7.2911799200170851e-12
  EXPECT_NEAR(FindValue(b.inputs, "etilde_exit")->value, 7.2911799200170851e-12, 1e-10 * 7.2911799200170851e-12);
  // An exit state given explicitly is used as given.
  ParameterValues explicit_exit = given;
  explicit_exit["ehat_exit"] = 0.1;
  explicit_exit["etilde_exit"] = 0.2;
  const Budget bx = ComputeBudget(FindBudgetCondition("rem4.2"), explicit_exit);
  EXPECT_FALSE(FindValue(bx.inputs, "etilde_exit")->defaulted);
  EXPECT_NEAR(*bx.max_outside_s, 12.0, Tol(12.0));  // (0.9 - 0.1 - 0.2)/0.05 = 12
}

TEST(BudgetDefaults, ResetMapEtildeDefaultsToZero) {
  const Budget b = ComputeBudget(FindBudgetCondition("rem4.2-reset"), {{"d_bar", 0.05}, {"e_M", 0.9}});
  const NamedValue* etilde = FindValue(b.inputs, "etilde_exit");
  ASSERT_NE(etilde, nullptr);
  EXPECT_TRUE(etilde->defaulted);
  EXPECT_EQ(etilde->value, 0.0);
}

// ---------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------

const ParameterValues kThm31{{"k1", 3.0}, {"k2", 3.0}, {"c", 0.5}, {"d_bar", 0.06}, {"V_M", 0.2025}, {"V_T", 1e-4}};
const ParameterValues kThm41{{"lambda_s", 0.4}, {"lambda_etilde", 4.0}, {"lambda_u", 0.5},
                             {"delta", 0.00125}, {"e_M", 0.9},          {"ehat_T", 0.14}};

ParameterValues With(ParameterValues values, const std::string& name, double value) {
  values[name] = value;
  return values;
}
ParameterValues Without(ParameterValues values, const std::string& name) {
  values.erase(name);
  return values;
}

TEST(BudgetErrors, UnknownParameterListsTheExpectedOnes) {
  const std::string message =
      InvalidArgumentMessage([] { ComputeBudget(FindBudgetCondition("thm3.1"), With(kThm31, "k9", 1.0)); });
  EXPECT_TRUE(Contains(message, "thm3.1")) << message;
  EXPECT_TRUE(Contains(message, "unknown parameter 'k9'")) << message;
  EXPECT_TRUE(Contains(message, "k1, k2, c, d_bar, V_M, V_T, V_entry, V_exit")) << message;
  EXPECT_FALSE(Contains(message, "\n")) << message;
}

TEST(BudgetErrors, Thm21NeedsC) {
  // c of (2-38) has no safe default (c = sup |v1|): it is required and its meaning says so.
  const std::string message =
      InvalidArgumentMessage([] { ComputeBudget(FindBudgetCondition("thm2.1"), Without(kThm21, "c")); });
  EXPECT_TRUE(Contains(message, "thm2.1: parameter c is required")) << message;
  EXPECT_TRUE(Contains(message, "sup |v1|")) << message;
  EXPECT_FALSE(Contains(message, "\n")) << message;
}

TEST(BudgetErrors, MissingRequiredParameterIsNamed) {
  const std::string message =
      InvalidArgumentMessage([] { ComputeBudget(FindBudgetCondition("thm3.1"), Without(kThm31, "k1")); });
  EXPECT_TRUE(Contains(message, "thm3.1: parameter k1 is required")) << message;
  const std::string message41 =
      InvalidArgumentMessage([] { ComputeBudget(FindBudgetCondition("thm4.1"), Without(kThm41, "delta")); });
  EXPECT_TRUE(Contains(message41, "parameter delta is required")) << message41;
}

struct BudgetErrorCase {
  std::string name;
  std::string condition;
  ParameterValues given;
  std::string parameter;  ///< expected InvalidParameter::parameter()
  std::string shown;      ///< expected in the message
};

void PrintTo(const BudgetErrorCase& c, std::ostream* os) { *os << c.name; }

class BudgetInvalid : public testing::TestWithParam<BudgetErrorCase> {};

TEST_P(BudgetInvalid, NamesTheParameterAndValue) {
  const BudgetErrorCase& c = GetParam();
  const auto e = InvalidParameterThrown([&] { ComputeBudget(FindBudgetCondition(c.condition), c.given); });
  ASSERT_TRUE(e.has_value());
  const std::string what = e->what();
  EXPECT_EQ(e->parameter(), c.parameter) << what;
  EXPECT_TRUE(Contains(what, c.shown)) << "expected '" << c.shown << "' in: " << what;
  EXPECT_FALSE(Contains(what, "\n")) << what;
}

std::vector<BudgetErrorCase> ErrorCases() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  return {
      {"NaNValue", "thm3.1", With(kThm31, "k1", nan), "k1", "k1 = nan"},
      {"InfValue", "thm3.1", With(kThm31, "d_bar", inf), "d_bar", "d_bar = inf"},
      {"NegativeRate", "thm4.1", With(kThm41, "lambda_u", -0.5), "lambda_u", "lambda_u = -0.5"},
      {"VTAboveVM", "thm3.1", With(kThm31, "V_T", 0.3), "V_T", "V_T = 0.3 is invalid; expected < V_M = 0.2025"},
      {"VTEqualsVM", "thm2.1", With(kThm21, "V_T", 0.5), "V_T", "V_T = 0.5 is invalid; expected < V_M = 0.5"},
      {"Thm21VTAboveVM", "thm2.1", With(kThm21, "V_T", 0.6), "V_T", "V_T = 0.6"},
      {"Thm21ZeroK1", "thm2.1", With(kThm21, "k1", 0.0), "k1", "k1 = 0 is invalid; expected > 0"},
      {"Thm21NegativeK2", "thm2.1", With(kThm21, "k2", -0.8), "k2", "k2 = -0.8 is invalid; expected > 0"},
      {"Thm21ZeroK3", "thm2.1", With(kThm21, "k3", 0.0), "k3", "k3 = 0 is invalid; expected > 0"},
      {"Thm21NegativeC", "thm2.1", With(kThm21, "c", -0.7), "c", "c = -0.7 is invalid; expected >= 0"},
      {"Thm21NegativeDbar", "thm2.1", With(kThm21, "d_bar", -0.05), "d_bar", "d_bar = -0.05"},
      {"Thm21VExitAboveVM", "thm2.1", With(kThm21, "V_exit", 0.6), "V_exit", "V_exit = 0.6"},
      {"VExitAboveVM", "thm3.1", With(kThm31, "V_exit", 0.25), "V_exit", "V_exit = 0.25"},
      {"NegativeVM", "thm3.1", With(kThm31, "V_M", -1.0), "V_M", "V_M = -1"},
      {"NegativeVMRemark31", "rem3.1", With(kThm31, "V_M", -1.0), "V_M", "V_M = -1"},
      {"K2EqualsC", "thm3.1", With(kThm31, "k2", 0.5), "k2", "k2 = 0.5"},
      {"EMBelowTwiceEhatT", "thm4.1", With(kThm41, "e_M", 0.2), "e_M", "e_M = 0.2 is invalid; expected >= 2 ehat_T = 0.28"},
      {"EMBelowTwiceEhatTRemark42", "rem4.2",
       {{"lambda_s", 0.4}, {"lambda_etilde", 4.0}, {"d_bar", 0.05}, {"e_M", 0.2}, {"ehat_T", 0.14}},
       "e_M",
       "e_M = 0.2"},
      {"NegativeEM", "rem4.1", With(kThm41, "e_M", -0.9), "e_M", "e_M = -0.9"},
      {"ExitSumAboveEM", "thm4.1", With(With(kThm41, "ehat_exit", 0.5), "etilde_exit", 0.5), "ehat_exit + etilde_exit",
       "ehat_exit + etilde_exit = 1"},
      {"ResetEtildeAboveEM", "thm4.1-reset",
       {{"lambda_u", 0.5}, {"delta", 0.00125}, {"e_M", 0.9}, {"etilde_exit", 1.0}},
       "ehat_exit + etilde_exit",
       "ehat_exit + etilde_exit = 1"},
      {"VhatBoundAtGap", "thm5.4",
       {{"dt_e_u", 30.0}, {"V_hat_bound", 0.2}, {"V_rI", 0.2}, {"V_eM", 0.4}},
       "V_hat_bound",
       "V_hat_bound = 0.2 is invalid; expected > V_eM - V_rI = 0.2"},
      {"VrIAboveVeM", "rem5.1", {{"delta_e_u", 0.0067}, {"V_eM", 0.4}, {"V_rI", 0.5}}, "V_rI", "V_rI = 0.5"},
      {"ZeroVBound", "thm5.1", {{"lambda_r_u", 0.5}, {"delta_r_u", 0.01}, {"V_bound", 0.0}}, "V_bound", "V_bound = 0"},
  };
}

INSTANTIATE_TEST_SUITE_P(Budgets, BudgetInvalid, testing::ValuesIn(ErrorCases()),
                         [](const testing::TestParamInfo<BudgetErrorCase>& param_info) { return param_info.param.name; });

}  // namespace
}  // namespace dwell::theory
