#pragma once
/// What the ROS translation units of dwell_node and dwell_sim_node see of
/// dwell: plain C++17 types only. Debian 12's generated ROS 1 messages do not
/// compile as C++20 (they name std::allocator<void>::rebind, removed in C++20),
/// so the two nodes' ROS files are C++17 and reach the C++20 library through
/// this header; node_api.cpp (C++20) implements it with bridge.hpp.
///
/// - Controller: dwell_node's whole per-tick decision (which pose a tick uses,
///   Supervisor::Step, the command as twist fields, the status as key/values);
/// - World: dwell_sim_node's true plant, disturbance and sensor.
/// Neither needs a master: ros/tests/bridge_test.cpp runs them.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace dwell::ros_bridge {

/// A bad node parameter: what() is one line naming the parameter, the value
/// and what was expected, e.g. "~status_every = 0; expected an integer >= 1".
class ParamError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A geometry_msgs/PoseStamped without ROS: stamp, position,
/// orientation quaternion (x, y, z, w) and the frame id.
struct PoseSample {
  std::int64_t stamp_ns = 0;  ///< ROS time in nanoseconds (ros::Time::toNSec)
  std::array<double, 3> position{};
  std::array<double, 4> orientation{0.0, 0.0, 0.0, 1.0};
  std::string frame_id;
};

/// Twist fields: linear x, y, z, angular x, y, z.
using TwistArray = std::array<double, 6>;
using KeyValues = std::vector<std::pair<std::string, std::string>>;

struct ControllerConfig {
  std::string scenario;                ///< built-in name or YAML file (as `dwell run`)
  std::vector<std::string> overrides;  ///< "key=value", as `dwell run --set`
  std::vector<std::string> state_fields, command_fields;  ///< empty: the defaults (bridge.hpp)
  bool deny_outside_region = false;    ///< ignore poses outside F
  std::string pose_frame;              ///< expected frame id of the poses; empty: any
  bool initial_estimate_from_scenario = false;  ///< x̂(0) = the scenario's initial.x_hat, else the first pose
  std::string pose_topic = "pose";     ///< named in the status message before the first pose
  /// ~command_scale, ~command_limit (bridge.hpp's CommandMapping); empty: the identity.
  std::vector<double> command_scale, command_limit;
};

/// One tick's output.
struct TickOutput {
  bool stepped = false;  ///< false: the tick was not later than the last one (ROS time went back); nothing to publish
  TwistArray twist{};    ///< the command (zero before the first pose)
  int level = 0;         ///< diagnostic_msgs/DiagnosticStatus level: 0 OK, 1 WARN, 2 ERROR
  std::string message;
  KeyValues values;
};

class Controller {
 public:
  /// Loads the scenario and checks the parameters; throws ParamError or
  /// dwell::InvalidParameter (one line each).
  explicit Controller(const ControllerConfig& config);
  ~Controller();
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  /// A pose as it arrived; judged at the next tick. Returns "" when accepted,
  /// else why not (not_finite, out_of_order, stale, outside_region, wrong_frame).
  std::string OfferPose(const PoseSample& pose, std::int64_t now_ns);
  /// Odometry: the twist of a nav_msgs/Odometry, stamped.
  void OfferOdometry(const TwistArray& twist, std::int64_t stamp_ns);
  /// A pose is due at this tick and has not come: the newest pose was taken
  /// one sensor period (the scenario's) before `tick_ns` and none newer is
  /// pending. In a lockstep simulation the world publishes that pose before
  /// the tick's clock, on another connection: dwell_node's ~lockstep_pose_wait_s
  /// waits for it (a real sensor that stops, or an exit from F, costs one wait).
  bool PoseDue(std::int64_t tick_ns) const;
  /// The control tick at ROS time `tick_ns` (the timer's expected time). The
  /// output is the controller's, rewritten in place by the next tick: after
  /// the first ticks (which build the status's keys) a tick allocates nothing.
  const TickOutput& Tick(std::int64_t tick_ns);

  double period_s() const;            ///< the scenario's control period
  double feedback_timeout_s() const;  ///< the supervisor's
  const std::string& scenario_name() const;
  const std::string& scenario_source() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class World {
 public:
  /// `state_fields`, `command_fields`: as the controller's (empty: defaults).
  World(const std::string& scenario, const std::vector<std::string>& overrides,
        const std::vector<std::string>& state_fields, const std::vector<std::string>& command_fields);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// The sensor's pose at tick k (call once per tick, in order), if it measures.
  std::optional<PoseSample> Measure(std::int64_t k, std::int64_t stamp_ns, const std::string& frame_id);
  /// The odometry at tick k (call once per tick, after Measure), as the twist
  /// of a nav_msgs/Odometry (world frame: linear.* the position rates,
  /// angular.z the yaw rate), when the scenario's odometry is enabled and
  /// from tick 1 (SimWorld::Odometry).
  std::optional<TwistArray> Odometry();
  /// The true state at tick k as a pose.
  PoseSample Truth(std::int64_t stamp_ns, const std::string& frame_id) const;
  /// The plant over [k T, (k + 1) T] with the command of `twist` held.
  void Advance(std::int64_t k, const TwistArray& twist);

  double period_s() const;
  std::int64_t ticks() const;  ///< the last tick of duration_s
  bool odometry_enabled() const;  ///< the scenario's odometry.enabled
  const std::string& scenario_name() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dwell::ros_bridge
