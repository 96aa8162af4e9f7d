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

using Local = std::array<double, kMaxStateDim>;

/// û = u/‖u‖ (for ‖u‖ > 0) and û·u̇, in one pass.
double UnitVector(const Local& u, double norm, const Local& u_dot, std::size_t m, Local& u_hat) {
  double along = 0.0;
  ForEachEntry(static_cast<Eigen::Index>(m), [&](Eigen::Index k) {
    u_hat[k] = u[k] / norm;
    along += u_hat[k] * u_dot[k];
  });
  return along;
}

/// scale (I − û ûᵀ) u̇ without forming the matrix, given along = û·u̇ (r/‖u‖ for
/// the derivative of r u/‖u‖ along u̇).
void ScaledTangentialPart(const Local& u_hat, double along, double scale, const Local& u_dot, std::size_t m,
                          Local& out) {
  ForEachEntry(static_cast<Eigen::Index>(m), [&](Eigen::Index k) { out[k] = scale * (u_dot[k] - u_hat[k] * along); });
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

double BallRegion::Offset(const Vec& x, const Vec* x_dot, Local& u, Local& u_dot) const {
  double squared = 0.0;
  const int* components = components_.data();
  ForEachEntry(static_cast<Eigen::Index>(components_.size()), [&](Eigen::Index k) {
    const int c = components[k];
    u[k] = x(c) - center_(k);
    if (x_dot != nullptr) u_dot[k] = (*x_dot)(c);
    squared += u[k] * u[k];
  });
  return std::sqrt(squared);
}

double BallRegion::Witness(const Vec& x) const {
  // Signed distance to the sphere ‖P x − c‖ = r (the boundary of F, §3.2).
  Local u, unused;
  return Offset(x, nullptr, u, unused) - radius_;
}

void BallRegion::ProjectToBoundary(const Vec& x, const Vec& x_dot, Vec& x_b, Vec& x_b_dot) const {
  const std::size_t m = components_.size();
  Local u, u_dot, b, b_dot;
  const double norm = Offset(x, &x_dot, u, u_dot);

  // x_b: closest orthogonal projection on ∂F (§3.5, §4.4): c + r û.
  if (norm > 0.0) {
    Local u_hat;
    const double along = UnitVector(u, norm, u_dot, m, u_hat);
    ForEachEntry(static_cast<Eigen::Index>(m), [&](Eigen::Index k) { b[k] = center_(k) + radius_ * u_hat[k]; });
    ScaledTangentialPart(u_hat, along, radius_ / norm, u_dot, m, b_dot);  // (r/‖u‖)(I − û ûᵀ) u̇
  } else {
    // At the centre every boundary point is closest: take the first constrained axis.
    for (std::size_t k = 0; k < m; ++k) b[k] = center_(static_cast<Eigen::Index>(k));
    b[0] += radius_;
    b_dot.fill(0.0);
  }
  CopyVec(x, x_b);
  CopyVec(x_dot, x_b_dot);
  const int* components = components_.data();
  ForEachEntry(static_cast<Eigen::Index>(m), [&](Eigen::Index k) {
    x_b(components[k]) = b[k];
    x_b_dot(components[k]) = b_dot[k];
  });
}

/// The inward unit normal at a boundary point x_b and what its derivative needs:
/// û = u/‖u‖, u = P x_b − c, and along = û·u̇ (4-16).
struct BallRegion::Normal {
  Local u_hat, u_dot;
  double norm = 0.0, along = 0.0;
};

// Inlined into Cushion and Cushions (a call, and the Normal through memory, cost a
// per-tick planner more than the normal itself).
[[gnu::always_inline]] inline BallRegion::Normal BallRegion::NormalAt(const Vec& x_b, const Vec& x_b_dot) const {
  Normal n;
  Local u;
  n.norm = Offset(x_b, &x_b_dot, u, n.u_dot);
  if (n.norm > 0.0) n.along = UnitVector(u, n.norm, n.u_dot, components_.size(), n.u_hat);
  return n;
}

[[gnu::always_inline]] inline void BallRegion::CushionAlong(const Normal& n, const Vec& x_b, const Vec& x_b_dot, double depth, Vec& x_eps,
                              Vec& x_eps_dot) const {
  const std::size_t m = components_.size();
  const double h = depth > 0.0 ? std::min(depth, radius_) : 0.0;  // NaN -> 0
  Local phi, phi_dot;
  // (4-16): x_ε = x_b + Φ, Φ = −h û (depth times the inward unit normal at x_b).
  if (n.norm > 0.0) {
    ForEachEntry(static_cast<Eigen::Index>(m), [&](Eigen::Index k) { phi[k] = -h * n.u_hat[k]; });
    ScaledTangentialPart(n.u_hat, n.along, -h / n.norm, n.u_dot, m, phi_dot);  // −(h/‖u‖)(I − û ûᵀ) u̇
  } else {
    phi.fill(0.0);  // x_b at the centre (not a boundary point): same axis as ProjectToBoundary
    phi[0] = -h;
    phi_dot.fill(0.0);
  }
  CopyVec(x_b, x_eps);
  CopyVec(x_b_dot, x_eps_dot);
  const int* components = components_.data();
  ForEachEntry(static_cast<Eigen::Index>(m), [&](Eigen::Index k) {
    x_eps(components[k]) += phi[k];
    x_eps_dot(components[k]) += phi_dot[k];
  });
}

void BallRegion::Cushion(const Vec& x_b, const Vec& x_b_dot, double depth, Vec& x_eps, Vec& x_eps_dot) const {
  CushionAlong(NormalAt(x_b, x_b_dot), x_b, x_b_dot, depth, x_eps, x_eps_dot);
}

void BallRegion::Cushions(const Vec& x_b, const Vec& x_b_dot, double depth_a, Vec& a, Vec& a_dot, double depth_b,
                          Vec& b, Vec& b_dot) const {
  const Normal n = NormalAt(x_b, x_b_dot);
  CushionAlong(n, x_b, x_b_dot, depth_a, a, a_dot);
  CushionAlong(n, x_b, x_b_dot, depth_b, b, b_dot);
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
