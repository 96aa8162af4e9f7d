#include "dwell/regions/communication_range.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <string_view>

#include "validation.hpp"

namespace dwell::regions {
namespace {

constexpr std::string_view kWhere = "CommunicationRangeRegion";

void RequirePlanarPair(std::string_view block, int block_dim, int x, int y) {
  const int pair[2] = {x, y};
  for (int k = 0; k < 2; ++k) {
    if (pair[k] < 0 || pair[k] >= block_dim) {
      detail::Fail(kWhere, fmt::format("{}_{}", block, k == 0 ? "x" : "y"), std::to_string(pair[k]),
                   fmt::format("a component of the {} block, in [0, {}) ({}_dim)", block, block_dim, block));
    }
  }
  if (x == y) {
    detail::Fail(kWhere, fmt::format("{}_y", block), std::to_string(y), fmt::format("!= {}_x = {}", block, x));
  }
}

}  // namespace

void CommunicationRangeConfig::Validate() const {
  // (x, y) of each agent: each block holds at least two components.
  if (relay_dim < 2) detail::Fail(kWhere, "relay_dim", std::to_string(relay_dim), ">= 2 (the relay's x and y)");
  if (explorer_dim < 2) {
    detail::Fail(kWhere, "explorer_dim", std::to_string(explorer_dim), ">= 2 (the explorer's x and y)");
  }
  if (relay_dim + explorer_dim > kMaxStateDim) {
    detail::Fail(kWhere, "explorer_dim", std::to_string(explorer_dim),
                 fmt::format("<= {} − relay_dim = {}: the joint state [x_r; x_e] holds at most {} components",
                             kMaxStateDim, kMaxStateDim - relay_dim, kMaxStateDim));
  }
  RequirePlanarPair("relay", relay_dim, relay_x, relay_y);
  RequirePlanarPair("explorer", explorer_dim, explorer_x, explorer_y);
  if (!std::isfinite(range_m) || !(range_m > 0.0)) {
    detail::Fail(kWhere, "range_m", range_m, "a finite number > 0 (R_com of Assumption 5.4)");
  }
}

bool CommunicationRangeConfig::IsValid(std::string* error) const {
  return dwell::detail::CatchInvalid([this] { Validate(); }, error);
}

CommunicationRangeRegion::CommunicationRangeRegion(const CommunicationRangeConfig& config) : config_(config) {
  config_.Validate();
}

double CommunicationRangeRegion::Witness(const Vec& x) const {
  // Assumption 5.4 on the planar components: ‖P(x_e − x_r)‖ − R_com.
  const int e0 = config_.relay_dim;
  const double dx = x(e0 + config_.explorer_x) - x(config_.relay_x);
  const double dy = x(e0 + config_.explorer_y) - x(config_.relay_y);
  return std::hypot(dx, dy) - config_.range_m;
}

double CommunicationRangeRegion::WitnessLipschitz() const { return std::numbers::sqrt2; }

double CommunicationRangeRegion::PlanarDistance(const Vec& x_r, const Vec& x_e) const {
  return std::hypot(x_e(config_.explorer_x) - x_r(config_.relay_x), x_e(config_.explorer_y) - x_r(config_.relay_y));
}

void CommunicationRangeRegion::StackJointState(const Vec& x_r, const Vec& x_e, Vec& joint) const {
  const int n_r = config_.relay_dim;
  joint.resize(dim());  // within the fixed capacity: no allocation
  ForEachEntry(n_r, [&](Eigen::Index i) { joint(i) = x_r(i); });
  ForEachEntry(config_.explorer_dim, [&](Eigen::Index i) { joint(n_r + i) = x_e(i); });
}

std::string CommunicationRangeRegion::Describe() const {
  const int e0 = config_.relay_dim;
  return fmt::format(
      "communication range R_com = {} m between relay (x, y) = components [{}, {}] and explorer (x, y) = components "
      "[{}, {}] of the joint state [x_r ({}); x_e ({})]",
      config_.range_m, config_.relay_x, config_.relay_y, e0 + config_.explorer_x, e0 + config_.explorer_y,
      config_.relay_dim, config_.explorer_dim);
}

}  // namespace dwell::regions
