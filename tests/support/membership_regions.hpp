#pragma once
// Membership-only feedback regions for tests: they implement regions::Region
// (witness, Lipschitz constant, Describe) and nothing of ShapedRegion, to
// show that the region laws, sim::Plant and sim::Sensor need no more than
// membership. HeadingSector is a region of a pose, |θ − θ₀| <= α on the
// circle (the bearing part of a camera's field of view). The region of two
// agents' joint state, ‖P_r x_r − P_e x_e‖ <= R (Assumption 5.4), is the
// library's regions::CommunicationRangeRegion; JointRange builds its config.

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "dwell/math/vector.hpp"
#include "dwell/regions/communication_range.hpp"
#include "dwell/regions/region.hpp"

namespace dwell::testing {

/// F = {x : d(x_i, θ₀) <= α}, d(a, b) = |remainder(a − b, 2π)| the distance on
/// the circle: continuous across ±π and 1-Lipschitz, so w = d − α is too.
class HeadingSector final : public regions::Region {
 public:
  /// @param dim n; @param heading the component holding θ; @param center θ₀ (rad); @param half_width α in (0, π).
  HeadingSector(int dim, int heading, double center_rad, double half_width_rad)
      : dim_(dim), heading_(heading), center_rad_(center_rad), half_width_rad_(half_width_rad) {
    if (heading < 0 || heading >= dim || !(half_width_rad > 0.0 && half_width_rad < std::numbers::pi)) {
      throw std::invalid_argument("HeadingSector: bad parameters");
    }
  }
  int dim() const override { return dim_; }
  double Witness(const Vec& x) const override {
    return std::abs(std::remainder(x(heading_) - center_rad_, 2.0 * std::numbers::pi)) - half_width_rad_;
  }
  double WitnessLipschitz() const override { return 1.0; }
  std::string Describe() const override {
    return fmt::format("heading sector |theta - {}| <= {} rad on component {}", center_rad_, half_width_rad_, heading_);
  }

 private:
  int dim_, heading_;
  double center_rad_, half_width_rad_;
};

/// The chapter 5 communication range (regions/communication_range.hpp) over the
/// joint state [x_r (relay_dim); x_e (explorer_dim)], planar components 0, 1 of
/// each block: the region itself, not a copy, is what the sim tests use.
inline regions::CommunicationRangeConfig JointRange(int relay_dim, int explorer_dim, double range_m) {
  regions::CommunicationRangeConfig c;
  c.relay_dim = relay_dim;
  c.explorer_dim = explorer_dim;
  c.range_m = range_m;
  return c;
}

}  // namespace dwell::testing
