#pragma once
/// The true plant ẋ = f(x, t) + v + d (3-1), integrated between control ticks
/// with v and d held (zero-order hold) by Boost.Odeint, and the localisation
/// of every crossing of the feedback region's boundary inside a tick.
///
/// Integrators (PlantSettings::method):
///  - Dormand–Prince 5(4), adaptive, with Odeint's dense output (default);
///  - classical RK4 with `substeps` equal steps per tick (fixed cost; the
///    numpy baseline's algorithm), crossings located on the cubic Hermite
///    interpolant of each step (x and ẋ at both ends; Odeint has no dense
///    output for RK4).
///
/// Crossings: the witness w(x(t)) of the region (≤ 0 inside F) is sampled at
/// `samples_per_step` points of each step's interpolant; each change of
/// membership between neighbouring samples is localised by TOMS 748 on the
/// interpolant to ~1e-12 s. Two crossings inside one step are found when a
/// sample falls between them. A tangential graze (w touches 0 without changing
/// sign, or leaves and comes back between two samples) is not a crossing:
/// membership did not change at any sampled instant, and the sensor samples
/// membership the same way. Documented and tested in tests/sim/plant_test.cpp.
///
/// The search is skipped in a tick that provably cannot reach ∂F: when f is
/// time-invariant with Lipschitz constant c and w is L-Lipschitz (a signed
/// distance: L = 1), the exact solution satisfies ‖x(s) − x0‖ ≤ ‖ẋ(t0)‖
/// (e^{cs} − 1)/c (Grönwall), so |w(x0)| > L · that + a margin far above the
/// integrator's local error means no crossing on [t0, t1]. Most ticks of a run
/// are such ticks; their cost is the step alone.

#include <array>
#include <cstddef>
#include <string>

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

enum class PlantMethod { kDormandPrince, kRungeKutta4 };

/// "dopri5" or "rk4"; throws std::invalid_argument naming the accepted values.
PlantMethod ParsePlantMethod(const std::string& name);
std::string ToString(PlantMethod method);

struct PlantSettings {
  PlantMethod method = PlantMethod::kDormandPrince;
  double absolute = 1e-10;   ///< Dormand–Prince tolerances (and the skip test's margin)
  double relative = 1e-8;
  int substeps = 1;          ///< RK4: equal steps per Advance interval (>= 1)
  int samples_per_step = 8;  ///< witness samples per step searched for crossings (>= 1)
};

class Plant {
 public:
  /// `drift` and `region` must outlive the plant. Throws std::invalid_argument
  /// on mismatched dimensions or bad settings.
  Plant(const models::Drift& drift, const regions::Region& region, PlantSettings settings = {});

  /// Integrates x from t0 to t1 (> t0) with v, d constant; appends the region
  /// crossings in (t0, t1] to `crossings`. Returns the number of steps taken.
  int Advance(Vec& x, double t0, double t1, const Vec& v, const Vec& d, CrossingList& crossings) const;

  /// False when no solution from x0 (witness w(x0) = witness0) with ẋ(t0) =
  /// dxdt0 can reach ∂F within `duration` (see the header comment); true when
  /// it may, or when f or w give no bound.
  bool MayCross(double witness0, const Vec& x0, const Vec& dxdt0, double duration) const;

  const models::Drift& drift() const { return drift_; }
  const regions::Region& region() const { return region_; }

 private:
  const models::Drift& drift_;
  const regions::Region& region_;
  PlantSettings settings_;
  double witness_lipschitz_ = 0.0, drift_lipschitz_ = 0.0;
  bool bounded_reach_ = false;  ///< f time-invariant and w Lipschitz: MayCross can say no
};

}  // namespace dwell::sim
