#pragma once
/// Smoother-step blend S(ρ) = 6ρ⁵ − 15ρ⁴ + 10ρ³ (3-23) and its derivative; C²
/// at both ends (S' = S'' = 0 at ρ = 0 and 1). Inputs outside [0, 1] are clamped.

#include <algorithm>

namespace dwell::math {

/// (3-23)
constexpr double SmootherStep(double rho) {
  const double r = std::clamp(rho, 0.0, 1.0);
  return r * r * r * (r * (6.0 * r - 15.0) + 10.0);
}

/// dS/dρ = 30ρ²(ρ − 1)², derivative of (3-23); 0 outside [0, 1].
constexpr double SmootherStepDerivative(double rho) {
  if (rho <= 0.0 || rho >= 1.0) return 0.0;
  const double s = rho * (rho - 1.0);
  return 30.0 * s * s;
}

}  // namespace dwell::math
