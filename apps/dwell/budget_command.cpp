#include "budget_command.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "cli.hpp"
#include "dwell/error.hpp"
#include "dwell/scenario/yaml_reader.hpp"
#include "dwell/theory/budget.hpp"

namespace dwell::cli {
namespace {

using theory::Budget;
using theory::BudgetCondition;
using theory::ParameterValues;

/// A budget request read from YAML: the condition and the parameter values,
/// with the line of each key so that errors can point at it.
struct BudgetFile {
  std::string source;  ///< file name, or "example NAME"
  std::string condition;
  ParameterValues values;
  std::map<std::string, int> line_of;
};

[[noreturn]] void FileError(const std::string& source, int line, const std::string& message) {
  throw std::invalid_argument(OneLine(line > 0 ? fmt::format("{}:{}: {}", source, line, message)
                                               : fmt::format("{}: {}", source, message)));
}

BudgetFile ParseBudgetYaml(const std::string& source, const std::string& text) {
  const YAML::Node root = scenario::LoadYaml(text, source);  // the scenarios' reading: no duplicate keys
  if (!root.IsMap()) FileError(source, 0, "expected a mapping with 'condition' and the condition's parameters");
  BudgetFile file{source, {}, {}, {}};
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>();
    const int line = entry.first.Mark().line + 1;
    if (key == "condition") {
      if (!entry.second.IsScalar()) FileError(source, line, "condition must be a name such as thm3.1");
      file.condition = entry.second.as<std::string>();
      continue;
    }
    file.line_of[key] = line;
    double value = 0.0;
    if (!entry.second.IsScalar() || !YAML::convert<double>::decode(entry.second, value)) {
      std::ostringstream shown;
      shown << entry.second;
      FileError(source, line, fmt::format("{} = '{}' is not a number", key, shown.str()));
    }
    file.values[key] = value;
  }
  if (file.condition.empty()) FileError(source, 0, "missing key 'condition' (for example 'condition: thm3.1')");
  try {
    const BudgetCondition& condition = theory::FindBudgetCondition(file.condition);
    for (const auto& [key, line] : file.line_of) {
      bool known = false;
      for (const auto& p : condition.parameters) known = known || p.name == key;
      if (!known) {
        std::string names;
        for (const auto& p : condition.parameters) names += (names.empty() ? "" : ", ") + p.name;
        FileError(source, line, fmt::format("unknown key '{}' for condition {}; expected one of: {}", key,
                                            file.condition, names));
      }
    }
  } catch (const InvalidParameter&) {
    throw;
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).starts_with(source)) throw;
    FileError(source, 0, e.what());
  }
  return file;
}

BudgetFile ReadBudgetFile(const std::string& path) {
  if (std::filesystem::is_directory(path)) {
    throw std::invalid_argument(fmt::format("--config {}: is a directory; expected a YAML file", path));
  }
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(fmt::format("--config {}: cannot open the file", path));
  std::stringstream text;
  text << in.rdbuf();
  return ParseBudgetYaml(path, text.str());
}

std::string FormatSeconds(std::optional<double> s) {
  if (!s) return "-";
  if (std::isinf(*s)) return "unbounded";
  return fmt::format("{:.3f} s", *s);
}

void PrintTable(std::ostream& out, const BudgetCondition& condition, const Budget& b) {
  out << fmt::format("Dwell-time budget [{}]: {}\n  from {}\n", condition.name, condition.title, condition.citation);
  if (b.min_inside_s) out << fmt::format("  min time inside F    {:>12}\n", FormatSeconds(b.min_inside_s));
  if (b.max_outside_s) out << fmt::format("  max time outside F   {:>12}\n", FormatSeconds(b.max_outside_s));
  if (!b.derived.empty()) {
    out << "derived\n";
    for (const auto& d : b.derived) out << fmt::format("  {:<16} {:>12.6g}   {}\n", d.name, d.value, d.meaning);
  }
  out << "inputs\n";
  for (const auto& i : b.inputs) {
    out << fmt::format("  {:<16} {:>12.6g}   {}{}\n", i.name, i.value, i.meaning, i.defaulted ? " [default]" : "");
  }
}

nlohmann::json OptionalSeconds(std::optional<double> s) {
  if (!s || std::isinf(*s)) return nullptr;
  return *s;
}

void PrintJson(std::ostream& out, const Budget& b) {
  nlohmann::json j;
  j["condition"] = b.condition;
  j["citation"] = b.citation;
  j["min_inside_s"] = OptionalSeconds(b.min_inside_s);
  j["max_outside_s"] = OptionalSeconds(b.max_outside_s);
  j["max_outside_unbounded"] = b.max_outside_s && std::isinf(*b.max_outside_s);
  j["derived"] = nlohmann::json::object();
  for (const auto& d : b.derived) j["derived"][d.name] = d.value;
  j["inputs"] = nlohmann::json::object();
  j["defaulted"] = nlohmann::json::array();
  for (const auto& i : b.inputs) {
    j["inputs"][i.name] = i.value;
    if (i.defaulted) j["defaulted"].push_back(i.name);
  }
  out << j.dump(2) << '\n';
}

std::string DefaultText(const theory::BudgetParameter& p) {
  if (p.default_value) return fmt::format(" (default {})", *p.default_value);
  if (p.default_from.starts_with("rule: ")) return " (default " + p.default_from.substr(6) + ")";
  if (!p.default_from.empty()) return " (default = " + p.default_from + ")";
  return " (required)";
}

/// The budget of `condition` for the file's values and the flags' (which win), with an invalid
/// parameter that came from the file named at its line.
Budget ComputeFromFileAndFlags(const BudgetCondition& condition, const std::optional<BudgetFile>& file,
                               const ParameterValues& flags) {
  ParameterValues values = file ? file->values : ParameterValues{};
  for (const auto& [k, v] : flags) values[k] = v;
  try {
    return theory::ComputeBudget(condition, values);
  } catch (const InvalidParameter& e) {
    const bool from_file = file && file->line_of.contains(e.parameter()) && !flags.contains(e.parameter());
    if (from_file) FileError(file->source, file->line_of.at(e.parameter()), e.what());
    throw;
  }
}

struct BudgetOptions {
  std::string config;
  std::string example;
  bool json = false;
  bool list_examples = false;
  std::map<std::string, ParameterValues> flag_values;  // per condition; only options given are read
};

}  // namespace

Budget BudgetFromYaml(const std::string& text, const std::string& source) {
  const BudgetFile file = ParseBudgetYaml(source, text);
  return ComputeFromFileAndFlags(theory::FindBudgetCondition(file.condition), file, {});
}

std::function<int()> AddBudgetCommand(CLI::App& app, std::ostream& out, std::ostream& err) {
  auto options = std::make_shared<BudgetOptions>();
  CLI::App* budget = app.add_subcommand(
      "budget",
      "Dwell-time budget: the minimum time to stay inside the feedback region F and the maximum time\n"
      "outside it, for one condition of the dissertation. Give the condition and its parameters as\n"
      "flags (dwell budget thm3.1 --k1 3 ...), in a YAML file (--config), or pick a built-in example.\n"
      "Flags override the file. Parameters not given take the documented worst-case defaults.");
  budget->require_subcommand(0, 1);
  budget->fallthrough();
  std::string example_names;
  for (const auto& e : BudgetExamples()) example_names += (example_names.empty() ? "" : ", ") + std::string(e.name);
  budget->add_option("--config", options->config, "YAML file with 'condition: NAME' and its parameters");
  budget->add_option("--example", options->example, "built-in example: " + example_names);
  budget->add_flag("--json", options->json, "print JSON instead of a table");
  budget->add_flag("--list-examples", options->list_examples, "list the built-in examples and exit");
  budget->footer("Conditions: run 'dwell budget <condition> --help' for its parameters and defaults.");

  std::map<std::string, CLI::App*> condition_commands;
  for (const BudgetCondition& condition : theory::BudgetConditions()) {
    CLI::App* sub = budget->add_subcommand(condition.name, condition.title + "; " + condition.citation);
    ParameterValues& store = options->flag_values[condition.name];
    for (const auto& p : condition.parameters) {
      sub->add_option_function<double>(
          "--" + p.name, [&store, name = p.name](const double& v) { store[name] = v; }, p.meaning + DefaultText(p));
    }
    condition_commands[condition.name] = sub;
  }

  return [options, budget, condition_commands, &out, &err]() -> int {
    if (options->list_examples) {
      for (const auto& e : BudgetExamples()) {
        const auto first_line = e.text.substr(0, e.text.find('\n'));
        out << fmt::format("{:<16} {}\n", e.name, first_line.starts_with("# ") ? first_line.substr(2) : first_line);
      }
      return kOk;
    }
    if (!options->config.empty() && !options->example.empty()) {
      throw std::invalid_argument("--config and --example are exclusive; give one");
    }
    std::optional<BudgetFile> file;
    if (!options->config.empty()) file = ReadBudgetFile(options->config);
    if (!options->example.empty()) {
      for (const auto& e : BudgetExamples()) {
        if (e.name == options->example) file = ParseBudgetYaml("example " + options->example, std::string(e.text));
      }
      if (!file) {
        throw std::invalid_argument(fmt::format("--example {}: no such example; expected one of: {}", options->example,
                                                [] {
                                                  std::string s;
                                                  for (const auto& e : BudgetExamples())
                                                    s += (s.empty() ? "" : ", ") + std::string(e.name);
                                                  return s;
                                                }()));
      }
    }
    std::string condition_name = file ? file->condition : "";
    for (const auto& [name, sub] : condition_commands) {
      if (!sub->parsed()) continue;
      if (!condition_name.empty() && condition_name != name) {
        throw std::invalid_argument(fmt::format("{} asks for condition {}, the command line for {}; give one",
                                                file->source, condition_name, name));
      }
      condition_name = name;
    }
    if (condition_name.empty()) {
      throw std::invalid_argument(
          "dwell budget needs a condition (dwell budget --help lists them), --config FILE or --example NAME");
    }
    const BudgetCondition& condition = theory::FindBudgetCondition(condition_name);
    const Budget result = ComputeFromFileAndFlags(condition, file, options->flag_values[condition_name]);
    if (options->json) {
      PrintJson(out, result);
    } else {
      PrintTable(out, condition, result);
    }
    (void)err;
    (void)budget;
    return kOk;
  };
}

}  // namespace dwell::cli
