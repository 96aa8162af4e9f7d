#include "dwell/sim/plant.hpp"

#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>
#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "dwell/math/odeint_algebra.hpp"
#include "dwell/math/roots.hpp"

namespace dwell::sim {
namespace odeint = boost::numeric::odeint;
namespace {

using DormandPrince = odeint::runge_kutta_dopri5<Vec, double, Vec, double, math::VecLoopAlgebra>;
using RungeKutta4 = odeint::runge_kutta4_classic<Vec, double, Vec, double, math::VecLoopAlgebra>;

/// Cubic Hermite interpolant of one step from x and ẋ at both ends: 4th-order
/// accurate, like Dormand–Prince's dense output, and exact on straight lines.
struct HermiteStep {
  const Vec &x0, &dxdt0, &x1, &dxdt1;
  double t0, h;
  void operator()(double t, Vec& x) const {
    const double s = (t - t0) / h, s2 = s * s, s3 = s2 * s;
    const double h00 = 2.0 * s3 - 3.0 * s2 + 1.0, h10 = s3 - 2.0 * s2 + s, h01 = 3.0 * s2 - 2.0 * s3, h11 = s3 - s2;
    x = h00 * x0 + (h10 * h) * dxdt0 + h01 * x1 + (h11 * h) * dxdt1;
  }
};

}  // namespace

PlantMethod ParsePlantMethod(const std::string& name) {
  if (name == "dopri5") return PlantMethod::kDormandPrince;
  if (name == "rk4") return PlantMethod::kRungeKutta4;
  throw std::invalid_argument(fmt::format("plant integrator '{}' is unknown; expected dopri5 or rk4", name));
}

std::string ToString(PlantMethod method) { return method == PlantMethod::kDormandPrince ? "dopri5" : "rk4"; }

void CrossingList::push(Crossing c) {
  if (size < kCapacity) {
    items[size++] = c;
  } else {
    overflowed = true;
  }
}

Plant::Plant(const models::Drift& drift, const regions::Region& region, PlantSettings settings)
    : drift_(drift), region_(region), settings_(settings), input_dim_(drift.dim()) {
  if (drift.dim() != region.dim()) {
    throw std::invalid_argument(
        fmt::format("plant: drift has dimension {} but the region lives in dimension {}", drift.dim(), region.dim()));
  }
  if (!(settings.absolute > 0.0) || !(settings.relative > 0.0)) {
    throw std::invalid_argument(
        fmt::format("plant: tolerances abs = {}, rel = {}; expected > 0", settings.absolute, settings.relative));
  }
  if (settings.samples_per_step < 1) {
    throw std::invalid_argument(fmt::format("plant: samples_per_step = {}; expected >= 1", settings.samples_per_step));
  }
  if (settings.substeps < 1) {
    throw std::invalid_argument(fmt::format("plant: substeps = {}; expected >= 1", settings.substeps));
  }
  witness_lipschitz_ = region.WitnessLipschitz();
  drift_lipschitz_ = drift.LipschitzConstant();
  bounded_reach_ = drift.TimeInvariant() && std::isfinite(witness_lipschitz_) && std::isfinite(drift_lipschitz_);
}

Plant::Plant(const models::Dynamics& dynamics, const regions::Region& region, PlantSettings settings)
    : Plant(dynamics.drift(), region, settings) {
  if (dynamics.holonomic()) return;  // B = I: the holonomic code, bit for bit
  dynamics_ = &dynamics;
  input_dim_ = dynamics.input_dim();
  // B(x)u is Lipschitz in x with L_B ‖u‖ (0 when B is state-independent); unknown L_B: never skip.
  bounded_reach_ = bounded_reach_ &&
                   (dynamics.input_state_independent() || std::isfinite(dynamics.input_map().LipschitzConstant()));
}

bool Plant::MayCross(double witness0, const Vec& x0, const Vec& dxdt0, double duration) const {
  // Without the command, c_f bounds the right-hand side only when B(x)u does not depend on x.
  if (dynamics_ != nullptr && !dynamics_->input_state_independent()) return true;
  return MayCrossWithin(drift_lipschitz_, witness0, x0, dxdt0, duration);
}

bool Plant::MayCross(double witness0, const Vec& x0, const Vec& dxdt0, double duration, const Vec& command) const {
  if (dynamics_ == nullptr) return MayCrossWithin(drift_lipschitz_, witness0, x0, dxdt0, duration);
  if (command.size() != input_dim_) return true;
  return MayCrossWithin(dynamics_->LipschitzConstant(command), witness0, x0, dxdt0, duration);
}

bool Plant::MayCrossWithin(double lipschitz, double witness0, const Vec& x0, const Vec& dxdt0,
                           double duration) const {
  if (!bounded_reach_ || !std::isfinite(lipschitz)) return true;
  // c: the Lipschitz constant of the held right-hand side: of f, as in (3-19) /
  // (4-9), when B = I; c_f + L_B ‖u‖ with an input map.
  // ‖ẋ(s)‖ ≤ ‖ẋ(t0)‖ + c ‖x(s) − x0‖ (f autonomous, u and d held), so by Grönwall
  // ‖x(s) − x0‖ ≤ ‖ẋ(t0)‖ (e^{cs} − 1)/c, and (e^{y} − 1)/y ≤ 1 + y for y ≤ 1.
  const double y = lipschitz * duration;
  const double growth = y <= 1.0 ? duration * (1.0 + y) : duration * std::expm1(y) / y;
  // The numerical solution differs from the exact one by its local error:
  // stay a margin far above it (and above rounding) before trusting the bound.
  // For RK4 the tolerances' margin suffices: its stages bound the step by
  // h ‖ẋ(t0)‖ (1 + y/2 + y²/6 + y³/24), the series above cut short (tested up to c h = 6).
  // √n max|x_i| ≥ ‖x0‖ keeps the margin an upper bound without a square root.
  double largest = 0.0, speed_sq = 0.0;
  ForEachEntry(x0.size(), [&](Eigen::Index i) {
    largest = std::max(largest, std::abs(x0[i]));
    speed_sq += dxdt0[i] * dxdt0[i];
  });
  const double scale = std::sqrt(static_cast<double>(x0.size())) * largest;
  const double margin = std::max(1e-6 * (1.0 + scale), 100.0 * (settings_.absolute + settings_.relative * scale));
  // |w(x0)| ≤ L ‖ẋ(t0)‖ growth + margin, compared in squares.
  const double clearance = std::abs(witness0) - margin;
  const double reach_per_speed = witness_lipschitz_ * growth;
  return clearance <= 0.0 || clearance * clearance <= reach_per_speed * reach_per_speed * speed_sq;
}

namespace {

/// Samples w on (a, b] of an interpolant and localises each change of
/// membership with TOMS 748; `inside` is membership at a, updated to b.
template <class Interpolant>
void SearchCrossings(const regions::Region& region, const Interpolant& state_at, double a, double b, int samples,
                     Vec& scratch, bool& inside, CrossingList& crossings) {
  const auto witness_at = [&](double t) {
    state_at(t, scratch);
    return region.Witness(scratch);
  };
  double previous_t = a;
  for (int k = 1; k <= samples; ++k) {
    const double t = a + (b - a) * k / samples;
    const bool now_inside = witness_at(t) <= 0.0;
    if (now_inside != inside) {
      // Membership changed on (previous_t, t]: localise w = 0 on the interpolant.
      crossings.push({math::FindRootBracketed(witness_at, previous_t, t).upper, now_inside});
      inside = now_inside;
    }
    previous_t = t;
  }
}

}  // namespace

int Plant::Advance(Vec& x, double t0, double t1, const Vec& v, const Vec& d, CrossingList& crossings) const {
  if (dynamics_ == nullptr) {
    Vec u(x.size());  // held over the tick (zero-order hold)
    ForEachEntry(x.size(), [&](Eigen::Index i) { u[i] = v[i] + d[i]; });
    const auto rhs = [&](const Vec& state, Vec& dxdt, double t) {
      drift_.Evaluate(state, t, dxdt);  // (3-1): ẋ = f(x, t) + v + d
      ForEachEntry(dxdt.size(), [&](Eigen::Index i) { dxdt[i] += u[i]; });
    };
    return AdvanceWith(rhs, drift_lipschitz_, x, t0, t1, crossings);
  }
  const Eigen::Index n = drift_.dim();
  if (x.size() != n || v.size() != input_dim_ || d.size() != n) {
    throw std::invalid_argument(fmt::format(
        "plant: Advance got x, v, d of dimensions {}, {}, {}; expected {}, {} (input dimension m), {} (state "
        "dimension n)",
        x.size(), v.size(), d.size(), n, input_dim_, n));
  }
  const auto rhs = [&](const Vec& state, Vec& dxdt, double t) {
    dynamics_->Evaluate(state, t, v, d, dxdt);  // (2-1)/(5-47): ẋ = f(x, t) + (B(x) v + d), v and d held
  };
  return AdvanceWith(rhs, dynamics_->LipschitzConstant(v), x, t0, t1, crossings);
}

template <class Rhs>
int Plant::AdvanceWith(const Rhs& rhs, double lipschitz, Vec& x, double t0, double t1,
                       CrossingList& crossings) const {
  Vec dxdt(x.size());
  rhs(x, dxdt, t0);
  const double witness0 = region_.Witness(x);
  const bool search = MayCrossWithin(lipschitz, witness0, x, dxdt, t1 - t0);
  bool inside = witness0 <= 0.0;
  Vec scratch(x.size());
  int steps = 0;

  if (settings_.method == PlantMethod::kRungeKutta4) {
    RungeKutta4 rk4;
    const double h = (t1 - t0) / settings_.substeps;
    Vec x_begin(x.size()), dxdt_begin(x.size());
    for (int k = 0; k < settings_.substeps; ++k, ++steps) {
      const double t = t0 + k * h;
      if (!search) {
        rk4.do_step(rhs, x, dxdt, t, h);
        if (k + 1 < settings_.substeps) rhs(x, dxdt, t + h);
        continue;
      }
      x_begin = x;
      dxdt_begin = dxdt;
      rk4.do_step(rhs, x, dxdt_begin, t, h);
      rhs(x, dxdt, t + h);
      SearchCrossings(region_, HermiteStep{x_begin, dxdt_begin, x, dxdt, t, h}, t, t + h, settings_.samples_per_step,
                      scratch, inside, crossings);
    }
    return steps;
  }

  const double first_step = std::min(t1 - t0, 1e-3);
  if (!search) {
    // As odeint::integrate_adaptive, but handing the stepper ẋ(t0), already
    // computed, and its FSAL derivative from step to step.
    auto stepper = odeint::make_controlled(settings_.absolute, settings_.relative, DormandPrince());
    odeint::failed_step_checker fail_checker;
    double t = t0, dt = first_step;
    while (t < t1) {
      dt = std::min(dt, t1 - t);
      if (stepper.try_step(rhs, x, dxdt, t, dt) == odeint::success) {
        ++steps;
        fail_checker.reset();
      } else {
        fail_checker();  // throws odeint::step_adjustment_error after 500 rejected trials in a row
      }
    }
    return steps;
  }
  auto dense = odeint::make_dense_output(settings_.absolute, settings_.relative, DormandPrince());
  const auto state_at = [&](double t, Vec& out) { dense.calc_state(t, out); };
  dense.initialize(x, t0, first_step);
  while (dense.current_time() < t1) {
    dense.do_step(rhs);
    ++steps;
    SearchCrossings(region_, state_at, dense.previous_time(), std::min(dense.current_time(), t1),
                    settings_.samples_per_step, scratch, inside, crossings);
  }
  dense.calc_state(t1, x);
  return steps;
}

}  // namespace dwell::sim
