#pragma once
/// A ball (disc, interval) feedback region: F = {x : ‖P x − c‖ ≤ r}, where P
/// picks the constrained components of the state (§3.6 and §4.6 use a 1 m
/// disc about the origin in x, y).
///
/// Use for motion-capture volumes, the coverage of a beacon, or any region
/// whose boundary is a round sphere in some of the state's components. With
/// one component it is an interval, with two a disc, with three a ball. Not
/// for regions with corners (PolygonRegion) or several pieces (UnionRegion).
///
/// Maps (u = P x − c, û = u/‖u‖; only the constrained components are written,
/// the others are copied from the input):
///   Witness              w(x) = ‖u‖ − r, the signed distance to ∂F.
///   ProjectToBoundary    x_b = c + r û, the closest orthogonal projection on
///                        ∂F of §3.5 / §4.4; ẋ_b = (r/‖u‖)(I − û ûᵀ) u̇, u̇ = P ẋ.
///                        At the centre (u = 0) every boundary point is
///                        closest; we return c + r e₁ (e₁ = the first
///                        constrained component's positive axis) and ẋ_b = 0
///                        there (ẋ_b is unbounded as u → 0).
///   Cushion              x_ε = x_b + Φ, Φ = −depth · û(x_b), the inward unit
///                        normal at x_b scaled by depth (4-16); ‖Φ‖ = depth.
///                        ẋ_ε = ẋ_b − (depth/‖u_b‖)(I − û_b û_bᵀ) P ẋ_b.
///   InscribedBall        F itself: (c, r).
///   MaxCushionDepth      r. The set A = {y : ‖y − x_ε‖ ≤ ‖Φ‖} of §3.5/§4.4 has
///                        its centre at distance r − depth from c, so its
///                        farthest point from c is at (r − depth) + depth = r:
///                        A ⊆ F for every depth ∈ [0, r] (A = F at depth = r),
///                        and for depth > r the centre passes c and A pokes
///                        out by 2(depth − r). r is also the inscribed radius,
///                        the bound §4.3 puts on e_M.

#include <array>
#include <string>
#include <vector>

#include "dwell/math/vector.hpp"
#include "dwell/regions/region.hpp"

namespace dwell::regions {

class BallRegion final : public ShapedRegion {
 public:
  /// @param dim        state dimension n, 1..kMaxStateDim
  /// @param components indices of the constrained components, distinct, in
  ///                   [0, n), 1..n of them (e.g. {0, 1} for x, y of x, y, θ)
  /// @param center     c, one entry per constrained component, in that order
  /// @param radius     r > 0 (m)
  /// @throws dwell::InvalidParameter (a std::invalid_argument) naming the parameter.
  BallRegion(int dim, std::vector<int> components, const Vec& center, double radius);

  int dim() const override { return dim_; }
  double Witness(const Vec& x) const override;
  double WitnessLipschitz() const override { return 1.0; }  // a signed distance
  void ProjectToBoundary(const Vec& x, const Vec& x_dot, Vec& x_b, Vec& x_b_dot) const override;
  /// depth is clamped to [0, MaxCushionDepth()].
  void Cushion(const Vec& x_b, const Vec& x_b_dot, double depth, Vec& x_eps, Vec& x_eps_dot) const override;
  /// One normal for both depths; the same values as two Cushion calls.
  void Cushions(const Vec& x_b, const Vec& x_b_dot, double depth_a, Vec& a, Vec& a_dot, double depth_b, Vec& b,
                Vec& b_dot) const override;
  Ball InscribedBall() const override;
  double MaxCushionDepth() const override { return radius_; }
  /// e.g. "disc r = 1 m at (0, 0) on components [0, 1]" ("interval", "disc", "ball").
  std::string Describe() const override;

  const std::vector<int>& components() const { return components_; }
  /// c in the constrained components.
  const Vec& center() const { return center_; }
  double radius() const { return radius_; }

 private:
  /// Values in the constrained components (m of them), on the stack.
  using Local = std::array<double, kMaxStateDim>;
  /// u = P x − c into u[0, m) and, if x_dot is given, u̇ = P ẋ into u_dot[0, m); returns ‖u‖.
  double Offset(const Vec& x, const Vec* x_dot, Local& u, Local& u_dot) const;
  struct Normal;
  Normal NormalAt(const Vec& x_b, const Vec& x_b_dot) const;
  void CushionAlong(const Normal& n, const Vec& x_b, const Vec& x_b_dot, double depth, Vec& x_eps,
                    Vec& x_eps_dot) const;

  int dim_;
  std::vector<int> components_;
  Vec center_;
  double radius_;
};

}  // namespace dwell::regions
