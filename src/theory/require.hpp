#pragma once
// Input checks for the theory layer: each failure is one line naming the
// condition, the parameter, its value and the rule, e.g.
//   "Theorem 3.1 (3-17): V_M = -1 is invalid; expected > 0".

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>

#include "dwell/error.hpp"

namespace dwell::theory::detail {

[[noreturn]] inline void Fail(std::string_view where, std::string_view name, double value,
                              std::string_view expected) {
  throw InvalidParameter(std::string(name), fmt::format("{}: {} = {} is invalid; expected {}", where, name, value, expected));
}

inline void RequireFinite(std::string_view where, std::string_view name, double value) {
  if (!std::isfinite(value)) Fail(where, name, value, "a finite number");
}
inline void RequirePositive(std::string_view where, std::string_view name, double value) {
  RequireFinite(where, name, value);
  if (!(value > 0.0)) Fail(where, name, value, "> 0");
}
inline void RequireNonNegative(std::string_view where, std::string_view name, double value) {
  RequireFinite(where, name, value);
  if (!(value >= 0.0)) Fail(where, name, value, ">= 0");
}
/// value <= limit, where limit is the parameter `limit_name`.
inline void RequireAtMost(std::string_view where, std::string_view name, double value, std::string_view limit_name,
                          double limit) {
  if (!(value <= limit)) Fail(where, name, value, fmt::format("<= {} = {}", limit_name, limit));
}
inline void RequireLess(std::string_view where, std::string_view name, double value, std::string_view limit_name,
                        double limit) {
  if (!(value < limit)) Fail(where, name, value, fmt::format("< {} = {}", limit_name, limit));
}

}  // namespace dwell::theory::detail
