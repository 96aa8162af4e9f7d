#include "dwell/regions/ball.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string_view>
#include <utility>

#include "validation.hpp"

namespace dwell::regions {
namespace {

constexpr std::string_view kWhere = "BallRegion";

/// r/‖u‖ (I − û ûᵀ) u̇ without forming the matrix: derivative of r u/‖u‖ along u̇.
Vec ScaledTangentialPart(const Vec& u_hat, double scale, const Vec& u_dot) {
  return scale * (u_dot - u_hat * u_hat.dot(u_dot));
}

}  // namespace

BallRegion::BallRegion(int dim, std::vector<int> components, const Vec& center, double radius)
    : dim_(dim), components_(std::move(components)), center_(center), radius_(radius) {
  detail::RequireStateDim(kWhere, dim_, 1);
  detail::RequireComponents(kWhere, dim_, components_.data(), components_.data() + components_.size());
  const auto m = static_cast<Eigen::Index>(components_.size());
  if (center_.size() != m) {
    detail::Fail(kWhere, "center", detail::FormatPoint(center_),
                 fmt::format("{} entries, one per constrained component", m));
  }
  if (!center_.allFinite()) detail::Fail(kWhere, "center", detail::FormatPoint(center_), "finite entries");
  if (!std::isfinite(radius_) || !(radius_ > 0.0)) {
    detail::Fail(kWhere, "radius", fmt::format("{}", radius_), "a finite number > 0");
  }
}

Vec BallRegion::Offset(const Vec& x) const {
  const auto m = static_cast<Eigen::Index>(components_.size());
  Vec u(m);
  for (Eigen::Index k = 0; k < m; ++k) u(k) = x(components_[k]) - center_(k);
  return u;
}

double BallRegion::Witness(const Vec& x) const {
  // Signed distance to the sphere ‖P x − c‖ = r (the boundary of F, §3.2).
  return Offset(x).norm() - radius_;
}

void BallRegion::ProjectToBoundary(const Vec& x, const Vec& x_dot, Vec& x_b, Vec& x_b_dot) const {
  const auto m = static_cast<Eigen::Index>(components_.size());
  const Vec u = Offset(x);
  Vec u_dot(m);
  for (Eigen::Index k = 0; k < m; ++k) u_dot(k) = x_dot(components_[k]);
  const double norm = u.norm();

  // x_b: closest orthogonal projection on ∂F (§3.5, §4.4): c + r û.
  Vec b(m), b_dot(m);
  if (norm > 0.0) {
    const Vec u_hat = u / norm;
    b = center_ + radius_ * u_hat;
    b_dot = ScaledTangentialPart(u_hat, radius_ / norm, u_dot);  // (r/‖u‖)(I − û ûᵀ) u̇
  } else {
    // At the centre every boundary point is closest: take the first constrained axis.
    b = center_;
    b(0) += radius_;
    b_dot.setZero();
  }
  x_b = x;
  x_b_dot = x_dot;
  for (Eigen::Index k = 0; k < m; ++k) {
    x_b(components_[k]) = b(k);
    x_b_dot(components_[k]) = b_dot(k);
  }
}

void BallRegion::Cushion(const Vec& x_b, const Vec& x_b_dot, double depth, Vec& x_eps, Vec& x_eps_dot) const {
  const auto m = static_cast<Eigen::Index>(components_.size());
  const double h = depth > 0.0 ? std::min(depth, radius_) : 0.0;  // NaN -> 0
  const Vec u = Offset(x_b);
  Vec u_dot(m);
  for (Eigen::Index k = 0; k < m; ++k) u_dot(k) = x_b_dot(components_[k]);
  const double norm = u.norm();

  // (4-16): x_ε = x_b + Φ, Φ = −h û (depth times the inward unit normal at x_b).
  Vec phi(m), phi_dot(m);
  if (norm > 0.0) {
    const Vec u_hat = u / norm;
    phi = -h * u_hat;
    phi_dot = ScaledTangentialPart(u_hat, -h / norm, u_dot);  // −(h/‖u‖)(I − û ûᵀ) u̇
  } else {
    phi.setZero();  // x_b at the centre (not a boundary point): same axis as ProjectToBoundary
    phi(0) = -h;
    phi_dot.setZero();
  }
  x_eps = x_b;
  x_eps_dot = x_b_dot;
  for (Eigen::Index k = 0; k < m; ++k) {
    x_eps(components_[k]) += phi(k);
    x_eps_dot(components_[k]) += phi_dot(k);
  }
}

Ball BallRegion::InscribedBall() const {
  Vec c = Vec::Zero(dim_);
  for (std::size_t k = 0; k < components_.size(); ++k) c(components_[k]) = center_(static_cast<Eigen::Index>(k));
  return {c, radius_};
}

std::string BallRegion::Describe() const {
  const std::size_t m = components_.size();
  const char* kind = m == 1 ? "interval" : m == 2 ? "disc" : "ball";
  return fmt::format("{} r = {} m at {} on components {}", kind, radius_, detail::FormatPoint(center_),
                     detail::FormatIndices(components_.data(), components_.data() + components_.size()));
}

}  // namespace dwell::regions
