#include "dwell/planning/circle_path.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "dwell/math/validate.hpp"

namespace dwell::planning {

void CirclePathOptions::Validate() const {
  constexpr std::string_view kWhere = "CirclePath";
  detail::RequireFinite(kWhere, "center_x_m", center_x_m);
  detail::RequireFinite(kWhere, "center_y_m", center_y_m);
  detail::RequirePositive(kWhere, "radius_m", radius_m);
  detail::RequireFinite(kWhere, "angular_rate_rad_s", angular_rate_rad_s);
  detail::RequireFinite(kWhere, "initial_phase_rad", initial_phase_rad);
  embedding.Validate();
}

bool CirclePathOptions::IsValid(std::string* error) const {
  return detail::CatchInvalid([this] { Validate(); }, error);
}

CirclePath::CirclePath(CirclePathOptions options) : options_(std::move(options)) { options_.Validate(); }

/// g(x_d, t) and ġ of (3-24) / (4-20) for a circle traversed at rate ω.
void CirclePath::Evaluate(double t, Vec& g, Vec& g_dot) const {
  const CirclePathOptions& o = options_;
  const double omega = o.angular_rate_rad_s;
  const double phase = o.initial_phase_rad + omega * t;
  const double c = std::cos(phase);
  const double s = std::sin(phase);
  // Tangent heading of the direction of travel; CCW (ω >= 0) leads the radius by π/2.
  const double heading = phase + (omega >= 0.0 ? 0.5 : -0.5) * std::numbers::pi;
  o.embedding.Write(o.center_x_m + o.radius_m * c, o.center_y_m + o.radius_m * s,  //
                    -o.radius_m * omega * s, o.radius_m * omega * c,                //
                    heading, omega, g, g_dot);
}

std::string CirclePath::Describe() const {
  const CirclePathOptions& o = options_;
  return fmt::format("circle r = {} m about ({}, {}) on components [{}, {}] of {}, omega = {} rad/s, phi0 = {} rad{}",
                     o.radius_m, o.center_x_m, o.center_y_m, o.embedding.x_component, o.embedding.y_component,
                     o.embedding.dim, o.angular_rate_rad_s, o.initial_phase_rad,
                     o.embedding.heading_component >= 0
                         ? fmt::format(", heading on component {}", o.embedding.heading_component)
                         : std::string());
}

}  // namespace dwell::planning
