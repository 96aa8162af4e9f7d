#include "dwell/regions/union.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>
#include <utility>

#include "validation.hpp"

namespace dwell::regions {

// ---- membership, shared by both kinds ------------------------------------------

template <class Member>
UnionOf<Member>::UnionOf(std::string_view where, std::vector<MemberPtr> members)
    : members_(std::move(members)), dim_(0) {
  if (members_.empty()) detail::Fail(where, "members", "[]", "at least one region");
  for (std::size_t k = 0; k < members_.size(); ++k) {
    if (!members_[k]) detail::Fail(where, fmt::format("members[{}]", k), "null", "a region");
  }
  dim_ = members_[0]->dim();
  for (std::size_t k = 0; k < members_.size(); ++k) {
    if (members_[k]->dim() != dim_) {
      detail::Fail(where, fmt::format("members[{}].dim", k), std::to_string(members_[k]->dim()),
                   fmt::format("{} (the dim of members[0])", dim_));
    }
  }
}

template <class Member>
int UnionOf<Member>::DeepestMember(const Vec& x) const {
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

template <class Member>
double UnionOf<Member>::Witness(const Vec& x) const {
  // x ∈ ∪F_k iff some w_k(x) <= 0; the min of continuous functions is continuous.
  double w = std::numeric_limits<double>::infinity();
  for (const auto& member : members_) w = std::min(w, member->Witness(x));
  return w;
}

template <class Member>
double UnionOf<Member>::WitnessLipschitz() const {
  double L = 0.0;
  for (const auto& member : members_) L = std::max(L, member->WitnessLipschitz());
  return L;
}

template <class Member>
std::string UnionOf<Member>::Describe() const {
  std::string out = "union of {";
  for (std::size_t k = 0; k < members_.size(); ++k) out += (k == 0 ? "" : "; ") + members_[k]->Describe();
  return out + "}";
}

template class UnionOf<Region>;
template class UnionOf<ShapedRegion>;

// ---- the two kinds --------------------------------------------------------------

MembershipUnion::MembershipUnion(std::vector<RegionPtr> members) : UnionOf("MembershipUnion", std::move(members)) {}

UnionRegion::UnionRegion(std::vector<ShapedRegionPtr> members)
    : UnionOf("UnionRegion", std::move(members)), max_cushion_depth_(std::numeric_limits<double>::infinity()) {
  for (const auto& member : this->members()) max_cushion_depth_ = std::min(max_cushion_depth_, member->MaxCushionDepth());
}

void UnionRegion::ProjectToBoundary(const Vec& x, const Vec& x_dot, Vec& x_b, Vec& x_b_dot) const {
  // x_b of §3.5 / §4.4 through the member with the smallest witness (see the header for inside F).
  members()[DeepestMember(x)]->ProjectToBoundary(x, x_dot, x_b, x_b_dot);
}

void UnionRegion::Cushion(const Vec& x_b, const Vec& x_b_dot, double depth, Vec& x_eps, Vec& x_eps_dot) const {
  // (4-16) through the member whose boundary x_b lies on.
  const auto& members = this->members();
  std::size_t owner = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < members.size(); ++k) {
    const double w = std::abs(members[k]->Witness(x_b));
    if (w < best) {
      best = w;
      owner = k;
    }
  }
  members[owner]->Cushion(x_b, x_b_dot, std::min(depth, max_cushion_depth_), x_eps, x_eps_dot);
}

Ball UnionRegion::InscribedBall() const {
  const auto& members = this->members();
  Ball best = members[0]->InscribedBall();
  for (std::size_t k = 1; k < members.size(); ++k) {
    Ball ball = members[k]->InscribedBall();
    if (ball.radius > best.radius) best = std::move(ball);
  }
  return best;
}

RegionPtr MakeUnion(std::vector<RegionPtr> members) {
  std::vector<ShapedRegionPtr> shaped;
  shaped.reserve(members.size());
  for (const auto& member : members) {
    auto as_shaped = std::dynamic_pointer_cast<const ShapedRegion>(member);
    if (!as_shaped) return std::make_shared<const MembershipUnion>(std::move(members));  // null or membership-only
    shaped.push_back(std::move(as_shaped));
  }
  return std::make_shared<const UnionRegion>(std::move(shaped));
}

}  // namespace dwell::regions
