#pragma once
/// Typed, validated reading of a YAML scenario tree.
///
/// A reader wraps one mapping node and remembers which keys were read; every
/// error is one line naming the file, the line, the dotted key, the value and
/// what was expected, e.g.
///   ch3.yaml:14: observer.k2 = -1; expected > 0
/// RejectUnknownKeys() then reports any key that nothing read (a typo is an
/// error, never a silent default). Errors are dwell::InvalidParameter whose
/// parameter() is the dotted key.

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "dwell/math/vector.hpp"

namespace dwell::scenario {

/// Parses the YAML text of `source` (a file name, "example NAME", ...): the one
/// way dwell reads YAML, for scenarios, budget files and `--set` values.
/// yaml-cpp accepts, silently, what this refuses with one line
/// "SOURCE:LINE: ..." (an InvalidParameter whose parameter() is the dotted key):
///   - a key given twice in one mapping (yaml-cpp keeps both; a lookup finds
///     the first, a dump read back finds the last): both lines and the key;
///   - a key that is not a plain scalar ("[a, b]: 1", "{a: 1}: 2");
///   - nesting deeper than yaml-cpp's limit (which it calls "bad file");
///   - text that is not YAML (yaml-cpp's message and line).
YAML::Node LoadYaml(const std::string& text, const std::string& source);

/// Reads a non-negative integer given as plain decimal digits, at most
/// 2^64 - 1 ("010" is ten; "-1", "0x10", "1e3", "18446744073709551616" and ""
/// are refused). The one reading of seeds and counts on the command line and
/// in YAML, so `run --seed`, `sweep --seed` and `seed:` agree.
std::optional<std::uint64_t> ParseDecimalUint64(const std::string& text);

/// A string that is usable as one component of a file name: non-empty, no
/// '/' or '\\', no "..", no control characters.
/// Returns "" when `name` is usable, else what is wrong with it.
std::string FileNameComponentError(const std::string& name);

class YamlReader {
 public:
  YamlReader(YAML::Node node, std::string file, std::string prefix = "");

  bool Has(const std::string& key) const;
  /// Required or defaulted number; `rule` checks it ("> 0", ">= 0", "in [0, 1)", or "" for any finite).
  double Number(const std::string& key, std::optional<double> fallback = std::nullopt, const std::string& rule = "");
  int Integer(const std::string& key, std::optional<int> fallback = std::nullopt, const std::string& rule = "");
  std::uint64_t Seed(const std::string& key, std::uint64_t fallback);
  bool Flag(const std::string& key, bool fallback);
  std::string String(const std::string& key, std::optional<std::string> fallback = std::nullopt);
  /// A string used as part of a file name (FileNameComponentError), e.g. the
  /// scenario's name, which names its run directory: it cannot leave the
  /// output directory.
  std::string FileName(const std::string& key);
  /// A string that must be one of `choices`.
  std::string Choice(const std::string& key, const std::vector<std::string>& choices,
                     std::optional<std::string> fallback = std::nullopt);
  /// A list of numbers; size checked when `size` >= 0.
  std::vector<double> Numbers(const std::string& key, int size = -1,
                              std::optional<std::vector<double>> fallback = std::nullopt);
  Vec Vector(const std::string& key, int size, std::optional<Vec> fallback = std::nullopt);
  /// An n×n matrix: a number a (a I), a list of n numbers (diagonal), or n rows of n numbers.
  /// Any n (a network's Γ has L + 1 rows): assign it to a `Mat` only for n <= kMaxStateDim.
  Eigen::MatrixXd Matrix(const std::string& key, int n);
  /// A list of planar points [[x, y], ...] with at least `min_points`.
  std::vector<std::array<double, 2>> Points2(const std::string& key, int min_points);
  /// A nested mapping (required unless `optional`; an absent optional child reads as empty).
  YamlReader Child(const std::string& key, bool optional = false);
  /// A list of mappings.
  std::vector<YamlReader> Children(const std::string& key);

  /// Fails on the first key of this mapping that was never read.
  void RejectUnknownKeys() const;

  /// Throws InvalidParameter for `key` (line of the key if present).
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;
  const std::string& file() const { return file_; }
  std::string Dotted(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

 private:
  YAML::Node Get(const std::string& key) const;
  int LineOf(const std::string& key) const;
  [[noreturn]] void FailValue(const std::string& key, const YAML::Node& value, const std::string& expected) const;

  YAML::Node node_;
  std::string file_;
  std::string prefix_;
  std::set<std::string> read_;
};

/// Applies `--set key=value` overrides to a tree: dotted keys address nested
/// mappings (created when absent, so a typo is caught later as an unknown
/// key); the value is parsed as YAML ("0.5", "[1, 2]", "sliding_mode") by
/// LoadYaml. Throws dwell::InvalidParameter for a malformed assignment and for
/// an empty value ("key=", which would otherwise read as the default).
void ApplyOverride(YAML::Node& root, const std::string& assignment);

}  // namespace dwell::scenario
