#pragma once
/// What the simulator takes from a supervisor, apart from the time-series
/// columns (recorder.hpp): the facts of its design, read once before the loop
/// (which quantity the dwell condition bounds, whether exits are checked
/// against a threshold, the bound and the threshold, the feedback timeout),
/// and the few per-tick reads of its Status (the excursion it began, the loss
/// of feedback it found, whether the planner is on the path, x̂ and x_σ for
/// the true errors). The simulator
/// reads Supervisor, DwellPolicy and Status here and in the recorder's column
/// table only, so a change of those types is followed in these two places.
///
/// The plain structs (DesignFacts, TrueErrors, PlannedExcursion) are what the
/// cycle analysis consumes; they can be filled by hand (tests) or by a world
/// for each of its agents. Not for a robot: TrueErrors needs the true state.

#include <cmath>
#include <optional>

#include "dwell/math/vector.hpp"
#include "dwell/supervisor/supervisor.hpp"

namespace dwell::sim {

/// The quantity a design's dwell condition bounds outside F.
/// V_σ = ½‖z‖² (chapter 3, (3-13)-(3-15); threshold V_T on V_σ at exit) or
/// ‖e‖ = ‖x − x_σ‖ (chapter 4, (4-1); threshold ê_T on ‖ê‖ at exit), from the condition registry.
using theory::BoundedQuantity;

/// The facts of a design that the recorder and the cycle analysis need.
struct DesignFacts {
  BoundedQuantity bounded = BoundedQuantity::kLyapunovValue;
  /// False for designs with reset maps: no minimum dwell and no threshold to meet at exit (§4.3).
  bool check_threshold = true;
  double upper_bound = 0.0;         ///< V_M or e_M
  double threshold = 0.0;           ///< V_T or ê_T
  double feedback_timeout_s = 0.0;  ///< the supervisor detects a lost feedback at most this late
};

/// Read once, before the loop.
DesignFacts ReadDesignFacts(const supervisor::Supervisor& supervisor);

/// True errors of one tick (the simulator knows x): e = x − x_σ (4-1),
/// ê = x̂ − x_σ (3-3)/(4-2), ẽ = x − x̂ (3-4)/(4-3), z = [ê; ẽ], V = ½‖z‖²
/// (3-13)-(3-15), and the two the design's condition reads.
struct TrueErrors {
  double e = 0.0, e_hat = 0.0, e_tilde = 0.0, z = 0.0, V = 0.0;
  double bounded = 0.0;        ///< V (ch. 3, ch. 2's V_σ (2-32)) or ‖e‖ (ch. 4): vs the upper bound while outside F
  double value_at_exit = 0.0;  ///< V (ch. 3, ch. 2) or ‖ê‖ (ch. 4): vs the threshold at the exit
};

/// From the true state x and the supervisor's x̂ and x_σ (dim n each).
inline TrueErrors CalcTrueErrors(const Vec& x, const Vec& x_hat, const Vec& x_sigma, BoundedQuantity bounded) {
  TrueErrors r;
  r.e = Distance(x, x_sigma);
  r.e_hat = Distance(x_hat, x_sigma);
  r.e_tilde = Distance(x, x_hat);
  r.z = std::sqrt(r.e_hat * r.e_hat + r.e_tilde * r.e_tilde);
  r.V = 0.5 * r.z * r.z;  // (3-13)-(3-15)
  const bool lyapunov = bounded == BoundedQuantity::kLyapunovValue;
  r.bounded = lyapunov ? r.V : r.e;
  r.value_at_exit = lyapunov ? r.V : r.e_hat;
  return r;
}

inline TrueErrors CalcTrueErrors(const Vec& x, const supervisor::Status& status, const DesignFacts& facts) {
  TrueErrors r = CalcTrueErrors(x, status.x_hat, status.x_sigma, facts.bounded);
  if (facts.bounded == BoundedQuantity::kDesignLyapunovValue) {
    // Chapter 2: V_σ = V1 + ½‖e2‖² (2-32) with the design's V1 (2-30), which
    // it knows exactly (a function of q̂, q_d, z_d), and the true e2 = x − x̂.
    r.V = status.errors.tracking_lyapunov + 0.5 * r.e_tilde * r.e_tilde;
    r.bounded = r.V;
    r.value_at_exit = r.V;
  }
  if (facts.bounded == BoundedQuantity::kEstimationError) r.bounded = r.e_tilde;  // the relay: V_r̃ = ‖ẽ_r‖ (5-37)
  return r;
}

/// An excursion as the planner decided it: when its budget clock started,
/// its maximum dwell Δt_u and the minimum dwell Δt_a of its cycle.
struct PlannedExcursion {
  double start_s = 0.0, max_dwell_s = 0.0, min_dwell_s = 0.0;
};

/// The excursion the supervisor began at this tick, if it began one.
inline std::optional<PlannedExcursion> ExcursionBegun(const supervisor::Status& status) {
  if (!status.excursion_began) return std::nullopt;
  return PlannedExcursion{status.excursion_start_s, status.max_dwell_s, status.min_dwell_s};
}

/// The supervisor's t_u when its feedback monitor found feedback lost at this
/// tick (switched to mode u): the time of the last measurement before.
inline std::optional<double> FeedbackLost(const supervisor::Status& status) {
  if (!status.exited) return std::nullopt;
  return status.last_exit_s;
}

/// True while the switching trajectory is in its path phase u2 (time on the desired path).
inline bool OnPath(const supervisor::Status& status) { return status.phase == planning::SwitchingPhase::kU2; }

}  // namespace dwell::sim
