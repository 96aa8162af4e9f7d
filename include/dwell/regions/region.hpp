#pragma once
/// Feedback regions F: where the agent gets state feedback (§3.2, §4.2).
///
/// A region lives in the agent's state space R^n but usually constrains only
/// some components (a disc in x, y of a state x, y, θ). It answers membership
/// through a continuous witness (negative inside, zero on the boundary,
/// positive outside; the simulator localises crossings on it), the boundary
/// projection x_b with its time derivative (the planner's feed-forward needs
/// ẋ_b analytically), the cushion x_ε = x_b + Φ (4-16), and the inscribed
/// ball that bounds how deep a cushion can be.
///
/// Components a region does not constrain are passed through unchanged by
/// every map (x_b keeps x's heading). Implementations are immutable and
/// allocation-free.

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "dwell/math/vector.hpp"

namespace dwell::regions {

struct Ball {
  Vec center;     ///< in state space (unconstrained components 0)
  double radius;  ///< in the region's components
};

class Region {
 public:
  virtual ~Region() = default;
  /// Dimension n of the state space the region lives in.
  virtual int dim() const = 0;
  /// Continuous witness w(x): < 0 inside, 0 on the boundary, > 0 outside.
  /// A signed distance where that is cheap.
  virtual double Witness(const Vec& x) const = 0;
  /// L with |w(x) − w(y)| <= L ‖x − y‖ for all x, y (1 for a signed distance),
  /// or +infinity when unknown. Lets the simulator skip the crossing search in
  /// a step that provably stays away from ∂F (sim::Plant).
  virtual double WitnessLipschitz() const { return std::numeric_limits<double>::infinity(); }
  /// F is closed: x ∈ F iff Witness(x) <= 0.
  bool Contains(const Vec& x) const { return Witness(x) <= 0.0; }
  /// Closest point x_b on ∂F to x, and its derivative along ẋ: ẋ_b = (∂x_b/∂x) ẋ.
  /// Components not constrained by the region are copied from x and ẋ.
  virtual void ProjectToBoundary(const Vec& x, const Vec& x_dot, Vec& x_b, Vec& x_b_dot) const = 0;
  /// Cushion x_ε = x_b + Φ pointing into F (4-16), and its derivative, for a
  /// boundary point x_b moving at ẋ_b. Contract: for 0 <= depth <=
  /// MaxCushionDepth() the ball of radius depth around x_ε lies in F (so the
  /// set B of §3.5/§4.4 is in F when e_M <= depth), and ‖Φ‖ >= depth, with
  /// ‖Φ‖ = depth (Φ = depth × inward unit normal) where ∂F is smooth; at
  /// corners ‖Φ‖ is larger (see PolygonRegion). depth is clamped to
  /// [0, MaxCushionDepth()] (NaN -> 0); never throws.
  virtual void Cushion(const Vec& x_b, const Vec& x_b_dot, double depth, Vec& x_eps, Vec& x_eps_dot) const = 0;
  /// Largest ball inside F (in the constrained components).
  virtual Ball InscribedBall() const = 0;
  /// Largest depth for which the ball of radius depth around every cushion
  /// point lies inside F (the set A ⊆ F of §3.5 / §4.4).
  virtual double MaxCushionDepth() const = 0;
  /// Short description, e.g. "disc r = 1 m at (0, 0) on components [0, 1]".
  virtual std::string Describe() const = 0;
};

using RegionPtr = std::shared_ptr<const Region>;

}  // namespace dwell::regions
