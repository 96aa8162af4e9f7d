#pragma once
/// Dwell-time budgets: the conditions of dwell_time.hpp, packaged with named
/// parameters so that a command line, a YAML file or a script can pick one
/// ("thm3.1", "rem4.2", ...) and get the minimum time inside the feedback
/// region and the maximum time outside, with the rates the theorem derived.
///
/// Each condition lists its parameters (name, meaning, default). A default is
/// either a number or another parameter's value (V_entry defaults to V_M: the
/// worst case an entry can have under the theorem), so a designer gets the
/// vehicle's worst-case budget from its gains and bounds alone; every value
/// used, given or defaulted, is reported back.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dwell/theory/online_condition.hpp"

namespace dwell::theory {

struct BudgetParameter {
  std::string name;     ///< key in flags (--name) and YAML
  std::string meaning;  ///< one line, with the paper's symbol
  std::optional<double> default_value;  ///< a number ...
  std::string default_from;             ///< ... or the name of another parameter, or a rule
};

struct NamedValue {
  std::string name;
  std::string meaning;
  double value;
  bool defaulted = false;  ///< inputs only: true when the value came from a default
};

struct Budget {
  std::string condition;                ///< e.g. "thm3.1"
  std::string citation;                 ///< e.g. "Theorem 3.1, (3-16) and (3-17)"
  std::optional<double> min_inside_s;   ///< minimum dwell in F (absent for gain rules)
  std::optional<double> max_outside_s;  ///< maximum dwell outside F; may be +inf
  std::vector<NamedValue> derived;      ///< rates and constants the condition computed
  std::vector<NamedValue> inputs;       ///< every parameter value used
};

using ParameterValues = std::map<std::string, double, std::less<>>;

struct BudgetCondition;

/// The values a condition reads: given ones, else defaults; records what was used.
class BudgetInputs {
 public:
  BudgetInputs(const BudgetCondition& condition, const ParameterValues& given);
  /// Given value, else numeric default, else the value of `default_from`.
  double operator()(const std::string& name);
  /// Given value, else `rule_value` (for defaults computed by a rule).
  double Or(const std::string& name, double rule_value);
  /// Every parameter read so far, in the condition's parameter order.
  std::vector<NamedValue> Used() const;

 private:
  const BudgetParameter& Parameter(const std::string& name) const;
  const BudgetCondition& condition_;
  const ParameterValues& given_;
  std::map<std::string, NamedValue, std::less<>> used_;
};

struct BudgetCondition {
  std::string name;
  std::string title;
  std::string citation;
  std::vector<BudgetParameter> parameters;
  Budget (*compute)(BudgetInputs& inputs);
  /// How a supervisor evaluates it online (its form names the design it
  /// belongs to: thm2.1's is chapter 2's, thm5.1's the relay's, thm5.2's and
  /// rem5.1's the explorer's); null for thm5.3, a bound on ‖e_e‖, and thm5.4, a gain rule.
  const OnlineForm* online = nullptr;
};

/// All conditions, in the dissertation's order.
const std::vector<BudgetCondition>& BudgetConditions();

/// The condition called `name`; std::invalid_argument listing the known names otherwise.
const BudgetCondition& FindBudgetCondition(const std::string& name);

/// The conditions with an online form, in the registry's order.
std::vector<const BudgetCondition*> OnlineConditions();
/// The registry entry of an online condition.
const BudgetCondition& ConditionOf(DwellCondition id);
/// The online condition called `name`; std::invalid_argument listing the online names otherwise.
const BudgetCondition& FindOnlineCondition(const std::string& name);

/// Fills defaults, rejects unknown or missing parameters, evaluates.
/// std::invalid_argument with a one-line message on any bad input.
Budget ComputeBudget(const BudgetCondition& condition, const ParameterValues& given);

}  // namespace dwell::theory
