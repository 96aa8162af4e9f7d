#pragma once
/// Bounded exogenous disturbance d(t) of (3-1): piecewise constant, redrawn
/// every `period_s` from a seeded distribution.
///
/// Kinds: uniform per component in [low_i, high_i] (§3.6 draws each component
/// from U[0, 0.06]); truncated normal per component (N(mean_i, σ²) restricted
/// to [mean_i − bound, mean_i + bound]); norm-bounded (uniform in the ball
/// ‖d‖₂ ≤ bound). `scale` multiplies every draw, so a test can break the
/// dwell-time hypothesis on purpose (scale 2: twice the assumed bound).
/// Its two bounds matter separately: the sliding-mode term d̄ sgn(ẽ) needs the
/// per-component bound ‖d‖_∞, the growth rate of the estimation error the
/// Euclidean ‖d‖₂ (docs/FIDELITY.md).

#include <cstdint>
#include <string>

#include "dwell/math/vector.hpp"
#include "dwell/sim/random.hpp"

namespace dwell::sim {

enum class DisturbanceKind { kNone, kUniform, kTruncatedNormal, kNormBounded };

/// "none", "uniform", "truncated_normal", "norm_bounded"; throws std::invalid_argument otherwise.
DisturbanceKind ParseDisturbanceKind(const std::string& name);
std::string ToString(DisturbanceKind kind);

struct DisturbanceConfig {
  DisturbanceKind kind = DisturbanceKind::kNone;
  Vec low;             ///< uniform: per-component lower limits (dim n)
  Vec high;            ///< uniform: per-component upper limits (dim n)
  Vec mean;            ///< truncated normal: per-component means (dim n; empty = 0)
  double sigma = 0.0;  ///< truncated normal: standard deviation
  double bound = 0.0;  ///< truncated normal: half-width; norm-bounded: radius
  double period_s = 0.0;  ///< hold time of each draw (> 0)
  double scale = 1.0;     ///< multiplies every draw (>= 0)

  /// Empty when valid, else a one-line reason naming the field.
  std::string Validate(int dim) const;
};

class Disturbance {
 public:
  /// Throws std::invalid_argument when config.Validate(dim) is not empty.
  /// Draws from the disturbance stream of `agent` for master seed `seed`
  /// (random.hpp; agent 0 for a single agent).
  Disturbance(const DisturbanceConfig& config, int dim, std::uint64_t seed, AgentIndex agent = 0);

  /// d(t) for t >= 0. Draws are made in order of their hold intervals, so the
  /// sequence depends only on the seed; calls must not go back in time past
  /// the current interval. No allocation.
  const Vec& At(double t);

  /// sup ‖d‖₂ over the distribution (scale included).
  double NormBound() const;
  /// sup ‖d‖_∞ over the distribution (scale included).
  double ComponentBound() const;

 private:
  void Draw();
  DisturbanceConfig config_;
  int dim_;
  Rng rng_;
  std::int64_t interval_ = -1;
  double hold_until_s_ = -1.0;  ///< below this t the current interval certainly continues
  Vec value_;
};

}  // namespace dwell::sim
