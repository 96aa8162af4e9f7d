#pragma once
/// Bracketed scalar root finding (Boost.Math TOMS Algorithm 748).
///
/// Use when a sign change of a continuous function is known on [lo, hi]; the
/// dwell-time conditions whose inequalities have no closed form (Theorem 4.1)
/// are solved this way. Not for unbracketed problems: the caller must prove
/// the bracket, and a bracket without a sign change is a programming error
/// reported as std::invalid_argument.

#include <boost/math/tools/toms748_solve.hpp>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace dwell::math {

struct RootResult {
  double root;              ///< midpoint of the final bracket
  double lower, upper;      ///< final bracket, f changes sign on it
  std::uintmax_t evaluations;
};

/// Root of `f` on [lo, hi] where f(lo) and f(hi) have opposite signs (or one is
/// zero). Stops when the bracket is within ~4 ulp relative, or after
/// `max_evaluations`.
template <class F>
RootResult FindRootBracketed(F&& f, double lo, double hi, std::uintmax_t max_evaluations = 100) {
  const double f_lo = f(lo);
  const double f_hi = f(hi);
  if (f_lo == 0.0) return {lo, lo, lo, 2};
  if (f_hi == 0.0) return {hi, hi, hi, 2};
  if (!(lo < hi) || std::signbit(f_lo) == std::signbit(f_hi)) {
    throw std::invalid_argument("FindRootBracketed: [" + std::to_string(lo) + ", " + std::to_string(hi) +
                                "] does not bracket a sign change");
  }
  std::uintmax_t iterations = max_evaluations;
  const auto tolerance = boost::math::tools::eps_tolerance<double>(50);
  const auto [a, b] = boost::math::tools::toms748_solve(f, lo, hi, f_lo, f_hi, tolerance, iterations);
  return {0.5 * (a + b), a, b, iterations + 2};
}

}  // namespace dwell::math
