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
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "dwell/math/vector.hpp"

namespace dwell::scenario {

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
  /// A string that must be one of `choices`.
  std::string Choice(const std::string& key, const std::vector<std::string>& choices,
                     std::optional<std::string> fallback = std::nullopt);
  /// A list of numbers; size checked when `size` >= 0.
  std::vector<double> Numbers(const std::string& key, int size = -1,
                              std::optional<std::vector<double>> fallback = std::nullopt);
  Vec Vector(const std::string& key, int size, std::optional<Vec> fallback = std::nullopt);
  /// An n×n matrix: a number a (a I), a list of n numbers (diagonal), or n rows of n numbers.
  Mat Matrix(const std::string& key, int n);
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
/// key); the value is parsed as YAML ("0.5", "[1, 2]", "sliding_mode").
/// Throws dwell::InvalidParameter for a malformed assignment.
void ApplyOverride(YAML::Node& root, const std::string& assignment);

}  // namespace dwell::scenario
