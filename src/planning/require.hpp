#pragma once
// Input checks for the planning layer's configuration (never used on the
// per-tick path): each failure is one line naming the object, the parameter,
// its value and the rule, e.g.
//   "SwitchingTrajectory: partition_weights[1] = 0 is invalid; expected > 0".

#include <fmt/format.h>

#include <cmath>
#include <string>
#include <string_view>

#include "dwell/error.hpp"

namespace dwell::planning::detail {

[[noreturn]] inline void Fail(std::string_view where, std::string_view name, std::string_view value,
                              std::string_view expected) {
  throw InvalidParameter(std::string(name),
                         fmt::format("{}: {} = {} is invalid; expected {}", where, name, value, expected));
}

[[noreturn]] inline void Fail(std::string_view where, std::string_view name, double value,
                              std::string_view expected) {
  Fail(where, name, fmt::format("{}", value), expected);
}

inline void RequireFinite(std::string_view where, std::string_view name, double value) {
  if (!std::isfinite(value)) Fail(where, name, value, "a finite number");
}
inline void RequirePositive(std::string_view where, std::string_view name, double value) {
  RequireFinite(where, name, value);
  if (!(value > 0.0)) Fail(where, name, value, "> 0");
}

/// Runs `check` (which throws InvalidParameter) and turns it into the
/// IsValid(std::string* error) convention.
template <class Check>
bool CatchInvalid(Check&& check, std::string* error) {
  try {
    check();
  } catch (const InvalidParameter& e) {
    if (error != nullptr) *error = e.what();
    return false;
  }
  if (error != nullptr) error->clear();
  return true;
}

}  // namespace dwell::planning::detail
