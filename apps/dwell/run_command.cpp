#include "run_command.hpp"

#include <fmt/format.h>

#include <sys/statvfs.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <ostream>

#include "cli.hpp"
#include "report_command.hpp"
#include "dwell/error.hpp"
#include "dwell/scenario/output_directory.hpp"
#include "dwell/scenario/scenario.hpp"
#include "dwell/scenario/visibility_check.hpp"
#include "dwell/sim/recorder.hpp"
#include "dwell/sim/run_output.hpp"
#include "dwell/sim/simulation.hpp"

namespace dwell::cli {
namespace {

/// Empty when timeseries.csv (about kBytesPerRecordedValue − 8 bytes of text a
/// value) fits in the space free on the file system that `dir` (or its nearest
/// existing parent) lies on, else one line naming output.record_every.
std::string CheckSeriesFitsOnDisk(const sim::SimulationConfig& config, int dim, const std::string& dir) {
  std::filesystem::path probe = std::filesystem::absolute(dir);
  std::error_code ec;
  while (!std::filesystem::exists(probe, ec) && probe.has_parent_path() && probe != probe.parent_path()) {
    probe = probe.parent_path();
  }
  struct statvfs fs {};
  if (::statvfs(probe.c_str(), &fs) != 0) return {};  // the write itself will say what is wrong
  const double free_bytes = static_cast<double>(fs.f_bavail) * static_cast<double>(fs.f_frsize);
  const double ticks = std::round(config.duration_s / config.control_period_s) + 1.0;
  const double rows = std::floor((ticks - 1.0) / config.record_every) + 2.0;
  const double columns = static_cast<double>(sim::Recorder(dim).columns().size());
  const double text_per_value = sim::kBytesPerRecordedValue - sizeof(double);
  const double bytes = rows * columns * text_per_value;
  if (bytes <= free_bytes) return {};
  const double gb = 1e9;
  const double needed = std::ceil((ticks - 1.0) * columns * text_per_value / std::max(free_bytes, 1.0));
  return fmt::format("output.record_every = {} writes about {:.3g} GB of timeseries.csv ({:.3g} rows of {} columns); "
                     "{} has {:.3g} GB free: set output.record_every >= {:.0f} or shorten duration_s",
                     config.record_every, bytes / gb, rows, columns, probe.string(), free_bytes / gb, needed);
}

struct RunOptions {
  std::string scenario;
  std::string output;
  std::vector<std::string> overrides;
  std::optional<std::uint64_t> seed;
  std::optional<double> duration_s;
  bool quiet = false;
  bool no_report = false;
  bool check_only = false;
};

/// The chapter 5 relay's excursions (sim/relay_report.hpp) in a few lines.
/// The design's own counters (e.g. chapter 2's planner_events), when any is non-zero.
void PrintDesignCounters(std::ostream& out, const sim::SimulationResult& result) {
  bool any = false;
  for (const supervisor::RunCounter& c : result.design_counters) any = any || c.value != 0.0;
  if (!any) return;
  std::string line = fmt::format("  {}:", result.design_counters_name);
  for (const supervisor::RunCounter& c : result.design_counters) {
    line += c.integral ? fmt::format(" {} {},", c.name, c.value) : fmt::format(" {} {:.3f} {},", c.name, c.value, c.unit);
  }
  line.back() = '\n';
  out << line;
}

void PrintRelay(std::ostream& out, const sim::RelayReport& r) {
  std::size_t back = 0;
  for (const auto& e : r.excursions) back += e.back() ? 1 : 0;
  out << fmt::format("  relay excursions            {} ({} back in F); T (lambda_min >= lambda_bar) {}\n",
                     r.excursions.size(), back,
                     r.excited ? fmt::format("at {:.2f} s", r.excitation_time_s) : std::string("not reached"));
  if (!r.excursions.empty()) {
    const sim::RelayExcursionReport& first = r.excursions.front();
    const sim::RelayExcursionReport& last = r.excursions.back();
    out << fmt::format("  budgets at exit, first/last to target {:.2f} / {:.2f} s, back in F {:.2f} / {:.2f} s\n",
                       first.budgets.to_target_s, last.budgets.to_target_s, first.budgets.in_F_by_s,
                       last.budgets.in_F_by_s);
    out << fmt::format("  |W_tilde| at exit, first/last true {:.3g} / {:.3g}, bound {:.3g} / {:.3g}\n",
                       first.weight_error_at_exit, last.weight_error_at_exit, first.weight_error_bound,
                       last.weight_error_bound);
  }
  out << fmt::format("  relay violations            {} (|e_tilde| > {} at target {}, > {} before F {}, late {}); "
                     "relay_excursions.csv\n",
                     r.Violations(), r.etilde_I, r.TargetViolations(), r.etilde_M, r.BoundViolations(), r.LateReturns());
}

void PrintSummary(std::ostream& out, const scenario::Scenario& s, const sim::SimulationResult& result,
                  const std::string& dir) {
  const sim::Metrics& m = result.metrics;
  // What the condition bounds, from the condition registry (theory/online_condition.hpp).
  const supervisor::Supervisor supervisor = scenario::MakeSupervisor(s);
  const supervisor::DwellPolicy& policy = supervisor.policy();
  const theory::OnlineForm& form = policy.form();
  if (result.divergence.diverged) {
    // Its metrics are those of a run cut short by non-finite values: no line of them, so none reads as a result.
    out << fmt::format("{} (seed {}, condition {}): {}\n", s.name, s.simulation.seed, policy.condition().name,
                       result.divergence.Message());
    out << fmt::format("results in {} (up to the tick where it stopped; summary.json: \"status\": \"diverged\")\n", dir);
    return;
  }
  out << fmt::format("{} (seed {}, {:.0f} s simulated, condition {})\n", s.name, s.simulation.seed, m.simulated_s,
                     policy.condition().name);
  out << fmt::format("  cycles completed            {}{}\n", m.cycles,
                     m.excursions == 0 ? " (no excursion: the supervisor never left F)" : "");
  out << fmt::format("  mean max dwell (planned)    {:.3f} s\n", m.mean_max_dwell_s);
  out << fmt::format("  mean min dwell (planned)    {:.3f} s ({:.3f} s without the first cycle, from t = 0)\n",
                     m.mean_min_dwell_s, m.mean_min_dwell_after_entry_s);
  out << fmt::format("  mean time outside / inside  {:.3f} s / {:.3f} s (ratio {:.2f})\n", m.mean_outside_s,
                     m.mean_inside_s, m.time_outside_inside_ratio);
  out << fmt::format("  share of max dwell on path  {:.1f} %\n", 100.0 * m.path_share_of_max_dwell);
  // V_σ (ch. 3, ch. 2), or a norm in metres named by the condition: ‖e‖ (ch. 4), ‖ẽ_r‖ (ch. 5's relay).
  const bool lyapunov = form.bounded == theory::BoundedQuantity::kLyapunovValue ||
                        form.bounded == theory::BoundedQuantity::kDesignLyapunovValue;
  const char* unit = lyapunov ? "" : " m";  // V_σ in m², printed bare as the text does
  out << fmt::format("  peak {:<23}{:.4g}{} ({} = {:.4g}{}, {:.1f} % of it)\n",
                     fmt::format("{} outside F", lyapunov ? std::string_view("V") : form.bounded_symbol),
                     m.peak_bounded_value, unit,
                     form.upper_bound_name, m.upper_bound, unit, 100.0 * m.peak_over_bound);
  out << fmt::format("  peak / RMS |e|              {:.4g} / {:.4g} m\n", m.peak_e, m.rms_e);
  out << fmt::format("  violations                  {} (bound {}, threshold {}, late re-entry {})\n", m.violations(),
                     m.bound_violation_cycles, m.threshold_violations, m.late_reentries);
  if (result.saturation) {
    out << fmt::format("  commands limited by the base {} ticks (|v1| {}, |v2| {}, wheels {})\n", result.saturation->ticks,
                       result.saturation->linear, result.saturation->angular, result.saturation->wheel);
  }
  if (result.relay) PrintRelay(out, *result.relay);
  PrintDesignCounters(out, result);
  out << fmt::format("results in {}\n", dir);
}

}  // namespace

std::function<int()> AddRunCommand(CLI::App& app, std::ostream& out, std::ostream& err) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* run = app.add_subcommand(
      "run",
      "Simulate a scenario (built-in name or YAML file) and write its run directory: timeseries.csv,\n"
      "cycles.csv, summary.json and scenario.yaml. The run is written beside the directory and replaces it\n"
      "whole when complete (an interrupted rerun leaves the earlier run); a second run into the same\n"
      "directory meanwhile is refused. 'dwell list' shows the built-in scenarios. A chapter 2\n"
      "scenario first prints its visibility plan (the nominal path's losses of the landmark against\n"
      "Theorem 2.1's worst-case budget, also in summary.json as \"visibility_plan\"); --check-only stops there.");
  run->add_option("scenario", o->scenario, "built-in scenario name or path to a YAML file")->required();
  CLI::Option* output = run->add_option("-o,--output", o->output, "run directory (default runs/<scenario>-seed<N>)");
  run->add_option("--seed", o->seed, "master seed (overrides the scenario's seed)")->transform(DecimalInteger());
  run->add_option("--duration", o->duration_s, "simulated time in seconds (overrides duration_s)");
  run->add_option("--set", o->overrides, "override a scenario key, e.g. --set dwell.V_T=2e-4 (repeatable)");
  run->add_flag("-q,--quiet", o->quiet, "print only the run directory");
  run->add_flag("--no-report", o->no_report, "do not make the figures and report.html (needs Python with matplotlib)");
  run->add_flag("--check-only", o->check_only,
                "chapter 2 only: print the visibility plan of the nominal path (each predicted loss of the landmark\n"
                "against Theorem 2.1's worst-case max loss (2-36)) and stop before simulating; exit code 0 when every\n"
                "loss is within budget, 5 when one is over, 2 for a holonomic scenario (nothing to check at load)");
  return [o, output, &out, &err]() -> int {
    if (output->count() > 0 && o->output.empty()) scenario::CheckOutputLocation("", "run directory");  // -o '' is no default
    std::vector<std::string> overrides = o->overrides;
    if (o->seed) overrides.push_back(fmt::format("seed={}", *o->seed));
    if (o->duration_s) overrides.push_back(fmt::format("duration_s={}", *o->duration_s));
    scenario::Scenario s = scenario::LoadScenario(o->scenario, overrides);
    // Chapter 2: the nominal path's visibility against Theorem 2.1, before anything is simulated or created.
    const std::optional<scenario::VisibilityCheck> visibility = scenario::CheckVisibility(s);
    if (o->check_only) {
      if (!visibility) {
        throw InvalidParameter("--check-only", fmt::format("--check-only: {} is a {} scenario; the check at load applies "
                                                           "to chapter 2 scenarios (design chapter2), the holonomic "
                                                           "designs plan their excursions online",
                                                           s.name, s.design));
      }
      if (!o->quiet) out << scenario::FormatVisibilityCheck(*visibility);
      return visibility->plan.AllLossesWithinBudget() ? kOk : kLossOverBudget;
    }
    const std::string dir = o->output.empty() ? fmt::format("runs/{}-seed{}", s.name, s.simulation.seed) : o->output;
    // The size of the work, then the output, both before the simulation and before anything is created.
    // (timeseries.csv is streamed to disk: its rows count against the free space, not the memory.)
    if (auto error = sim::CheckRunSize(s.simulation, s.dim, /*rows_streamed=*/true); !error.empty()) {
      throw InvalidParameter("duration_s", fmt::format("{}: {}", s.source, error));
    }
    // Checked, locked and staged before the simulation, not after it: the run is
    // written beside `dir` and swapped in whole, so a rerun that is killed or
    // fails leaves the earlier run, and a second run into `dir` meanwhile is refused.
    // Ctrl-C (or SIGTERM) from here to the end of the simulation stops it at its
    // next poll; the staging directory goes with `staged`. Installed before the
    // staging directory exists, so that a signal while it is there is never the default kill.
    std::optional<InterruptScope> interrupt(std::in_place);
    s.simulation.cancel = interrupt->flag();
    scenario::StagedRunDirectory staged(dir, "run directory");
    // -o is checked and staged: does its file system have room for the rows? (Refused, nothing stays.)
    if (auto error = CheckSeriesFitsOnDisk(s.simulation, s.dim, dir); !error.empty()) {
      throw InvalidParameter("record_every", fmt::format("{}: {}", s.source, error));
    }
    if (visibility && !o->quiet) out << scenario::FormatVisibilityCheck(*visibility);
    // timeseries.csv is written as the run goes: memory flat in the duration.
    sim::CsvFileSink series(staged.staging() / "timeseries.csv");
    s.simulation.series_sink = &series;
    sim::SimulationResult result;
    try {
      result = scenario::RunScenario(s);
    } catch (const sim::Cancelled& e) {
      err << fmt::format("dwell: interrupted by {}: {}; nothing was written to {} (an earlier run there is as it "
                         "was)\n",
                         interrupt->SignalName(), e.what(), dir);
      return interrupt->ExitCode();
    }
    interrupt.reset();  // writing is not polled: a signal now takes its default action
    sim::WriteRunDirectory(staged.staging(), result, s.metadata, s.yaml);
    staged.Commit();
    if (o->quiet) {
      out << dir << '\n';
    } else {
      PrintSummary(out, s, result, dir);
    }
    if (result.divergence.diverged) {
      // No report: its figures would be scaled by the values that blew up.
      err << fmt::format("dwell: error: {} {}; the run stopped there, no report made\n", s.name,
                         result.divergence.Message());
      return kDiverged;
    }
    // The data is written; a report that cannot be made on this machine (no
    // python3 or matplotlib) is said once and is not a failure of the run, a
    // report that was tried and failed is.
    if (!o->no_report) {
      const int code = MakeReport(dir, o->quiet ? err : out, err, false);
      if (code != kOk && code != kReportUnavailable) return kFailure;
    }
    return kOk;
  };
}

std::function<int()> AddListCommand(CLI::App& app, std::ostream& out) {
  app.add_subcommand("list", "List the built-in scenarios, one line each.");
  return [&out]() -> int {
    std::size_t width = 16;  // the names in one column
    for (const auto& b : scenario::BuiltinScenarios()) width = std::max(width, b.name.size());
    for (const auto& b : scenario::BuiltinScenarios()) {
      const scenario::Scenario s = scenario::ParseScenario(std::string(b.text), std::string(b.name) + ".yaml");
      out << fmt::format("{:<{}} {}\n", b.name, width, s.description);
    }
    return kOk;
  };
}

}  // namespace dwell::cli
