#pragma once
/// The cycle analysis of one agent's run: from the excursions its supervisor
/// planned, the crossings of ∂F its plant localised and a few true values per
/// tick, the switching cycles (planned against actual dwell times, the value
/// at exit, the peak outside) and the metrics the dissertation reports.
///
/// Fed during the loop (AddPlan, AddFeedbackLoss, AddTick, AddCrossings),
/// evaluated at the end (Finish). A world keeps one per agent. The metrics come
/// from every tick, never from a decimated record. Not for a robot: it needs
/// the true state.
///
/// Memory is flat in the run's length: the per-tick values are kept only for
/// the last RetainedTicks() ticks (a ring), the horizon within which a plan's
/// window may still begin or a t_u may still lie; older ticks are folded into
/// the window they belong to as they leave it, in tick order, so the sums are
/// those of a pass over every tick. Plans, losses and crossings (a few per
/// cycle) are kept whole. A plan whose window begins before the horizon, or a
/// t_u older than it, is a design's bug (plans come in order, within a
/// feedback timeout of their start): std::logic_error naming both times.
///
/// How a cycle is matched with what happened: a cycle is one planned
/// excursion, with a window from its start less the detection lag (feedback
/// timeout + one tick) to the next excursion's start less the lag. Its start
/// is where the supervisor's budget Δt_u (3-17)/(4-11) counts from, so the
/// threshold (2-34) is checked there, on the true value at the start's tick
/// (the planner left, or the last measurement when feedback was lost first).
/// Its exit is the supervisor's t_u: the first loss of feedback in the window
/// (the time of the last measurement before the monitor switched to mode u);
/// the true value there is reported (value_at_exit) and counted when above
/// the threshold, but it is no violation: between the start and t_u feedback
/// still holds, so V_σ grows no faster than the budget allows (docs/FIDELITY.md).
/// A graze of ∂F shorter than the timeout is no loss of feedback, and the
/// monitor's later losses in the window (an outbound graze back into F) do not
/// move it. Its spell outside F is physical: the longest spell [exit, entry)
/// of the localised crossings whose exit lies in the window; the spell's entry
/// is the re-entry t_{i+1}^a (lateness, Δt_u = t_{i+1}^a − t_u), the ticks
/// outside F in the window give the peak against the bound. A spell that never
/// ended has entry −1 and counts as late once the run outlasts the deadline.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "dwell/sim/design_facts.hpp"
#include "dwell/sim/plant.hpp"

namespace dwell::sim {

/// One excursion: from the planner's decision to leave until the next entry.
struct Cycle {
  int index = 0;
  double inside_start_s = 0.0;     ///< physical entry that began the preceding inside spell (0 for the first)
  double planned_min_dwell_s = 0.0;
  double excursion_start_s = 0.0;  ///< planner began the excursion (budget clock starts)
  double planned_max_dwell_s = 0.0;
  /// The supervisor's t_u: time of the last measurement before it found feedback lost, -1 if it never did.
  double exit_s = -1.0;
  double entry_s = -1.0;           ///< physical re-entry t_{i+1}^a (crossing time), -1 if none
  double actual_inside_s = 0.0;    ///< Δt_i^a = t_u − inside_start_s, 0 without a t_u
  double actual_outside_s = 0.0;   ///< Δt_i^u = entry_s − exit_s, 0 unless both are known
  /// True V_σ (ch. 3) or ‖ê‖ (ch. 4) where the budget starts (excursion_start_s), vs the threshold (2-34).
  double value_at_start = 0.0;
  double value_at_exit = 0.0;      ///< the same at t_u (reported; above the threshold is no violation)
  double peak_outside = 0.0;       ///< peak true bounded value (V_σ or ‖e‖) while outside
  double time_on_path_s = 0.0;     ///< time the trajectory spent in u2 (on the path)
  bool late = false;               ///< re-entered after excursion_start + Δt_u (or never)
  bool threshold_violated = false; ///< value_at_start > threshold (checked designs only)
  bool bound_violated = false;     ///< peak_outside > upper bound
  /// Left F before the planned minimum dwell was served (counted by Metrics::min_dwell_shortfalls).
  bool min_dwell_shortfall = false;
};

struct Metrics {
  /// Excursions the planner began. 0: the supervisor never left F (e.g. V_σ
  /// never reached V_T, so it held), and a run without violations tested nothing.
  int excursions = 0;
  int cycles = 0;                   ///< excursions that ended with a re-entry
  double mean_max_dwell_s = 0.0;    ///< average planned Δt_u
  /// Average planned Δt_a over every cycle, the first (computed at t = 0 from
  /// the initial condition, Assumption 3.2) included, as Table 3-1 averages.
  double mean_min_dwell_s = 0.0;
  /// Average planned Δt_a over the cycles after the first: each computed at a
  /// physical entry t_i^a (3-16), so it is the figure an entry costs. 0
  /// without a second cycle.
  double mean_min_dwell_after_entry_s = 0.0;
  double planned_outside_inside_ratio = 0.0;  ///< mean Δt_u / mean Δt_a
  double mean_outside_s = 0.0, mean_inside_s = 0.0;  ///< physical
  double time_outside_inside_ratio = 0.0;            ///< physical
  double path_share_of_max_dwell = 0.0;   ///< Σ time on path / Σ Δt_u, over completed cycles
  double peak_e = 0, rms_e = 0, peak_e_hat = 0, rms_e_hat = 0, peak_e_tilde = 0, rms_e_tilde = 0, peak_z = 0, rms_z = 0;
  double peak_V = 0.0;                     ///< true V_σ = ½‖z‖²
  double peak_bounded_value = 0.0;         ///< V_σ (ch. 3) or ‖e‖ (ch. 4)
  double upper_bound = 0.0, threshold = 0.0;
  double peak_over_bound = 0.0;            ///< peak_bounded_value / upper_bound
  int bound_violation_ticks = 0;           ///< ticks outside F with the true bounded value above its bound
  int bound_violation_cycles = 0;          ///< excursions with such a tick
  int threshold_violations = 0;            ///< excursions whose budget started above the threshold
  /// Exits whose value at t_u was above the threshold, the start's below it (not a violation: the
  /// budget counts from the start; a sampled-data bump between the two, docs/FIDELITY.md).
  int exits_above_threshold = 0;
  int late_reentries = 0;                  ///< excursions that overran Δt_u (incl. one never ended)
  /// Exits after less time in F than the planned minimum dwell (the agent
  /// drifted out before the inside phase ended). Not a violation by itself:
  /// the threshold at exit, which the minimum dwell exists to guarantee, is
  /// checked separately.
  int min_dwell_shortfalls = 0;
  /// Violations of the theorems' promises: excursions whose bound was exceeded
  /// (2-33), exits above the threshold (2-34), excursions that overran Δt_u.
  int violations() const { return bound_violation_cycles + threshold_violations + late_reentries; }
  std::int64_t ticks = 0;
  double simulated_s = 0.0;
  bool crossing_overflow = false;
  // Inputs the supervisor refused during the run (Status): never silent.
  std::int64_t rejected_measurements = 0;
  std::int64_t rejected_odometry = 0;
  std::int64_t invalid_ticks = 0;
};

/// What Finish() returns.
struct CycleReport {
  std::vector<Cycle> cycles;
  Metrics metrics;
};

class CycleAnalysis {
 public:
  /// Ticks k = 0, 1, ... at t = k · control_period_s; `expected_ticks` (the
  /// number of AddTick calls the run will make, or more) only bounds the ring.
  CycleAnalysis(const DesignFacts& facts, double control_period_s, std::int64_t expected_ticks);

  /// Ticks the ring keeps for a run at `control_period_s` whose feedback timeout
  /// is `feedback_timeout_s`: those of max(kRetainedSeconds, 8 (timeout + one tick)),
  /// at most `expected_ticks`, rounded up to a power of two.
  static std::size_t RetainedTicks(double control_period_s, double feedback_timeout_s, std::int64_t expected_ticks);
  /// The seconds of ticks the ring keeps at least.
  static constexpr double kRetainedSeconds = 5.0;
  /// Bytes per retained tick.
  static constexpr std::size_t kBytesPerRetainedTick = 2 * sizeof(double) + 8;

  /// An excursion the planner began (in order of their starts); the window of
  /// the one before ends where this one's begins. Reads the value at its start's tick.
  void AddPlan(const PlannedExcursion& plan);
  /// The supervisor found feedback lost at this tick; `t_u_s` is its t_u, the
  /// time of the last measurement before (FeedbackMonitorState::last_exit_s).
  /// In order of the ticks. Reads the value at exit of t_u's tick.
  void AddFeedbackLoss(double t_u_s);
  /// Tick k's true errors (called once per tick, in order). `outside`: the
  /// true state is outside F at the tick, as the crossings so far say;
  /// `on_path`: the planner is in its path phase.
  /// (Inlined into the loop: a call per tick costs a tenth of what it does.)
  [[gnu::always_inline]] void AddTick(const TrueErrors& errors, bool outside, bool on_path) {
    e_.Add(errors.e);
    e_hat_.Add(errors.e_hat);
    e_tilde_.Add(errors.e_tilde);
    z_.Add(errors.z);
    peak_V_ = std::max(peak_V_, errors.V);
    if (ticks_ - next_fold_ == ring_ticks_) FoldOldest();  // the slot this tick takes is next_fold_'s
    ring_[static_cast<std::size_t>(ticks_) & mask_] = {errors.value_at_exit, errors.bounded, outside, on_path};
    ++ticks_;
  }
  /// The crossings the plant localised in one step (in time order).
  void AddCrossings(const CrossingList& crossings) {
    crossing_overflow_ = crossing_overflow_ || crossings.overflowed;
    for (std::size_t i = 0; i < crossings.size; ++i) crossings_.push_back(crossings.items[i]);
  }
  /// The cycles and the metrics of the ticks added so far.
  CycleReport Finish() const;

 private:
  /// Peak and sum of squares of one signal.
  struct PeakRms {
    double peak = 0.0, sum_sq = 0.0;
    void Add(double v) {
      peak = std::max(peak, v);
      sum_sq += v * v;
    }
  };
  /// What a tick leaves for its window.
  struct TickValues {
    double value_at_exit = 0.0, bounded = 0.0;
    bool outside = false, on_path = false;
  };
  /// The per-tick part of one cycle: its window's ticks [begin_tick, next plan's begin_tick).
  struct WindowTicks {
    std::int64_t begin_tick = 0;
    double time_on_path_s = 0.0;
    double peak_outside = 0.0;
    int violation_ticks = 0;  ///< outside F with the bounded value above the upper bound
    void Fold(const TickValues& tick, double T, double upper_bound) {
      if (tick.on_path) time_on_path_s += T;
      if (!tick.outside) return;
      peak_outside = std::max(peak_outside, tick.bounded);
      if (tick.bounded > upper_bound) ++violation_ticks;
    }
  };
  std::int64_t TickOf(double time_s) const;  ///< the first tick at or after time_s (>= 0)
  const TickValues& RetainedTick(std::int64_t k) const { return ring_[static_cast<std::size_t>(k) & mask_]; }
  /// Folds tick next_fold_ into the open window (or drops it, before the first window) as it leaves the ring.
  void FoldOldest();
  /// A value read at a tick that may not have been added yet: read now if it
  /// has been, or once it is (the tick of a t_u or of a plan's start).
  /// `values.back()` takes it; `pending` is the tick still to come, or -1.
  void Read(std::int64_t tick, std::vector<double>& values, std::int64_t& pending);
  void Resolve(std::vector<double>& values, std::int64_t& pending);

  DesignFacts facts_;
  double T_;  ///< control period
  PeakRms e_, e_hat_, e_tilde_, z_;
  double peak_V_ = 0.0;
  bool crossing_overflow_ = false;
  std::vector<PlannedExcursion> plans_;
  std::vector<WindowTicks> windows_;     ///< one per plan; the last is open (its ticks still arriving)
  std::vector<double> start_values_;     ///< the true value at each plan's start tick
  std::vector<double> feedback_losses_;  ///< t_u of each loss of feedback
  std::vector<double> loss_values_;      ///< the true value at exit of each t_u's tick
  std::vector<Crossing> crossings_;
  std::vector<TickValues> ring_;         ///< the last ring_ticks_ ticks, tick k at k & mask_
  std::int64_t ring_ticks_ = 1;
  std::size_t mask_ = 0;
  std::int64_t pending_loss_tick_ = -1;   ///< a t_u's tick not added yet (its value waits for it), or -1
  std::int64_t pending_start_tick_ = -1;  ///< a plan's start tick not added yet, or -1
  std::int64_t ticks_ = 0;      ///< ticks added
  std::int64_t next_fold_ = 0;  ///< ticks before it are folded (or before every window)
};

}  // namespace dwell::sim
