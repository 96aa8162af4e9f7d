#pragma once
/// The true plant ẋ = f(x, t) + v + d (3-1), integrated between control ticks
/// with v and d held (zero-order hold), by Boost.Odeint's Dormand–Prince 5(4)
/// with dense output, and the localisation of every crossing of the feedback
/// region's boundary inside a step.
///
/// Crossings: the witness w(x(t)) of the region (≤ 0 inside F) is sampled at
/// `samples_per_step` points of each accepted step's interpolant; each change
/// of membership between neighbouring samples is localised by TOMS 748 on the
/// interpolant to ~1e-12 s. Two crossings inside one step are found when a
/// sample falls between them. A tangential graze (w touches 0 without changing
/// sign, or leaves and comes back between two samples) is not a crossing:
/// membership did not change at any sampled instant, and the sensor samples
/// membership the same way. Documented and tested in tests/sim/plant_test.cpp.

#include <array>
#include <cstddef>

#include "dwell/math/vector.hpp"
#include "dwell/models/drift.hpp"
#include "dwell/regions/region.hpp"

namespace dwell::sim {

struct Crossing {
  double time_s;
  bool entering;  ///< true: F^c -> F, false: F -> F^c
};

/// Fixed-capacity list of crossings found during one Advance (no heap).
struct CrossingList {
  static constexpr std::size_t kCapacity = 16;
  std::array<Crossing, kCapacity> items{};
  std::size_t size = 0;
  bool overflowed = false;  ///< more crossings than kCapacity in one interval
  void clear() { size = 0; overflowed = false; }
  void push(Crossing c);
};

struct PlantTolerances {
  double absolute = 1e-10;
  double relative = 1e-8;
  int samples_per_step = 8;  ///< witness samples per accepted step (>= 1)
};

class Plant {
 public:
  /// `drift` and `region` must outlive the plant. Throws std::invalid_argument
  /// on mismatched dimensions or bad tolerances.
  Plant(const models::Drift& drift, const regions::Region& region, PlantTolerances tolerances = {});

  /// Integrates x from t0 to t1 (> t0) with v, d constant; appends the region
  /// crossings in (t0, t1] to `crossings`. Returns the number of accepted steps.
  int Advance(Vec& x, double t0, double t1, const Vec& v, const Vec& d, CrossingList& crossings) const;

  const models::Drift& drift() const { return drift_; }
  const regions::Region& region() const { return region_; }

 private:
  const models::Drift& drift_;
  const regions::Region& region_;
  PlantTolerances tolerances_;
};

}  // namespace dwell::sim
