#pragma once
/// The visibility plan of a nominal path: when the feedback region's witness
/// along the desired trajectory q_d(t) says the feedback is there (visible)
/// and when it is not (lost), and each predicted loss's length against a
/// budget, the maximum loss dwell Δt_u (chapter 2: Theorem 2.1's (2-36)).
///
/// Use at load, before a run, to ask whether the nominal reference itself
/// keeps the landmark's losses within the budget ("is the path feasible
/// under Theorem 2.1?"). It sees q_d(t) only: the true pose q = q_d − e1 − e2
/// differs by the tracking and estimation errors, so the intervals of a run
/// differ from the planned ones by about the errors' effect on the witness
/// (the run's cycles.csv has the actual ones). Not an online check (the
/// supervisor's budget clock evaluates (2-36) at each actual loss from the
/// V_σ(t_u) it estimates), and not for paths whose witness oscillates faster
/// than the grid (see below).
///
/// Method: w(t) = region.Witness(g(t)) with g(t) = path.Evaluate(t) on a
/// uniform grid of [start_s, end_s]; every grid cell whose ends lie on both
/// sides of the boundary (F is closed: visible iff w <= 0) brackets a
/// crossing, refined by TOMS 748 (Boost.Math, math/roots.hpp) to a few ulp.
/// A crossing pair inside a window of the grid (a short loss between two
/// visible samples, or a short regain between two lost ones) shows as a
/// discrete local extremum of w; around each one w is maximised (minimised)
/// by Brent's method (Boost.Math brent_find_minima) over its two cells, and
/// when the extremum lies strictly past the boundary the two crossings on
/// either side are refined by TOMS 748 again. A tangency (max w = 0 exactly
/// while visible) is no loss, since F is closed; a touch from outside (min
/// w = 0 while lost) is no regain: a regain of zero length gives no
/// measurement. Intervals of zero length are dropped and their neighbours
/// joined. A loss under the grid whose samples show no extremum (several
/// wiggles of w in one cell) is not seen: choose grid_step_s well under the
/// path's shortest feature.

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "dwell/planning/path.hpp"
#include "dwell/regions/region.hpp"

namespace dwell::planning {

struct VisibilityPlanOptions {
  double start_s = 0.0;       ///< the plan covers [start_s, end_s]
  double end_s = 1.0;         ///< > start_s
  double grid_step_s = 1e-2;  ///< bracketing grid (> 0); the cell count is ceil((end − start)/step)
  /// Throws dwell::InvalidParameter naming the field, its value and the rule.
  void Validate() const;
};

/// One interval of the plan: the feedback is there throughout (visible) or
/// not (lost), from one crossing of the boundary to the next.
struct VisibilityInterval {
  double start_s = 0.0;
  double end_s = 0.0;
  bool visible = true;
  bool from_start = false;  ///< begins at the plan's start_s, not at a crossing (a loss: no t_u inside the plan)
  bool to_end = false;      ///< lasts to the plan's end_s (a loss: no regain inside the plan, longer after)
  /// Lost intervals: length_s() <= the plan's max_loss_s. Visible ones: true.
  bool within_budget = true;
  double length_s() const { return end_s - start_s; }
};

struct VisibilityPlan {
  VisibilityPlanOptions options;
  /// Δt_u each loss is compared with (s); +infinity when nothing limits a loss.
  double max_loss_s = std::numeric_limits<double>::infinity();
  /// Alternating visible and lost, in time order, covering [start_s, end_s] exactly.
  std::vector<VisibilityInterval> intervals;
  std::size_t crossings = 0;         ///< boundary crossings found (interval joints)
  std::size_t witness_evaluations = 0;

  std::size_t LossCount() const;
  std::size_t LossesOverBudget() const;
  bool AllLossesWithinBudget() const { return LossesOverBudget() == 0; }
};

/// The plan of `path` through `region` over options' [start_s, end_s], each
/// loss compared with `max_loss_s` (>= 0; +infinity: no limit).
/// @throws dwell::InvalidParameter for bad options, a negative or NaN
///         max_loss_s, or a path and region of different dimensions ("region").
VisibilityPlan PlanVisibility(const Path& path, const regions::Region& region, double max_loss_s,
                              const VisibilityPlanOptions& options);

}  // namespace dwell::planning
