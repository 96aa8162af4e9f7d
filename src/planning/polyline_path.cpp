#include "dwell/planning/polyline_path.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dwell/math/validate.hpp"

namespace dwell::planning {
namespace {

/// Angle reduced to (−π, π].
double WrapToPi(double angle) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double a = std::remainder(angle, kTwoPi);  // in [−π, π]
  if (a <= -std::numbers::pi) a += kTwoPi;
  return a;
}

}  // namespace

void PolylinePathOptions::Validate() const {
  constexpr std::string_view kWhere = "PolylinePath";
  if (waypoints.size() < 2) {
    detail::Fail(kWhere, "waypoints.size", static_cast<double>(waypoints.size()), ">= 2");
  }
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    detail::RequireFinite(kWhere, fmt::format("waypoints[{}].x", i), waypoints[i][0]);
    detail::RequireFinite(kWhere, fmt::format("waypoints[{}].y", i), waypoints[i][1]);
  }
  const std::size_t segments = closed ? waypoints.size() : waypoints.size() - 1;
  for (std::size_t k = 0; k < segments; ++k) {
    const auto& a = waypoints[k];
    const auto& b = waypoints[(k + 1) % waypoints.size()];
    if (std::hypot(b[0] - a[0], b[1] - a[1]) == 0.0) {
      const std::size_t next = (k + 1) % waypoints.size();
      detail::Fail(kWhere, fmt::format("waypoints[{}]", next), fmt::format("({}, {})", b[0], b[1]),
                   next == 0 ? std::string("a point different from the last waypoint: a closed polyline closes "
                                           "itself, do not repeat the first waypoint")
                             : fmt::format("a point different from waypoints[{}]", k));
    }
  }
  detail::RequirePositive(kWhere, "speed_mps", speed_mps);
  detail::RequireFinite(kWhere, "initial_arc_length_m", initial_arc_length_m);
  embedding.Validate();
}

bool PolylinePathOptions::IsValid(std::string* error) const {
  return detail::CatchInvalid([this] { Validate(); }, error);
}

PolylinePath::PolylinePath(PolylinePathOptions options) : options_(std::move(options)) {
  options_.Validate();
  const auto& w = options_.waypoints;
  const std::size_t segments = options_.closed ? w.size() : w.size() - 1;
  cumulative_m_.push_back(0.0);
  for (std::size_t k = 0; k < segments; ++k) {
    const auto& a = w[k];
    const auto& b = w[(k + 1) % w.size()];
    const double dx = b[0] - a[0];
    const double dy = b[1] - a[1];
    const double length = std::hypot(dx, dy);
    start_.push_back(a);
    direction_.push_back({dx / length, dy / length});
    cumulative_m_.push_back(cumulative_m_.back() + length);
    const double heading = std::atan2(dy, dx);
    heading_rad_.push_back(k == 0 ? heading : heading_rad_.back() + WrapToPi(heading - heading_rad_.back()));
  }
  if (options_.closed) {
    const double next = heading_rad_.back() + WrapToPi(heading_rad_.front() - heading_rad_.back());
    lap_turn_rad_ = next - heading_rad_.front();
  }
}

/// g(x_d, t) and ġ of (3-24) / (4-20) for a polyline traversed at speed v.
void PolylinePath::Evaluate(double t, Vec& g, Vec& g_dot) const {
  const double length = cumulative_m_.back();
  double s = options_.initial_arc_length_m + options_.speed_mps * t;
  double lap = 0.0;
  double speed = options_.speed_mps;
  if (options_.closed) {
    lap = std::floor(s / length);
    s -= lap * length;
  } else if (s <= 0.0 || s >= length) {  // hold at an end
    s = std::clamp(s, 0.0, length);
    speed = 0.0;
  }
  // Segment k with S_k <= s < S_{k+1} (the last segment also takes s = L).
  const auto it = std::upper_bound(cumulative_m_.begin(), cumulative_m_.end(), s);
  const std::ptrdiff_t last = static_cast<std::ptrdiff_t>(start_.size()) - 1;
  const std::size_t k = static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(it - cumulative_m_.begin() - 1, 0, last));
  const double along = s - cumulative_m_[k];
  const auto& p = start_[k];
  const auto& u = direction_[k];
  options_.embedding.Write(p[0] + along * u[0], p[1] + along * u[1], speed * u[0], speed * u[1],
                           heading_rad_[k] + lap * lap_turn_rad_, 0.0, g, g_dot);
}

std::string PolylinePath::Describe() const {
  return fmt::format("{} polyline of {} waypoints, L = {} m, v = {} m/s on components [{}, {}] of {}",
                     options_.closed ? "closed" : "open", options_.waypoints.size(), length_m(), options_.speed_mps,
                     options_.embedding.x_component, options_.embedding.y_component, options_.embedding.dim);
}

}  // namespace dwell::planning
