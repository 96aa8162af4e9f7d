#pragma once
/// `dwell report DIR`: (re)make the figures and report.html of a run directory
/// with the Python package dwell.report (python/dwell/report), run by Debian's
/// /usr/bin/python3 with matplotlib. The run's data files are never touched.

#include <CLI/CLI.hpp>

#include <functional>
#include <iosfwd>
#include <string>

namespace dwell::cli {

/// Exit code when the report cannot be made on this machine: python3,
/// matplotlib/numpy or the dwell.report package is missing. Distinct from
/// kOk / kFailure / kUsage so `dwell run` can still succeed with its data.
inline constexpr int kReportUnavailable = 3;

/// Adds the `report` subcommand (`dwell report DIR`). The returned action runs
/// MakeReport(DIR, out, err, false) and returns its exit code.
std::function<int()> AddReportCommand(CLI::App& app, std::ostream& out, std::ostream& err);

/// Runs `python3 -m dwell.report DIR`; the package is found through PYTHONPATH
/// (DWELL_PYTHON_DIR, the source tree's python/, unless the environment sets
/// DWELL_PYTHONPATH). The interpreter is /usr/bin/python3 unless DWELL_PYTHON
/// names another. Its standard output (one line: where the report is) goes to
/// `out`, its diagnostics to `err`.
///
/// Returns kOk; kUsage when DIR is not a complete run directory (one line on
/// `err` naming the missing or malformed file); kFailure when the report
/// itself failed; kReportUnavailable when python3, numpy/matplotlib or the
/// package is missing: then ONE line on `err` says so, unless
/// quiet_if_unavailable (for a caller that has already said so once, e.g. the
/// second run of a sweep).
int MakeReport(const std::string& dir, std::ostream& out, std::ostream& err, bool quiet_if_unavailable);

}  // namespace dwell::cli
