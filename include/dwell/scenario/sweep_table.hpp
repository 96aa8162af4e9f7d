#pragma once
/// The results table of a sweep: one SampleRow per sample (its identity and
/// its metrics), the one text form of a row (FormatRow, and ParseRow its exact
/// inverse), and the per grid point statistics computed from the rows
/// (Summarize). Each table's columns are listed once (kSampleMetricColumns,
/// kPointSummaryColumns); the CSV, the JSON and the Python bindings are
/// driven by those lists. Use sweep.hpp to compute rows.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "dwell/scenario/sweep_spec.hpp"

namespace dwell::scenario {

/// One result row: the sample's identity and its metrics (sim::Metrics).
struct SampleRow {
  std::size_t index = 0;
  std::uint64_t seed = 0;
  std::size_t grid_point = 0;
  std::vector<std::string> grid_values;  ///< one per axis
  /// Excursions the planner began (sim::Metrics::excursions). 0: the supervisor
  /// never left F, so the sample's 0 violations test nothing (e.g. at 3× the
  /// assumed disturbance V_σ never reaches V_T and the supervisor holds in F).
  int excursions = 0;
  int cycles = 0;                        ///< completed excursions
  int violations = 0;                    ///< bound + threshold + late
  int bound_violations = 0;              ///< excursions whose bound was exceeded (2-33)
  int threshold_violations = 0;          ///< exits above the threshold (2-34)
  int late_reentries = 0;                ///< excursions that overran Δt_u
  double peak_over_bound = 0.0;          ///< peak bounded value outside F / its bound (V/V_M ch. 3, ‖e‖/e_M ch. 4)
  double peak_bounded_value = 0.0;
  double upper_bound = 0.0;              ///< V_M (ch. 3) or e_M (ch. 4)
  double mean_max_dwell_s = 0.0;         ///< average planned Δt_u
  double mean_min_dwell_s = 0.0;         ///< average planned Δt_a
  double rms_e = 0.0;                    ///< RMS of ‖e‖ = ‖x − x_d‖ over the run
  double peak_e = 0.0;
  /// Ticks whose command the base limited (chapter 2's saturation |v1| <= v_max,
  /// |v2| <= ω_max or a wheel limit: SimulationResult::saturation, summary.json
  /// "saturation"); 0 for the designs whose plant has no limits. A sample with
  /// limited ticks broke a hypothesis of its condition (Theorem 2.1's
  /// c = v_max of (2-38) and the design's own command applied), so it is not
  /// clean even without violations. An int: a run has at most 10⁹ ticks (sim::kMaxTicks).
  int limited_ticks = 0;
  /// 1 when the run stopped because x, x̂ or v was no longer finite
  /// (sim::Divergence): its metrics are those of the ticks up to there.
  int diverged = 0;
};

/// One column of a table: its name (CSV header, JSON key, Python attribute),
/// the member it holds and a one-line description.
template <class Record, class... Types>
struct Column {
  const char* name;
  std::variant<Types Record::*...> member;
  const char* doc;
};

using SampleColumn = Column<SampleRow, int, double>;

/// The metric columns of results.csv, in order, after index, seed,
/// grid_point and the grid values. Integers are written as such, reals as
/// {:.12g}.
inline constexpr std::array<SampleColumn, 15> kSampleMetricColumns{{
    {"excursions", &SampleRow::excursions, "excursions begun; 0: never left F, its 0 violations test nothing"},
    {"cycles", &SampleRow::cycles, "completed excursions"},
    {"violations", &SampleRow::violations, "bound + threshold + late"},
    {"bound_violations", &SampleRow::bound_violations, "excursions whose bound was exceeded (2-33)"},
    {"threshold_violations", &SampleRow::threshold_violations, "exits above the threshold (2-34)"},
    {"late_reentries", &SampleRow::late_reentries, "excursions that overran the maximum dwell time"},
    {"peak_over_bound", &SampleRow::peak_over_bound, "peak bounded value outside F / its bound"},
    {"peak_bounded_value", &SampleRow::peak_bounded_value, "peak bounded value outside F"},
    {"upper_bound", &SampleRow::upper_bound, "V_M (ch. 3) or e_M (ch. 4)"},
    {"mean_max_dwell_s", &SampleRow::mean_max_dwell_s, "average planned maximum dwell time"},
    {"mean_min_dwell_s", &SampleRow::mean_min_dwell_s, "average planned minimum dwell time"},
    {"rms_e", &SampleRow::rms_e, "RMS of the tracking error over the run"},
    {"peak_e", &SampleRow::peak_e, "peak tracking error"},
    {"limited_ticks", &SampleRow::limited_ticks,
     "ticks whose command the base limited (chapter 2); > 0: a hypothesis of the condition broken, not clean"},
    {"diverged", &SampleRow::diverged, "1: the run stopped where x, x_hat or v was not finite"},
}};

/// CSV header (no newline): index,seed,grid_point,<grid keys...>, then the
/// names of kSampleMetricColumns: excursions,cycles,violations,bound_violations,
/// threshold_violations,late_reentries,peak_over_bound,peak_bounded_value,
/// upper_bound,mean_max_dwell_s,mean_min_dwell_s,rms_e,peak_e,limited_ticks,diverged
std::string FormatHeader(const std::vector<std::string>& grid_keys);
std::string FormatHeader(const SweepSpec& spec);

/// One CSV line (no newline); numbers as {:.12g}, grid values quoted when
/// they hold a comma or a quote. The single source of a row's text.
std::string FormatRow(const SampleRow& row);

/// Inverse of FormatRow for a row with `grid_axes` grid columns. Throws
/// std::invalid_argument unless FormatRow(ParseRow(line)) == line.
SampleRow ParseRow(const std::string& line, std::size_t grid_axes);

/// `row` as results.csv holds it: every real metric rounded to the 12
/// significant digits FormatRow writes (ParseRow(FormatRow(row)) without the text).
SampleRow RoundAsWritten(SampleRow row);

/// Per grid point statistics over the rows of that point. A diverged sample
/// counts in `samples` and `diverged_samples` only: every other statistic is
/// over the samples that ran to the end (NaN means when none did), so a run
/// cut short is never averaged in.
struct PointSummary {
  std::size_t grid_point = 0;
  std::vector<std::string> grid_values;
  std::size_t samples = 0;
  std::size_t diverged_samples = 0;  ///< samples whose run diverged (SampleRow::diverged)
  std::size_t samples_with_violations = 0;
  /// Samples that ran to the end without beginning an excursion (SampleRow::excursions
  /// = 0): no violation there is a success, as nothing was tested.
  std::size_t no_excursion_samples = 0;
  /// Samples whose base limited at least one command (SampleRow::limited_ticks > 0), and their ticks:
  /// counted apart from the violations, as the hypothesis they break is the condition's, not its bound.
  std::size_t limited_samples = 0;
  long long limited_ticks = 0;
  long long violations = 0, bound_violations = 0, threshold_violations = 0, late_reentries = 0;
  long long cycles = 0;
  double max_peak_over_bound = 0.0;   ///< worst sample: actual peak / theoretical bound
  double mean_peak_over_bound = 0.0;  ///< conservatism: mean of actual peak / theoretical bound
  double mean_max_dwell_s = 0.0, mean_min_dwell_s = 0.0;
  double mean_rms_e = 0.0, max_peak_e = 0.0;
};

using SummaryColumn = Column<PointSummary, std::size_t, long long, double>;

/// The statistics columns of summary.csv, in order, after grid_point and the
/// grid values; summary.json has the same keys, and "conservatism" as
/// another name of mean_peak_over_bound.
inline constexpr std::array<SummaryColumn, 17> kPointSummaryColumns{{
    {"samples", &PointSummary::samples, "samples of the grid point"},
    {"samples_with_violations", &PointSummary::samples_with_violations, "samples with at least one violation"},
    {"violations", &PointSummary::violations, "sum over the samples"},
    {"bound_violations", &PointSummary::bound_violations, "sum over the samples (2-33)"},
    {"threshold_violations", &PointSummary::threshold_violations, "sum over the samples (2-34)"},
    {"late_reentries", &PointSummary::late_reentries, "sum over the samples"},
    {"cycles", &PointSummary::cycles, "sum over the samples"},
    {"max_peak_over_bound", &PointSummary::max_peak_over_bound, "worst sample: actual peak / theoretical bound"},
    {"mean_peak_over_bound", &PointSummary::mean_peak_over_bound, "conservatism: mean of actual peak / bound"},
    {"mean_max_dwell_s", &PointSummary::mean_max_dwell_s, "mean of the samples' mean_max_dwell_s"},
    {"mean_min_dwell_s", &PointSummary::mean_min_dwell_s, "mean of the samples' mean_min_dwell_s"},
    {"mean_rms_e", &PointSummary::mean_rms_e, "mean of the samples' rms_e"},
    {"max_peak_e", &PointSummary::max_peak_e, "largest peak_e of the samples"},
    {"limited_samples", &PointSummary::limited_samples, "samples whose base limited a command (not clean)"},
    {"limited_ticks", &PointSummary::limited_ticks, "sum of the samples' limited_ticks"},
    {"diverged_samples", &PointSummary::diverged_samples, "samples that diverged (not in the other statistics)"},
    {"no_excursion_samples", &PointSummary::no_excursion_samples,
     "samples that never left F (0 excursions): their 0 violations test nothing"},
}};

/// Summaries of `rows` (sorted by index) grouped by grid point, ascending.
/// Computed from the rows as FormatRow writes them (RoundAsWritten: 12
/// significant digits), so it is a function of the results table: rows fresh
/// from RunSample and the same rows parsed back from results.csv give the
/// same summary, which makes merged shards identical to a single run.
std::vector<PointSummary> Summarize(const SweepSpec& spec, const std::vector<SampleRow>& rows);

}  // namespace dwell::scenario
