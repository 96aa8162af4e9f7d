#include "dwell/sim/cycle_analysis.hpp"

#include <algorithm>
#include <cmath>

namespace dwell::sim {

CycleAnalysis::CycleAnalysis(const DesignFacts& facts, double control_period_s, std::int64_t expected_ticks)
    : facts_(facts), T_(control_period_s) {
  const auto n = static_cast<std::size_t>(expected_ticks > 0 ? expected_ticks : 0);
  tick_value_at_exit_.reserve(n);
  tick_bounded_.reserve(n);
  tick_outside_.reserve(n);
  tick_on_path_.reserve(n);
}

CycleReport CycleAnalysis::Finish() const {
  CycleReport report;
  Metrics& m = report.metrics;
  std::vector<Cycle>& cycles = report.cycles;
  m.upper_bound = facts_.upper_bound;
  m.threshold = facts_.threshold;
  m.crossing_overflow = crossing_overflow_;
  m.peak_V = peak_V_;
  if (tick_bounded_.empty()) return report;
  const double T = T_;
  const auto ticks = static_cast<std::int64_t>(tick_bounded_.size()) - 1;  // index of the last tick

  const auto rms = [](const PeakRms& acc, std::int64_t n) {
    return n > 0 ? std::sqrt(acc.sum_sq / static_cast<double>(n)) : 0.0;
  };
  m.ticks = ticks + 1;
  m.simulated_s = static_cast<double>(ticks) * T;
  m.peak_e = e_.peak, m.rms_e = rms(e_, m.ticks);
  m.peak_e_hat = e_hat_.peak, m.rms_e_hat = rms(e_hat_, m.ticks);
  m.peak_e_tilde = e_tilde_.peak, m.rms_e_tilde = rms(e_tilde_, m.ticks);
  m.peak_z = z_.peak, m.rms_z = rms(z_, m.ticks);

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
  const auto tick_of = [&](double time_s) {
    return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::ceil(time_s / T - 1e-9)), 0, ticks);
  };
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
    const auto t_u = std::find_if(feedback_losses_.begin(), feedback_losses_.end(),
                                  [&](double t) { return t >= window_begin && t < window_end; });
    if (t_u != feedback_losses_.end()) {
      c.exit_s = *t_u;
      // V_σ(z(t_u)) of (3-17), against V_T (2-34) (‖ê(t_u)‖ against ê_T in ch. 4).
      c.value_at_exit = tick_value_at_exit_[static_cast<std::size_t>(tick_of(*t_u))];
      c.threshold_violated = facts_.check_threshold && c.value_at_exit > m.threshold * (1.0 + 1e-9);
    }
    const double deadline = c.excursion_start_s + c.planned_max_dwell_s;
    if (best != nullptr) {
      c.entry_s = best->entry_s;
      c.actual_outside_s = best->entry_s < 0.0 || c.exit_s < 0.0 ? 0.0 : best->entry_s - c.exit_s;
      c.late = best->entry_s < 0.0 ? m.simulated_s > deadline + 1e-9 : best->entry_s > deadline + 1e-9;
    }
    const std::int64_t k0 = tick_of(std::max(0.0, window_begin));
    const std::int64_t k1 = i + 1 < plans.size() ? tick_of(window_end) : ticks + 1;
    for (std::int64_t k = k0; k < k1; ++k) {
      const auto idx = static_cast<std::size_t>(k);
      if (tick_on_path_[idx]) c.time_on_path_s += T;
      if (!tick_outside_[idx]) continue;
      c.peak_outside = std::max(c.peak_outside, tick_bounded_[idx]);
      if (tick_bounded_[idx] > m.upper_bound) {
        ++m.bound_violation_ticks;
        c.bound_violated = true;
      }
    }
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
