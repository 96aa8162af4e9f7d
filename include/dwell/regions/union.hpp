#pragma once
/// The union of feedback regions F = F_1 ∪ … ∪ F_m (several motion-capture
/// volumes, an L-shaped room built from two rectangles, the fields of view of
/// several landmarks).
///
/// Use to combine regions over the same state space; members may constrain
/// different components and may overlap. Not a boolean-geometry engine: the
/// maps below are exact outside F and conservative inside, as documented.
///
/// Two kinds, one mechanism. Any regions may be united: UnionOf<Member>
/// implements the membership maps once, for Member = Region (a
/// MembershipUnion of membership-only regions, e.g. cameras' fields of view)
/// and Member = ShapedRegion (a UnionRegion). The union of Members is itself a
/// Member: a union is shaped exactly when every member is shaped, and only
/// then does it add the shape maps (UnionRegion). MakeUnion picks the kind
/// from the members.
///
/// Maps:
///   Witness            min_k w_k(x): continuous, negative exactly on the
///                      interior of some member. Outside F it is the distance
///                      to F when every member's witness is a signed distance
///                      (BallRegion, PolygonRegion). Inside it is −(depth in
///                      the deepest member), which can be smaller in magnitude
///                      than the distance to ∂F where members overlap.
///   WitnessLipschitz   max_k L_k (a min of L_k-Lipschitz functions).
/// Shape maps (UnionRegion only):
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

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "dwell/math/vector.hpp"
#include "dwell/regions/region.hpp"

namespace dwell::regions {

/// The membership maps of a union whose members are Members (Region or
/// ShapedRegion); derived classes name the kind. Instantiated for those two
/// in union.cpp.
template <class Member>
class UnionOf : public Member {
 public:
  using MemberPtr = std::shared_ptr<const Member>;

  int dim() const final { return dim_; }
  double Witness(const Vec& x) const final;
  double WitnessLipschitz() const final;
  /// "union of {<member 1>; <member 2>}".
  std::string Describe() const final;

  const std::vector<MemberPtr>& members() const { return members_; }
  /// Index of the member with the smallest witness at x (lowest on ties).
  int DeepestMember(const Vec& x) const;

 protected:
  /// @param where   the class named in messages
  /// @param members at least one non-null region, all of the same dim().
  /// @throws dwell::InvalidParameter (a std::invalid_argument) naming the parameter.
  UnionOf(std::string_view where, std::vector<MemberPtr> members);

 private:
  std::vector<MemberPtr> members_;
  int dim_;
};

extern template class UnionOf<Region>;
extern template class UnionOf<ShapedRegion>;

/// A union of membership-only regions (at least one member is not shaped, or
/// the caller needs membership only): witness, Lipschitz constant, Describe.
class MembershipUnion final : public UnionOf<Region> {
 public:
  /// @param members at least one non-null region, all of the same dim().
  /// @throws dwell::InvalidParameter (a std::invalid_argument) naming the parameter.
  explicit MembershipUnion(std::vector<RegionPtr> members);
};

/// A union of shaped regions, itself shaped (the maps in the header comment).
class UnionRegion final : public UnionOf<ShapedRegion> {
 public:
  /// @param members at least one non-null shaped region, all of the same dim().
  /// @throws dwell::InvalidParameter (a std::invalid_argument) naming the parameter.
  explicit UnionRegion(std::vector<ShapedRegionPtr> members);

  void ProjectToBoundary(const Vec& x, const Vec& x_dot, Vec& x_b, Vec& x_b_dot) const override;
  void Cushion(const Vec& x_b, const Vec& x_b_dot, double depth, Vec& x_eps, Vec& x_eps_dot) const override;
  Ball InscribedBall() const override;
  double MaxCushionDepth() const override { return max_cushion_depth_; }

 private:
  double max_cushion_depth_;
};

/// The union of `members` as the strongest kind they allow: a UnionRegion
/// (returned as a Region; dynamic_pointer_cast<const ShapedRegion> recovers
/// the shape) when every member is a ShapedRegion, else a MembershipUnion.
/// @throws dwell::InvalidParameter as the constructors do.
RegionPtr MakeUnion(std::vector<RegionPtr> members);

}  // namespace dwell::regions
