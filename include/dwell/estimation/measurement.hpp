#pragma once
/// A time-stamped measurement of (some components of) an agent's state, as a
/// sensor delivers it: GPS or motion capture measure the whole pose, a chapter 5
/// explorer always measures its own heading (Assumption 5.8) and receives its
/// planar position only as a relative update from the relay.
///
/// `measured` says which components of `state` hold a measured value; the
/// others are unspecified. A relative update (the relay's x̂_r,xy + (x_e −
/// x_r)_xy at contact, §5.3) arrives as a measurement of the components it
/// updates, stamped with the contact time; its error is the relay's, which the
/// receiving design accounts for. A design states which components it needs: the
/// holonomic designs of chapters 3 and 4 need every component, and a
/// measurement that lacks one, has the wrong size or a non-finite measured
/// entry is rejected (counted in the supervisor's Status, never silently used).
///
/// Not for measured velocities (odometry is a separate input of
/// Supervisor::Step) nor for delayed measurements: the estimate is corrected at
/// the tick the measurement arrives.

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <optional>

#include "dwell/math/vector.hpp"

namespace dwell::estimation {

/// A set of state components, bit i for component i (i < kMaxStateDim).
class ComponentMask {
 public:
  /// Every component.
  constexpr ComponentMask() = default;
  /// Components 0, ..., n − 1.
  static constexpr ComponentMask FirstN(int n) {
    return ComponentMask(n >= kMaxStateDim ? kAll : static_cast<std::uint8_t>((1u << n) - 1u));
  }
  static constexpr ComponentMask All() { return ComponentMask(kAll); }
  static constexpr ComponentMask Of(std::initializer_list<int> components) {
    std::uint8_t bits = 0;
    for (int i : components) bits = static_cast<std::uint8_t>(bits | (1u << i));
    return ComponentMask(bits);
  }
  constexpr bool Has(int i) const { return (bits_ >> i) & 1u; }
  /// Every component of `other` is in this mask.
  constexpr bool Covers(ComponentMask other) const { return (bits_ & other.bits_) == other.bits_; }
  constexpr std::uint8_t bits() const { return bits_; }
  constexpr bool operator==(const ComponentMask&) const = default;

 private:
  static constexpr std::uint8_t kAll = static_cast<std::uint8_t>((1u << kMaxStateDim) - 1u);
  constexpr explicit ComponentMask(std::uint8_t bits) : bits_(bits) {}
  std::uint8_t bits_ = kAll;
};

struct Measurement {
  double time_s = 0.0;  ///< when the sensor took it
  Vec state;            ///< dim n; entries outside `measured` are unspecified
  ComponentMask measured = ComponentMask::All();
  /// The sender's bound on the error of the measured components (Euclidean,
  /// in the state's units), when it gives one: a relay's bound on ‖ẽ_r‖ at a
  /// contact, which is the error of the update it sends (Theorem 5.2). Absent
  /// for a sensor reading the agent itself; a design that needs a bound and
  /// gets none uses its worst case.
  std::optional<double> error_bound = {};

  /// Size n, and every component `required` asks for is measured and finite.
  bool UsableFor(int n, ComponentMask required) const {
    if (state.size() != n || !measured.Covers(required)) return false;
    bool finite = true;
    const double* x = state.data();
    ForEachEntry(n, [&](Eigen::Index i) { finite = finite && (!required.Has(static_cast<int>(i)) || std::isfinite(x[i])); });
    return finite;
  }
};

}  // namespace dwell::estimation
