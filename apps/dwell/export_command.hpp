#pragma once
/// `dwell export --bag RUN_DIR OUT.bag`: a run directory of `dwell run` as a
/// ROS 1 bag (the true pose, x̂, x_σ, the command, the status, the feedback
/// region as markers, on the run's simulated time; ros/README.md). The bag is
/// written by dwell_bag_export, the ROS component's program (ros/), which this
/// command runs: installed beside dwell, or in the build tree it was built in.
/// A dwell built without ROS says so in one line (exit code 3).

#include <CLI/CLI.hpp>

#include <functional>
#include <iosfwd>

namespace dwell::cli {

/// Exit code when the export cannot be made on this machine: dwell was built
/// without the ROS component, or its dwell_bag_export is not found (as
/// `dwell report`'s kReportUnavailable).
inline constexpr int kExportUnavailable = 3;

std::function<int()> AddExportCommand(CLI::App& app, std::ostream& out, std::ostream& err);

}  // namespace dwell::cli
