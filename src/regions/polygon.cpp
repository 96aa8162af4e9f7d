#include "dwell/regions/polygon.hpp"

#include <fmt/format.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string_view>
#include <utility>

#include "validation.hpp"

namespace dwell::regions {
namespace {

constexpr std::string_view kWhere = "PolygonRegion";

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

std::string FormatVertices(const std::vector<Eigen::Vector2d>& vertices) {
  std::string out;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    out += (i == 0 ? "" : ", ") + detail::FormatPoint(vertices[i]);
  }
  return out;
}

[[noreturn]] void FailShape(const std::vector<Eigen::Vector2d>& vertices, std::string_view why) {
  detail::Fail(kWhere, "vertices", FormatVertices(vertices), fmt::format("a strictly convex polygon ({})", why));
}

/// Closest point of the segment [start, start + length·direction] to y; `interior` says
/// whether it is strictly between the end points.
Eigen::Vector2d ClosestOnSegment(const Eigen::Vector2d& start, const Eigen::Vector2d& direction, double length,
                                 const Eigen::Vector2d& y, bool& interior) {
  const double s = (y - start).dot(direction);
  if (s <= 0.0) {
    interior = false;
    return start;
  }
  if (s >= length) {
    interior = false;
    return start + length * direction;
  }
  interior = true;
  return start + s * direction;
}

}  // namespace

PolygonRegion::PolygonRegion(int dim, std::array<int, 2> components, std::vector<Eigen::Vector2d> vertices)
    : dim_(dim), components_(components), vertices_(std::move(vertices)), chebyshev_center_(0.0, 0.0),
      inradius_(0.0) {
  detail::RequireStateDim(kWhere, dim_, 2);
  detail::RequireComponents(kWhere, dim_, components_.data(), components_.data() + components_.size());
  const int n = static_cast<int>(vertices_.size());
  if (n < 3 || n > kMaxVertices) {
    detail::Fail(kWhere, "vertices", FormatVertices(vertices_),
                 fmt::format("3 to {} vertices (got {})", kMaxVertices, n));
  }
  for (const auto& v : vertices_) {
    if (!v.allFinite()) detail::Fail(kWhere, "vertices", FormatVertices(vertices_), "finite coordinates");
  }

  // Shape checks, with tolerances relative to the polygon's size; indices refer to the caller's order.
  Eigen::Vector2d lo = vertices_[0], hi = vertices_[0];
  for (const auto& v : vertices_) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const double scale = (hi - lo).norm();
  const auto edge = [&](int i) -> Eigen::Vector2d { return vertices_[(i + 1) % n] - vertices_[i]; };
  for (int i = 0; i < n; ++i) {
    if (!(edge(i).norm() > 1e-12 * scale)) {
      FailShape(vertices_, fmt::format("vertices {} and {} coincide", i, (i + 1) % n));
    }
  }
  double twice_area = 0.0;  // shoelace
  for (int i = 0; i < n; ++i) twice_area += Cross(vertices_[i], vertices_[(i + 1) % n]);
  if (!(std::abs(twice_area) > 1e-12 * scale * scale)) FailShape(vertices_, "it has zero area");
  const double orientation = twice_area > 0.0 ? 1.0 : -1.0;
  double total_turn = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d in = edge((i + n - 1) % n), out = edge(i);
    const double sine = orientation * Cross(in, out) / (in.norm() * out.norm());
    if (std::abs(sine) <= 1e-12) FailShape(vertices_, fmt::format("vertex {} is collinear with its neighbours", i));
    if (sine < 0.0) FailShape(vertices_, fmt::format("it is not convex at vertex {}", i));
    total_turn += std::atan2(orientation * Cross(in, out), in.dot(out));
  }
  if (total_turn > 2.0 * std::numbers::pi + 1e-6) {
    FailShape(vertices_, fmt::format("it winds {} times around its interior (self-intersecting)",
                                     std::lround(total_turn / (2.0 * std::numbers::pi))));
  }
  if (orientation < 0.0) std::reverse(vertices_.begin() + 1, vertices_.end());  // CCW, same first vertex

  edges_.reserve(vertices_.size());
  for (int i = 0; i < n; ++i) {
    Edge e;
    e.start = vertices_[i];
    const Eigen::Vector2d d = vertices_[(i + 1) % n] - vertices_[i];
    e.length = d.norm();
    e.direction = d / e.length;
    e.outward = Eigen::Vector2d(e.direction.y(), -e.direction.x());  // right of travel for CCW
    e.offset = e.outward.dot(e.start);
    edges_.push_back(e);
  }

  // Chebyshev centre: max t s.t. a_iᵀ y + t <= b_i. The LP's optimum is attained at a vertex of
  // its feasible set in (y, t), where three constraints are active: enumerate the triples.
  const double tolerance = 1e-10 * scale;
  const auto solve_triple = [&](int i, int j, int k, Eigen::Vector3d& z) {
    Eigen::Matrix3d M;
    Eigen::Vector3d rhs;
    const int idx[3] = {i, j, k};
    for (int r = 0; r < 3; ++r) {
      M.row(r) << edges_[idx[r]].outward.x(), edges_[idx[r]].outward.y(), 1.0;
      rhs(r) = edges_[idx[r]].offset;
    }
    if (!(std::abs(M.determinant()) > 1e-12)) return false;
    z = M.partialPivLu().solve(rhs);
    for (const auto& e : edges_) {
      if (e.outward.dot(z.head<2>()) + z(2) > e.offset + tolerance) return false;
    }
    return true;
  };
  double best = -std::numeric_limits<double>::infinity();
  Eigen::Vector3d z;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k)
        if (solve_triple(i, j, k, z)) best = std::max(best, z(2));
  // Non-unique optimum (e.g. a rectangle): the mean of the optimal LP vertices lies on the
  // optimal face, which is convex; for a rectangle it is the centre.
  Eigen::Vector2d sum(0.0, 0.0);
  int count = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k)
        if (solve_triple(i, j, k, z) && z(2) >= best - tolerance) {
          sum += z.head<2>();
          ++count;
        }
  chebyshev_center_ = sum / count;
  inradius_ = -SignedDistance(chebyshev_center_);  // == best up to rounding, and consistent with Witness
}

Eigen::Vector2d PolygonRegion::Constrained(const Vec& x) const {
  return {x(components_[0]), x(components_[1])};
}

double PolygonRegion::SignedDistance(const Eigen::Vector2d& y) const {
  double inside = -std::numeric_limits<double>::infinity();
  for (const auto& e : edges_) inside = std::max(inside, e.outward.dot(y) - e.offset);
  if (inside <= 0.0) return inside;  // −(distance to the nearest edge line) = −(distance to ∂F), F convex
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& e : edges_) {
    bool interior = false;
    nearest = std::min(nearest, (ClosestOnSegment(e.start, e.direction, e.length, y, interior) - y).norm());
  }
  return nearest;
}

double PolygonRegion::Witness(const Vec& x) const { return SignedDistance(Constrained(x)); }

void PolygonRegion::ProjectToBoundary(const Vec& x, const Vec& x_dot, Vec& x_b, Vec& x_b_dot) const {
  const Eigen::Vector2d y = Constrained(x);
  const Eigen::Vector2d y_dot(x_dot(components_[0]), x_dot(components_[1]));
  // x_b: closest point of ∂F (§3.5, §4.4), over every edge segment.
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector2d b(0.0, 0.0), b_dot(0.0, 0.0);
  for (const auto& e : edges_) {
    bool interior = false;
    const Eigen::Vector2d p = ClosestOnSegment(e.start, e.direction, e.length, y, interior);
    const double distance = (p - y).squaredNorm();
    if (distance < best) {
      best = distance;
      b = p;
      // Edge interior: x_b slides with the tangential part of ẋ; vertex: x_b is fixed.
      b_dot = interior ? Eigen::Vector2d(e.direction * e.direction.dot(y_dot)) : Eigen::Vector2d(0.0, 0.0);
    }
  }
  x_b = x;
  x_b_dot = x_dot;
  x_b(components_[0]) = b.x();
  x_b(components_[1]) = b.y();
  x_b_dot(components_[0]) = b_dot.x();
  x_b_dot(components_[1]) = b_dot.y();
}

void PolygonRegion::Cushion(const Vec& x_b, const Vec& x_b_dot, double depth, Vec& x_eps, Vec& x_eps_dot) const {
  const double h = depth > 0.0 ? std::min(depth, inradius_) : 0.0;  // NaN -> 0
  const Eigen::Vector2d y = Constrained(x_b);
  const Eigen::Vector2d y_dot(x_b_dot(components_[0]), x_b_dot(components_[1]));
  x_eps = x_b;
  x_eps_dot = x_b_dot;
  if (h == 0.0 || SignedDistance(y) <= -h) return;  // already at depth h: Φ = 0

  // The eroded polygon F_h = ∩_i {a_iᵀ p <= b_i − h}, by Sutherland–Hodgman clipping of F with
  // each shifted edge line. label[j] = the line that the output edge from vertex j lies on.
  constexpr int kCapacity = 2 * kMaxVertices + 2;  // each clip adds at most one vertex
  std::array<Eigen::Vector2d, kCapacity> poly_a, poly_b;
  std::array<int, kCapacity> label_a, label_b;
  int count = static_cast<int>(vertices_.size());
  for (int j = 0; j < count; ++j) {
    poly_a[j] = vertices_[j];
    label_a[j] = j;
  }
  auto* poly = &poly_a;
  auto* next = &poly_b;
  auto* label = &label_a;
  auto* next_label = &label_b;
  for (std::size_t i = 0; i < edges_.size() && count > 0; ++i) {
    const Eigen::Vector2d& a = edges_[i].outward;
    const double c = edges_[i].offset - h;
    int out = 0;
    for (int j = 0; j < count; ++j) {
      const Eigen::Vector2d& p = (*poly)[j];
      const Eigen::Vector2d& q = (*poly)[(j + 1) % count];
      const double fp = a.dot(p) - c, fq = a.dot(q) - c;
      if (fp <= 0.0) {
        (*next)[out] = p;
        (*next_label)[out++] = (*label)[j];
        if (fq > 0.0) {  // leaving: the edge from the exit point runs along line i
          (*next)[out] = p + (fp / (fp - fq)) * (q - p);
          (*next_label)[out++] = static_cast<int>(i);
        }
      } else if (fq <= 0.0) {  // entering: the rest of edge j
        (*next)[out] = p + (fp / (fp - fq)) * (q - p);
        (*next_label)[out++] = (*label)[j];
      }
    }
    count = out;
    std::swap(poly, next);
    std::swap(label, next_label);
  }

  // (4-16): x_ε = x_b + Φ with x_ε the nearest point of F_h to x_b.
  Eigen::Vector2d e(0.0, 0.0), e_dot(0.0, 0.0);
  if (count == 0) {
    e = chebyshev_center_;  // h = r_in and rounding emptied F_h: it is the Chebyshev centre
  } else {
    double best = std::numeric_limits<double>::infinity();
    for (int j = 0; j < count; ++j) {
      const Eigen::Vector2d& p = (*poly)[j];
      const Eigen::Vector2d d = (*poly)[(j + 1) % count] - p;
      const Edge& line = edges_[(*label)[j]];
      bool interior = false;
      const Eigen::Vector2d candidate = ClosestOnSegment(p, line.direction, std::max(0.0, d.dot(line.direction)), y, interior);
      const double distance = (candidate - y).squaredNorm();
      if (distance < best) {
        best = distance;
        e = candidate;
        e_dot = interior ? Eigen::Vector2d(line.direction * line.direction.dot(y_dot)) : Eigen::Vector2d(0.0, 0.0);
      }
    }
  }
  x_eps(components_[0]) = e.x();
  x_eps(components_[1]) = e.y();
  x_eps_dot(components_[0]) = e_dot.x();
  x_eps_dot(components_[1]) = e_dot.y();
}

Ball PolygonRegion::InscribedBall() const {
  Vec c = Vec::Zero(dim_);
  c(components_[0]) = chebyshev_center_.x();
  c(components_[1]) = chebyshev_center_.y();
  return {c, inradius_};
}

std::string PolygonRegion::Describe() const {
  return fmt::format("convex polygon {} on components {}", FormatVertices(vertices_),
                     detail::FormatIndices(components_.data(), components_.data() + components_.size()));
}

}  // namespace dwell::regions
