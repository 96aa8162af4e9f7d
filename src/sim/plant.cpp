#include "dwell/sim/plant.hpp"

#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>
#include <fmt/format.h>

#include <stdexcept>

#include "dwell/math/roots.hpp"

namespace dwell::sim {
namespace odeint = boost::numeric::odeint;

void CrossingList::push(Crossing c) {
  if (size < kCapacity) {
    items[size++] = c;
  } else {
    overflowed = true;
  }
}

Plant::Plant(const models::Drift& drift, const regions::Region& region, PlantTolerances tolerances)
    : drift_(drift), region_(region), tolerances_(tolerances) {
  if (drift.dim() != region.dim()) {
    throw std::invalid_argument(
        fmt::format("plant: drift has dimension {} but the region lives in dimension {}", drift.dim(), region.dim()));
  }
  if (!(tolerances.absolute > 0.0) || !(tolerances.relative > 0.0)) {
    throw std::invalid_argument(fmt::format("plant: tolerances abs = {}, rel = {}; expected > 0", tolerances.absolute,
                                            tolerances.relative));
  }
  if (tolerances.samples_per_step < 1) {
    throw std::invalid_argument(
        fmt::format("plant: samples_per_step = {}; expected >= 1", tolerances.samples_per_step));
  }
}

int Plant::Advance(Vec& x, double t0, double t1, const Vec& v, const Vec& d, CrossingList& crossings) const {
  using Stepper = odeint::runge_kutta_dopri5<Vec, double, Vec, double, odeint::vector_space_algebra>;
  auto dense = odeint::make_dense_output(tolerances_.absolute, tolerances_.relative, Stepper());
  const auto rhs = [&](const Vec& state, Vec& dxdt, double t) {
    drift_.Evaluate(state, t, dxdt);  // (3-1): ẋ = f(x, t) + v + d
    dxdt += v + d;
  };
  Vec sample(x.size());
  const auto witness_at = [&](double t) {
    dense.calc_state(t, sample);
    return region_.Witness(sample);
  };
  dense.initialize(x, t0, std::min(t1 - t0, 1e-3));
  bool inside = region_.Witness(x) <= 0.0;
  int steps = 0;
  while (dense.current_time() < t1) {
    dense.do_step(rhs);
    ++steps;
    const double step_begin = dense.previous_time();
    const double step_end = std::min(dense.current_time(), t1);
    const int n = tolerances_.samples_per_step;
    double previous_t = step_begin;
    for (int k = 1; k <= n; ++k) {
      const double t = step_begin + (step_end - step_begin) * k / n;
      const double w = witness_at(t);
      const bool now_inside = w <= 0.0;
      if (now_inside != inside) {
        // Membership changed on (previous_t, t]: localise w = 0 on the interpolant.
        const double root = math::FindRootBracketed(witness_at, previous_t, t).upper;
        crossings.push({root, now_inside});
        inside = now_inside;
      }
      previous_t = t;
    }
  }
  dense.calc_state(t1, x);
  return steps;
}

}  // namespace dwell::sim
