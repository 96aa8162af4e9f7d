#include "dwell/planning/switching_trajectory.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <boost/math/tools/minima.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "dwell/math/smoothstep.hpp"
#include "dwell/math/validate.hpp"

namespace dwell::planning {
namespace {

constexpr std::string_view kWhere = "SwitchingTrajectory";
constexpr double kWeightSumTolerance = 1e-9;

/// S(ρ) of the chosen blend: (3-23) or ρ itself ((4-20), (4-21) as printed).
double BlendValue(BlendKind kind, double rho) {
  return kind == BlendKind::kSmootherStep ? math::SmootherStep(rho) : rho;
}

/// dS/dρ on a blending partition (ρ ∈ [0, 1)).
double BlendSlope(BlendKind kind, double rho) {
  return kind == BlendKind::kSmootherStep ? math::SmootherStepDerivative(rho) : 1.0;
}

/// H(S(ρ), q, r) = S q + (1 − S) r (3-24) and its time derivative
/// S'(ρ) ρ̇ (q − r) + S q̇ + (1 − S) ṙ.
void Blend(BlendKind kind, double rho, double rho_rate, const Vec& q, const Vec& q_dot, const Vec& r,
           const Vec& r_dot, Vec& x, Vec& x_dot) {
  const double s = BlendValue(kind, rho);
  const double s_rate = BlendSlope(kind, rho) * rho_rate;
  const double rest = 1.0 - s;
  const Eigen::Index n = q.size();
  x.resize(n);
  x_dot.resize(n);
  ForEachEntry(n, [&](Eigen::Index i) {
    x[i] = s * q[i] + rest * r[i];
    x_dot[i] = s_rate * (q[i] - r[i]) + s * q_dot[i] + rest * r_dot[i];
  });
}

/// Where t falls in a schedule: the phase (with ρ and the time left) and ρ̇.
struct Segment {
  SwitchingSample sample;
  double rho_rate = 0.0;  ///< 0 in holds and before the phase began (ρ held at 0)
};

Segment Locate(double t, const SwitchingSchedule& schedule) {
  switch (schedule.mode) {
    case ScheduleMode::kInside: {
      const double duration = schedule.inside_duration_s;
      const double elapsed = std::max(t - schedule.inside_start_s, 0.0);
      if (!(elapsed < duration)) return {{SwitchingPhase::kAwaitingExit, 0.0, 1.0}, 0.0};
      const double rate = 1.0 / duration;  // ρ^a = (t − t_a)/Δt_a (3-24), Δt_a >= α (Remark 3.3)
      // Before t_a, ρ is held at 0: no ρ̇ term.
      return {{SwitchingPhase::kInside, duration - elapsed, elapsed * rate}, t < schedule.inside_start_s ? 0.0 : rate};
    }
    case ScheduleMode::kExcursion:
    case ScheduleMode::kResetExcursion: {
      const auto& b = schedule.partition_bounds_s;
      const double tc = std::max(t, b[0]);
      if (!(tc < b[4])) return {{SwitchingPhase::kAtCushion, 0.0, 1.0}, 0.0};
      // The partition [b_j, b_{j+1}) holding tc; never an empty one (b_j <= tc < b_{j+1}).
      std::size_t j = 3;
      while (tc < b[j]) --j;
      const double span = 1.0 / (b[j + 1] - b[j]);  // ρ^{u j} = (t − b_j)/(p_j Δt_u) (3-24)
      const double rho = std::min((tc - b[j]) * span, 1.0);
      const double rate = t < b[0] ? 0.0 : span;  // before t_u, ρ is held at 0: no ρ̇ term
      constexpr std::array<SwitchingPhase, 4> kPartitions{SwitchingPhase::kU0, SwitchingPhase::kU1,
                                                          SwitchingPhase::kU2, SwitchingPhase::kU3};
      return {{kPartitions[j], b[j + 1] - tc, rho}, rate};
    }
    case ScheduleMode::kIdle: break;
  }
  return {{SwitchingPhase::kIdle, 0.0, 0.0}, 0.0};
}

/// Whether x_σ in `phase` is made of x_int (the observer design's start of u0, u1) or of x_ε.
bool UsesIntermediate(SwitchingPhase phase, bool reset) {
  return phase == SwitchingPhase::kInside || phase == SwitchingPhase::kAwaitingExit ||
         (!reset && (phase == SwitchingPhase::kU0 || phase == SwitchingPhase::kU1));
}
bool UsesCushion(SwitchingPhase phase) {
  return phase == SwitchingPhase::kIdle || phase == SwitchingPhase::kInside || phase == SwitchingPhase::kU3 ||
         phase == SwitchingPhase::kAtCushion;
}

}  // namespace

std::string_view ToString(BlendKind kind) {
  switch (kind) {
    case BlendKind::kSmootherStep: return "smootherstep";
    case BlendKind::kLinear: return "linear";
  }
  return "unknown";
}

std::optional<BlendKind> ParseBlendKind(std::string_view text) {
  if (text == "smootherstep") return BlendKind::kSmootherStep;
  if (text == "linear") return BlendKind::kLinear;
  return std::nullopt;
}

std::string_view ToString(HoldPoint point) {
  switch (point) {
    case HoldPoint::kBoundary: return "boundary";
    case HoldPoint::kInside: return "inside";
  }
  return "unknown";
}

std::optional<HoldPoint> ParseHoldPoint(std::string_view text) {
  if (text == "inside") return HoldPoint::kInside;
  if (text == "boundary") return HoldPoint::kBoundary;
  return std::nullopt;
}

double DeriveHoldMargin(double entry_bound_m, double exit_bound_m, double cushion_depth_m, BlendKind blend) {
  constexpr std::string_view kFunction = "DeriveHoldMargin";
  detail::RequirePositive(kFunction, "entry_bound_m", entry_bound_m);
  detail::RequireFinite(kFunction, "exit_bound_m", exit_bound_m);
  if (!(exit_bound_m >= 0.0 && exit_bound_m < entry_bound_m)) {
    detail::Fail(kFunction, "exit_bound_m", exit_bound_m, fmt::format("in [0, entry_bound_m = {})", entry_bound_m));
  }
  detail::RequirePositive(kFunction, "cushion_depth_m", cushion_depth_m);
  // The depth of x_ε (4-16) and the bound when the inside phase begins: the
  // agent is then within E_M of x_ε, and taken within D when the cushion is
  // thinner (the re-entry (4-16) guarantees no more; docs/FIDELITY.md).
  const double d = cushion_depth_m;
  const double e_m = std::min(entry_bound_m, cushion_depth_m);
  if (!(exit_bound_m < e_m)) return exit_bound_m;  // a cushion within E_T: only the hold is covered
  const double r = exit_bound_m / e_m;
  // f(ρ) = [E_M r^ρ − D (1 − S(ρ))] / S(ρ): the depth x_int needs so that, at
  // the blend's fraction ρ, S m + (1 − S) D (a lower bound of the depth of
  // H(S(ρ), x_int, x_ε) in a convex F) is at least the error bound
  // E_M^{1−ρ} E_T^ρ (the decay (3-21) / (4-12) from E_M to E_T over Δt_a).
  const auto f = [&](double rho) {
    const double s = BlendValue(blend, rho);
    return (e_m * std::pow(r, rho) - d * (1.0 - s)) / s;
  };
  // The largest value on a grid of ρ, refined by Brent's method (Boost.Math)
  // between its neighbours (f falls off as ρ → 0, where S(ρ) → 0 and D >= E_M).
  constexpr int kGrid = 1000;
  int best = kGrid;
  double best_value = f(1.0);
  for (int k = 1; k < kGrid; ++k) {
    const double value = f(static_cast<double>(k) / kGrid);
    if (value > best_value) {
      best_value = value;
      best = k;
    }
  }
  const double lo = static_cast<double>(best - 1) / kGrid;
  const double hi = std::min(1.0, static_cast<double>(best + 1) / kGrid);
  if (lo > 0.0) {
    const auto [rho, negated] = boost::math::tools::brent_find_minima([&](double x) { return -f(x); }, lo, hi,
                                                                       std::numeric_limits<double>::digits / 2);
    best_value = std::max(best_value, -negated);
    (void)rho;
  }
  return std::max(best_value, exit_bound_m);
}

std::string_view ToString(SwitchingPhase phase) {
  switch (phase) {
    case SwitchingPhase::kIdle: return "idle";
    case SwitchingPhase::kInside: return "inside";
    case SwitchingPhase::kAwaitingExit: return "awaiting_exit";
    case SwitchingPhase::kU0: return "u0";
    case SwitchingPhase::kU1: return "u1";
    case SwitchingPhase::kU2: return "u2";
    case SwitchingPhase::kU3: return "u3";
    case SwitchingPhase::kAtCushion: return "at_cushion";
  }
  return "unknown";
}

std::string_view ToString(ScheduleStatus status) {
  switch (status) {
    case ScheduleStatus::kOk: return "ok";
    case ScheduleStatus::kInvalidTime: return "invalid_time";
    case ScheduleStatus::kInvalidDuration: return "invalid_duration";
    case ScheduleStatus::kInvalidAnchor: return "invalid_anchor";
  }
  return "unknown";
}

// ---- options ------------------------------------------------------------------

void SwitchingTrajectoryOptions::Validate() const {
  detail::RequirePositive(kWhere, "cushion_depth_m", cushion_depth_m);
  double sum = 0.0;
  for (std::size_t k = 0; k < partition_weights.size(); ++k) {
    const std::string name = fmt::format("partition_weights[{}]", k);
    const double p = partition_weights[k];
    detail::RequireFinite(kWhere, name, p);
    // p_k ∈ [0, 1) (3-24); p1, p3 > 0: ρ^{u1}, ρ^{u3} divide by p_k Δt_u.
    if (k == 1 || k == 3) {
      if (!(p > 0.0 && p < 1.0)) {
        detail::Fail(kWhere, name, p, "in (0, 1): a blending partition needs time (p_k Δt_u divides rho)");
      }
    } else if (!(p >= 0.0 && p < 1.0)) {
      detail::Fail(kWhere, name, p, "in [0, 1) (3-24)");
    }
    sum += p;
  }
  if (!(std::abs(sum - 1.0) <= kWeightSumTolerance)) {
    detail::Fail(kWhere, "partition_weights", fmt::format("[{}] (sum {:.12g})", fmt::join(partition_weights, ", "), sum),
                 "p0 + p1 + p2 + p3 = 1 (t^u3 coincides with t^a_{i+1} = t_u + dt_u, (3-24))");
  }
  detail::RequireFinite(kWhere, "intermediate_scale", intermediate_scale);
  if (!(intermediate_scale > 0.0 && intermediate_scale <= 1.0)) {
    detail::Fail(kWhere, "intermediate_scale", intermediate_scale, "in (0, 1] (x_int = c + s (x_b - c), §3.7)");
  }
  if (intermediate_scale < 1.0 && intermediate_components.empty()) {
    detail::Fail(kWhere, "intermediate_components", "[]",
                 "the components to scale (the region's, e.g. [0, 1]) when intermediate_scale < 1");
  }
  for (std::size_t i = 0; i < intermediate_components.size(); ++i) {
    const int c = intermediate_components[i];
    const std::string name = fmt::format("intermediate_components[{}]", i);
    if (c < 0 || c >= kMaxStateDim) detail::Fail(kWhere, name, c, fmt::format("in [0, {})", kMaxStateDim));
    for (std::size_t j = 0; j < i; ++j) {
      if (intermediate_components[j] == c) detail::Fail(kWhere, name, c, "a component not listed before");
    }
  }
  detail::RequirePositive(kWhere, "min_inside_duration_s", min_inside_duration_s);
  detail::RequireFinite(kWhere, "hold_margin_m", hold_margin_m);
  if (!(hold_margin_m >= 0.0)) detail::Fail(kWhere, "hold_margin_m", hold_margin_m, ">= 0 (the depth of the hold point in F)");
}

bool SwitchingTrajectoryOptions::IsValid(std::string* error) const {
  return detail::CatchInvalid([this] { Validate(); }, error);
}

// ---- trajectory ---------------------------------------------------------------

SwitchingTrajectory::SwitchingTrajectory(regions::ShapedRegionPtr region, PathPtr path, SwitchingTrajectoryOptions options)
    : region_(std::move(region)), path_(std::move(path)), options_(std::move(options)) {
  options_.Validate();
  if (!region_) detail::Fail(kWhere, "region", "null", "a feedback region");
  if (!path_) detail::Fail(kWhere, "path", "null", "a desired path");
  const int n = path_->dim();
  if (region_->dim() != n) {
    detail::Fail(kWhere, "path.dim", n, fmt::format("region.dim() = {} ({})", region_->dim(), region_->Describe()));
  }
  for (std::size_t i = 0; i < options_.intermediate_components.size(); ++i) {
    const int c = options_.intermediate_components[i];
    if (c >= n) detail::Fail(kWhere, fmt::format("intermediate_components[{}]", i), c, fmt::format("< dim = {}", n));
  }
  const double max_depth = region_->MaxCushionDepth();
  if (!(options_.cushion_depth_m <= max_depth)) {
    detail::Fail(kWhere, "cushion_depth_m", options_.cushion_depth_m,
                 fmt::format("<= region.MaxCushionDepth() = {} ({}): the ball around x_eps must lie in F (4-16)",
                             max_depth, region_->Describe()));
  }
  if (options_.hold_point == HoldPoint::kInside && !(options_.hold_margin_m <= max_depth)) {
    detail::Fail(kWhere, "hold_margin_m", options_.hold_margin_m,
                 fmt::format("<= region.MaxCushionDepth() = {} ({}): the ball around the hold point must lie in F",
                             max_depth, region_->Describe()));
  }
  const regions::Ball ball = region_->InscribedBall();
  if (ball.center.size() != n) {
    detail::Fail(kWhere, "region.InscribedBall().center.size", static_cast<double>(ball.center.size()),
                 fmt::format("dim = {}", n));
  }
  inscribed_center_ = ball.center;
  // Σ_{k<=j} p_k, normalised so that the excursion ends exactly at t_u + Δt_u.
  const auto& p = options_.partition_weights;
  const double total = p[0] + p[1] + p[2] + p[3];
  double running = 0.0;
  for (std::size_t j = 0; j < 3; ++j) {
    running += p[j];
    cumulative_weights_[j] = running / total;
  }
  cumulative_weights_[3] = 1.0;
}

std::string SwitchingTrajectory::Describe() const {
  std::string text = fmt::format(
      "switching trajectory (3-24): path {}; region {}; cushion depth {} m; weights [{}]; blend {}; "
      "intermediate scale {}; alpha {} s",
      path_->Describe(), region_->Describe(), options_.cushion_depth_m, fmt::join(options_.partition_weights, ", "),
      ToString(options_.blend), options_.intermediate_scale, options_.min_inside_duration_s);
  if (options_.hold_point == HoldPoint::kInside) text += fmt::format("; hold point {} m inside F", options_.hold_margin_m);
  return text;
}

SwitchingSchedule SwitchingTrajectory::MakeSchedule() const {
  SwitchingSchedule schedule;
  schedule.reset_anchor.setZero(dim());
  return schedule;
}

ScheduleStatus SwitchingTrajectory::BeginInside(double t_a, double min_dwell_s, SwitchingSchedule& schedule) const {
  if (!std::isfinite(t_a)) return ScheduleStatus::kInvalidTime;
  if (!std::isfinite(min_dwell_s) || min_dwell_s < 0.0) return ScheduleStatus::kInvalidDuration;
  schedule.mode = ScheduleMode::kInside;
  schedule.inside_start_s = t_a;
  schedule.inside_duration_s = std::max(min_dwell_s, options_.min_inside_duration_s);  // Remark 3.3
  return ScheduleStatus::kOk;
}

namespace {

/// b₀ = t_u, b_{j+1} = t_u + Σ_{k<=j} p_k Δt_u (3-24), b₄ = t_u + Δt_u exactly.
bool PartitionBounds(double t_u, double dt_u, const std::array<double, 4>& cumulative, std::array<double, 5>& bounds) {
  bounds[0] = t_u;
  for (std::size_t j = 0; j < 3; ++j) bounds[j + 1] = t_u + cumulative[j] * dt_u;
  bounds[4] = t_u + dt_u;
  return std::all_of(bounds.begin(), bounds.end(), [](double b) { return std::isfinite(b); });
}

}  // namespace

ScheduleStatus SwitchingTrajectory::BeginExcursion(double t_u, double max_dwell_s, SwitchingSchedule& schedule) const {
  if (!std::isfinite(t_u)) return ScheduleStatus::kInvalidTime;
  if (!std::isfinite(max_dwell_s) || !(max_dwell_s > 0.0)) return ScheduleStatus::kInvalidDuration;
  std::array<double, 5> bounds{};
  if (!PartitionBounds(t_u, max_dwell_s, cumulative_weights_, bounds)) return ScheduleStatus::kInvalidDuration;
  schedule.mode = ScheduleMode::kExcursion;
  schedule.excursion_start_s = t_u;
  schedule.excursion_budget_s = max_dwell_s;
  schedule.partition_bounds_s = bounds;
  return ScheduleStatus::kOk;
}

ScheduleStatus SwitchingTrajectory::BeginReset(double t_a, const Vec& x_at_reset, double max_dwell_s,
                                               SwitchingSchedule& schedule) const {
  if (!std::isfinite(t_a)) return ScheduleStatus::kInvalidTime;
  if (x_at_reset.size() != dim() || !x_at_reset.allFinite()) return ScheduleStatus::kInvalidAnchor;
  // The partitions of an excursion from t_a, anchored at the reset state (4-21).
  if (const ScheduleStatus status = BeginExcursion(t_a, max_dwell_s, schedule); status != ScheduleStatus::kOk) {
    return status;
  }
  schedule.mode = ScheduleMode::kResetExcursion;
  schedule.reset_anchor = x_at_reset;
  return ScheduleStatus::kOk;
}

void SwitchingTrajectory::EvaluateReferencePoints(double t, ReferencePoints& points) const {
  EvaluatePoints(t, true, true, points);
}

void SwitchingTrajectory::EvaluatePoints(double t, bool with_x_int, bool with_x_eps, ReferencePoints& points) const {
  path_->Evaluate(t, points.g, points.g_dot);
  if (!with_x_int && !with_x_eps) return;
  // x_b = proj_∂F(g(x_d, t)), ẋ_b = (∂x_b/∂x) ġ (§3.5, §4.4; projection of the path point).
  region_->ProjectToBoundary(points.g, points.g_dot, points.x_b, points.x_b_dot);
  // x_ε = x_b + Φ, ‖Φ‖ = depth (4-16); x_h: x_b on ∂F (3-24) or x_b + Φ,
  // ‖Φ‖ = hold margin (4-16), strictly inside F.
  const bool inside_hold = with_x_int && options_.hold_point == HoldPoint::kInside;
  if (with_x_eps && inside_hold) {
    region_->Cushions(points.x_b, points.x_b_dot, options_.cushion_depth_m, points.x_eps, points.x_eps_dot,
                      options_.hold_margin_m, points.x_int, points.x_int_dot);
  } else if (with_x_eps) {
    region_->Cushion(points.x_b, points.x_b_dot, options_.cushion_depth_m, points.x_eps, points.x_eps_dot);
  } else if (inside_hold) {
    region_->Cushion(points.x_b, points.x_b_dot, options_.hold_margin_m, points.x_int, points.x_int_dot);
  }
  if (!with_x_int) return;
  if (!inside_hold) {
    CopyVec(points.x_b, points.x_int);
    CopyVec(points.x_b_dot, points.x_int_dot);
  }
  // x_int = c + s (x_h − c) on the scaled components (§3.7, x_int = 0.7 x_b).
  const double s = options_.intermediate_scale;
  for (const int c : options_.intermediate_components) {
    points.x_int[c] = inscribed_center_[c] + s * (points.x_int[c] - inscribed_center_[c]);
    points.x_int_dot[c] = s * points.x_int_dot[c];
  }
}

SwitchingSample SwitchingTrajectory::Evaluate(double t, const SwitchingSchedule& schedule, Vec& x_sigma,
                                              Vec& x_sigma_dot) const {
  const Segment segment = Locate(t, schedule);
  const SwitchingPhase phase = segment.sample.phase;
  const double rho = segment.sample.rho;
  const double rate = segment.rho_rate;
  const BlendKind kind = options_.blend;
  // Start point of u0, u1: x_int (observer design) or the frozen x(t_a) (reset design, (4-21)).
  const bool reset = schedule.mode == ScheduleMode::kResetExcursion;
  ReferencePoints p;  // only the points this phase is made of
  EvaluatePoints(t, UsesIntermediate(phase, reset), UsesCushion(phase), p);
  Vec zero;
  if (reset) zero.setZero(dim());
  const Vec& start = reset ? schedule.reset_anchor : p.x_int;
  const Vec& start_dot = reset ? zero : p.x_int_dot;

  switch (phase) {
    case SwitchingPhase::kIdle:
    case SwitchingPhase::kAtCushion:
      CopyVec(p.x_eps, x_sigma);
      CopyVec(p.x_eps_dot, x_sigma_dot);
      break;
    case SwitchingPhase::kInside:
      Blend(kind, rho, rate, p.x_int, p.x_int_dot, p.x_eps, p.x_eps_dot, x_sigma, x_sigma_dot);  // (3-24) case 1
      break;
    case SwitchingPhase::kAwaitingExit:
      CopyVec(p.x_int, x_sigma);
      CopyVec(p.x_int_dot, x_sigma_dot);
      break;
    case SwitchingPhase::kU0:  // hold for p₀ Δt_u
      CopyVec(start, x_sigma);
      CopyVec(start_dot, x_sigma_dot);
      break;
    case SwitchingPhase::kU1:  // (3-24) case 2 / (4-20), (4-21) case 1, in (3-24)'s direction
      Blend(kind, rho, rate, p.g, p.g_dot, start, start_dot, x_sigma, x_sigma_dot);
      break;
    case SwitchingPhase::kU2:  // (3-24) case 3: H(S, g, g) = g
      CopyVec(p.g, x_sigma);
      CopyVec(p.g_dot, x_sigma_dot);
      break;
    case SwitchingPhase::kU3:  // (3-24) case 4 / (4-20) case 4, (4-21) case 3
      Blend(kind, rho, rate, p.x_eps, p.x_eps_dot, p.g, p.g_dot, x_sigma, x_sigma_dot);
      break;
  }
  return segment.sample;
}

}  // namespace dwell::planning
