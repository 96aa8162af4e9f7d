#include "dwell/regions/union.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>
#include <utility>

#include "validation.hpp"

namespace dwell::regions {
namespace {
constexpr std::string_view kWhere = "UnionRegion";
}  // namespace

UnionRegion::UnionRegion(std::vector<RegionPtr> members)
    : members_(std::move(members)), dim_(0), max_cushion_depth_(std::numeric_limits<double>::infinity()) {
  if (members_.empty()) detail::Fail(kWhere, "members", "[]", "at least one region");
  for (std::size_t k = 0; k < members_.size(); ++k) {
    if (!members_[k]) detail::Fail(kWhere, fmt::format("members[{}]", k), "null", "a region");
  }
  dim_ = members_[0]->dim();
  for (std::size_t k = 0; k < members_.size(); ++k) {
    if (members_[k]->dim() != dim_) {
      detail::Fail(kWhere, fmt::format("members[{}].dim", k), std::to_string(members_[k]->dim()),
                   fmt::format("{} (the dim of members[0])", dim_));
    }
    max_cushion_depth_ = std::min(max_cushion_depth_, members_[k]->MaxCushionDepth());
  }
}

int UnionRegion::DeepestMember(const Vec& x) const {
  int best = 0;
  double best_witness = members_[0]->Witness(x);
  for (std::size_t k = 1; k < members_.size(); ++k) {
    const double w = members_[k]->Witness(x);
    if (w < best_witness) {
      best_witness = w;
      best = static_cast<int>(k);
    }
  }
  return best;
}

double UnionRegion::Witness(const Vec& x) const {
  // x ∈ ∪F_k iff some w_k(x) <= 0; the min of continuous functions is continuous.
  double w = std::numeric_limits<double>::infinity();
  for (const auto& member : members_) w = std::min(w, member->Witness(x));
  return w;
}

double UnionRegion::WitnessLipschitz() const {
  double L = 0.0;
  for (const auto& member : members_) L = std::max(L, member->WitnessLipschitz());
  return L;
}

void UnionRegion::ProjectToBoundary(const Vec& x, const Vec& x_dot, Vec& x_b, Vec& x_b_dot) const {
  // x_b of §3.5 / §4.4 through the member with the smallest witness (see the header for inside F).
  members_[DeepestMember(x)]->ProjectToBoundary(x, x_dot, x_b, x_b_dot);
}

void UnionRegion::Cushion(const Vec& x_b, const Vec& x_b_dot, double depth, Vec& x_eps, Vec& x_eps_dot) const {
  // (4-16) through the member whose boundary x_b lies on.
  std::size_t owner = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < members_.size(); ++k) {
    const double w = std::abs(members_[k]->Witness(x_b));
    if (w < best) {
      best = w;
      owner = k;
    }
  }
  members_[owner]->Cushion(x_b, x_b_dot, std::min(depth, max_cushion_depth_), x_eps, x_eps_dot);
}

Ball UnionRegion::InscribedBall() const {
  Ball best = members_[0]->InscribedBall();
  for (std::size_t k = 1; k < members_.size(); ++k) {
    Ball ball = members_[k]->InscribedBall();
    if (ball.radius > best.radius) best = std::move(ball);
  }
  return best;
}

std::string UnionRegion::Describe() const {
  std::string out = "union of {";
  for (std::size_t k = 0; k < members_.size(); ++k) out += (k == 0 ? "" : "; ") + members_[k]->Describe();
  return out + "}";
}

}  // namespace dwell::regions
