#pragma once
/// Switching trajectory x̄_d (3-24) / auxiliary trajectory x_σ (4-20), (4-21):
/// the reference an agent tracks so that it follows the desired path x_d as
/// far as the dwell-time budget allows and is back inside the feedback region
/// F, at the cushion x_ε, when the maximum dwell runs out.
///
/// One cycle, with H(S, q, r) = S q + (1 − S) r (3-24) and S the blend:
///
///   inside  [t_a, t_a + Δt_a)      H(S(ρ^a),  x_int, x_ε)   x_ε → x_int   (observer design only)
///   u0      [t_u, b₁)               x_int (or the reset anchor)             (only when p₀ > 0)
///   u1      [b₁, b₂)                H(S(ρ^u1), g, x_int)    x_int → g
///   u2      [b₂, b₃)                g
///   u3      [b₃, t_u + Δt_u)        H(S(ρ^u3), x_ε, g)      g → x_ε
///
/// b_{j+1} = t_u + Σ_{k<=j} p_k Δt_u, ρ = (t − b_j)/(p_j Δt_u) (3-24). x_int,
/// the hold point, is x_h = x_b (§3.5, hold_point = kBoundary) or x_h = x_b + Φ
/// with ‖Φ‖ = hold_margin_m (the construction of (4-16), hold_point = kInside:
/// strictly inside F, see DeriveHoldMargin), and, with intermediate_scale
/// s < 1, c + s (x_h − c) (§3.7: 0.7 x_b). After u3 the trajectory holds at
/// x_ε(t) (which moves with the path) until the next BeginInside /
/// BeginReset; after the inside phase it holds at x_int(t) until
/// BeginExcursion.
///
/// Readings of the text (docs/FIDELITY.md):
/// - x_b(t) is the boundary projection of the *path point* g(x_d, t), not of
///   x̄_d / x_σ (that would be circular); ẋ_b = (∂x_b/∂x) ġ analytically.
/// - x_ε(t) = ShapedRegion::Cushion(x_b(t), depth) = x_b + Φ (4-16), pointing into F;
///   ‖Φ‖ = depth where ∂F is smooth (larger at polygon corners).
/// - Every blend runs in (3-24)'s direction (x_ε → x_b, x_b → g, g → x_ε).
///   (4-20) and (4-21) print ρ and 1 − ρ swapped, which taken literally makes
///   x_σ jump at every partition boundary; they also blend with ρ itself
///   (BlendKind::kLinear) instead of S(ρ) (BlendKind::kSmootherStep).
/// - Reset-map design (4-21): no inside phase; at the entry time t_a the
///   trajectory restarts from the state x(t_a) measured then, frozen (x(t)
///   is not available outside F): u1 blends x(t_a) → g.
/// - The weights satisfy p₀ + p₁ + p₂ + p₃ = 1 (t^{u3} coincides with
///   t_{i+1}^a, i.e. the excursion ends at t_u + Δt_u), each in [0, 1) as
///   printed, with p₁, p₃ > 0 (ρ^{u1}, ρ^{u3} would be singular). p₂ = 0
///   (no path following) is allowed. p₀ > 0 delays u1: x_σ holds at x_int.
/// - Δt_a is lower-bounded by α > 0 (Remark 3.3): the inside phase lasts
///   max(Δt_a, α).
///
/// Description vs. values: a SwitchingTrajectory is immutable; the schedule
/// (which phase began when, Δt_a, Δt_u, the reset anchor) lives in a
/// SwitchingSchedule the caller owns. Begin* and Evaluate never throw and
/// never allocate; configuration errors are thrown once, at construction.
///
/// Not for the relay's auxiliary trajectory (5-50) (different endpoints).

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "dwell/config_field.hpp"
#include "dwell/math/vector.hpp"
#include "dwell/planning/path.hpp"
#include "dwell/regions/region.hpp"

namespace dwell::planning {

/// The blend S(ρ) in H(S(ρ), q, r).
enum class BlendKind {
  kSmootherStep,  ///< S(ρ) = 6ρ⁵ − 15ρ⁴ + 10ρ³ (3-23): x_σ is C² at partition boundaries
  kLinear,        ///< S(ρ) = ρ, as (4-20), (4-21) print: x_σ is only C⁰
};
std::string_view ToString(BlendKind kind);  ///< "smootherstep" | "linear"
std::optional<BlendKind> ParseBlendKind(std::string_view text);
/// The names of the blends, as ToString gives them.
inline constexpr std::array<std::pair<BlendKind, std::string_view>, 2> kBlendKindNames{
    {{BlendKind::kSmootherStep, "smootherstep"}, {BlendKind::kLinear, "linear"}}};

/// Where the inside partition of (3-24) ends, i.e. the point x_int the agent
/// holds at until Δt_a has elapsed and the threshold holds.
enum class HoldPoint {
  kBoundary,  ///< x_b on ∂F, as (3-24) prints: tracked with any error outward, the agent leaves F early
  kInside,    ///< x_b + Φ, ‖Φ‖ = hold_margin_m (4-16): the ball of that radius around it lies in F
};
std::string_view ToString(HoldPoint point);  ///< "boundary" | "inside"
std::optional<HoldPoint> ParseHoldPoint(std::string_view text);
inline constexpr std::array<std::pair<HoldPoint, std::string_view>, 2> kHoldPointNames{
    {{HoldPoint::kInside, "inside"}, {HoldPoint::kBoundary, "boundary"}}};

/// The depth m of the hold point inside F (HoldPoint::kInside) that keeps
/// the agent in F while the inside phase blends x_ε → x_int and while it
/// holds at x_int, from what the supervisor certifies (docs/FIDELITY.md,
/// "The hold point"):
///
///   m = max over ρ ∈ (0, 1] of [E_M r^ρ − D (1 − S(ρ))] / S(ρ),  r = E_T / E_M,
///
/// with E_M the bound on ‖x − x_σ‖ when the inside phase begins (2√V_M in
/// ch. 3, ‖e‖ <= 2√V_σ by (3-13)-(3-15) as §3.5 reads it; e_M in ch. 4;
/// taken as D when the cushion is thinner), E_T the bound once Δt_a has
/// elapsed (2√V_T by (3-16), (3-21); ê_T by (4-10), (4-12)), D the cushion
/// depth, the depth of x_ε (4-16), and S the blend (3-23). The error bound decays exponentially, E_M^{1−ρ} E_T^ρ at
/// the blend's fraction ρ, and for a convex F the depth of
/// H(S, x_int, x_ε) is at least S m + (1 − S) D; m is the least depth for
/// which the second is never below the first. m >= E_T (ρ = 1: the hold).
/// Throws dwell::InvalidParameter unless 0 <= E_T < E_M and D > 0, all finite.
double DeriveHoldMargin(double entry_bound_m, double exit_bound_m, double cushion_depth_m, BlendKind blend);

/// Where x_σ is at a time t, as Evaluate reports it.
enum class SwitchingPhase {
  kIdle,          ///< nothing begun yet; x_σ = x_ε
  kInside,        ///< x_ε → x_int
  kAwaitingExit,  ///< inside phase over; holding at x_int until BeginExcursion
  kU0,            ///< holding at x_int / the reset anchor for p₀ Δt_u
  kU1,            ///< x_int (or the reset anchor) → g
  kU2,            ///< on the path: x_σ = g
  kU3,            ///< g → x_ε
  kAtCushion,     ///< budget used up; holding at x_ε until BeginInside / BeginReset
};
std::string_view ToString(SwitchingPhase phase);  ///< "idle", "inside", "awaiting_exit", "u0", ..., "at_cushion"

/// What the caller last began.
enum class ScheduleMode {
  kIdle,
  kInside,          ///< BeginInside (observer design, (3-24), (4-20))
  kExcursion,       ///< BeginExcursion (observer design)
  kResetExcursion,  ///< BeginReset (reset-map design, (4-21))
};

/// Result of a Begin* call; on anything but kOk the schedule is unchanged.
enum class ScheduleStatus {
  kOk,
  kInvalidTime,      ///< t not finite
  kInvalidDuration,  ///< Δt_a not finite or < 0, or Δt_u not finite or <= 0
  kInvalidAnchor,    ///< reset anchor of the wrong dimension or not finite
};
std::string_view ToString(ScheduleStatus status);

struct SwitchingTrajectoryOptions {
  /// ‖Φ‖ of the cushion x_ε = x_b + Φ (4-16): >= e_M (ch. 4) or >= 2√V_M
  /// (ch. 3) for the guarantee (the caller checks that, it knows the bound);
  /// here > 0 and <= region.MaxCushionDepth().
  double cushion_depth_m = 0.9;
  /// p₀, p₁, p₂, p₃ of (3-24); default §3.6 (0, 0.3, 0.4, 0.3).
  std::array<double, 4> partition_weights{0.0, 0.3, 0.4, 0.3};
  BlendKind blend = BlendKind::kSmootherStep;
  /// s in x_int = c + s (x_b − c), c the centre of region.InscribedBall();
  /// 1 uses x_b itself (§3.5), 0.7 is §3.7's x_int = 0.7 x_b. In (0, 1].
  double intermediate_scale = 1.0;
  /// Components scaled by intermediate_scale (the region's constrained ones,
  /// e.g. {0, 1} for a disc in x, y of (x, y, ψ)); the others keep x_b's
  /// value. Required when intermediate_scale < 1.
  std::vector<int> intermediate_components;
  /// α of Remark 3.3: the inside phase lasts max(Δt_a, α). > 0.
  double min_inside_duration_s = 0.01;
  /// Where the inside phase ends. The library's default is (3-24) as printed
  /// (kBoundary): a margin needs the caller's bounds (DeriveHoldMargin);
  /// scenarios default to kInside with the derived margin.
  HoldPoint hold_point = HoldPoint::kBoundary;
  /// ‖Φ‖ of the hold point x_b + Φ (kInside; unused with kBoundary). >= 0
  /// (0 is x_b) and <= region.MaxCushionDepth().
  double hold_margin_m = 0.0;

  /// The fields, their scenario keys (section `planner`) and rules (config_field.hpp).
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(DWELL_FIELD(partition_weights).Key("weights").Meaning("p₀..p₃ of (3-24), summing to 1"));
    a->Visit(DWELL_FIELD(blend).Names(kBlendKindNames).Meaning(
        "S(ρ) of (3-23), or `linear` (ρ, as (4-20)/(4-21) print)"));
    a->Visit(DWELL_FIELD(cushion_depth_m).Key("cushion_depth").Rule("> 0").Auto("2√V_M (ch. 3) or e_M (ch. 4)").Meaning(
        "‖Φ‖ of x_ε = x_b + Φ (4-16); at most the region's largest cushion"));
    a->Visit(DWELL_FIELD(intermediate_scale).Rule("in (0, 1]").Meaning(
        "s of x_int = c + s (x_h − c), x_h = x_b or the hold point inside F (§3.7 uses 0.7 x_b)"));
    a->Visit(DWELL_FIELD(intermediate_components).Rule("indices in [0, n)").Meaning("components scaled by s"));
    a->Visit(DWELL_FIELD(min_inside_duration_s).Key("min_inside_s").Rule("> 0").Meaning("α of Remark 3.3"));
    a->Visit(DWELL_FIELD(hold_point).Names(kHoldPointNames).Meaning(
        "where the inside partition of (3-24) ends: `inside` F by hold_margin, or `boundary` (x_b on ∂F, as printed)"));
    a->Visit(DWELL_FIELD(hold_margin_m).Key("hold_margin").Rule(">= 0").Auto(
        "from the bounds 2√V_M, 2√V_T (ch. 3) or e_M, ê_T (ch. 4), and the cushion; 0 with reset maps").Meaning(
        "‖Φ‖ of the hold point x_b + Φ (4-16) with hold_point inside; at most the region's largest cushion"));
  }

  /// Region-independent checks; throws dwell::InvalidParameter.
  void Validate() const;
  bool IsValid(std::string* error) const;
};

/// The caller-owned schedule of one agent's trajectory. Written by Begin*,
/// read by Evaluate. Times in s.
struct SwitchingSchedule {
  ScheduleMode mode = ScheduleMode::kIdle;
  double inside_start_s = 0.0;     ///< t_a of the last BeginInside
  double inside_duration_s = 0.0;  ///< max(Δt_a, α)
  double excursion_start_s = 0.0;  ///< t_u (BeginExcursion) or t_a (BeginReset)
  double excursion_budget_s = 0.0; ///< Δt_u
  /// b₀ = t_u, b₁ = t_u + p₀Δt_u, b₂ = b₁ + p₁Δt_u, b₃ = b₂ + p₂Δt_u, b₄ = t_u + Δt_u:
  /// u0 = [b₀, b₁), u1 = [b₁, b₂), u2 = [b₂, b₃), u3 = [b₃, b₄).
  std::array<double, 5> partition_bounds_s{};
  Vec reset_anchor;                ///< x(t_a), frozen (kResetExcursion only)
};

/// The phase at the evaluated time and how far along it is.
struct SwitchingSample {
  SwitchingPhase phase = SwitchingPhase::kIdle;
  double phase_time_left_s = 0.0;  ///< until the current partition ends; 0 in idle and hold phases
  double rho = 0.0;                ///< elapsed fraction of the current partition (ρ of (3-24)); 1 in holds
};

/// The moving points x_σ blends between, at one time.
struct ReferencePoints {
  Vec g, g_dot;          ///< path g(x_d, t), ġ
  Vec x_b, x_b_dot;      ///< boundary projection of g
  Vec x_int, x_int_dot;  ///< intermediate point (= x_b when intermediate_scale = 1)
  Vec x_eps, x_eps_dot;  ///< cushion (4-16)
};

class SwitchingTrajectory {
 public:
  /// `region` is a ShapedRegion: the trajectory needs x_b, ẋ_b, the cushion
  /// (4-16) and the inscribed ball, which a membership-only Region lacks.
  /// Throws dwell::InvalidParameter: invalid options, null region or path,
  /// dimensions that differ, intermediate_components out of range,
  /// cushion_depth_m > region->MaxCushionDepth().
  SwitchingTrajectory(regions::ShapedRegionPtr region, PathPtr path, SwitchingTrajectoryOptions options);

  int dim() const { return path_->dim(); }
  const SwitchingTrajectoryOptions& options() const { return options_; }
  const regions::ShapedRegion& region() const { return *region_; }
  const Path& path() const { return *path_; }
  std::string Describe() const;

  /// An idle schedule sized for this trajectory.
  SwitchingSchedule MakeSchedule() const;

  /// Observer design: the inside phase starts at t_a (x_σ(t_a) = x_ε(t_a)) and
  /// reaches x_int at t_a + max(Δt_a, α). Δt_a is the minimum dwell
  /// (3-16)/(4-10) the caller computed, >= 0. Called before the previous
  /// excursion reached x_ε, x_σ jumps to x_ε.
  ScheduleStatus BeginInside(double t_a, double min_dwell_s, SwitchingSchedule& schedule) const;

  /// Observer design: the excursion starts at t_u (x_σ(t_u) = x_int(t_u)) and
  /// ends at x_ε at t_u + Δt_u. Δt_u is the maximum dwell (3-17)/(4-11) the
  /// caller computed, finite and > 0. Called before the inside phase reached
  /// x_int, x_σ jumps to x_int.
  ScheduleStatus BeginExcursion(double t_u, double max_dwell_s, SwitchingSchedule& schedule) const;

  /// Reset-map design (4-21): at the entry time t_a the excursion restarts from
  /// the measured state x(t_a) (kept, frozen) and ends at x_ε at t_a + Δt_u.
  ScheduleStatus BeginReset(double t_a, const Vec& x_at_reset, double max_dwell_s, SwitchingSchedule& schedule) const;

  /// x_σ(t) and ẋ_σ(t) (analytic: S'(ρ) ρ̇ (q − r) + S q̇ + (1 − S) ṙ), written
  /// into x_sigma, x_sigma_dot (resized to dim()). A t before the current
  /// phase began is evaluated with ρ held at 0 (x_σ is the phase's start
  /// point at t, no ρ̇ term). Allocation-free.
  SwitchingSample Evaluate(double t, const SwitchingSchedule& schedule, Vec& x_sigma, Vec& x_sigma_dot) const;

  /// g, x_b, x_int, x_ε and their derivatives at t. Allocation-free.
  void EvaluateReferencePoints(double t, ReferencePoints& points) const;

 private:
  /// g always; x_b when x_int or x_ε is asked for; x_int, x_ε as asked. The others are left as they were.
  void EvaluatePoints(double t, bool with_x_int, bool with_x_eps, ReferencePoints& points) const;

  regions::ShapedRegionPtr region_;
  PathPtr path_;
  SwitchingTrajectoryOptions options_;
  std::array<double, 4> cumulative_weights_{};  ///< Σ_{k<=j} p_k, normalised so the last is 1
  Vec inscribed_center_;                        ///< c of x_int
};

}  // namespace dwell::planning
