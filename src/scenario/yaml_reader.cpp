#include "dwell/scenario/yaml_reader.hpp"

#include <fmt/format.h>
#include <yaml-cpp/depthguard.h>  // YAML::DeepRecursion

#include <charconv>
#include <cmath>
#include <map>
#include <sstream>

#include "dwell/error.hpp"

namespace dwell::scenario {
namespace {

std::string Show(const YAML::Node& value) {
  if (!value.IsDefined() || value.IsNull()) return "(empty)";
  std::ostringstream out;
  out << YAML::Dump(value);
  std::string s = out.str();
  for (char& c : s) {
    if (c == '\n') c = ' ';
  }
  return s;
}

bool ParseDouble(const YAML::Node& node, double& out) {
  if (!node.IsScalar()) return false;
  return YAML::convert<double>::decode(node, out) && std::isfinite(out);
}

/// Checks `rule` on v; returns the failed expectation or "".
std::string CheckRule(double v, const std::string& rule) {
  if (rule.empty()) return "";
  if (rule == "> 0") return v > 0.0 ? "" : "> 0";
  if (rule == ">= 0") return v >= 0.0 ? "" : ">= 0";
  if (rule == ">= 1") return v >= 1.0 ? "" : ">= 1";
  if (rule == "in [0, 1)") return v >= 0.0 && v < 1.0 ? "" : "in [0, 1)";
  if (rule == "in [0, 1]") return v >= 0.0 && v <= 1.0 ? "" : "in [0, 1]";
  if (rule == "in (0, 1]") return v > 0.0 && v <= 1.0 ? "" : "in (0, 1]";
  return "";
}

/// yaml-cpp's YAML::Load with its exceptions as one line at `where` (a file
/// name, or "--set KEY" without lines).
YAML::Node ParseText(const std::string& text, const std::string& where, bool with_lines) {
  const auto at = [&](const YAML::Mark& mark) {
    return with_lines && !mark.is_null() ? fmt::format("{}:{}", where, mark.line + 1) : where;
  };
  try {
    return YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {  // yaml-cpp's message for it is "bad file"
    throw InvalidParameter("", fmt::format("{}: nesting reaches yaml-cpp's depth limit ({} parser levels); "
                                           "expected a shallower document",
                                           at(e.mark), e.depth()));
  } catch (const YAML::Exception& e) {
    throw InvalidParameter("", fmt::format("{}: not valid YAML: {}", at(e.mark), e.msg));
  }
}

/// Walks every mapping under `node`: keys must be plain scalars, each given
/// once. `seen` holds the positions of the collections already walked, so an
/// alias (*name) of a checked node is not walked again.
void CheckKeys(const YAML::Node& node, const std::string& where, bool with_lines, const std::string& prefix,
               std::set<int>& seen) {
  if (!node.IsMap() && !node.IsSequence()) return;
  const YAML::Mark mark = node.Mark();
  if (!mark.is_null() && !seen.insert(mark.pos).second) return;
  const auto at = [&](const YAML::Node& n) {
    return with_lines && !n.Mark().is_null() ? fmt::format("{}:{}", where, n.Mark().line + 1) : where;
  };
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      CheckKeys(node[i], where, with_lines, fmt::format("{}[{}]", prefix, i), seen);
    }
    return;
  }
  std::map<std::string, int> first_line;
  for (const auto& entry : node) {
    const YAML::Node& key = entry.first;
    if (!key.IsScalar()) {
      const char* kind = key.IsMap() ? "a mapping" : key.IsSequence() ? "a list" : "empty";
      throw InvalidParameter(prefix, fmt::format("{}: a key {}is {} ({}); expected a plain name such as duration_s",
                                                 at(key), prefix.empty() ? "" : "of " + prefix + " ", kind, Show(key)));
    }
    const std::string dotted = prefix.empty() ? key.Scalar() : prefix + "." + key.Scalar();
    const int line = key.Mark().line + 1;
    const auto [first, inserted] = first_line.emplace(key.Scalar(), line);
    if (!inserted) {
      throw InvalidParameter(dotted, with_lines ? fmt::format("{}: duplicate key {} ({}); give each key once", at(key), dotted,
                                                              first->second == line ? fmt::format("twice on line {}", line)
                                                                                    : fmt::format("lines {} and {}",
                                                                                                  first->second, line))
                                                : fmt::format("{}: duplicate key {}; give each key once", where, dotted));
    }
    CheckKeys(entry.second, where, with_lines, dotted, seen);
  }
}

}  // namespace

YAML::Node LoadYaml(const std::string& text, const std::string& source) {
  YAML::Node root = ParseText(text, source, true);
  std::set<int> seen;
  CheckKeys(root, source, true, "", seen);
  return root;
}

std::optional<std::uint64_t> ParseDecimalUint64(const std::string& text) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value, 10);
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;  // > 2^64 - 1
  return value;
}

std::string FileNameComponentError(const std::string& name) {
  if (name.empty()) return "is empty";
  if (name.find_first_of("/\\") != std::string::npos) return "contains a path separator";
  if (name.find("..") != std::string::npos) return "contains '..'";
  for (const char c : name) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return "contains a control character";
  }
  return "";
}

YamlReader::YamlReader(YAML::Node node, std::string file, std::string prefix)
    : node_(std::move(node)), file_(std::move(file)), prefix_(std::move(prefix)) {
  if (!node_.IsDefined()) node_ = YAML::Node();  // an absent optional section reads as empty
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
    const int line = node_.Mark().line + 1;
    throw InvalidParameter(prefix_, fmt::format("{}:{}: {} must be a mapping of keys to values", file_, line,
                                                prefix_.empty() ? "the scenario" : prefix_));
  }
}

bool YamlReader::Has(const std::string& key) const {
  if (!node_.IsMap()) return false;
  const YAML::Node value = node_[key];
  return value.IsDefined() && !value.IsNull();
}

YAML::Node YamlReader::Get(const std::string& key) const {
  if (!node_.IsMap()) return YAML::Node();
  const YAML::Node& map = node_;
  const YAML::Node value = map[key];
  return value.IsDefined() ? value : YAML::Node();
}

int YamlReader::LineOf(const std::string& key) const {
  if (node_.IsMap()) {
    for (const auto& entry : node_) {
      if (entry.first.as<std::string>() == key) return entry.first.Mark().line + 1;
    }
  }
  return node_.IsDefined() ? node_.Mark().line + 1 : 0;
}

void YamlReader::Fail(const std::string& key, const std::string& message) const {
  const int line = LineOf(key);
  const std::string where = line > 0 ? fmt::format("{}:{}", file_, line) : file_;
  throw InvalidParameter(Dotted(key), fmt::format("{}: {}", where, message));
}

void YamlReader::FailValue(const std::string& key, const YAML::Node& value, const std::string& expected) const {
  Fail(key, fmt::format("{} = {}; expected {}", Dotted(key), Show(value), expected));
}

double YamlReader::Number(const std::string& key, std::optional<double> fallback, const std::string& rule) {
  read_.insert(key);
  const YAML::Node value = Get(key);
  if (!value.IsDefined() || value.IsNull()) {
    if (fallback) return *fallback;
    Fail(key, fmt::format("missing key {} (a number{})", Dotted(key), rule.empty() ? "" : " " + rule));
  }
  double v = 0.0;
  if (!ParseDouble(value, v)) FailValue(key, value, "a finite number");
  if (auto failed = CheckRule(v, rule); !failed.empty()) FailValue(key, value, failed);
  return v;
}

int YamlReader::Integer(const std::string& key, std::optional<int> fallback, const std::string& rule) {
  const double v = Number(key, fallback ? std::optional<double>(*fallback) : std::nullopt, rule);
  if (v != std::floor(v) || std::abs(v) > 1e9) FailValue(key, Get(key), "an integer");
  return static_cast<int>(v);
}

std::uint64_t YamlReader::Seed(const std::string& key, std::uint64_t fallback) {
  read_.insert(key);
  const YAML::Node value = Get(key);
  if (!value.IsDefined() || value.IsNull()) return fallback;
  const std::optional<std::uint64_t> seed = value.IsScalar() ? ParseDecimalUint64(value.Scalar()) : std::nullopt;
  if (!seed) FailValue(key, value, "a decimal integer in 0..18446744073709551615");
  return *seed;
}

bool YamlReader::Flag(const std::string& key, bool fallback) {
  read_.insert(key);
  const YAML::Node value = Get(key);
  if (!value.IsDefined() || value.IsNull()) return fallback;
  bool b = false;
  if (!value.IsScalar() || !YAML::convert<bool>::decode(value, b)) FailValue(key, value, "true or false");
  return b;
}

std::string YamlReader::String(const std::string& key, std::optional<std::string> fallback) {
  read_.insert(key);
  const YAML::Node value = Get(key);
  if (!value.IsDefined() || value.IsNull()) {
    if (fallback) return *fallback;
    Fail(key, fmt::format("missing key {}", Dotted(key)));
  }
  if (!value.IsScalar()) FailValue(key, value, "a string");
  return value.as<std::string>();
}

std::string YamlReader::FileName(const std::string& key) {
  const std::string name = String(key);
  if (const std::string why = FileNameComponentError(name); !why.empty()) {
    FailValue(key, Get(key), fmt::format("a name usable as a directory name ({}; it names the run directory, "
                                         "which must stay inside the output directory)", why));
  }
  return name;
}

std::string YamlReader::Choice(const std::string& key, const std::vector<std::string>& choices,
                               std::optional<std::string> fallback) {
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  read_.insert(key);
  const YAML::Node value = Get(key);
  if (!value.IsDefined() || value.IsNull()) {
    if (fallback) return *fallback;
    Fail(key, fmt::format("missing key {} (one of: {})", Dotted(key), list));
  }
  const std::string s = value.IsScalar() ? value.as<std::string>() : "";
  for (const auto& c : choices) {
    if (s == c) return s;
  }
  FailValue(key, value, "one of: " + list);
}

std::vector<double> YamlReader::Numbers(const std::string& key, int size, std::optional<std::vector<double>> fallback) {
  read_.insert(key);
  const YAML::Node value = Get(key);
  if (!value.IsDefined() || value.IsNull()) {
    if (fallback) return *fallback;
    Fail(key, fmt::format("missing key {} (a list of {} numbers)", Dotted(key), size >= 0 ? std::to_string(size) : "n"));
  }
  const std::string expected = size >= 0 ? fmt::format("a list of {} numbers", size) : "a list of numbers";
  if (!value.IsSequence()) FailValue(key, value, expected);
  if (size >= 0 && static_cast<int>(value.size()) != size) FailValue(key, value, expected);
  std::vector<double> out;
  for (const auto& item : value) {
    double v = 0.0;
    if (!ParseDouble(item, v)) FailValue(key, value, expected);
    out.push_back(v);
  }
  return out;
}

Vec YamlReader::Vector(const std::string& key, int size, std::optional<Vec> fallback) {
  if (size < 1 || size > kMaxStateDim) Fail(key, fmt::format("{}: dimension {} is out of 1..{}", Dotted(key), size, kMaxStateDim));
  std::optional<std::vector<double>> fb;
  if (fallback) fb = std::vector<double>(fallback->data(), fallback->data() + fallback->size());
  const auto values = Numbers(key, size, fb);
  Vec v(size);
  for (int i = 0; i < size; ++i) v[i] = values[static_cast<std::size_t>(i)];
  return v;
}

Eigen::MatrixXd YamlReader::Matrix(const std::string& key, int n) {
  read_.insert(key);
  const YAML::Node value = Get(key);
  const std::string expected = fmt::format("a number (times I), a list of {} numbers (diagonal) or {} rows of {} numbers", n, n, n);
  if (!value.IsDefined() || value.IsNull()) Fail(key, fmt::format("missing key {} ({})", Dotted(key), expected));
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  double v = 0.0;
  if (ParseDouble(value, v)) {
    A.diagonal().setConstant(v);
    return A;
  }
  if (!value.IsSequence() || static_cast<int>(value.size()) != n) FailValue(key, value, expected);
  const bool rows = value[0].IsSequence();
  for (int i = 0; i < n; ++i) {
    const YAML::Node item = value[static_cast<std::size_t>(i)];
    if (!rows) {
      if (!ParseDouble(item, v)) FailValue(key, value, expected);
      A(i, i) = v;
      continue;
    }
    if (!item.IsSequence() || static_cast<int>(item.size()) != n) FailValue(key, value, expected);
    for (int j = 0; j < n; ++j) {
      if (!ParseDouble(item[static_cast<std::size_t>(j)], v)) FailValue(key, value, expected);
      A(i, j) = v;
    }
  }
  return A;
}

std::vector<std::array<double, 2>> YamlReader::Points2(const std::string& key, int min_points) {
  read_.insert(key);
  const YAML::Node value = Get(key);
  const std::string expected = fmt::format("a list of at least {} points [x, y]", min_points);
  if (!value.IsDefined() || value.IsNull()) Fail(key, fmt::format("missing key {} ({})", Dotted(key), expected));
  if (!value.IsSequence() || static_cast<int>(value.size()) < min_points) FailValue(key, value, expected);
  std::vector<std::array<double, 2>> out;
  for (const auto& item : value) {
    std::array<double, 2> p{};
    if (!item.IsSequence() || item.size() != 2 || !ParseDouble(item[0], p[0]) || !ParseDouble(item[1], p[1])) {
      FailValue(key, value, expected);
    }
    out.push_back(p);
  }
  return out;
}

YamlReader YamlReader::Child(const std::string& key, bool optional) {
  read_.insert(key);
  const YAML::Node value = Get(key);
  if ((!value.IsDefined() || value.IsNull()) && !optional) Fail(key, fmt::format("missing section {}", Dotted(key)));
  if (value.IsDefined() && !value.IsNull() && !value.IsMap()) FailValue(key, value, "a mapping of keys to values");
  return YamlReader(value, file_, Dotted(key));
}

std::vector<YamlReader> YamlReader::Children(const std::string& key) {
  read_.insert(key);
  const YAML::Node value = Get(key);
  if (!value.IsDefined() || !value.IsSequence() || value.size() == 0) {
    FailValue(key, value, "a non-empty list of mappings");
  }
  std::vector<YamlReader> out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (!value[i].IsMap()) FailValue(key, value, "a non-empty list of mappings");
    out.emplace_back(value[i], file_, fmt::format("{}[{}]", Dotted(key), i));
  }
  return out;
}

void YamlReader::RejectUnknownKeys() const {
  if (!node_.IsMap()) return;
  for (const auto& entry : node_) {
    const std::string key = entry.first.as<std::string>();
    if (read_.count(key) == 0) {
      std::string known;
      for (const auto& k : read_) known += (known.empty() ? "" : ", ") + k;
      Fail(key, fmt::format("unknown key {}{}", Dotted(key), known.empty() ? "" : "; expected one of: " + known));
    }
  }
}

void ApplyOverride(YAML::Node& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InvalidParameter("--set", fmt::format("--set {}: expected key=value, e.g. --set planner.weights=[0,0.3,0.4,0.3]",
                                                assignment));
  }
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  if (text.find_first_not_of(" \t") == std::string::npos) {
    throw InvalidParameter(key, fmt::format("--set {}=: no value; expected key=value (leave the key out for its default)", key));
  }
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InvalidParameter(key, fmt::format("--set {}: value '{}' is not valid YAML ({})", key, text,
                                            dynamic_cast<const YAML::DeepRecursion*>(&e) != nullptr
                                                ? "nesting reaches yaml-cpp's depth limit" : e.msg));
  }
  std::set<int> seen;
  try {
    CheckKeys(value, fmt::format("--set {}", key), false, key, seen);
  } catch (const InvalidParameter& e) {
    throw InvalidParameter(key, e.what());
  }
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  // yaml-cpp nodes are handles: walk with fresh handles so assignment does not rebind.
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (next.IsDefined() && !next.IsNull() && !next.IsMap()) {
      throw InvalidParameter(key, fmt::format("--set {}: {} is not a section", key, parts[i]));
    }
    chain.push_back(next);
  }
  chain.back()[parts.back()] = value;
}

}  // namespace dwell::scenario
