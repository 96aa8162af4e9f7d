#pragma once
/// Feedback regions F: where the agent gets state feedback (§2.2, §3.2, §4.2,
/// §5.2). Two interfaces, because the two users of a region need different
/// things:
///
///   Region        membership only: the continuous witness w(x) (negative
///                 inside, zero on ∂F, positive outside; the simulator
///                 localises crossings on it), its Lipschitz constant,
///                 Contains and Describe. That is all the sensor
///                 (sim::Sensor) and the plant's crossing search (sim::Plant)
///                 need, and all a region has to give when nothing plans a
///                 return into it by its geometry: a camera's field of view
///                 over a pose (chapter 2), a communication range over two
///                 agents' joint state (chapter 5).
///   ShapedRegion  a Region with the planning geometry of §3.5 / §4.4 that
///                 planning::SwitchingTrajectory requires: the boundary
///                 projection x_b with its time derivative (the planner's
///                 feed-forward needs ẋ_b analytically), the cushion
///                 x_ε = x_b + Φ (4-16), and the inscribed ball that bounds how
///                 deep a cushion can be. BallRegion, PolygonRegion and
///                 UnionRegion (a union of shaped members) are shaped.
///
/// Derive a new region from Region unless x_b, ẋ_b and the cushion are exact
/// for it; a membership-only region is never handed to a planner that needs
/// them (SwitchingTrajectory takes a ShapedRegionPtr). Components a region
/// does not constrain are passed through unchanged by every map (x_b keeps
/// x's heading). Implementations are immutable and allocation-free, and the
/// concrete ones are `final` (the witness is evaluated several times per
/// plant step).
///
/// Regions over a pose or over two agents' joint state. A region's state is
/// the vector its witness reads, and dim() is its length, at most
/// kMaxStateDim = 6 (math/vector.hpp).
///   * Pose. For a unicycle q = (x, y, θ) (2-3) a camera's field of view of a
///     landmark is a Region of dim 3 whose witness reads all three
///     components, e.g. the larger of the range excess and the bearing error
///     past the half-angle; angles enter through the distance on the circle,
///     |remainder(θ − θ₀, 2π)|, which is continuous across ±π, so the
///     unwrapped heading the models integrate needs no wrapping first. It is
///     not shaped: (x, y, θ) has no Euclidean cushion to plan a return
///     against. Several landmarks are a MembershipUnion (union.hpp) of such
///     regions.
///   * Joint state. A region that depends on two agents, the relay's
///     communication range ‖x_e − x_r‖ <= R_com of Assumption 5.4, is a
///     Region over the stacked state x = [x_r; x_e] of dim n_r + n_e, with
///     the witness on the planar components of the difference,
///     w(x) = ‖P_r x_r − P_e x_e‖ − R_com (P picks x, y), and
///     WitnessLipschitz() = √2 (|Δw| <= ‖P_r Δx_r‖ + ‖P_e Δx_e‖ <= √2 ‖Δx‖).
///     Two 3-state unicycles (or a relay and an explorer of up to 6 states
///     together) fit in kMaxStateDim. The multi-agent world stacks the agents'
///     true states into one Vec to ask the region (sensor, crossing search);
///     an agent's supervisor never sees the joint state, only its
///     measurement.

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

/// Membership: what the sensor and the plant's crossing search need.
class Region {
 public:
  virtual ~Region() = default;
  /// Dimension n of the state space the region lives in (the stacked joint
  /// state for a region over several agents), 1..kMaxStateDim.
  virtual int dim() const = 0;
  /// Continuous witness w(x): < 0 inside, 0 on the boundary, > 0 outside.
  /// A signed distance where that is cheap. Allocation-free, never throws.
  virtual double Witness(const Vec& x) const = 0;
  /// L with |w(x) − w(y)| <= L ‖x − y‖ for all x, y (1 for a signed distance),
  /// or +infinity when unknown. Lets the simulator skip the crossing search in
  /// a step that provably stays away from ∂F (sim::Plant).
  virtual double WitnessLipschitz() const { return std::numeric_limits<double>::infinity(); }
  /// F is closed: x ∈ F iff Witness(x) <= 0.
  bool Contains(const Vec& x) const { return Witness(x) <= 0.0; }
  /// Short one-line description, e.g. "disc r = 1 m at (0, 0) on components [0, 1]".
  virtual std::string Describe() const = 0;
};

using RegionPtr = std::shared_ptr<const Region>;

/// A region a planner can return into: membership plus the geometry of
/// §3.5 / §4.4 (x_b, ẋ_b, the cushion (4-16), the inscribed ball).
class ShapedRegion : public Region {
 public:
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
  /// The cushions of one x_b at two depths (the planner's x_ε and hold
  /// point), exactly as two Cushion calls; a region overrides it to find the
  /// normal at x_b once.
  virtual void Cushions(const Vec& x_b, const Vec& x_b_dot, double depth_a, Vec& a, Vec& a_dot, double depth_b, Vec& b,
                        Vec& b_dot) const {
    Cushion(x_b, x_b_dot, depth_a, a, a_dot);
    Cushion(x_b, x_b_dot, depth_b, b, b_dot);
  }
  /// Largest ball inside F (in the constrained components).
  virtual Ball InscribedBall() const = 0;
  /// Largest depth for which the ball of radius depth around every cushion
  /// point lies inside F (the set A ⊆ F of §3.5 / §4.4).
  virtual double MaxCushionDepth() const = 0;
};

using ShapedRegionPtr = std::shared_ptr<const ShapedRegion>;

}  // namespace dwell::regions
