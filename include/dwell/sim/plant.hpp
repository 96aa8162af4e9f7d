#pragma once
/// The true plant ẋ = f(x, t) + B(x) u + d, integrated between control ticks
/// with u and d held (zero-order hold) by Boost.Odeint, and the localisation
/// of every crossing of the feedback region's boundary inside a tick.
///
/// Dynamics: a Drift alone is the holonomic plant ẋ = f(x, t) + v + d (3-1)
/// (B = I, v ∈ R^n), computed as f + (v + d); a models::Dynamics adds an input
/// map, e.g. the unicycle q̇ = S(q) v + d of (2-1)/(5-47) with v ∈ R^2,
/// computed as f + (B(x) v + d). A Dynamics whose B is the identity is
/// detected at construction and runs the holonomic code (same bits).
/// The command has the input dimension m, the disturbance the state dimension n.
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
/// integrator's local error means no crossing on [t0, t1]. With an input map,
/// c is the Lipschitz constant of the whole held right-hand side,
/// c_f + L_B ‖u‖ (models::Dynamics::LipschitzConstant; L_B = 0 for a
/// state-independent B, 1 for S(q)); a map without a bound (L_B = ∞) never
/// skips. Most ticks of a run are such ticks; their cost is the step alone.

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>

#include "dwell/config_field.hpp"
#include "dwell/math/vector.hpp"
#include "dwell/models/drift.hpp"
#include "dwell/models/dynamics.hpp"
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

/// The names of the integrators, as YAML and ParsePlantMethod take them.
inline constexpr std::array<std::pair<PlantMethod, std::string_view>, 2> kPlantMethodNames{
    {{PlantMethod::kDormandPrince, "dopri5"}, {PlantMethod::kRungeKutta4, "rk4"}}};

struct PlantSettings {
  PlantMethod method = PlantMethod::kDormandPrince;
  double absolute = 1e-10;   ///< Dormand–Prince tolerances (and the skip test's margin)
  double relative = 1e-8;
  int substeps = 1;          ///< RK4: equal steps per Advance interval (>= 1)
  int samples_per_step = 8;  ///< witness samples per step searched for crossings (>= 1)

  /// The fields, their scenario keys (section `timing`) and rules (config_field.hpp).
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(DWELL_FIELD(method).Key("plant_integrator").Names(kPlantMethodNames).Meaning(
        "the true plant's integrator (Boost.Odeint): `dopri5`, adaptive Dormand–Prince 5(4) with dense output; "
        "`rk4`, classical Runge–Kutta 4 with fixed steps (constant cost per tick, the numpy baseline's algorithm), "
        "crossings located on each step's cubic Hermite interpolant"));
    a->Visit(DWELL_FIELD(substeps).Key("plant_substeps").Rule(">= 1").Meaning("`rk4`: equal steps per control period"));
    a->Visit(DWELL_FIELD(relative).Key("plant_rtol").Rule("> 0").Meaning(
        "Dormand–Prince 5(4) relative tolerance for the true plant"));
    a->Visit(DWELL_FIELD(absolute).Key("plant_atol").Rule("> 0").Meaning(
        "Dormand–Prince 5(4) absolute tolerance for the true plant (and the margin of the skip test)"));
    a->Visit(DWELL_FIELD(samples_per_step).Key("crossing_samples").Rule(">= 1").Meaning(
        "witness samples per plant step for locating region crossings; ticks that provably cannot reach ∂F "
        "(time-invariant f, signed-distance witness: the Grönwall bound in `include/dwell/sim/plant.hpp`) skip the search"));
  }
};

class Plant {
 public:
  /// The holonomic plant ẋ = f(x, t) + v + d (3-1). `drift` and `region` must
  /// outlive the plant. Throws std::invalid_argument on mismatched dimensions
  /// or bad settings.
  Plant(const models::Drift& drift, const regions::Region& region, PlantSettings settings = {});
  /// ẋ = f(x, t) + B(x) u + d; `dynamics` and `region` must outlive the plant.
  /// B = I runs exactly the holonomic code above. Throws std::invalid_argument
  /// on mismatched dimensions or bad settings.
  Plant(const models::Dynamics& dynamics, const regions::Region& region, PlantSettings settings = {});

  /// Integrates x (dim n) from t0 to t1 (> t0) with v (dim m) and d (dim n)
  /// constant; appends the region crossings in (t0, t1] to `crossings`.
  /// Returns the number of steps taken. With a non-identity input map, wrong
  /// sizes of x, v or d throw std::invalid_argument (one integer comparison
  /// each; the holonomic path checks nothing, as before).
  int Advance(Vec& x, double t0, double t1, const Vec& v, const Vec& d, CrossingList& crossings) const;

  /// False when no solution from x0 (witness w(x0) = witness0) with ẋ(t0) =
  /// dxdt0 can reach ∂F within `duration` (see the header comment); true when
  /// it may, or when f or w give no bound. Without the command this bound
  /// holds for B = I or a state-independent B only; with a state-dependent B
  /// it returns true (use the overload with the command).
  bool MayCross(double witness0, const Vec& x0, const Vec& dxdt0, double duration) const;
  /// As above for the held command u (dim m): c = c_f + L_B ‖u‖.
  bool MayCross(double witness0, const Vec& x0, const Vec& dxdt0, double duration, const Vec& command) const;

  const models::Drift& drift() const { return drift_; }
  /// The input map; null when B = I (the holonomic code path).
  const models::InputMap* input_map() const { return dynamics_ != nullptr ? &dynamics_->input_map() : nullptr; }
  /// Input dimension m (= n when B = I).
  int input_dim() const { return input_dim_; }
  const regions::Region& region() const { return region_; }

 private:
  /// The Grönwall test of MayCross with the right-hand side's Lipschitz constant c.
  bool MayCrossWithin(double lipschitz, double witness0, const Vec& x0, const Vec& dxdt0, double duration) const;
  /// One Advance for a right-hand side rhs(x, dxdt, t) whose Lipschitz constant is `lipschitz`.
  template <class Rhs>
  int AdvanceWith(const Rhs& rhs, double lipschitz, Vec& x, double t0, double t1, CrossingList& crossings) const;

  const models::Drift& drift_;
  const models::Dynamics* dynamics_ = nullptr;  ///< null: B = I, the holonomic code
  const regions::Region& region_;
  PlantSettings settings_;
  int input_dim_ = 0;
  double witness_lipschitz_ = 0.0, drift_lipschitz_ = 0.0;
  bool bounded_reach_ = false;  ///< f time-invariant, w Lipschitz and B(x)u Lipschitz: MayCross can say no
};

}  // namespace dwell::sim
