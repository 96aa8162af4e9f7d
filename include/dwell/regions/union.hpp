#pragma once
/// The union of feedback regions F = F_1 ∪ … ∪ F_m (several motion-capture
/// volumes, an L-shaped room built from two rectangles).
///
/// Use to combine regions over the same state space; members may constrain
/// different components and may overlap. Not a boolean-geometry engine: the
/// maps below are exact outside F and conservative inside, as documented.
///
/// Maps:
///   Witness            min_k w_k(x): continuous, negative exactly on the
///                      interior of some member. Outside F it is the distance
///                      to F when every member's witness is a signed distance
///                      (BallRegion, PolygonRegion). Inside it is −(depth in
///                      the deepest member), which can be smaller in magnitude
///                      than the distance to ∂F where members overlap.
///   ProjectToBoundary  delegates to the member with the smallest witness.
///                      Outside F that member holds the nearest point of F, and
///                      its x_b is the nearest point of ∂F (exact, given signed
///                      distances). Inside F it is the nearest boundary point
///                      of the deepest member containing x; where members
///                      overlap that point can lie inside another member, i.e.
///                      not on ∂F (known limitation: x_b is then on a member's
///                      boundary, the cushion built from it is still inside F).
///   Cushion (4-16)     delegates to the member whose boundary x_b is on (the
///                      smallest |w_k(x_b)|, lowest index on ties). The
///                      member's ball(x_ε, depth) lies in that member, so in F.
///   InscribedBall      the largest member ball. A ball inside F; the union's
///                      own largest ball may be bigger where members overlap.
///   MaxCushionDepth    min over members, so any member may own x_b.

#include <string>
#include <vector>

#include "dwell/math/vector.hpp"
#include "dwell/regions/region.hpp"

namespace dwell::regions {

class UnionRegion final : public Region {
 public:
  /// @param members at least one non-null region, all of the same dim().
  /// @throws dwell::InvalidParameter (a std::invalid_argument) naming the parameter.
  explicit UnionRegion(std::vector<RegionPtr> members);

  int dim() const override { return dim_; }
  double Witness(const Vec& x) const override;
  double WitnessLipschitz() const override;  // max over members: a min of L_k-Lipschitz functions
  void ProjectToBoundary(const Vec& x, const Vec& x_dot, Vec& x_b, Vec& x_b_dot) const override;
  void Cushion(const Vec& x_b, const Vec& x_b_dot, double depth, Vec& x_eps, Vec& x_eps_dot) const override;
  Ball InscribedBall() const override;
  double MaxCushionDepth() const override { return max_cushion_depth_; }
  /// "union of {<member 1>; <member 2>}".
  std::string Describe() const override;

  const std::vector<RegionPtr>& members() const { return members_; }
  /// Index of the member with the smallest witness at x (lowest on ties).
  int DeepestMember(const Vec& x) const;

 private:
  std::vector<RegionPtr> members_;
  int dim_;
  double max_cushion_depth_;
};

}  // namespace dwell::regions
