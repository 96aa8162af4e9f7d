#include "dwell/sim/run_output.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "dwell/sim/provenance.hpp"

namespace dwell::sim {

nlohmann::json RealToJson(double value) {
  if (std::isfinite(value)) return value;
  return std::isnan(value) ? "nan" : value > 0 ? "inf" : "-inf";
}

nlohmann::json DesignMetadata(const supervisor::Supervisor& supervisor) {
  const supervisor::Design& design = supervisor.design();
  const supervisor::DwellPolicy& policy = supervisor.policy();
  const theory::OnlineForm& form = policy.form();
  // V_σ: chapter 3's, or chapter 2's with the design's V1 (2-32); else a norm.
  const bool lyapunov = form.bounded == theory::BoundedQuantity::kLyapunovValue ||
                        form.bounded == theory::BoundedQuantity::kDesignLyapunovValue;
  const bool threshold_on_V = form.threshold_quantity == theory::ThresholdQuantity::kLyapunovValue ||
                              form.threshold_quantity == theory::ThresholdQuantity::kDesignLyapunovValue;
  const char* threshold_quantity = threshold_on_V ? "V"
                                   : form.threshold_quantity == theory::ThresholdQuantity::kEstimatedTrackingError
                                       ? "e_hat"
                                       : "none";
  nlohmann::json phases = nlohmann::json::array();
  for (int p = 0; p <= static_cast<int>(planning::SwitchingPhase::kAtCushion); ++p) {
    phases.push_back(std::string(planning::ToString(static_cast<planning::SwitchingPhase>(p))));
  }
  nlohmann::json kinds = nlohmann::json::array();
  for (int k = 0; k < supervisor::kBudgetKindCount; ++k) {
    kinds.push_back(std::string(supervisor::ToString(static_cast<supervisor::BudgetKind>(k))));
  }
  nlohmann::json metadata = {
      {"design", design.info().name},
      {"design_description", design.info().description},
      {"condition", policy.condition().name},
      {"theorem", policy.condition().citation},
      {"bounded_quantity", lyapunov ? "V" : "e"},
      {"threshold_quantity", threshold_quantity},
      {"upper_bound", policy.UpperBound()},
      {"threshold", policy.Threshold()},
      {"bound_names", {{"upper", std::string(form.upper_bound_name)}, {"threshold", std::string(form.threshold_name)}}},
      {"phases", phases},
      {"budget_kinds", kinds},
      {"design_values", design.info().value_names},
  };
  if (!form.reset_bound_name.empty()) {
    // Chapter 5 (the relay's thm5.1, the explorer's thm5.2, rem5.1): no threshold; ẽ_r,I under its own name.
    metadata["bound_names"]["reset"] = std::string(form.reset_bound_name);
    if (design.info().reset_bound) metadata["reset_bound"] = *design.info().reset_bound;
  }
  return metadata;
}

nlohmann::json MetricsToJson(const Metrics& m) {
  // Reals through RealToJson: nlohmann::json would write an infinite peak as null.
  return {
      {"excursions", m.excursions},
      {"cycles", m.cycles},
      {"mean_max_dwell_s", RealToJson(m.mean_max_dwell_s)},
      {"mean_min_dwell_s", RealToJson(m.mean_min_dwell_s)},
      {"mean_min_dwell_after_entry_s", RealToJson(m.mean_min_dwell_after_entry_s)},
      {"planned_outside_inside_ratio", RealToJson(m.planned_outside_inside_ratio)},
      {"mean_outside_s", RealToJson(m.mean_outside_s)},
      {"mean_inside_s", RealToJson(m.mean_inside_s)},
      {"time_outside_inside_ratio", RealToJson(m.time_outside_inside_ratio)},
      {"path_share_of_max_dwell", RealToJson(m.path_share_of_max_dwell)},
      {"peak_e", RealToJson(m.peak_e)},
      {"rms_e", RealToJson(m.rms_e)},
      {"peak_e_hat", RealToJson(m.peak_e_hat)},
      {"rms_e_hat", RealToJson(m.rms_e_hat)},
      {"peak_e_tilde", RealToJson(m.peak_e_tilde)},
      {"rms_e_tilde", RealToJson(m.rms_e_tilde)},
      {"peak_z", RealToJson(m.peak_z)},
      {"rms_z", RealToJson(m.rms_z)},
      {"peak_V", RealToJson(m.peak_V)},
      {"peak_bounded_value_outside", RealToJson(m.peak_bounded_value)},
      {"upper_bound", RealToJson(m.upper_bound)},
      {"threshold", RealToJson(m.threshold)},
      {"peak_over_bound", RealToJson(m.peak_over_bound)},
      {"bound_violation_ticks", m.bound_violation_ticks},
      {"bound_violation_cycles", m.bound_violation_cycles},
      {"threshold_violations", m.threshold_violations},
      {"exits_above_threshold", m.exits_above_threshold},
      {"late_reentries", m.late_reentries},
      {"min_dwell_shortfalls", m.min_dwell_shortfalls},
      {"violations", m.violations()},
      {"ticks", m.ticks},
      {"simulated_s", RealToJson(m.simulated_s)},
      {"crossing_overflow", m.crossing_overflow},
      {"rejected_measurements", m.rejected_measurements},
      {"rejected_odometry", m.rejected_odometry},
      {"invalid_ticks", m.invalid_ticks},
  };
}

namespace {

/// fsync of a directory, so that a rename in it survives a crash; false with errno set on failure.
bool SyncDirectory(const std::filesystem::path& directory) {
  const int fd = ::open(directory.empty() ? "." : directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool synced = ::fsync(fd) == 0;
  const int error = errno;
  ::close(fd);
  errno = error;
  return synced;
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path path)
    : path_(std::move(path)), temporary_(path_.string() + fmt::format(".tmp-{}", static_cast<long>(::getpid()))) {
  fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd_ < 0) {
    const int error = errno;
    throw std::runtime_error(fmt::format("cannot write {}: cannot create {} ({})", path_.string(), temporary_.string(),
                                         std::strerror(error)));
  }
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(temporary_.c_str());
  }
}

// Every error path removes the temporary (disk full used to leave one per try).
void AtomicFile::Fail(const std::string& what, int error) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(temporary_.c_str());
  throw std::runtime_error(fmt::format("cannot write {}: {} ({})", path_.string(), what, std::strerror(error)));
}

void AtomicFile::Write(const std::string& text) {
  if (fd_ < 0) throw std::logic_error(fmt::format("AtomicFile: {} written after it failed or was committed", path_.string()));
  for (std::size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      Fail(fmt::format("writing {} failed after {} of {} bytes", temporary_.string(), written_ + done,
                       written_ + text.size()),
           n < 0 ? errno : ENOSPC);
    }
    done += static_cast<std::size_t>(n);
  }
  written_ += text.size();
}

void AtomicFile::Commit() {
  if (fd_ < 0) throw std::logic_error(fmt::format("AtomicFile: {} committed after it failed or was committed", path_.string()));
  // On disk before the rename: a crash never leaves a renamed file with missing data.
  if (::fsync(fd_) != 0) Fail(fmt::format("fsync of {} failed", temporary_.string()), errno);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(temporary_.c_str());
    throw std::runtime_error(fmt::format("cannot write {}: closing {} failed ({})", path_.string(), temporary_.string(),
                                         std::strerror(error)));
  }
  if (::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const int error = errno;
    ::unlink(temporary_.c_str());
    throw std::runtime_error(fmt::format("cannot write {}: renaming {} to it failed ({})", path_.string(),
                                         temporary_.string(), std::strerror(error)));
  }
  if (!SyncDirectory(path_.parent_path())) {
    const int error = errno;
    throw std::runtime_error(fmt::format("cannot write {}: fsync of its directory failed ({})", path_.string(),
                                         std::strerror(error)));
  }
}

void WriteFileAtomically(const std::filesystem::path& path, const std::string& text) {
  AtomicFile file(path);
  file.Write(text);
  file.Commit();
}

std::string CsvHeader(const std::vector<std::string>& columns) {
  std::string out;
  for (std::size_t c = 0; c < columns.size(); ++c) out += (c ? "," : "") + columns[c];
  out += '\n';
  return out;
}

void AppendCsvRows(const double* values, std::size_t rows, std::size_t columns, std::string& out) {
  out.reserve(out.size() + rows * columns * 14);
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < columns; ++c) {
      if (c) out += ',';
      fmt::format_to(std::back_inserter(out), "{:.12g}", values[r * columns + c]);
    }
    out += '\n';
  }
}

std::string TableToCsv(const Table& table) {
  std::string out = CsvHeader(table.columns);
  AppendCsvRows(table.values.data(), table.rows(), table.columns.size(), out);
  return out;
}

void CsvFileSink::Rows(const double* values, std::size_t rows, std::size_t columns) {
  buffer_.clear();
  AppendCsvRows(values, rows, columns, buffer_);
  file_.Write(buffer_);
}

std::string CyclesToCsv(const std::vector<Cycle>& cycles) {
  std::string out =
      "cycle,inside_start_s,planned_min_dwell_s,actual_inside_s,excursion_start_s,planned_max_dwell_s,exit_s,entry_s,"
      "actual_outside_s,value_at_start,value_at_exit,peak_outside,time_on_path_s,late,threshold_violated,bound_violated,"
      "min_dwell_shortfall\n";
  for (const Cycle& c : cycles) {
    fmt::format_to(std::back_inserter(out),
                   "{},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{},{},{},{}\n",
                   c.index, c.inside_start_s, c.planned_min_dwell_s, c.actual_inside_s, c.excursion_start_s,
                   c.planned_max_dwell_s, c.exit_s, c.entry_s, c.actual_outside_s, c.value_at_start, c.value_at_exit,
                   c.peak_outside,
                   c.time_on_path_s, int(c.late), int(c.threshold_violated), int(c.bound_violated), int(c.min_dwell_shortfall));
  }
  return out;
}

nlohmann::json RunSummary(const SimulationResult& result, const nlohmann::json& metadata,
                          const std::string& scenario_yaml) {
  nlohmann::json summary = metadata;
  summary["status"] = result.divergence.diverged ? "diverged" : "ok";
  if (result.divergence.diverged) {
    summary["diverged_at_s"] = result.divergence.time_s;
    summary["diverged_tick"] = result.divergence.tick;
    summary["diverged_signal"] = std::string(result.divergence.signal);
    summary["diverged_message"] = result.divergence.Message();
  }
  summary["dwell_version"] = std::string(DwellVersion());
  summary["source_commit"] = std::string(SourceCommit());
  summary["scenario_sha256"] = Sha256Hex(scenario_yaml);
  summary["metrics"] = MetricsToJson(result.metrics);
  if (result.saturation) {
    // Ticks whose command the base limited: the design assumed it applied (a hypothesis, counted).
    const SaturationCounts& c = *result.saturation;
    summary["saturation"] = {{"ticks", c.ticks}, {"linear", c.linear}, {"angular", c.angular}, {"wheel", c.wheel}};
  }
  // The chapter 5 relay: its excursions with the true weight error (relay_report.hpp).
  if (result.relay) summary["relay"] = RelayReportToJson(*result.relay);
  if (!result.design_counters_name.empty()) {
    // The design's own counts (Design::RunCounters), e.g. chapter 2's "planner_events".
    nlohmann::json& counters = summary[result.design_counters_name] = nlohmann::json::object();
    for (const supervisor::RunCounter& c : result.design_counters) {
      counters[c.name] = c.integral ? nlohmann::json(static_cast<std::int64_t>(c.value)) : RealToJson(c.value);
    }
  }
  return summary;
}

void WriteRunDirectory(const std::filesystem::path& directory, const SimulationResult& result,
                       const nlohmann::json& metadata, const std::string& scenario_yaml) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error) throw std::runtime_error(fmt::format("cannot create {}: {}", directory.string(), error.message()));
  nlohmann::json summary = RunSummary(result, metadata, scenario_yaml);
  summary["files"] = {{"timeseries", "timeseries.csv"}, {"cycles", "cycles.csv"}, {"scenario", "scenario.yaml"}};
  if (!result.series_streamed) WriteFileAtomically(directory / "timeseries.csv", TableToCsv(result.series));
  WriteFileAtomically(directory / "cycles.csv", CyclesToCsv(result.cycles));
  WriteFileAtomically(directory / "scenario.yaml", scenario_yaml);
  if (result.relay) {
    summary["files"]["relay_excursions"] = "relay_excursions.csv";
    WriteFileAtomically(directory / "relay_excursions.csv", RelayReportToCsv(*result.relay));
  }
  // summary.json last: its presence says the directory is complete.
  WriteFileAtomically(directory / "summary.json", summary.dump(2) + "\n");
}

}  // namespace dwell::sim
