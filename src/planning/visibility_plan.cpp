#include "dwell/planning/visibility_plan.hpp"

#include <fmt/format.h>

#include <boost/math/tools/minima.hpp>

#include <algorithm>
#include <cmath>
#include <utility>

#include "dwell/error.hpp"
#include "dwell/math/roots.hpp"

namespace dwell::planning {
namespace {

/// Brent's method to about half the double's bits: the extremum's value, not
/// its place, decides whether a window holds a hidden crossing pair.
constexpr int kBrentBits = 40;
/// Largest grid, so that a plan cannot be asked for more work than a run.
constexpr double kMaxCells = 1e8;

/// F is closed (region.hpp): the feedback is there iff w <= 0.
bool Visible(double w) { return w <= 0.0; }

/// The witness along the path: w(t) = region.Witness(g(t)).
class WitnessAlongPath {
 public:
  WitnessAlongPath(const Path& path, const regions::Region& region) : path_(path), region_(region) {}
  double operator()(double t) {
    path_.Evaluate(t, g_, g_dot_);
    ++evaluations_;
    return region_.Witness(g_);
  }
  std::size_t evaluations() const { return evaluations_; }

 private:
  const Path& path_;
  const regions::Region& region_;
  Vec g_, g_dot_;
  std::size_t evaluations_ = 0;
};

/// A crossing of ∂F at time_s after which the feedback is `visible_after`.
struct Crossing {
  double time_s;
  bool visible_after;
};

/// The crossing in [lo, hi], whose ends lie on both sides of the boundary
/// (w_lo, w_hi already evaluated), by TOMS 748. The boundary itself is
/// visible, so the function searched is w with its zeros moved to the
/// visible side: a root of w at an end is that end.
Crossing Refine(WitnessAlongPath& w, double lo, double hi, double w_lo, double w_hi) {
  const bool visible_after = Visible(w_hi);
  if (w_lo == 0.0) return {lo, visible_after};  // visible at lo, lost right after (w_hi > 0)
  if (w_hi == 0.0) return {hi, visible_after};  // lost before hi, visible at hi
  const math::RootResult r = math::FindRootBracketed([&](double t) { return w(t); }, lo, hi);
  // The final bracket [lower, upper] holds the sign change; the crossing is its visible end's side.
  return {visible_after ? r.upper : r.lower, visible_after};
}

/// Appends [a, b] with the given visibility, joining it to the last interval
/// when that has the same visibility; an empty interval is dropped.
void Append(std::vector<VisibilityInterval>& out, bool visible, double a, double b) {
  if (!(b > a)) return;
  if (!out.empty() && out.back().visible == visible) {
    out.back().end_s = b;
    return;
  }
  out.push_back(VisibilityInterval{a, b, visible, false, false, true});
}

}  // namespace

void VisibilityPlanOptions::Validate() const {
  if (!std::isfinite(start_s)) {
    throw InvalidParameter("start_s", fmt::format("visibility plan: start_s = {}; expected a finite time", start_s));
  }
  if (!std::isfinite(end_s) || !(end_s > start_s)) {
    throw InvalidParameter("end_s", fmt::format("visibility plan: end_s = {}; expected finite and > start_s = {}", end_s,
                                                start_s));
  }
  if (!std::isfinite(grid_step_s) || !(grid_step_s > 0.0)) {
    throw InvalidParameter("grid_step_s", fmt::format("visibility plan: grid_step_s = {}; expected > 0", grid_step_s));
  }
  if ((end_s - start_s) / grid_step_s > kMaxCells) {
    throw InvalidParameter("grid_step_s", fmt::format("visibility plan: grid_step_s = {} gives more than {:g} cells over "
                                                      "[{}, {}] s; expected a coarser grid",
                                                      grid_step_s, kMaxCells, start_s, end_s));
  }
}

std::size_t VisibilityPlan::LossCount() const {
  return static_cast<std::size_t>(
      std::count_if(intervals.begin(), intervals.end(), [](const VisibilityInterval& i) { return !i.visible; }));
}

std::size_t VisibilityPlan::LossesOverBudget() const {
  return static_cast<std::size_t>(std::count_if(intervals.begin(), intervals.end(), [](const VisibilityInterval& i) {
    return !i.visible && !i.within_budget;
  }));
}

VisibilityPlan PlanVisibility(const Path& path, const regions::Region& region, double max_loss_s,
                              const VisibilityPlanOptions& options) {
  options.Validate();
  if (std::isnan(max_loss_s) || max_loss_s < 0.0) {
    throw InvalidParameter("max_loss_s", fmt::format("visibility plan: max_loss_s = {}; expected >= 0", max_loss_s));
  }
  if (path.dim() != region.dim()) {
    throw InvalidParameter("region", fmt::format("visibility plan: the region is over {} components, the path over {}; "
                                                 "expected the same state",
                                                 region.dim(), path.dim()));
  }
  WitnessAlongPath w(path, region);
  const double t0 = options.start_s, t1 = options.end_s;
  const auto cells = static_cast<std::size_t>(std::max(1.0, std::ceil((t1 - t0) / options.grid_step_s)));
  std::vector<double> t(cells + 1), value(cells + 1);
  for (std::size_t i = 0; i <= cells; ++i) {
    t[i] = i == cells ? t1 : t0 + (t1 - t0) * (static_cast<double>(i) / static_cast<double>(cells));
    value[i] = w(t[i]);
  }

  std::vector<Crossing> crossings;
  // Sign changes between grid points.
  for (std::size_t i = 0; i < cells; ++i) {
    if (Visible(value[i]) != Visible(value[i + 1])) crossings.push_back(Refine(w, t[i], t[i + 1], value[i], value[i + 1]));
  }
  // Crossing pairs hidden between samples on one side: around each discrete
  // local extremum (a maximum while visible, a minimum while lost), the
  // extremum of w over its cells by Brent's method.
  for (std::size_t i = 0; i <= cells; ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1, b = std::min(i + 1, cells);
    const bool visible = Visible(value[i]);
    if (Visible(value[a]) != visible || Visible(value[b]) != visible) continue;  // a sign change: found above
    const double sign = visible ? 1.0 : -1.0;  // maximise w while visible, minimise it while lost
    const bool left = i == 0 || sign * value[i] > sign * value[a];
    const bool right = i == cells || sign * value[i] > sign * value[b];
    if (!left || !right || a == b) continue;
    const auto [t_star, negated] =
        boost::math::tools::brent_find_minima([&](double s) { return -sign * w(s); }, t[a], t[b], kBrentBits);
    const double w_star = -sign * negated;
    if (Visible(w_star) == visible) continue;  // no crossing: a tangency from inside, or not even that
    if (w_star == 0.0) continue;               // a touch from outside: a regain of zero length, no measurement
    crossings.push_back(Refine(w, t[a], t_star, value[a], w_star));
    crossings.push_back(Refine(w, t_star, t[b], w_star, value[b]));
  }
  std::sort(crossings.begin(), crossings.end(),
            [](const Crossing& x, const Crossing& y) { return x.time_s < y.time_s; });

  VisibilityPlan plan;
  plan.options = options;
  plan.max_loss_s = max_loss_s;
  bool visible = Visible(value[0]);
  double since = t0;
  for (const Crossing& c : crossings) {
    if (c.visible_after == visible) continue;  // two refinements of one crossing cannot happen; be safe
    Append(plan.intervals, visible, since, c.time_s);
    visible = c.visible_after;
    since = c.time_s;
  }
  Append(plan.intervals, visible, since, t1);
  if (plan.intervals.empty()) Append(plan.intervals, Visible(value[0]), t0, t1);  // defensive: [t0, t1] is not empty
  plan.intervals.front().from_start = true;
  plan.intervals.back().to_end = true;
  for (auto& interval : plan.intervals) {
    if (!interval.visible) interval.within_budget = interval.length_s() <= max_loss_s;
  }
  plan.crossings = plan.intervals.size() - 1;
  plan.witness_evaluations = w.evaluations();
  return plan;
}

}  // namespace dwell::planning
