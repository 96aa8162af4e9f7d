#pragma once
// Membership-only feedback regions for tests: they implement regions::Region
// (witness, Lipschitz constant, Describe) and nothing of ShapedRegion, to
// show that the region laws, sim::Plant and sim::Sensor need no more than
// membership. Both are the two shapes region.hpp describes:
//   * HeadingSector: a region of a pose, |θ − θ₀| <= α on the circle (the
//     bearing part of a camera's field of view);
//   * CommunicationRange: a region of two agents' joint state
//     x = [x_r; x_e], ‖P_r x_r − P_e x_e‖ <= R (Assumption 5.4).

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "dwell/math/vector.hpp"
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

/// F = {x = [x_r; x_e] : ‖(x_a − x_c, x_b − x_d)‖ <= R} with (a, b) the relay's
/// and (c, d) the explorer's planar components of the stacked state. The
/// witness is 1-Lipschitz in the difference, so √2-Lipschitz in x.
class CommunicationRange final : public regions::Region {
 public:
  CommunicationRange(int dim, std::array<int, 2> relay_xy, std::array<int, 2> explorer_xy, double range_m)
      : dim_(dim), relay_xy_(relay_xy), explorer_xy_(explorer_xy), range_m_(range_m) {
    if (!(range_m > 0.0)) throw std::invalid_argument("CommunicationRange: bad range");
  }
  int dim() const override { return dim_; }
  double Witness(const Vec& x) const override {
    return std::hypot(x(relay_xy_[0]) - x(explorer_xy_[0]), x(relay_xy_[1]) - x(explorer_xy_[1])) - range_m_;
  }
  double WitnessLipschitz() const override { return std::numbers::sqrt2; }
  std::string Describe() const override {
    return fmt::format("communication range {} m between components [{}, {}] and [{}, {}]", range_m_, relay_xy_[0],
                       relay_xy_[1], explorer_xy_[0], explorer_xy_[1]);
  }

 private:
  int dim_;
  std::array<int, 2> relay_xy_, explorer_xy_;
  double range_m_;
};

}  // namespace dwell::testing
