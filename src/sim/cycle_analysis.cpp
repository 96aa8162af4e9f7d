#include "dwell/sim/cycle_analysis.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

namespace dwell::sim {

std::size_t CycleAnalysis::RetainedTicks(double control_period_s, double feedback_timeout_s,
                                         std::int64_t expected_ticks) {
  // The horizon: a plan's window begins at most a feedback timeout and a tick
  // before the plan (its start, less the detection lag), and a t_u lies at
  // most that far back; eight lags, and never less than kRetainedSeconds.
  const double lag = std::max(0.0, feedback_timeout_s) + control_period_s;
  const double seconds = std::max(kRetainedSeconds, 8.0 * lag);
  const double wanted = std::min(std::ceil(seconds / control_period_s) + 2.0,
                                 static_cast<double>(std::max<std::int64_t>(expected_ticks, 1)));
  return std::bit_ceil(static_cast<std::size_t>(std::max(1.0, wanted)));
}

CycleAnalysis::CycleAnalysis(const DesignFacts& facts, double control_period_s, std::int64_t expected_ticks)
    : facts_(facts), T_(control_period_s) {
  ring_.resize(RetainedTicks(control_period_s, facts.feedback_timeout_s, expected_ticks));
  ring_ticks_ = static_cast<std::int64_t>(ring_.size());
  mask_ = ring_.size() - 1;
}

std::int64_t CycleAnalysis::TickOf(double time_s) const {
  return std::max<std::int64_t>(static_cast<std::int64_t>(std::ceil(time_s / T_ - 1e-9)), 0);
}

void CycleAnalysis::FoldOldest() {
  Resolve(loss_values_, pending_loss_tick_);
  Resolve(start_values_, pending_start_tick_);
  const TickValues& tick = RetainedTick(next_fold_);
  if (!windows_.empty() && next_fold_ >= windows_.back().begin_tick) {
    windows_.back().Fold(tick, T_, facts_.upper_bound);
  }
  ++next_fold_;
}

void CycleAnalysis::Resolve(std::vector<double>& values, std::int64_t& pending) {
  if (pending < 0 || pending >= ticks_) return;
  values.back() = RetainedTick(pending).value_at_exit;
  pending = -1;
}

void CycleAnalysis::Read(std::int64_t tick, std::vector<double>& values, std::int64_t& pending) {
  Resolve(values, pending);
  values.push_back(0.0);
  if (tick < ticks_) {
    values.back() = RetainedTick(tick).value_at_exit;
  } else {
    pending = tick;  // this tick or later: read once it is added
  }
}

void CycleAnalysis::AddPlan(const PlannedExcursion& plan) {
  // Window [start − lag, next start − lag): the supervisor detects a loss at
  // most one feedback timeout plus a tick after its t_u.
  const double lag = facts_.feedback_timeout_s + T_;
  const std::int64_t begin = TickOf(std::max(0.0, plan.start_s - lag));
  if (begin < next_fold_) {
    throw std::logic_error(fmt::format(
        "cycle analysis: the excursion planned by t = {} s began at {} s, its window at tick {}, before the ticks "
        "it keeps (from tick {}): plans must come in order and within {} s of their start",
        static_cast<double>(ticks_) * T_, plan.start_s, begin, next_fold_,
        static_cast<double>(ring_ticks_) * T_));
  }
  // The open window ends where this one begins: its ticks before `begin` are folded now.
  for (; next_fold_ < begin; ++next_fold_) {
    if (!windows_.empty() && next_fold_ >= windows_.back().begin_tick) {
      windows_.back().Fold(RetainedTick(next_fold_), T_, facts_.upper_bound);
    }
  }
  plans_.push_back(plan);
  windows_.push_back({begin});
  // The value the budget (3-17)/(4-11) starts from; the start lies within the ring (checked above).
  Read(TickOf(plan.start_s), start_values_, pending_start_tick_);
}

void CycleAnalysis::AddFeedbackLoss(double t_u_s) {
  const std::int64_t k = TickOf(t_u_s);
  if (k < ticks_ - ring_ticks_) {
    throw std::logic_error(fmt::format("cycle analysis: the loss of feedback found at t = {} s has t_u = {} s, older "
                                       "than the {} s of ticks it keeps",
                                       static_cast<double>(ticks_) * T_, t_u_s, static_cast<double>(ring_ticks_) * T_));
  }
  feedback_losses_.push_back(t_u_s);
  Read(k, loss_values_, pending_loss_tick_);  // t_u may be this tick (no feedback timeout)
}

CycleReport CycleAnalysis::Finish() const {
  CycleReport report;
  Metrics& m = report.metrics;
  std::vector<Cycle>& cycles = report.cycles;
  m.upper_bound = facts_.upper_bound;
  m.threshold = facts_.threshold;
  m.crossing_overflow = crossing_overflow_;
  m.peak_V = peak_V_;
  if (ticks_ == 0) return report;
  const double T = T_;
  const std::int64_t ticks = ticks_ - 1;  // index of the last tick

  const auto rms = [](const PeakRms& acc, std::int64_t n) {
    return n > 0 ? std::sqrt(acc.sum_sq / static_cast<double>(n)) : 0.0;
  };
  m.ticks = ticks + 1;
  m.simulated_s = static_cast<double>(ticks) * T;
  m.peak_e = e_.peak, m.rms_e = rms(e_, m.ticks);
  m.peak_e_hat = e_hat_.peak, m.rms_e_hat = rms(e_hat_, m.ticks);
  m.peak_e_tilde = e_tilde_.peak, m.rms_e_tilde = rms(e_tilde_, m.ticks);
  m.peak_z = z_.peak, m.rms_z = rms(z_, m.ticks);

  // The open window takes the ticks still in the ring; a loss still pending reads its tick.
  std::vector<WindowTicks> windows = windows_;
  for (std::int64_t k = next_fold_; k < ticks_; ++k) {
    if (!windows.empty() && k >= windows.back().begin_tick) windows.back().Fold(RetainedTick(k), T, m.upper_bound);
  }
  std::vector<double> loss_values = loss_values_, start_values = start_values_;
  if (pending_loss_tick_ >= 0) loss_values.back() = RetainedTick(std::min(pending_loss_tick_, ticks)).value_at_exit;
  if (pending_start_tick_ >= 0) start_values.back() = RetainedTick(std::min(pending_start_tick_, ticks)).value_at_exit;

  // Physical spells outside F: [exit, entry) from the localised crossings.
  struct Spell {
    double exit_s, entry_s;  // entry_s < 0: never came back
  };
  std::vector<Spell> spells;
  for (const Crossing& c : crossings_) {
    if (!c.entering) {
      spells.push_back({c.time_s, -1.0});
    } else if (!spells.empty() && spells.back().entry_s < 0.0) {
      spells.back().entry_s = c.time_s;
    }
  }
  // A cycle is one planned excursion, matched within its window (from its
  // start, less the supervisor's detection lag, to the next start). Its exit
  // is the supervisor's t_u, the first loss of feedback in the window; its
  // spell is the longest spell outside F whose exit lies in the window (short
  // grazes of the boundary around the exit are ignored), which gives the
  // re-entry. Detection lags by at most one feedback timeout plus a tick.
  const double lag = facts_.feedback_timeout_s + T;
  const std::vector<PlannedExcursion>& plans = plans_;
  for (std::size_t i = 0; i < plans.size(); ++i) {
    Cycle c;
    c.index = static_cast<int>(i);
    c.excursion_start_s = plans[i].start_s;
    c.planned_max_dwell_s = plans[i].max_dwell_s;
    c.planned_min_dwell_s = plans[i].min_dwell_s;
    const double window_begin = plans[i].start_s - lag;
    const double window_end = i + 1 < plans.size() ? plans[i + 1].start_s - lag : m.simulated_s + 1.0;
    const Spell* best = nullptr;
    for (const Spell& spell : spells) {
      if (spell.exit_s < window_begin || spell.exit_s >= window_end) continue;
      const double length = (spell.entry_s < 0.0 ? m.simulated_s : spell.entry_s) - spell.exit_s;
      const double best_length = best ? (best->entry_s < 0.0 ? m.simulated_s : best->entry_s) - best->exit_s : -1.0;
      if (length > best_length) best = &spell;
    }
    c.value_at_start = start_values[i];
    const auto t_u = std::find_if(feedback_losses_.begin(), feedback_losses_.end(),
                                  [&](double t) { return t >= window_begin && t < window_end; });
    if (t_u != feedback_losses_.end()) {
      c.exit_s = *t_u;
      c.value_at_exit = loss_values[static_cast<std::size_t>(t_u - feedback_losses_.begin())];
      // A switch to u: V_σ(z) where its budget (3-17) starts, against V_T (2-34) (‖ê‖ against ê_T for (4-11)).
      const double threshold = m.threshold * (1.0 + 1e-9);
      c.threshold_violated = facts_.check_threshold && c.value_at_start > threshold;
      m.exits_above_threshold += facts_.check_threshold && !c.threshold_violated && c.value_at_exit > threshold;
    }
    const double deadline = c.excursion_start_s + c.planned_max_dwell_s;
    if (best != nullptr) {
      c.entry_s = best->entry_s;
      c.actual_outside_s = best->entry_s < 0.0 || c.exit_s < 0.0 ? 0.0 : best->entry_s - c.exit_s;
      c.late = best->entry_s < 0.0 ? m.simulated_s > deadline + 1e-9 : best->entry_s > deadline + 1e-9;
    }
    const WindowTicks& w = windows[i];
    c.time_on_path_s = w.time_on_path_s;
    c.peak_outside = w.peak_outside;
    c.bound_violated = w.violation_ticks > 0;
    m.bound_violation_ticks += w.violation_ticks;
    m.peak_bounded_value = std::max(m.peak_bounded_value, c.peak_outside);
    cycles.push_back(c);
  }
  // Time inside before each cycle's exit: from the previous cycle's re-entry (or 0).
  for (std::size_t i = 0; i < cycles.size(); ++i) {
    const double since = i == 0 ? 0.0 : cycles[i - 1].entry_s;
    cycles[i].inside_start_s = since;
    if (cycles[i].exit_s >= 0.0 && since >= 0.0) cycles[i].actual_inside_s = cycles[i].exit_s - since;
    cycles[i].min_dwell_shortfall = cycles[i].exit_s >= 0.0 && cycles[i].actual_inside_s < cycles[i].planned_min_dwell_s;
  }
  m.excursions = static_cast<int>(cycles.size());
  double sum_max = 0, sum_min = 0, sum_out = 0, sum_in = 0, total_on_path = 0, sum_max_completed = 0;
  for (const Cycle& c : cycles) {
    m.late_reentries += c.late ? 1 : 0;
    m.min_dwell_shortfalls += c.min_dwell_shortfall ? 1 : 0;
    m.threshold_violations += c.threshold_violated ? 1 : 0;
    m.bound_violation_cycles += c.bound_violated ? 1 : 0;
    sum_max += c.planned_max_dwell_s;
    sum_min += c.planned_min_dwell_s;
    if (c.entry_s >= 0.0) {
      sum_max_completed += c.planned_max_dwell_s;
      total_on_path += c.time_on_path_s;
      ++m.cycles;
      sum_out += c.actual_outside_s;
      sum_in += c.actual_inside_s;
    }
  }
  if (!cycles.empty()) {
    const auto n_planned = static_cast<double>(cycles.size());
    m.mean_max_dwell_s = sum_max / n_planned;
    m.mean_min_dwell_s = sum_min / n_planned;
    if (cycles.size() > 1) {
      double sum_after = 0.0;
      for (std::size_t i = 1; i < cycles.size(); ++i) sum_after += cycles[i].planned_min_dwell_s;
      m.mean_min_dwell_after_entry_s = sum_after / (n_planned - 1.0);
    }
    m.planned_outside_inside_ratio = m.mean_min_dwell_s > 0 ? m.mean_max_dwell_s / m.mean_min_dwell_s : 0.0;
    m.path_share_of_max_dwell = sum_max_completed > 0 ? total_on_path / sum_max_completed : 0.0;
  }
  if (m.cycles > 0) {
    m.mean_outside_s = sum_out / m.cycles;
    m.mean_inside_s = sum_in / m.cycles;
    m.time_outside_inside_ratio = sum_in > 0 ? sum_out / sum_in : 0.0;
  }
  m.peak_over_bound = m.upper_bound > 0 ? m.peak_bounded_value / m.upper_bound : 0.0;
  return report;
}

}  // namespace dwell::sim
