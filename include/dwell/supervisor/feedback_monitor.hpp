#pragma once
/// The feedback monitor of a supervisor: it turns the measurements that arrive
/// into the mode σ (feedback available a / denied u), the entry time t_a, the
/// exit time t_u and the timeout. Feedback is available while the newest
/// usable measurement is at most `timeout_s` old; the first usable measurement
/// after a denied spell is the entry t_a (the tick it arrives), and t_u is the
/// time of the last measurement before feedback was found lost. A measurement
/// that is present but not usable (wrong size, a needed component missing or
/// not finite) is counted and otherwise ignored.
///
/// Description vs. values: the monitor is immutable; its per-tick values are a
/// FeedbackMonitorState. Every call is allocation-free and never throws.

#include <cstdint>

#include "dwell/estimation/measurement.hpp"
#include "dwell/math/vector.hpp"

namespace dwell::supervisor {

enum class Mode : std::uint8_t { kFeedback = 0 /* p = a */, kDenied = 1 /* p = u */ };

struct FeedbackMonitorState {
  Mode mode = Mode::kDenied;  ///< the first measurement is the first entry t_1^a (Assumption 3.2)
  bool entered = false;       ///< feedback regained this tick (t_a)
  bool exited = false;        ///< feedback lost this tick (detected; t_u = last measurement)
  bool fresh = false;         ///< a usable measurement arrived this tick
  bool have_measurement = false;
  double last_measurement_s = 0.0;  ///< time stamp of the newest usable measurement
  double last_entry_s = 0.0;        ///< t_a of the current / last inside spell
  double last_exit_s = 0.0;         ///< t_u of the current / last denied spell
  Vec newest;                       ///< the newest usable measurement
  std::int64_t rejected_measurements = 0;  ///< present but unusable, since Reset
};

class FeedbackMonitor {
 public:
  /// `dim`: state dimension n; `required`: the components a measurement must
  /// carry; `timeout_s` > 0 (checked by the supervisor's configuration).
  FeedbackMonitor(int dim, estimation::ComponentMask required, double timeout_s)
      : dim_(dim), required_(required), timeout_s_(timeout_s) {}

  FeedbackMonitorState MakeState() const {
    FeedbackMonitorState s;
    s.newest = Vec::Zero(dim_);
    return s;
  }

  /// Takes this tick's measurement (or null): stores it when usable, counts it
  /// when not. Returns whether it was usable.
  bool Accept(const estimation::Measurement* measurement, FeedbackMonitorState& s) const {
    s.entered = s.exited = false;
    s.fresh = measurement != nullptr && measurement->UsableFor(dim_, required_);
    if (s.fresh) {
      CopyVec(measurement->state, s.newest);
      s.have_measurement = true;
      s.last_measurement_s = measurement->time_s;
    } else if (measurement != nullptr) {
      ++s.rejected_measurements;
    }
    return s.fresh;
  }

  /// The mode at t from the newest measurement's age; sets entered / exited.
  /// Returns whether feedback is available.
  bool Update(double t, FeedbackMonitorState& s) const {
    const bool feedback = s.have_measurement && t - s.last_measurement_s <= timeout_s_;
    const Mode previous = s.mode;
    s.mode = feedback ? Mode::kFeedback : Mode::kDenied;
    if (feedback && previous == Mode::kDenied) {
      s.entered = true;
      s.last_entry_s = t;
    }
    if (!feedback && previous == Mode::kFeedback) {
      s.exited = true;
      s.last_exit_s = s.last_measurement_s;
    }
    return feedback;
  }

  int dim() const { return dim_; }
  estimation::ComponentMask required() const { return required_; }
  double timeout_s() const { return timeout_s_; }

 private:
  int dim_;
  estimation::ComponentMask required_;
  double timeout_s_;
};

}  // namespace dwell::supervisor
