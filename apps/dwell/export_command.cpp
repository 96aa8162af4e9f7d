#include "export_command.hpp"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "cli.hpp"

extern char** environ;

namespace dwell::cli {
namespace {

constexpr const char* kExporter = "dwell_bag_export";

struct ExportOptions {
  bool bag = false;
  std::string run_dir, output;
  bool force = false;
  std::string world_frame, body_frame, state_fields, command_fields;
  std::optional<double> time_offset_s;
};

/// dwell_bag_export: DWELL_BAG_EXPORT when set; else beside this executable
/// (an installed dwell); else where the build tree that built dwell put it
/// (DWELL_BAG_EXPORT_BUILD, set by ros/CMakeLists.txt only when the ROS
/// component is built). Empty when none is there.
std::string FindExporter(std::string& looked) {
  if (const char* set = std::getenv("DWELL_BAG_EXPORT"); set != nullptr && *set != '\0') {
    looked = set;
    return ::access(set, X_OK) == 0 ? std::string(set) : std::string();
  }
  std::vector<std::string> candidates;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back((exe.parent_path() / kExporter).string());
#ifdef DWELL_BAG_EXPORT_BUILD
  candidates.emplace_back(DWELL_BAG_EXPORT_BUILD);
#endif
  for (const std::string& c : candidates) {
    looked += (looked.empty() ? "" : " or ") + c;
    if (::access(c.c_str(), X_OK) == 0) return c;
  }
  return {};
}

int Export(const ExportOptions& o, std::ostream& out, std::ostream& err) {
  if (!o.bag) {
    throw std::invalid_argument("export: no format given; expected --bag (a ROS 1 bag, the one format so far)");
  }
  std::string looked;
  const std::string exporter = FindExporter(looked);
  if (exporter.empty()) {
#ifdef DWELL_BAG_EXPORT_BUILD
    err << fmt::format("dwell: export unavailable: {} not found ({}); build the target {} or set DWELL_BAG_EXPORT\n",
                       kExporter, looked, kExporter);
#else
    if (std::getenv("DWELL_BAG_EXPORT") != nullptr && *std::getenv("DWELL_BAG_EXPORT") != '\0') {
      err << fmt::format("dwell: export unavailable: DWELL_BAG_EXPORT = '{}' is not an executable\n", looked);
    } else {
      err << "dwell: export unavailable: this dwell was built without the ROS component (DWELL_ROS=OFF, or ROS 1 "
             "not found), which writes bags; see ros/README.md\n";
    }
#endif
    return kExportUnavailable;
  }
  std::vector<std::string> argv{exporter};
  if (o.force) argv.emplace_back("--force");
  const auto add = [&](const char* flag, const std::string& value) {
    if (value.empty()) return;
    argv.emplace_back(flag);
    argv.push_back(value);
  };
  add("--world-frame", o.world_frame);
  add("--body-frame", o.body_frame);
  add("--state-fields", o.state_fields);
  add("--command-fields", o.command_fields);
  if (o.time_offset_s) add("--time-offset", fmt::format("{:.17g}", *o.time_offset_s));
  argv.emplace_back("--");
  argv.push_back(o.run_dir);
  argv.push_back(o.output);
  std::vector<std::string> env;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    if (std::strncmp(*e, "DWELL_EXPORT_PROG=", 18) != 0) env.emplace_back(*e);
  }
  env.emplace_back("DWELL_EXPORT_PROG=dwell");
  // Ctrl-C reaches the exporter too (same process group): it removes its
  // temporary file and exits 128 + signal, which we wait for and pass on.
  const InterruptScope interrupt;
  const ChildResult child = RunChild(argv, env);
  if (child.spawn_error != 0) {
    err << fmt::format("dwell: export unavailable: cannot run {}: {}\n", exporter, std::strerror(child.spawn_error));
    return kExportUnavailable;
  }
  out << child.out;
  err << child.err;
  if (WIFSIGNALED(child.status)) {
    err << fmt::format("dwell: error: {} was killed by signal {}\n", exporter, WTERMSIG(child.status));
    return kFailure;
  }
  return WIFEXITED(child.status) ? WEXITSTATUS(child.status) : kFailure;
}

}  // namespace

std::function<int()> AddExportCommand(CLI::App& app, std::ostream& out, std::ostream& err) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "export",
      "Write a run directory of 'dwell run' in another format. --bag: a ROS 1 bag that rviz, PlotJuggler\n"
      "and Foxglove open: /dwell/true_pose, /dwell/estimate, /dwell/x_sigma (PoseStamped),\n"
      "/dwell/cmd_vel_stamped (TwistStamped), /dwell/status (DiagnosticArray), /tf, /dwell/feedback_region\n"
      "(MarkerArray), /dwell/cycles and /dwell/run_info, stamped time offset + t. Needs the ROS component\n"
      "(ros/README.md). The bag is written beside OUT and renamed when complete.");
  cmd->add_flag("--bag", o->bag, "write a ROS 1 bag (rosbag format 2.0)");
  cmd->add_option("run_dir", o->run_dir, "run directory (holds summary.json, timeseries.csv, cycles.csv)")->required();
  cmd->add_option("output", o->output, "the file to write, e.g. run.bag")->required();
  cmd->add_flag("-f,--force", o->force, "replace OUT when it exists (else refused)");
  cmd->add_option("--world-frame", o->world_frame, "frame id of the poses and markers (default world)");
  cmd->add_option("--body-frame", o->body_frame, "child frame of the true pose on /tf (default base_link)");
  cmd->add_option("--time-offset", o->time_offset_s, "ROS time of the run's t = 0, seconds > 0 (default 1)");
  cmd->add_option("--state-fields", o->state_fields,
                  "pose field of each state component, as dwell_node's ~state_fields, comma-separated\n"
                  "(default: chapter 2's unicycle position.x,position.y,yaw; else position.x, .y, .z, yaw, the first n)");
  cmd->add_option("--command-fields", o->command_fields,
                  "twist field of each command component, as dwell_node's ~command_fields, comma-separated\n"
                  "(default: the unicycle linear.x,angular.z; else linear.x, .y, .z, angular.z, the first m)");
  return [o, &out, &err]() -> int { return Export(*o, out, err); };
}

}  // namespace dwell::cli
