#include "dwell/theory/budget.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dwell/theory/dwell_time.hpp"
#include "dwell/math/validate.hpp"

namespace dwell::theory {

// ---- BudgetInputs -------------------------------------------------------------

BudgetInputs::BudgetInputs(const BudgetCondition& condition, const ParameterValues& given)
    : condition_(condition), given_(given) {}

const BudgetParameter& BudgetInputs::Parameter(const std::string& name) const {
  for (const auto& p : condition_.parameters) {
    if (p.name == name) return p;
  }
  throw std::logic_error(fmt::format("budget condition {} reads undeclared parameter {}", condition_.name, name));
}

double BudgetInputs::operator()(const std::string& name) {
  const BudgetParameter& parameter = Parameter(name);
  if (auto it = given_.find(name); it != given_.end()) {
    used_[name] = {name, parameter.meaning, it->second, false};
    return it->second;
  }
  double value = 0.0;
  if (parameter.default_value) {
    value = *parameter.default_value;
  } else if (!parameter.default_from.empty() && !parameter.default_from.starts_with("rule:")) {
    value = (*this)(parameter.default_from);
  } else {
    throw std::invalid_argument(
        fmt::format("{}: parameter {} is required ({})", condition_.name, name, parameter.meaning));
  }
  used_[name] = {name, parameter.meaning, value, true};
  return value;
}

double BudgetInputs::Or(const std::string& name, double rule_value) {
  const BudgetParameter& parameter = Parameter(name);
  if (auto it = given_.find(name); it != given_.end()) {
    used_[name] = {name, parameter.meaning, it->second, false};
    return it->second;
  }
  used_[name] = {name, parameter.meaning, rule_value, true};
  return rule_value;
}

std::vector<NamedValue> BudgetInputs::Used() const {
  std::vector<NamedValue> out;
  for (const auto& p : condition_.parameters) {
    if (auto it = used_.find(p.name); it != used_.end()) out.push_back(it->second);
  }
  return out;
}

// ---- conditions -----------------------------------------------------------------

namespace {

BudgetParameter Required(std::string name, std::string meaning) { return {std::move(name), std::move(meaning), {}, {}}; }
BudgetParameter DefaultsTo(std::string name, std::string meaning, double value) {
  return {std::move(name), std::move(meaning), value, {}};
}
BudgetParameter DefaultsFrom(std::string name, std::string meaning, std::string other) {
  return {std::move(name), std::move(meaning), {}, std::move(other)};
}
BudgetParameter DefaultsByRule(std::string name, std::string meaning, std::string rule) {
  return {std::move(name), std::move(meaning), {}, "rule: " + std::move(rule)};
}

void RequireVTBelowVM(const std::string& condition, double V_T, double V_M) {
  detail::RequirePositive(condition, "V_M", V_M);
  detail::RequirePositive(condition, "V_T", V_T);
  detail::RequireLess(condition, "V_T", V_T, "V_M", V_M);
}

void RequireEMAtLeastTwiceEhatT(const std::string& condition, double e_M, double ehat_T) {
  detail::RequirePositive(condition, "ehat_T", ehat_T);
  if (!(e_M >= 2.0 * ehat_T)) {
    detail::Fail(condition, "e_M", e_M, fmt::format(">= 2 ehat_T = {} (Section 4.3)", 2.0 * ehat_T));
  }
}

Budget Make(const BudgetInputs& in, const BudgetCondition& c, std::optional<double> min_inside,
            std::optional<double> max_outside, std::vector<NamedValue> derived) {
  return {c.name, c.citation, min_inside, max_outside, std::move(derived), in.Used()};
}

const BudgetCondition& Self(const char* name) { return FindBudgetCondition(name); }

// Parameters shared by several conditions.
const BudgetParameter kVM = Required("V_M", "V_M, maximum bound on the Lyapunov-like function V_sigma");
const BudgetParameter kVT = Required("V_T", "V_T, threshold V_sigma must reach before leaving F (< V_M)");
const BudgetParameter kVEntry = DefaultsFrom("V_entry", "V_sigma at entry into F, t_i^a (worst case V_M)", "V_M");
const BudgetParameter kVExit = DefaultsFrom("V_exit", "V_sigma at exit from F, t_i^u (worst case V_T)", "V_T");
const BudgetParameter kDBar = Required("d_bar", "d_bar, bound on the disturbance norm ||d(t)||");
const BudgetParameter kC = DefaultsTo("c", "c, Lipschitz constant of the drift f (0 for a single integrator)", 0.0);
const BudgetParameter kEM = Required("e_M", "e_M, desired bound on the tracking error ||e||");
const BudgetParameter kEhatT = Required("ehat_T", "ehat_T, threshold ||e_hat|| must reach before leaving F");
const BudgetParameter kLambdaS = Required("lambda_s", "lambda_s, decay rate of ||e|| in F and of ||e_hat|| outside (4-7), (4-8)");
const BudgetParameter kLambdaEtilde = Required("lambda_etilde", "lambda_etilde, decay rate of ||e_tilde|| in F (4-9)");
const BudgetParameter kLambdaU = Required("lambda_u", "lambda_u, growth rate of V_etilde = 1/2 ||e_tilde||^2 outside F (4-9)");
const BudgetParameter kDelta = Required("delta", "delta, constant term of (4-9)");
const BudgetParameter kEEntry = DefaultsFrom("e_entry", "||e(t_i^a)|| at entry (worst case e_M)", "e_M");
const BudgetParameter kEtildeEntry =
    DefaultsFrom("etilde_entry", "||e_tilde(t_i^a)|| at entry (worst case e_M)", "e_M");
const BudgetParameter kEhatExit = DefaultsFrom("ehat_exit", "||e_hat(t_i^u)|| at exit (worst case ehat_T)", "ehat_T");
const BudgetParameter kEtildeExit = DefaultsByRule(
    "etilde_exit", "||e_tilde(t_i^u)|| at exit", "etilde_entry exp(-lambda_etilde min_inside), the bound (4-13)");

Budget ComputeThm21(BudgetInputs& in) {
  const auto& c = Self("thm2.1");
  const Thm21Rates r = Thm21RatesFromGains(in("k1"), in("k2"), in("k3"), in("c"), in("d_bar"));
  const double V_M = in("V_M"), V_T = in("V_T");
  RequireVTBelowVM(c.name, V_T, V_M);
  return Make(in, c, Thm21MinVisibilityDwell(r.lambda_s, V_T, in("V_entry")),
              Thm21MaxLossOfVisibilityDwell(r.lambda_u, r.epsilon, V_M, in("V_exit")),
              {{"lambda_s", "2 min(k1, k2, k3) (2-39)", r.lambda_s},
               {"lambda_u", "2c + 1 (2-38)", r.lambda_u},
               {"epsilon", "1/2 d_bar^2 (2-38)", r.epsilon},
               {"eps_over_lambda", "epsilon/lambda_u, offset of the worst-case bound (2-40)",
                r.epsilon / r.lambda_u}});
}

Budget ComputeThm31Like(BudgetInputs& in, const BudgetCondition& c, bool single_integrator) {
  const Thm31Rates r = Thm31RatesFromGains(in("k1"), in("k2"), in("c"), in("d_bar"));
  const double V_M = in("V_M"), V_T = in("V_T");
  RequireVTBelowVM(c.name, V_T, V_M);
  const double min_inside = Thm31MinFeedbackDwell(r.lambda_s, V_T, in("V_entry"));
  const double V_exit = in("V_exit");
  std::vector<NamedValue> derived = {{"lambda_s", "2 min(k1, k2 - c) (3-20)", r.lambda_s}};
  if (!single_integrator) {
    derived.push_back({"lambda_u", "2c + 1 (3-19)", r.lambda_u});
    derived.push_back({"drift", "1/2 d_bar^2 (3-19)", r.drift});
    return Make(in, c, min_inside, Thm31MaxLossOfFeedbackDwell(r.lambda_u, in("d_bar"), V_M, V_exit), derived);
  }
  // ||e2|| <= sqrt(2 V_sigma) since V_sigma = 1/2 ||e1||^2 + 1/2 ||e2||^2 (3-13)-(3-15).
  const double e2_exit = in.Or("e2_exit", std::sqrt(2.0 * V_exit));
  return Make(in, c, min_inside, Rem31MaxLossOfFeedbackDwell(in("d_bar"), V_M, V_exit, e2_exit), derived);
}
Budget ComputeThm31(BudgetInputs& in) { return ComputeThm31Like(in, Self("thm3.1"), false); }
Budget ComputeRem31(BudgetInputs& in) { return ComputeThm31Like(in, Self("rem3.1"), true); }

enum class Ch4Max { kTheorem, kRemark41, kRemark42 };

Budget ComputeCh4(BudgetInputs& in, const BudgetCondition& c, Ch4Max form) {
  const double lambda_s = in("lambda_s"), lambda_etilde = in("lambda_etilde");
  const double e_M = in("e_M"), ehat_T = in("ehat_T");
  detail::RequirePositive(c.name, "e_M", e_M);
  RequireEMAtLeastTwiceEhatT(c.name, e_M, ehat_T);
  const double etilde_entry = in("etilde_entry");
  const double min_inside = Thm41MinFeedbackDwell(lambda_s, lambda_etilde, ehat_T, in("e_entry"), etilde_entry);
  const Thm41ExitState exit{e_M, in("ehat_exit"), in.Or("etilde_exit", etilde_entry * std::exp(-lambda_etilde * min_inside))};
  if (form == Ch4Max::kRemark42) return Make(in, c, min_inside, Rem42MaxLossOfFeedbackDwell(in("d_bar"), exit), {});
  const Thm41Rates rates{lambda_s, lambda_etilde, in("lambda_u"), in("delta")};
  const double max_outside = form == Ch4Max::kTheorem ? Thm41MaxLossOfFeedbackDwell(rates, exit)
                                                      : Rem41MaxLossOfFeedbackDwell(rates.lambda_u, rates.delta, exit);
  return Make(in, c, min_inside, max_outside,
              {{"kappa", "delta/lambda_u, offset of the e_tilde bound (4-15), see FIDELITY.md",
                rates.delta / rates.lambda_u}});
}
Budget ComputeThm41(BudgetInputs& in) { return ComputeCh4(in, Self("thm4.1"), Ch4Max::kTheorem); }
Budget ComputeRem41(BudgetInputs& in) { return ComputeCh4(in, Self("rem4.1"), Ch4Max::kRemark41); }
Budget ComputeRem42(BudgetInputs& in) { return ComputeCh4(in, Self("rem4.2"), Ch4Max::kRemark42); }

Budget ComputeThm41Reset(BudgetInputs& in) {
  const auto& c = Self("thm4.1-reset");
  return Make(in, c, 0.0,
              Thm41ResetMapMaxLossOfFeedbackDwell(in("lambda_u"), in("delta"), in("e_M"), in("etilde_exit")), {});
}

Budget ComputeRem42Reset(BudgetInputs& in) {
  const auto& c = Self("rem4.2-reset");
  return Make(in, c, 0.0, Rem42MaxLossOfFeedbackDwell(in("d_bar"), {in("e_M"), 0.0, in("etilde_exit")}), {});
}

Budget ComputeThm51(BudgetInputs& in) {
  const auto& c = Self("thm5.1");
  return Make(in, c, 0.0, Thm51RelayMaxLossOfFeedbackDwell(in("lambda_r_u"), in("delta_r_u"), in("V_bound")), {});
}

Budget ComputeThm52(BudgetInputs& in) {
  const auto& c = Self("thm5.2");
  return Make(in, c, std::nullopt,
              Thm52ExplorerMaxTimeBetweenUpdates(in("lambda_e_u"), in("delta_e_u"), in("V_eM"), in("V_rI")), {});
}

Budget ComputeRem51(BudgetInputs& in) {
  const auto& c = Self("rem5.1");
  return Make(in, c, std::nullopt, Rem51ExplorerMaxTimeBetweenUpdates(in("delta_e_u"), in("V_eM"), in("V_rI")), {});
}

Budget ComputeThm53(BudgetInputs& in) {
  const auto& c = Self("thm5.3");
  const double V_eM = in("V_eM"), V_rI = in("V_rI");
  const double limit = Thm53LimitOfEstimatedTrackingValue(in("lambda_e_a"), in("dt_e_u"), V_eM, V_rI);
  return Make(in, c, std::nullopt, std::nullopt,
              {{"V_hat_limit", "limit of V_e_hat at the updates, (V_eM - V_rI)/(1 - exp(-lambda_e_a dt_e_u))", limit},
               {"e_eM_least", "least e_e,M of (5-22) with V = ||.||: e_tilde_e,M + V_hat_limit", V_eM + limit}});
}

Budget ComputeThm54(BudgetInputs& in) {
  const auto& c = Self("thm5.4");
  const double gain = Thm54MinExplorerGain(in("dt_e_u"), in("V_hat_bound"), in("V_rI"), in("V_eM"));
  return Make(in, c, std::nullopt, std::nullopt,
              {{"lambda_e_a_min", "least explorer convergence rate lambda_e^a (5-22)", gain}});
}

const BudgetParameter kK1 = Required("k1", "k1, (minimum eigenvalue of the) tracking gain");
const BudgetParameter kK2 = Required("k2", "k2, (minimum eigenvalue of the) observer gain, > c");

std::vector<BudgetCondition> MakeConditions() {
  return {
      // c is not defined by the text: read as the bound |S(q)v - S(q_hat)v| <= c |e2| of the
      // predictor's error, which |v1| |e2| gives, so c = sup |v1| (v_max under a speed limit);
      // required, since no value is safe by default (dwell_time.hpp, docs/FIDELITY.md).
      {"thm2.1", "unicycle, landmark in the camera's field of view", "Theorem 2.1, (2-35), (2-36) and (2-40)",
       {Required("k1", "k1, tracking gain (2-21)"), Required("k2", "k2, tracking gain (2-20)"),
        Required("k3", "k3, observer gain (2-28)"),
        Required("c", "c of lambda_u = 2c + 1 (2-38): sup |v1| [m/s], v_max under a speed limit"),
        Required("d_bar", "d_bar, Euclidean bound on the disturbance norm ||d(t)|| (2-5)"), kVM, kVT, kVEntry, kVExit},
       ComputeThm21, &OnlineFormOf(DwellCondition::kThm21)},
      {"thm3.1", "holonomic agent, sliding-mode observer and predictor", "Theorem 3.1, (3-16) and (3-17)",
       {kK1, kK2, kC, kDBar, kVM, kVT, kVEntry, kVExit},
       ComputeThm31, &OnlineFormOf(DwellCondition::kThm31)},
      {"rem3.1", "as thm3.1 with a single-integrator model (linear error growth)", "Theorem 3.1 (3-16), Remark 3.1",
       {kK1, kK2, kC, kDBar, kVM, kVT, kVEntry, kVExit,
        DefaultsByRule("e2_exit", "||e2(t_i^u)|| at exit", "sqrt(2 V_exit), its largest value given V_exit")},
       ComputeRem31, &OnlineFormOf(DwellCondition::kRem31)},
      {"thm4.1", "generalised framework, observer in F", "Theorem 4.1, (4-10) and (4-11)",
       {kLambdaS, kLambdaEtilde, kLambdaU, kDelta, kEM, kEhatT, kEEntry, kEtildeEntry, kEhatExit, kEtildeExit},
       ComputeThm41, &OnlineFormOf(DwellCondition::kThm41)},
      {"rem4.1", "as thm4.1, conservative closed form", "Theorem 4.1 (4-10), Remark 4.1",
       {kLambdaS, kLambdaEtilde, kLambdaU, kDelta, kEM, kEhatT, kEEntry, kEtildeEntry, kEhatExit, kEtildeExit},
       ComputeRem41, &OnlineFormOf(DwellCondition::kRem41)},
      {"rem4.2", "as thm4.1 with a single-integrator model (linear error growth)", "Theorem 4.1 (4-10), Remark 4.2",
       {kLambdaS, kLambdaEtilde, kDBar, kEM, kEhatT, kEEntry, kEtildeEntry, kEhatExit, kEtildeExit},
       ComputeRem42, &OnlineFormOf(DwellCondition::kRem42)},
      {"thm4.1-reset", "generalised framework, reset map x_hat <- x on entry", "Theorem 4.1, reset-map form (Section 4.3)",
       {kLambdaU, kDelta, kEM, DefaultsTo("etilde_exit", "||e_tilde(t_i^u)|| at exit (0 after a reset)", 0.0)},
       ComputeThm41Reset, &OnlineFormOf(DwellCondition::kThm41Reset)},
      {"rem4.2-reset", "reset map with a single-integrator model", "Remark 4.2 with reset maps (Section 4.3)",
       {kDBar, kEM, DefaultsTo("etilde_exit", "||e_tilde(t_i^u)|| at exit (0 after a reset)", 0.0)},
       ComputeRem42Reset, &OnlineFormOf(DwellCondition::kRem42Reset)},
      {"thm5.1", "relay agent, reset on entry into F", "Theorem 5.1, (5-15)",
       {Required("lambda_r_u", "lambda_r^u, growth rate of V_r_tilde outside F (5-13)"),
        Required("delta_r_u", "delta_r^u, constant term of (5-13)"),
        Required("V_bound", "V_r_tilde,T (or V_r_tilde,I / V_r_tilde,M), bound on V_r_tilde")},
       ComputeThm51, &OnlineFormOf(DwellCondition::kThm51)},
      // The explorer (thm5.2, rem5.1) has no exit threshold: its deadline runs from the reset error
      // bound, V_rI here (online, the relay's bound at contact; ẽ_r,I, its form's reset_bound_name
      // "etilde_r_I", when an update carries none).
      {"thm5.2", "explorer, time between state updates from the relay (no threshold)", "Theorem 5.2, (5-18)",
       {Required("lambda_e_u", "lambda_e^u, growth rate of V_e_tilde between updates (5-14)"),
        Required("delta_e_u", "delta_e^u, constant term of (5-14)"),
        Required("V_eM", "V_e_tilde,M, bound on V_e_tilde"),
        Required("V_rI", "V_r_tilde,I, bound on V_r_tilde when the relay updates the explorer")},
       ComputeThm52, &OnlineFormOf(DwellCondition::kThm52)},
      {"rem5.1", "explorer without drift (lambda_e^u = 0; no threshold)", "Remark 5.1",
       {Required("delta_e_u", "delta_e^u, constant term of (5-14)"),
        Required("V_eM", "V_e_tilde,M, bound on V_e_tilde"),
        Required("V_rI", "V_r_tilde,I, bound on V_r_tilde when the relay updates the explorer")},
       ComputeRem51, &OnlineFormOf(DwellCondition::kRem51)},
      {"thm5.3", "explorer, ultimate bound on the estimated tracking error", "Theorem 5.3 (sign corrected)",
       {Required("lambda_e_a", "lambda_e^a, convergence rate of V_e_hat (5-20)"),
        Required("dt_e_u", "Delta t_e^u, time between the explorer's updates [s]"),
        Required("V_eM", "V_e_tilde,M, bound on V_e_tilde"),
        Required("V_rI", "V_r_tilde,I, bound on V_r_tilde when the relay updates the explorer")},
       ComputeThm53},
      {"thm5.4", "explorer gain selection rule", "Theorem 5.4, (5-22)",
       {Required("dt_e_u", "Delta t_e^u, time between the explorer's updates [s]"),
        Required("V_hat_bound", "V_e_hat(e_e,M - e_tilde_e,M)"),
        Required("V_rI", "V_r_tilde,I"), Required("V_eM", "V_e_tilde,M")},
       ComputeThm54},
  };
}

}  // namespace

const std::vector<BudgetCondition>& BudgetConditions() {
  static const std::vector<BudgetCondition> conditions = MakeConditions();
  return conditions;
}

const BudgetCondition& FindBudgetCondition(const std::string& name) {
  for (const auto& c : BudgetConditions()) {
    if (c.name == name) return c;
  }
  std::string known;
  for (const auto& c : BudgetConditions()) known += (known.empty() ? "" : ", ") + c.name;
  throw std::invalid_argument(fmt::format("unknown condition '{}'; expected one of: {}", name, known));
}

std::vector<const BudgetCondition*> OnlineConditions() {
  std::vector<const BudgetCondition*> out;
  for (const auto& c : BudgetConditions()) {
    if (c.online) out.push_back(&c);
  }
  return out;
}

const BudgetCondition& ConditionOf(DwellCondition id) {
  for (const auto& c : BudgetConditions()) {
    if (c.online && c.online->id == id) return c;
  }
  throw std::logic_error("no registry entry for an online condition id");
}

const BudgetCondition& FindOnlineCondition(const std::string& name) {
  for (const BudgetCondition* c : OnlineConditions()) {
    if (c->name == name) return *c;
  }
  std::string names;
  for (const BudgetCondition* c : OnlineConditions()) names += (names.empty() ? "" : ", ") + c->name;
  throw std::invalid_argument(fmt::format("dwell condition '{}' is unknown; expected one of: {}", name, names));
}

Budget ComputeBudget(const BudgetCondition& condition, const ParameterValues& given) {
  for (const auto& [name, value] : given) {
    const bool known = std::any_of(condition.parameters.begin(), condition.parameters.end(),
                                   [&key = name](const BudgetParameter& p) { return p.name == key; });
    if (!known) {
      std::string names;
      for (const auto& p : condition.parameters) names += (names.empty() ? "" : ", ") + p.name;
      throw std::invalid_argument(
          fmt::format("{}: unknown parameter '{}'; expected one of: {}", condition.name, name, names));
    }
    detail::RequireFinite(condition.name, name, value);
  }
  BudgetInputs inputs(condition, given);
  return condition.compute(inputs);
}

}  // namespace dwell::theory
