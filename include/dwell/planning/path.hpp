#pragma once
/// Desired paths x_d with their time parametrisation g(x_d, t) and ġ (§3.5, §4.4).
///
/// A Path is what the agent would follow if it had feedback everywhere: the
/// switching / auxiliary trajectory x_σ (3-24), (4-20), (4-21) blends between
/// g(x_d, t), the boundary of the feedback region and the cushion. The
/// planner needs ġ analytically (the controller's feed-forward ẋ_σ (3-10),
/// (4-17) contains it), so every path gives both.
///
/// Planar paths (circle, polyline) live in two chosen components of an
/// n-dimensional state; the other components hold constant values or,
/// optionally, one of them the heading of the path's tangent (PlanarEmbedding).
///
/// Implementations are immutable; Evaluate is allocation-free and defined for
/// every finite t (negative t included). Not for paths that depend on the
/// agent's state (those are controllers, not paths).

#include <memory>
#include <string>

#include "dwell/math/vector.hpp"

namespace dwell::planning {

class Path {
 public:
  virtual ~Path() = default;
  /// Dimension n of the state space the path lives in.
  virtual int dim() const = 0;
  /// Desired state g(x_d, t) and its time derivative ġ(x_d, t).
  /// @param t time (s), finite
  /// @param g written: g(x_d, t), resized to dim()
  /// @param g_dot written: ġ(x_d, t), resized to dim()
  /// Where g is only piecewise smooth (polyline vertices), g_dot is the
  /// right derivative.
  virtual void Evaluate(double t, Vec& g, Vec& g_dot) const = 0;
  /// Short description, e.g. "circle r = 2 m about (0, 0), ω = 0.628 rad/s".
  virtual std::string Describe() const = 0;
};

using PathPtr = std::shared_ptr<const Path>;

/// How a planar curve (p_x, p_y) sits in an n-dimensional state.
///
/// Components x_component and y_component carry the curve; heading_component
/// (if >= 0) carries the tangent's heading ψ = atan2(ṗ_y, ṗ_x), *unwrapped*
/// (continuous in t, not reduced to (−π, π]: a wrapped heading would jump by
/// 2π once a lap, and x_σ blends it). Every other component holds
/// constant_values[i] (0 when constant_values is empty) with derivative 0.
struct PlanarEmbedding {
  int dim = 2;              ///< state dimension n, 2 <= n <= kMaxStateDim
  int x_component = 0;      ///< component of p_x
  int y_component = 1;      ///< component of p_y
  int heading_component = -1;  ///< component of the tangent heading (rad); -1: none
  Vec constant_values;      ///< empty, or dim entries (those at the curve's components are ignored)

  /// Throws dwell::InvalidParameter naming the field and the rule.
  void Validate() const;
  /// Validate() as a bool; the message in *error (may be null).
  bool IsValid(std::string* error) const;

  /// Writes the embedded g, ġ from the curve point p, its velocity ṗ and the
  /// heading ψ with rate ψ̇. Allocation-free.
  void Write(double p_x, double p_y, double v_x, double v_y, double heading_rad, double heading_rate_rad_s,
             Vec& g, Vec& g_dot) const;
};

}  // namespace dwell::planning
