#pragma once
/// Polyline through waypoints, traversed at a constant speed, open or closed.
///
/// Arc length s(t) = s₀ + v t. A closed polyline repeats (the segment from the
/// last waypoint back to the first closes it; do not repeat the first point).
/// An open one holds at its first waypoint for s < 0 and at its last for
/// s > L, with ġ = 0 there. On segment k, g = P_k + (s − S_k) u_k and
/// ġ = v u_k (u_k the unit direction): g is continuous, ġ jumps at vertices
/// and is the right derivative at a vertex.
///
/// The tangent heading (PlanarEmbedding::heading_component) is constant per
/// segment, steps at vertices by the turn angle in (−π, π], and is unwrapped
/// across laps of a closed polyline (it grows by ±2π per lap of a simple loop).

#include <array>
#include <string>
#include <vector>

#include "dwell/planning/path.hpp"

namespace dwell::planning {

struct PolylinePathOptions {
  std::vector<std::array<double, 2>> waypoints;  ///< >= 2 points (m), consecutive points distinct
  double speed_mps = 0.5;                        ///< v > 0
  bool closed = false;                           ///< loop back from the last waypoint to the first
  double initial_arc_length_m = 0.0;             ///< s₀: arc length at t = 0
  PlanarEmbedding embedding;

  /// Throws dwell::InvalidParameter naming the field and the rule.
  void Validate() const;
  bool IsValid(std::string* error) const;
};

class PolylinePath final : public Path {
 public:
  /// Throws dwell::InvalidParameter on invalid options.
  explicit PolylinePath(PolylinePathOptions options);
  int dim() const override { return options_.embedding.dim; }
  void Evaluate(double t, Vec& g, Vec& g_dot) const override;
  std::string Describe() const override;
  const PolylinePathOptions& options() const { return options_; }
  /// Total length L (m), closing segment included when closed.
  double length_m() const { return cumulative_m_.back(); }

 private:
  PolylinePathOptions options_;
  std::vector<std::array<double, 2>> start_;      ///< P_k, one per segment
  std::vector<std::array<double, 2>> direction_;  ///< u_k
  std::vector<double> heading_rad_;               ///< unwrapped ψ_k
  std::vector<double> cumulative_m_;              ///< S_0 = 0, ..., S_K = L
  double lap_turn_rad_ = 0.0;                     ///< heading gained per lap (closed)
};

}  // namespace dwell::planning
