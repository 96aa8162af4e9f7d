#pragma once
/// A design: the estimator, controller and planner of one chapter, with their
/// per-tick state. The supervisor (supervisor.hpp) is a feedback monitor, a
/// budget clock and one design; it calls the design's Tick once per tick,
/// which runs (Design::RunTick):
///
///   Estimate: x̂ from the last tick to t with the command held over the period
///             (and the odometry of the last tick, if any), then this tick's
///             measurement (observer correction or reset map);
///   the monitor's mode for this tick (FeedbackMonitor::Update);
///   Act:      the planner (what an entry, a lost feedback or a met threshold
///             means; it starts the clock's budgets), then the controller's
///             command, then the design's part of the Status.
///
/// To add a design (docs/ARCHITECTURE.md): derive from Design and from
/// DesignState, make Estimate and Act allocation-free and non-throwing (a
/// final class may override Tick as `return RunTick(*this, c);`, which binds
/// both calls statically: one virtual call per tick instead of two), report
/// the generic Status fields and name the design's own monitor values in
/// DesignInfo::value_names. The design never sees the true state.
///
/// Description vs. values (Drake): a Design is immutable and shared; all it
/// changes lives in the DesignState it made. A state is copyable through
/// Clone, so a supervisor can be checkpointed and restored.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dwell/estimation/measurement.hpp"
#include "dwell/math/vector.hpp"
#include "dwell/planning/switching_trajectory.hpp"
#include "dwell/supervisor/budget_clock.hpp"
#include "dwell/supervisor/dwell_policy.hpp"
#include "dwell/supervisor/feedback_monitor.hpp"

namespace dwell::supervisor {

/// Most design-named monitor values a Status carries.
inline constexpr int kMaxDesignValues = 8;

/// What a design says about itself: for the status, the recorder and the run metadata.
struct DesignInfo {
  std::string name;         ///< e.g. "chapter3", "chapter4-observer", "chapter4-reset"
  std::string description;  ///< one line: estimator, controller, trajectory, with equation numbers
  std::vector<std::string> value_names;  ///< Status::design_values[i] is value_names[i] (<= kMaxDesignValues)
  /// The run summary's object for Design::RunCounters (summary.json), e.g.
  /// "planner_events"; empty when the design keeps none.
  std::string run_counters_name = {};
  /// The value of the condition's reset bound when it names one
  /// (theory::OnlineForm::reset_bound_name: the explorer's ẽ_r,I), for the
  /// run metadata; empty otherwise.
  std::optional<double> reset_bound = std::nullopt;
  /// The time series records Status::design_values as columns named
  /// value_names, after the generic ones (sim::Recorder): on for the chapter 5
  /// relay (‖Ŵ‖, λ_min, the budgets as it learns); off where the values follow
  /// from recorded columns (V1, V2, V_ẽ of the error norms).
  bool record_values = false;
};

/// A count or a total a design keeps over a run (e.g. how often chapter 2's
/// online planner paused the path), read once after the run for its summary.
struct RunCounter {
  std::string name;        ///< e.g. "holds", "held_s"
  double value = 0.0;
  bool integral = false;   ///< a count (written as an integer), else a total in `unit`
  std::string unit;        ///< e.g. "s"; empty for a count
};

/// The per-tick values of a design. Made by Design::MakeState.
class DesignState {
 public:
  virtual ~DesignState() = default;
  virtual std::unique_ptr<DesignState> Clone() const = 0;
};

/// What Act may read of this tick.
struct TickEvents {
  double t = 0.0;
  bool feedback = false;  ///< mode a this tick
  const FeedbackMonitorState* monitor = nullptr;  ///< entered, fresh, newest, last_entry_s, ...
};

/// Counters of inputs refused since Reset, never silent (the run summary
/// counts them too). A base of Status: a design adds to them in place.
struct DesignFaults {
  std::int64_t rejected_odometry = 0;  ///< odometry given but unusable: the model was used instead
  std::int64_t invalid_ticks = 0;      ///< the estimator refused a tick's inputs (a non-finite command or time)
};

/// The design's part of the Status, written by Act (a base of Status, so Act
/// writes it in place).
struct DesignReport {
  planning::SwitchingPhase phase = planning::SwitchingPhase::kIdle;
  bool excursion_under_way = false;  ///< the budget left counts the maximum dwell (BudgetClock::Update)
  ErrorNorms errors;                 ///< as estimated (ẽ, e known only in F)
  /// The design's own monitor values, named by DesignInfo::value_names.
  std::array<double, kMaxDesignValues> design_values{};
  /// Where x̂, x_σ and ẋ_σ (dim n each) are in the design's state, valid
  /// until the next call (the supervisor copies them into Status).
  const Vec* x_hat_source = nullptr;
  const Vec* x_sigma_source = nullptr;
  const Vec* x_sigma_dot_source = nullptr;
};

/// One tick of Supervisor::Step as a design sees it. The three states are
/// views of the supervisor's one Status, written in place.
struct TickContext {
  double t = 0.0;
  const Vec& held_command;                     ///< the command applied since the last tick (dim m)
  const Vec* odometry;                         ///< the measured velocity of the last tick, or null
  const estimation::Measurement* measurement;  ///< this tick's usable measurement, or null
  const FeedbackMonitor& monitor;
  FeedbackMonitorState& monitor_state;
  const BudgetClock& clock;
  BudgetClockState& clock_state;
  DesignState& state;
  Vec& command;                                ///< out: this tick's command (dim m)
  DesignReport& report;
  DesignFaults& faults;
};

class Design {
 public:
  virtual ~Design() = default;

  virtual int dim() const = 0;        ///< state dimension n
  virtual int input_dim() const = 0;  ///< command dimension m
  /// The components a measurement must carry to be used.
  virtual estimation::ComponentMask required_measurement() const { return estimation::ComponentMask::FirstN(dim()); }
  virtual const DesignInfo& info() const = 0;
  /// The dwell condition the design's budgets come from.
  virtual const DwellPolicy& policy() const = 0;

  virtual std::unique_ptr<DesignState> MakeState() const = 0;
  /// Starts at t0 with estimate x_hat0 (dim n).
  virtual void Reset(double t0, const Vec& x_hat0, DesignState& state) const = 0;

  /// Step 1-2 of a tick at t (see the header comment). `held_command`: the
  /// command applied since the last tick (dim m); `odometry`: the measured
  /// velocity of the last tick or null; `measurement`: this tick's usable
  /// measurement (it carries every component required_measurement() names,
  /// finite; the others only where its mask says so) or null: its state, time
  /// stamp, mask and the sender's error bound. Never allocates, never throws.
  virtual void Estimate(double t, const Vec& held_command, const Vec* odometry,
                        const estimation::Measurement* measurement, DesignState& state,
                        DesignFaults& faults) const = 0;

  /// Step 3-5 of the tick: planner, controller (`command`, dim m), report.
  /// Starts budgets on `clock_state` through `clock`. Never allocates, never throws.
  virtual void Act(const TickEvents& tick, const BudgetClock& clock, BudgetClockState& clock_state,
                   DesignState& state, Vec& command, DesignReport& report) const = 0;

  /// Steps 1-5 of a tick (see the header comment); returns whether feedback
  /// is available this tick (mode a). Never allocates, never throws.
  virtual bool Tick(const TickContext& c) const { return RunTick(*this, c); }

  /// The design's counters over the run so far (DesignInfo::run_counters_name);
  /// not per tick (it allocates). None unless a design keeps some.
  virtual std::vector<RunCounter> RunCounters(const DesignState&) const { return {}; }

 protected:
  template <class D>
  static bool RunTick(const D& design, const TickContext& c);
};

using DesignPtr = std::shared_ptr<const Design>;

/// The sequence of a tick, Estimate → mode → Act, on `design` of type D: with
/// D a class whose Estimate and Act are final the two calls bind statically.
template <class D>
bool Design::RunTick(const D& design, const TickContext& c) {
  design.Estimate(c.t, c.held_command, c.odometry, c.measurement, c.state, c.faults);
  const bool feedback = c.monitor.Update(c.t, c.monitor_state);  // mode a while the newest measurement is recent
  design.Act({c.t, feedback, &c.monitor_state}, c.clock, c.clock_state, c.state, c.command, c.report);
  return feedback;
}

}  // namespace dwell::supervisor
