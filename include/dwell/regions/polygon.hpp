#pragma once
/// A convex polygon feedback region in two components of the state (a room,
/// a camera's ground footprint, a rectangular motion-capture area).
///
/// Use for flat regions with straight sides. Not for non-convex shapes: build
/// those as a UnionRegion of convex pieces. Vertices may be given in either
/// orientation; they are stored counter-clockwise (a clockwise list is
/// reversed, keeping its first vertex first). Edge i runs from vertex i
/// to vertex i+1 with unit direction t_i, outward unit normal a_i and offset
/// b_i, so F = ∩_i {y : a_iᵀ y ≤ b_i} in the constrained components y = P x.
///
/// Maps (only the two constrained components are written; the others are
/// copied from the input):
///   Witness            inside: max_i (a_iᵀ y − b_i) = −(distance to the nearest
///                      edge); outside: the Euclidean distance to F. A signed
///                      distance, continuous, zero exactly on ∂F.
///   ProjectToBoundary  x_b = the nearest point of ∂F (§3.5 / §4.4). On an edge
///                      interior ẋ_b = t_i t_iᵀ ẋ; at a vertex ẋ_b = 0. Where
///                      the nearest point is not unique (inside, on the medial
///                      axis; outside it is always unique) the lowest edge
///                      index wins and x_b jumps there.
///   Cushion (4-16)     x_ε = the projection of x_b onto the eroded polygon
///                      F_h = {y : a_iᵀ y ≤ b_i − h} = {y : ball(y, h) ⊆ F},
///                      h = depth. See "Cushion at corners" below.
///                      ẋ_ε = t_j t_jᵀ ẋ_b on an edge j of F_h, 0 at its vertices.
///   InscribedBall      the largest inscribed circle (Chebyshev centre). The
///                      LP max{t : a_iᵀ y + t ≤ b_i} is solved exactly by
///                      enumerating its vertices: every triple of edges gives
///                      the point equidistant from their lines; the largest
///                      feasible distance is the inradius r_in. When the
///                      optimum is not unique (a rectangle) the centre is the
///                      mean of the optimal vertices (the rectangle's centre).
///   MaxCushionDepth    r_in.
///
/// Cushion at corners. §3.5/§4.4 ask for Φ with ‖Φ‖ ≥ e_M and the ball
/// A = {y : ‖y − x_ε‖ ≤ ‖Φ‖} inside F. Since ‖x_b − x_ε‖ = ‖Φ‖, A always has
/// x_b on its boundary. At a vertex with interior angle α < π no disc of
/// positive radius that has the vertex on its boundary fits in F, and at an
/// edge point a distance s from that vertex the disc of radius h tangent to
/// the edge fits only if h ≤ s tan(α/2); so "Φ = depth · inward normal (the
/// bisector at a vertex)" is valid for every boundary point only at depth 0,
/// and it jumps at vertices. What the argument needs is
/// B = {y : ‖y − x_σ‖ ≤ e_M} ⊆ F when x_σ = x_ε. The eroded-polygon cushion
/// gives ball(x_ε, depth) ⊆ F for every x_b and every depth ≤ r_in, so B ⊆ F
/// whenever e_M ≤ depth ≤ r_in:
///   * ‖Φ‖ ≥ depth, because x_b on edge i has a_iᵀ x_b = b_i while every
///     y ∈ F_h has a_iᵀ y ≤ b_i − h, so ‖y − x_b‖ ≥ a_iᵀ (x_b − y) ≥ h;
///   * ‖Φ‖ = depth and Φ = depth · (−a_i), the literal rule, on edge points at
///     least depth · cot(α/2) from both ends of the edge;
///   * at a vertex, Φ lies along the bisector of the two inward normals, with
///     ‖Φ‖ = depth / sin(α/2) (while the eroded polygon keeps that vertex);
///   * x_ε is continuous in x_b (projection onto a convex set is 1-Lipschitz),
///     so the auxiliary trajectory (4-20) stays continuous around corners.
/// The literal set A ⊆ F holds where ‖Φ‖ = depth; B ⊆ F holds everywhere.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "dwell/math/vector.hpp"
#include "dwell/regions/region.hpp"

namespace dwell::regions {

class PolygonRegion final : public ShapedRegion {
 public:
  /// Most vertices a polygon may have (the cushion works in fixed stack buffers).
  static constexpr int kMaxVertices = 64;

  /// @param dim        state dimension n, 2..kMaxStateDim
  /// @param components the two constrained components, distinct, in [0, n)
  /// @param vertices   3..kMaxVertices finite points in those components, in
  ///                   either orientation, forming a strictly convex polygon
  ///                   (no repeated or collinear consecutive vertices, no
  ///                   self-intersection)
  /// @throws dwell::InvalidParameter (a std::invalid_argument) naming the parameter.
  PolygonRegion(int dim, std::array<int, 2> components, std::vector<Eigen::Vector2d> vertices);

  int dim() const override { return dim_; }
  double Witness(const Vec& x) const override;
  double WitnessLipschitz() const override { return 1.0; }  // a signed distance (unit edge normals)
  void ProjectToBoundary(const Vec& x, const Vec& x_dot, Vec& x_b, Vec& x_b_dot) const override;
  /// depth is clamped to [0, MaxCushionDepth()]; x_b is expected on ∂F (a
  /// point already in F_h is returned unchanged, with ẋ_ε = ẋ_b).
  void Cushion(const Vec& x_b, const Vec& x_b_dot, double depth, Vec& x_eps, Vec& x_eps_dot) const override;
  Ball InscribedBall() const override;
  double MaxCushionDepth() const override { return inradius_; }
  /// e.g. "convex polygon (0, 0), (2, 0), (2, 1), (0, 1) on components [0, 1]".
  std::string Describe() const override;

  const std::array<int, 2>& components() const { return components_; }
  /// Counter-clockwise.
  const std::vector<Eigen::Vector2d>& vertices() const { return vertices_; }

 private:
  struct Edge {
    Eigen::Vector2d start;
    Eigen::Vector2d direction;  ///< t_i, unit
    Eigen::Vector2d outward;    ///< a_i, unit
    double offset;              ///< b_i = a_iᵀ start
    double length;
  };
  Eigen::Vector2d Constrained(const Vec& x) const;
  /// Signed distance of a point y in the constrained components.
  double SignedDistance(const Eigen::Vector2d& y) const;

  int dim_;
  std::array<int, 2> components_;
  std::vector<Eigen::Vector2d> vertices_;
  std::vector<Edge> edges_;
  Eigen::Vector2d chebyshev_center_;
  double inradius_;
};

}  // namespace dwell::regions
