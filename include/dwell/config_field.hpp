#pragma once
/// Config structs describe their fields once (Drake's `Serialize(Archive*)`
/// idiom): a flat config struct lists each member with its YAML key, its rule,
/// its one-line meaning and, when the key also takes `auto`, what auto means:
///
///   template <class Archive>
///   void Serialize(Archive* a) {
///     a->Visit(DWELL_FIELD(period_s).Rule("> 0").Auto("the control period").Meaning("time between samples"));
///   }
///
/// The default is the member's value when the archive visits it (an in-class
/// initializer, or what a loader filled in first). Archives decide what a
/// visit does: the scenario loader reads YAML and records the run metadata
/// (src/scenario/field_archive.hpp), the Python bindings define attributes
/// (python/src/fields.hpp), and docs/SCENARIOS.md's tables are generated from
/// the same descriptions. Not for structs with nested sections, dimension-
/// dependent vectors or kinds that change which keys exist (their loaders stay
/// hand-written).

#include <span>
#include <string_view>
#include <utility>

namespace dwell {

/// The name of each value of an enum, in the order a user reads them (YAML values, messages).
template <class E>
using EnumNames = std::span<const std::pair<E, std::string_view>>;

/// One member of a config struct, as its Serialize describes it.
template <class T>
struct Field {
  std::string_view name;  ///< the C++ member, also the Python attribute
  T* value;               ///< the member of the visited object
  std::string_view key;   ///< the YAML key (the member's name unless Key() says otherwise)
  /// "> 0", ">= 0", ">= 1", "in [0, 1)", "in [0, 1]", "in (0, 1]", or "" (any finite value);
  /// for component lists, "indices in [0, n)".
  std::string_view rule;
  std::string_view meaning;
  std::string_view automatic;  ///< non-empty: the key also takes `auto`, meaning this (the loader fills it in)
  bool required = false;       ///< no default: the key must be given
  EnumNames<T> names;          ///< enums: the accepted values

  constexpr Field Key(std::string_view k) const { Field f = *this; f.key = k; return f; }
  constexpr Field Rule(std::string_view r) const { Field f = *this; f.rule = r; return f; }
  constexpr Field Meaning(std::string_view m) const { Field f = *this; f.meaning = m; return f; }
  constexpr Field Auto(std::string_view what) const { Field f = *this; f.automatic = what; return f; }
  constexpr Field Required() const { Field f = *this; f.required = true; return f; }
  constexpr Field Names(EnumNames<T> n) const { Field f = *this; f.names = n; return f; }
};

template <class T>
constexpr Field<T> MakeField(std::string_view name, T* value) {
  return Field<T>{name, value, name, {}, {}, {}, false, {}};
}

/// The name of `value` in `names` (empty when it has none).
template <class E>
constexpr std::string_view NameOf(EnumNames<E> names, E value) {
  for (const auto& [v, n] : names) {
    if (v == value) return n;
  }
  return {};
}

}  // namespace dwell

/// The field `member` of the struct whose Serialize is running.
#define DWELL_FIELD(member) ::dwell::MakeField(#member, &member)
