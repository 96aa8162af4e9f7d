#include "dwell/planning/path.hpp"

#include <fmt/format.h>

#include "dwell/math/validate.hpp"

namespace dwell::planning {

void PlanarEmbedding::Validate() const {
  constexpr std::string_view kWhere = "PlanarEmbedding";
  if (dim < 2 || dim > kMaxStateDim) {
    detail::Fail(kWhere, "dim", dim, fmt::format("2 <= dim <= {}", kMaxStateDim));
  }
  const auto check_component = [&](std::string_view name, int value) {
    if (value < 0 || value >= dim) detail::Fail(kWhere, name, value, fmt::format("0 <= {} < dim = {}", name, dim));
  };
  check_component("x_component", x_component);
  check_component("y_component", y_component);
  if (x_component == y_component) {
    detail::Fail(kWhere, "y_component", y_component, fmt::format("!= x_component = {}", x_component));
  }
  if (heading_component != -1) {
    if (heading_component < 0 || heading_component >= dim) {
      detail::Fail(kWhere, "heading_component", heading_component, fmt::format("-1 (none) or 0 <= value < dim = {}", dim));
    }
    if (heading_component == x_component || heading_component == y_component) {
      detail::Fail(kWhere, "heading_component", heading_component,
                   fmt::format("a component other than x_component = {} and y_component = {}", x_component,
                               y_component));
    }
  }
  if (constant_values.size() != 0 && constant_values.size() != dim) {
    detail::Fail(kWhere, "constant_values.size", static_cast<double>(constant_values.size()),
                 fmt::format("0 (all zero) or dim = {}", dim));
  }
  for (int i = 0; i < constant_values.size(); ++i) {
    detail::RequireFinite(kWhere, fmt::format("constant_values[{}]", i), constant_values[i]);
  }
}

bool PlanarEmbedding::IsValid(std::string* error) const {
  return detail::CatchInvalid([this] { Validate(); }, error);
}

void PlanarEmbedding::Write(double p_x, double p_y, double v_x, double v_y, double heading_rad,
                            double heading_rate_rad_s, Vec& g, Vec& g_dot) const {
  if (constant_values.size() == dim) {
    CopyVec(constant_values, g);
  } else {
    ZeroEntries(dim, g);
  }
  ZeroEntries(dim, g_dot);
  g[x_component] = p_x;
  g[y_component] = p_y;
  g_dot[x_component] = v_x;
  g_dot[y_component] = v_y;
  if (heading_component >= 0) {
    g[heading_component] = heading_rad;
    g_dot[heading_component] = heading_rate_rad_s;
  }
}

}  // namespace dwell::planning
