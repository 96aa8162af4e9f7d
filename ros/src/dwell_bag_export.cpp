// dwell_bag_export RUN_DIR OUT.bag: a run directory of `dwell run` as a ROS 1
// bag (rosbag::Bag), which `dwell export --bag` runs. What goes in it is
// bag_export.hpp's RunReader; this file makes the messages and writes them.
// The bag is written to .OUT.bag.tmp-PID beside OUT.bag, fsynced, and renamed
// over it only when complete. Topics, frames and times: ros/README.md. C++17:
// see node_api.hpp.
//
// Exit codes: 0 written; 1 the write failed (disk full, interrupted: 130/143);
// 2 bad input (not a run directory, a missing column, an existing OUT.bag
// without --force, an unwritable directory, a bad option), one line each.

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <rosbag/bag.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>

#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <atomic>
#include <signal.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "bag_export.hpp"
#include "messages.hpp"

namespace dwell::ros_bridge {
namespace {

namespace fs = std::filesystem;

volatile std::sig_atomic_t g_signal = 0;
extern "C" void OnSignal(int signal) { g_signal = signal; }

/// SIGINT and SIGTERM stop the export at the next row (the temporary file is
/// removed); a signal ignored when we start (a background job's) stays ignored.
void CatchSignals() {
  for (int signal : {SIGINT, SIGTERM}) {
    struct sigaction previous {};
    ::sigaction(signal, nullptr, &previous);
    if (previous.sa_handler == SIG_IGN) continue;
    struct sigaction action {};
    action.sa_handler = OnSignal;
    sigemptyset(&action.sa_mask);
    ::sigaction(signal, &action, nullptr);
  }
}

std::string g_out;  // OUT.bag, for the last-resort error line

/// The prefix of every line: "dwell" when run by `dwell export`, else this program's name.
std::string Prog() {
  const char* prog = std::getenv("DWELL_EXPORT_PROG");
  return prog != nullptr && *prog != '\0' ? prog : "dwell_bag_export";
}

constexpr const char* kUsage =
    "usage: dwell_bag_export [--force] [--world-frame F] [--body-frame F] [--time-offset S]\n"
    "                        [--state-fields f,f,...] [--command-fields f,f,...] RUN_DIR OUT.bag\n";

struct Args {
  BagExportOptions options;
  std::string out;
  bool force = false;
};

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find(',', begin), text.size());
    std::string item = text.substr(begin, end - begin);
    item.erase(0, item.find_first_not_of(' '));
    item.erase(item.find_last_not_of(' ') + 1);
    out.push_back(item);
    begin = end + 1;
  }
  return out;
}

Args ParseArgs(int argc, char** argv) {
  Args a;
  std::vector<std::string> positional;
  bool options_end = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (options_end) {
      positional.push_back(arg);
      continue;
    }
    if (arg == "--") {
      options_end = true;
      continue;
    }
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw ExportError(arg + ": expected a value");
      return argv[++i];
    };
    if (arg == "--force") {
      a.force = true;
    } else if (arg == "--world-frame") {
      a.options.world_frame = value();
      if (a.options.world_frame.empty()) throw ExportError("--world-frame = ''; expected a frame id");
    } else if (arg == "--body-frame") {
      a.options.body_frame = value();
      if (a.options.body_frame.empty()) throw ExportError("--body-frame = ''; expected a frame id");
    } else if (arg == "--time-offset") {
      const std::string text = value();
      char* end = nullptr;
      a.options.time_offset_s = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0') {
        throw ExportError("--time-offset = '" + text + "'; expected a number of seconds > 0");
      }
    } else if (arg == "--state-fields") {
      a.options.state_fields = SplitList(value());
    } else if (arg == "--command-fields") {
      a.options.command_fields = SplitList(value());
    } else if (arg == "-h" || arg == "--help") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else if (arg.size() > 1 && arg[0] == '-') {
      throw ExportError("unknown option '" + arg + "'");
    } else {
      positional.push_back(arg);
    }
  }
  if (positional.size() != 2) {
    throw ExportError("expected RUN_DIR and OUT.bag, got " + std::to_string(positional.size()) + " argument(s)");
  }
  a.options.run_dir = positional[0];
  a.out = positional[1];
  return a;
}

/// OUT.bag may be written: not a directory, not there unless --force, its directory there and writable.
void CheckOutput(const Args& a) {
  const fs::path out(a.out);
  std::error_code ec;
  if (fs::is_directory(out, ec)) throw ExportError("OUT.bag '" + a.out + "' is a directory; expected a file name");
  if (fs::exists(out, ec) && !a.force) {
    throw ExportError("'" + a.out + "' exists; expected a new file (--force replaces it)");
  }
  const fs::path dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec)) {
    throw ExportError("cannot write '" + a.out + "': its directory '" + dir.string() + "' does not exist");
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    throw ExportError("cannot write '" + a.out + "': its directory '" + dir.string() + "' is not writable");
  }
}

ros::Time Stamp(std::int64_t ns) {
  ros::Time t;
  t.fromNSec(static_cast<std::uint64_t>(ns));
  return t;
}

void Fill(diagnostic_msgs::DiagnosticArray& msg, std::int64_t stamp_ns, const std::string& name, int level,
          const std::string& message, const KeyValues& values) {
  msg.header.stamp = Stamp(stamp_ns);
  msg.status.resize(1);
  diagnostic_msgs::DiagnosticStatus& s = msg.status[0];
  s.name = name;
  s.hardware_id = "dwell run";
  s.level = static_cast<std::uint8_t>(level);
  s.message = message;
  s.values.resize(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    s.values[i].key = values[i].first;
    s.values[i].value = values[i].second;
  }
}

visualization_msgs::MarkerArray Markers(const RunReader& run, const std::string& frame) {
  visualization_msgs::MarkerArray out;
  for (const RegionMarker& r : run.region_markers()) {
    visualization_msgs::Marker m;
    m.header.stamp = Stamp(run.start_stamp_ns());
    m.header.frame_id = frame;
    m.ns = r.ns;
    m.id = r.id;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    m.color.r = 0.2f;
    m.color.g = 0.7f;
    m.color.b = 0.3f;
    m.frame_locked = false;  // lifetime 0: shown until deleted
    if (r.shape == RegionMarker::Shape::kSphere) {
      m.type = visualization_msgs::Marker::SPHERE;
      m.pose.position.x = r.center[0];
      m.pose.position.y = r.center[1];
      m.pose.position.z = r.center[2];
      m.scale.x = m.scale.y = m.scale.z = r.diameter;
      m.color.a = r.ns == "landmark" ? 1.0f : 0.25f;
    } else {
      m.type = visualization_msgs::Marker::LINE_STRIP;
      m.scale.x = 0.02;  // line width, m
      m.color.a = 0.9f;
      for (const auto& p : r.points) {
        geometry_msgs::Point q;
        q.x = p[0];
        q.y = p[1];
        q.z = p[2];
        m.points.push_back(q);
      }
    }
    out.markers.push_back(m);
  }
  return out;
}

/// A connection header that marks a topic latched (rosbag play republishes it so).
template <class M>
boost::shared_ptr<ros::M_string> Latched(const M& msg) {
  auto h = boost::make_shared<ros::M_string>();
  (*h)["type"] = ros::message_traits::datatype(msg);
  (*h)["md5sum"] = ros::message_traits::md5sum(msg);
  (*h)["message_definition"] = ros::message_traits::definition(msg);
  (*h)["callerid"] = "/dwell_export";
  (*h)["latching"] = "1";
  return h;
}

void FsyncPath(const fs::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) return;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  if (!ok) throw std::runtime_error("fsync of '" + path.string() + "' failed: " + std::strerror(errno));
}

int Export(const Args& a) {
  g_out = a.out;
  RunReader run(a.options);
  CheckOutput(a);
  const fs::path out(a.out);
  const fs::path dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
  const fs::path tmp = dir / ("." + out.filename().string() + ".tmp-" + std::to_string(::getpid()));
  struct Cleanup {
    fs::path path;
    bool armed = true;
    ~Cleanup() {
      std::error_code ec;
      if (armed) fs::remove(path, ec);
    }
  } cleanup{tmp};

  rosbag::Bag bag;
  try {
    bag.open(tmp.string(), rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    throw ExportError("cannot write '" + a.out + "': " + e.what());
  }
  const std::string ns = "/dwell";
  const ros::Time t0 = Stamp(run.start_stamp_ns());
  {
    diagnostic_msgs::DiagnosticArray info;
    Fill(info, run.start_stamp_ns(), run.status_name(), 0, "run metadata (summary.json)", run.metadata());
    bag.write(ns + "/run_info", t0, info, Latched(info));
    const visualization_msgs::MarkerArray markers = Markers(run, a.options.world_frame);
    bag.write(ns + "/feedback_region", t0, markers, Latched(markers));
  }

  RunTick tick;
  geometry_msgs::PoseStamped pose;
  geometry_msgs::TwistStamped command;
  diagnostic_msgs::DiagnosticArray status;
  tf2_msgs::TFMessage tf;
  tf.transforms.resize(1);
  command.header.frame_id = run.command_frame();
  std::int64_t rows = 0;
  while (run.Next(tick)) {
    if (g_signal != 0) {
      std::fprintf(stderr, "%s: interrupted (%s): no bag written\n", Prog().c_str(),
                   g_signal == SIGTERM ? "SIGTERM" : "SIGINT");
      return 128 + g_signal;
    }
    const ros::Time t = Stamp(tick.stamp_ns);
    FillPoseMessage(tick.truth, pose);
    bag.write(ns + "/true_pose", t, pose);
    geometry_msgs::TransformStamped& tr = tf.transforms[0];
    tr.header = pose.header;
    tr.child_frame_id = a.options.body_frame;
    tr.transform.translation.x = pose.pose.position.x;
    tr.transform.translation.y = pose.pose.position.y;
    tr.transform.translation.z = pose.pose.position.z;
    tr.transform.rotation = pose.pose.orientation;
    bag.write("/tf", t, tf);
    FillPoseMessage(tick.estimate, pose);
    bag.write(ns + "/estimate", t, pose);
    FillPoseMessage(tick.x_sigma, pose);
    bag.write(ns + "/x_sigma", t, pose);
    command.header.stamp = t;
    FillTwistMessage(tick.command, command.twist);
    bag.write(ns + "/cmd_vel_stamped", t, command);
    Fill(status, tick.stamp_ns, run.status_name(), tick.level, tick.message, tick.values);
    bag.write(ns + "/status", t, status);
    ++rows;
  }
  diagnostic_msgs::DiagnosticArray cycle;
  for (const CycleRecord& c : run.cycles()) {
    Fill(cycle, c.stamp_ns, run.status_name() + " cycle", 0, "cycles.csv", c.values);
    bag.write(ns + "/cycles", Stamp(c.stamp_ns), cycle);
  }
  bag.close();
  FsyncPath(tmp, O_RDONLY);
  fs::rename(tmp, out);
  cleanup.armed = false;
  FsyncPath(dir, O_RDONLY | O_DIRECTORY);
  for (const std::string& note : run.notes()) std::fprintf(stderr, "%s: note: %s\n", Prog().c_str(), note.c_str());
  std::fputs(fmt::format("{}: {} ticks of {} (state as [{}], command as [{}]) written to {}\n", Prog(), rows,
                         run.scenario(), fmt::join(run.state_fields(), ", "), fmt::join(run.command_fields(), ", "),
                         a.out)
                 .c_str(),
             stdout);
  return 0;
}

}  // namespace
}  // namespace dwell::ros_bridge

int main(int argc, char** argv) {
  using namespace dwell::ros_bridge;
  CatchSignals();
  try {
    return Export(ParseArgs(argc, argv));
  } catch (const std::invalid_argument& e) {  // ExportError, ParamError: bad input
    std::fprintf(stderr, "%s: error: %s\n", Prog().c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {  // rosbag::BagIOException (disk full), a failed rename or fsync
    std::fprintf(stderr, "%s: error: writing '%s' failed: %s\n", Prog().c_str(), g_out.c_str(), e.what());
    return 1;
  }
}
