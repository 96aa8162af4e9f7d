#pragma once
// Archives over the field descriptions of config structs (dwell/config_field.hpp):
// YAML reading through a YamlReader (its messages, unchanged), the run
// metadata (JSON), and the key tables of docs/SCENARIOS.md (Markdown rows).
// Each takes In(owner) before the fields of a struct, so a section that mixes
// structs (timing: SimulationConfig and PlantSettings) names each field's owner.

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

#include "dwell/config_field.hpp"
#include "dwell/error.hpp"
#include "dwell/scenario/yaml_reader.hpp"

namespace dwell::scenario::detail {

template <class T>
struct IsDoubleArray : std::false_type {};
template <std::size_t N>
struct IsDoubleArray<std::array<double, N>> : std::true_type {};

template <class>
inline constexpr bool kUnsupportedField = false;

/// Component indices of an n-vector, each in [0, dim).
inline std::vector<int> Components(YamlReader& r, const std::string& key, int dim, std::vector<int> fallback) {
  std::vector<double> raw = r.Numbers(key, -1, std::vector<double>(fallback.begin(), fallback.end()));
  std::vector<int> out;
  for (double c : raw) {
    if (c != std::floor(c) || c < 0 || c >= dim) {
      r.Fail(key, fmt::format("{} = {}; expected component indices in [0, {})", r.Dotted(key), c, dim));
    }
    out.push_back(static_cast<int>(c));
  }
  return out;
}

/// "auto" (nullopt) or a number checked by `rule`.
inline std::optional<double> AutoOrNumber(YamlReader& r, const std::string& key, const std::string& rule) {
  if (r.Has(key)) {
    YamlReader probe = r;
    try {
      if (probe.String(key) == "auto") {
        r.String(key);
        return std::nullopt;
      }
    } catch (const InvalidParameter&) {
    }
    return r.Number(key, std::nullopt, rule);
  }
  r.String(key, "auto");
  return std::nullopt;
}

/// Reads each visited field from one YAML mapping. The value a field holds
/// when visited is its default (for `auto` fields: what auto resolved to).
class YamlArchive {
 public:
  /// `dim`: the state dimension n (for component lists).
  YamlArchive(YamlReader& reader, int dim) : reader_(reader), dim_(dim) {}
  YamlArchive& In(std::string_view) { return *this; }

  template <class T>
  void Visit(const Field<T>& f) {
    const std::string key(f.key), rule(f.rule);
    YamlReader& r = reader_;
    if constexpr (std::is_enum_v<T>) {
      std::vector<std::string> names;
      for (const auto& entry : f.names) names.emplace_back(entry.second);
      const std::string chosen = f.required ? r.Choice(key, names)
                                            : r.Choice(key, names, std::string(NameOf(f.names, *f.value)));
      for (const auto& [value, name] : f.names) {
        if (name == chosen) *f.value = value;
      }
    } else if constexpr (std::is_same_v<T, bool>) {
      *f.value = r.Flag(key, *f.value);
    } else if constexpr (std::is_same_v<T, int>) {
      *f.value = r.Integer(key, f.required ? std::nullopt : std::optional<int>(*f.value), rule);
    } else if constexpr (std::is_same_v<T, double>) {
      if (!f.automatic.empty()) {
        if (const auto v = AutoOrNumber(r, key, rule)) *f.value = *v;
      } else {
        *f.value = r.Number(key, f.required ? std::nullopt : std::optional<double>(*f.value), rule);
      }
    } else if constexpr (IsDoubleArray<T>::value) {
      const auto values = r.Numbers(key, static_cast<int>(f.value->size()),
                                    std::vector<double>(f.value->begin(), f.value->end()));
      for (std::size_t i = 0; i < f.value->size(); ++i) (*f.value)[i] = values[i];
    } else if constexpr (std::is_same_v<T, std::vector<int>>) {
      *f.value = Components(r, key, dim_, *f.value);
    } else {
      static_assert(kUnsupportedField<T>, "no YAML reading for this field type");
    }
  }

 private:
  YamlReader& reader_;
  int dim_;
};

/// The value of a field as JSON (enums by name).
template <class T>
nlohmann::json FieldJson(const Field<T>& f) {
  if constexpr (std::is_enum_v<T>) {
    return std::string(NameOf(f.names, *f.value));
  } else {
    return *f.value;
  }
}

/// Writes each visited field as `key: value` into a JSON object (the run metadata).
class JsonArchive {
 public:
  explicit JsonArchive(nlohmann::json& out) : out_(out) {}
  JsonArchive& In(std::string_view) { return *this; }
  template <class T>
  void Visit(const Field<T>& f) {
    out_[std::string(f.key)] = FieldJson(f);
  }

 private:
  nlohmann::json& out_;
};

/// The value of a field as a scenario file writes it: `dopri5`, `0.05`, `[0, 0.3, 0.4, 0.3]`.
template <class T>
std::string FieldText(const Field<T>& f) {
  if constexpr (std::is_enum_v<T>) {
    return std::string(NameOf(f.names, *f.value));
  } else if constexpr (std::is_same_v<T, bool>) {
    return *f.value ? "true" : "false";
  } else if constexpr (std::is_arithmetic_v<T>) {
    return fmt::format("{}", *f.value);
  } else {
    std::string out;
    for (const auto& item : *f.value) out += (out.empty() ? "" : ", ") + fmt::format("{}", item);
    return "[" + out + "]";
  }
}

/// One Markdown table row per visited field: key, C++ member (the Python
/// attribute), default, rule, meaning.
class TableArchive {
 public:
  TableArchive& In(std::string_view owner) {
    owner_ = owner;
    return *this;
  }
  template <class T>
  void Visit(const Field<T>& f) {
    std::string fallback;
    if (f.required) {
      fallback = "required";
    } else if (!f.automatic.empty()) {
      fallback = fmt::format("`auto`: {}", f.automatic);
    } else {
      fallback = fmt::format("`{}`", FieldText(f));
    }
    std::string rule(f.rule);
    if constexpr (std::is_enum_v<T>) {
      std::string names;
      for (const auto& entry : f.names) names += (names.empty() ? "" : ", ") + fmt::format("`{}`", entry.second);
      rule = "one of " + names;
    } else if constexpr (std::is_same_v<T, bool>) {
      rule = "true or false";
    } else if constexpr (IsDoubleArray<T>::value) {
      rule = fmt::format("{} numbers", f.value->size());
    }
    if (rule.empty()) rule = "finite";
    rows_ += fmt::format("| `{}` | `{}.{}` | {} | {} | {} |\n", f.key, owner_, f.name, fallback, rule, f.meaning);
  }
  /// The table: a header and one row per field visited so far.
  std::string Table() const {
    return "| key | C++ / Python | default | rule | meaning |\n|---|---|---|---|---|\n" + rows_;
  }

 private:
  std::string_view owner_;
  std::string rows_;
};

}  // namespace dwell::scenario::detail
