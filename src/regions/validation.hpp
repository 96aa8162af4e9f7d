#pragma once
// Input checks for the regions layer: each failure is one line naming the
// region, the parameter, its value and the rule, e.g.
//   "BallRegion: radius = -1 is invalid; expected a finite number > 0".

#include <fmt/format.h>

#include <string>
#include <string_view>
#include <vector>

#include "dwell/error.hpp"
#include "dwell/math/validate.hpp"
#include "dwell/math/vector.hpp"

namespace dwell::regions::detail {

using dwell::detail::Fail;
using dwell::detail::RequireStateDim;

/// "[0, 1]".
inline std::string FormatIndices(const int* begin, const int* end) {
  std::string out = "[";
  for (const int* it = begin; it != end; ++it) out += (it == begin ? "" : ", ") + std::to_string(*it);
  return out + "]";
}

/// Distinct indices in [0, dim), 1..dim of them.
inline void RequireComponents(std::string_view where, int dim, const int* begin, const int* end) {
  const auto count = end - begin;
  const std::string shown = FormatIndices(begin, end);
  if (count < 1 || count > dim) {
    Fail(where, "components", shown, fmt::format("1 to {} (dim) distinct indices", dim));
  }
  for (const int* it = begin; it != end; ++it) {
    if (*it < 0 || *it >= dim) Fail(where, "components", shown, fmt::format("indices in [0, {})", dim));
    for (const int* other = begin; other != it; ++other) {
      if (*other == *it) Fail(where, "components", shown, "distinct indices");
    }
  }
}

/// "(0, 0.5)".
template <class Vector>
std::string FormatPoint(const Vector& v) {
  std::string out = "(";
  for (Eigen::Index i = 0; i < v.size(); ++i) out += (i == 0 ? "" : ", ") + fmt::format("{}", v(i));
  return out + ")";
}

}  // namespace dwell::regions::detail
