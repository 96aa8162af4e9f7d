#pragma once
/// A run directory of `dwell run` (timeseries.csv, cycles.csv, summary.json)
/// read as the messages of a ROS 1 bag, without ROS: what `dwell export --bag`
/// writes, one tick at a time. dwell_bag_export.cpp (C++17, with rosbag::Bag)
/// only copies these plain values into messages; like node_api.hpp, this
/// header holds plain C++17 types so that file never sees the C++20 library.
///
/// Per recorded tick: the true state, x̂ and x_σ as poses and the true state as
/// a transform (the state mapped to pose fields as dwell_node does: by design,
/// or as given), the command as a twist, and a status whose keys are those of
/// dwell_node's where they mean the same (t_s, mode, phase, cycle,
/// budget_kind, budget_left_s, bounded_value, worst_case_bound, upper_bound,
/// threshold) followed by the run's other columns by their CSV names. Once:
/// the run's metadata and the feedback region as markers; per cycle, its row
/// of cycles.csv.
///
/// Not for a sweep's directory (no timeseries.csv) nor a run whose columns are
/// prefixed per agent (a multi-agent world): both are refused with one line.

#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "node_api.hpp"

namespace dwell::ros_bridge {

/// Bad input of an export (not a run directory, a missing column or key, a
/// malformed row, a state no pose holds): one line naming the file, what is
/// wrong and what was expected.
class ExportError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct BagExportOptions {
  std::string run_dir;
  std::string world_frame = "world";     ///< frame of the poses, the markers and (holonomic designs) the command
  std::string body_frame = "base_link";  ///< child frame of the true pose's transform; frame of a unicycle's command
  /// ROS time of the run's t = 0 (a bag holds no message at time 0: rosbag's TIME_MIN is 1 ns).
  double time_offset_s = 1.0;
  /// Pose field of each state component and twist field of each command
  /// component, as dwell_node's ~state_fields / ~command_fields; empty: by
  /// design (chapter 2's unicycle: position.x, position.y, yaw and linear.x,
  /// angular.z; the others: dwell_node's defaults by dimension).
  std::vector<std::string> state_fields, command_fields;
};

/// One visualization_msgs/Marker of the feedback region.
struct RegionMarker {
  enum class Shape { kLineStrip, kSphere };
  Shape shape = Shape::kLineStrip;
  std::string ns;  ///< "feedback_region" or "landmark"
  int id = 0;
  std::vector<std::array<double, 3>> points;  ///< kLineStrip: the outline (closed: last = first)
  std::array<double, 3> center{};             ///< kSphere
  double diameter = 0.0;                      ///< kSphere
};

/// One recorded tick as messages' contents. Keys are set once (by the
/// reader's first Next), values are overwritten in place.
struct RunTick {
  std::int64_t stamp_ns = 0;  ///< ROS time: time_offset_s + t
  PoseSample truth, estimate, x_sigma;
  TwistArray command{};
  int level = 0;  ///< diagnostic_msgs/DiagnosticStatus level, as dwell_node's status
  std::string message;
  KeyValues values;
};

/// One row of cycles.csv, stamped when the cycle's last event (entry, exit or
/// inside start, the latest that happened) took place.
struct CycleRecord {
  std::int64_t stamp_ns = 0;
  KeyValues values;
};

class RunReader {
 public:
  /// Reads summary.json, cycles.csv and the header of timeseries.csv; throws
  /// ExportError (or ParamError for a bad field list) on bad input.
  explicit RunReader(const BagExportOptions& options);
  ~RunReader();
  RunReader(const RunReader&) = delete;
  RunReader& operator=(const RunReader&) = delete;

  /// The next row of timeseries.csv into `tick`; false after the last row.
  /// Throws ExportError for a malformed row (naming its line).
  bool Next(RunTick& tick);

  const std::string& scenario() const;
  const std::string& status_name() const;  ///< "dwell: <scenario>", as dwell_node's
  const std::string& design() const;
  const std::string& command_frame() const;  ///< body frame for the unicycle, else the world frame
  /// The run's metadata (scenario, seed, design, condition, bounds, provenance), as key/values.
  const KeyValues& metadata() const;
  const std::vector<RegionMarker>& region_markers() const;
  const std::vector<CycleRecord>& cycles() const;
  /// Why the region is not (or not fully) drawn, e.g. a disc over the yaw; empty when it is.
  const std::vector<std::string>& notes() const;
  std::int64_t start_stamp_ns() const;  ///< time_offset_s
  const std::vector<std::string>& state_fields() const;
  const std::vector<std::string>& command_fields() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dwell::ros_bridge
