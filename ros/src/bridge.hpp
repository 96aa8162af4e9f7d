#pragma once
/// The ROS-free half of dwell's ROS 1 nodes: everything `dwell_node` and
/// `dwell_sim_node` decide, as plain functions and small classes that
/// GoogleTest runs without a master (ros/tests/bridge_test.cpp). The nodes
/// themselves (dwell_node.cpp, dwell_sim_node.cpp) only copy ROS messages into
/// these types and back.
///
/// - Field maps: which pose field is state component i (position.x/y/z, yaw)
///   and which twist field is command component j (linear.x/y/z,
///   angular.x/y/z). A new design (chapter 2's unicycle: state x, y, yaw;
///   command linear.x, angular.z) needs only these two lists, nothing else.
/// - PoseGate: what the node does with an arriving pose (NaN, out of order,
///   stale, outside F when denied there, wrong frame: counted and ignored),
///   and which pose a tick at time t uses (the newest with stamp <= t, once).
/// - StatusValues: the supervisor's Status as the key/value pairs of a
///   diagnostic_msgs/DiagnosticStatus, and its level and message.
/// - SimWorld: the simulator's true plant, disturbance and sensor stepped one
///   control period at a time in the order sim::Simulate uses, so that a
///   closed loop over ROS computes what `dwell run` computes.
///
/// Per tick, the controller does not allocate: the status's keys are built
/// once and its values rewritten in place (SetStatusValues); what roscpp does
/// to send a message (its serialisation buffer) is roscpp's.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "node_api.hpp"
#include "dwell/math/vector.hpp"
#include "dwell/regions/region.hpp"
#include "dwell/scenario/scenario.hpp"
#include "dwell/sim/disturbance.hpp"
#include "dwell/sim/plant.hpp"
#include "dwell/sim/random.hpp"
#include "dwell/sim/sensor.hpp"
#include "dwell/sim/unicycle_plant.hpp"
#include "dwell/supervisor/supervisor.hpp"

namespace dwell::ros_bridge {

/// A pose field that a state component reads (and the simulator writes).
enum class PoseField : std::uint8_t { kPositionX, kPositionY, kPositionZ, kYaw };
/// A twist field that a command component is written to (and read from).
enum class TwistField : std::uint8_t { kLinearX, kLinearY, kLinearZ, kAngularX, kAngularY, kAngularZ };

/// "position.x" | "position.y" | "position.z" | "yaw".
std::string ToString(PoseField field);
/// "linear.x" ... "angular.z".
std::string ToString(TwistField field);

/// The default state map for dimension `dim`: position.x, position.y,
/// position.z, yaw, in that order, the first `dim` of them (dim 1..4).
std::vector<PoseField> DefaultStateFields(int dim);
/// The default command map for input dimension `dim`: linear.x, linear.y,
/// linear.z, angular.z, the first `dim` (the holonomic designs: v = ẋ).
std::vector<TwistField> DefaultCommandFields(int dim);

/// Parses the `~state_fields` list (`param` names it in errors); an empty list
/// gives the default. Throws ParamError for an unknown name, a repeated one
/// or a length other than `dim`.
std::vector<PoseField> ParseStateFields(const std::vector<std::string>& names, int dim, const std::string& param);
/// `given`, or when it is empty the field maps of the scenario's `design`:
/// chapter 2's unicycle is a planar pose (position.x, position.y, yaw) driven by
/// (linear.x, angular.z); every other design maps by dimension (empty: the
/// Default*Fields of ParseStateFields / ParseCommandFields).
std::vector<std::string> StateFieldsOr(const std::vector<std::string>& given, const std::string& design);
std::vector<std::string> CommandFieldsOr(const std::vector<std::string>& given, const std::string& design);
/// As ParseStateFields, for `~command_fields`.
std::vector<TwistField> ParseCommandFields(const std::vector<std::string>& names, int dim, const std::string& param);

/// Yaw (rad, (−π, π]) of a quaternion (x, y, z, w): atan2(2(wz + xy), 1 − 2(y² + z²)).
double YawOf(const std::array<double, 4>& q);
/// The quaternion (x, y, z, w) of a rotation by `yaw` about z.
std::array<double, 4> QuaternionOfYaw(double yaw);

/// The state (dim fields.size()) a pose measures. A yaw is unwrapped to lie
/// within π of `previous_yaw` (when given), so a heading that crosses ±π stays
/// continuous for the observer.
Vec StateOf(const PoseSample& pose, const std::vector<PoseField>& fields, std::optional<double> previous_yaw = {});
/// The pose of state `x` (the simulator's sensor output); unmapped fields are 0.
PoseSample PoseOf(const Vec& x, const std::vector<PoseField>& fields, std::int64_t stamp_ns, const std::string& frame_id);

/// The supervisor's time of a ROS time `delta_ns` after its start: k T when
/// `delta_ns` is a whole number k of control periods in nanoseconds (ROS times
/// are integer nanoseconds; the simulator's tick k is at k T, computed so),
/// else delta_ns · 1e-9.
double SupervisorTime(std::int64_t delta_ns, double period_s);

/// Twist fields (linear x, y, z, angular x, y, z) of command `v`; unmapped fields are 0.
std::array<double, 6> TwistOf(const Vec& v, const std::vector<TwistField>& fields);
/// The command that a twist carries (the simulator's plant input).
Vec CommandOf(const std::array<double, 6>& twist, const std::vector<TwistField>& fields);
/// The velocity (dim fields.size()) an odometry twist gives for the state map:
/// position.* ← linear.*, yaw ← angular.z.
Vec VelocityOf(const std::array<double, 6>& twist, const std::vector<PoseField>& fields);
/// The odometry twist of velocity ẋ (the simulator's): linear.* ← position.*,
/// angular.z ← yaw; unmapped fields are 0. VelocityOf's inverse.
std::array<double, 6> TwistOfVelocity(const Vec& velocity, const std::vector<PoseField>& fields);

/// dwell_node's command mapping (~command_scale, ~command_limit): what a
/// driver takes from the supervisor's command v. Component j of the published
/// twist is scale_j · v_j, clamped to [−limit_j, limit_j]. bebop_autonomy's
/// cmd_vel, for one, is normalised to [-1, 1] (fractions of the maximum tilt,
/// climb rate and yaw rate): scale_j = 1 / (the speed at full command) and
/// limit_j = 1. Default: the identity (scale 1, no limit).
struct CommandMapping {
  std::vector<double> scale;  ///< per command component (dim m), finite and non-zero
  std::vector<double> limit;  ///< per command component, > 0 (+inf: none)

  /// The twist of command `v` (dim m) through the mapping; true when a component was clamped.
  bool Apply(const Vec& v, const std::vector<TwistField>& fields, std::array<double, 6>& twist) const;
};

/// Checks `~command_scale` and `~command_limit` (each empty, for the default,
/// or `dim` numbers in ~command_fields' order); throws ParamError naming the
/// parameter, the value and what was expected.
CommandMapping ParseCommandMapping(const std::vector<double>& scale, const std::vector<double>& limit, int dim);

/// What PoseGate did with a pose.
enum class PoseVerdict : std::uint8_t { kAccepted, kNotFinite, kOutOfOrder, kStale, kOutsideRegion, kWrongFrame };
std::string ToString(PoseVerdict verdict);

struct PoseGateConfig {
  std::vector<PoseField> fields;
  /// Poses older than this when they arrive (now − stamp) are stale (> 0; the
  /// supervisor's feedback timeout: a pose that old could not keep mode a).
  double stale_after_s = 0.0;
  /// Ignore poses outside F (the experiments: motion capture covered the
  /// room, the controller ignored it outside F). Null: use every pose.
  const regions::Region* deny_outside = nullptr;
  /// Expected frame id of the poses; empty: any.
  std::string frame_id;
};

/// Counters of the poses refused, reported in the status.
struct PoseCounts {
  std::int64_t accepted = 0, not_finite = 0, out_of_order = 0, stale = 0, outside_region = 0, wrong_frame = 0;
  /// Accepted poses that arrived after the tick at (or after) their stamp had
  /// run without them (they are used at the next tick, with their stamp).
  std::int64_t late = 0;
  std::int64_t refused() const { return not_finite + out_of_order + stale + outside_region + wrong_frame; }
};

/// Which pose a control tick uses. Offer each arriving pose (in arrival order)
/// with the ROS time it arrived; Take at each tick. A pose is used once, at
/// the first tick at or after its stamp, with its stamp as the measurement
/// time (so the supervisor's timeout counts from when the pose was taken).
class PoseGate {
 public:
  explicit PoseGate(PoseGateConfig config) : config_(std::move(config)) {}

  /// Judges a pose that arrived at ROS time `now_ns`; an accepted one replaces
  /// the pending pose.
  PoseVerdict Offer(const PoseSample& pose, std::int64_t now_ns);
  /// The pending pose if its stamp is <= `tick_ns`, as a measurement whose
  /// time is SupervisorTime(stamp − origin_ns, period_s); it is then consumed.
  std::optional<estimation::Measurement> Take(std::int64_t tick_ns, std::int64_t origin_ns, double period_s);

  bool has_pending() const { return pending_.has_value(); }
  /// The pending pose's state (dim n), or null.
  const Vec* pending_state() const { return pending_ ? &pending_->state : nullptr; }
  /// An accepted pose has been seen (the node started its supervisor).
  bool seen_any() const { return newest_stamp_ns_.has_value(); }
  /// The stamp of the newest accepted pose, if any.
  const std::optional<std::int64_t>& newest_stamp_ns() const { return newest_stamp_ns_; }
  const PoseCounts& counts() const { return counts_; }

 private:
  PoseGateConfig config_;
  PoseCounts counts_;
  std::optional<std::int64_t> newest_stamp_ns_;  ///< newest accepted stamp (out-of-order test)
  std::optional<double> last_yaw_;
  std::optional<std::int64_t> last_tick_ns_;
  struct Pending {
    std::int64_t stamp_ns;
    Vec state;
  };
  std::optional<Pending> pending_;
};

/// "return now": an excursion is under way and its trajectory has turned back
/// (phase u3, g → x_ε, or at_cushion), or it is late. Said to an operator or a
/// higher-level planner: head for F now.
bool ReturnNow(const supervisor::Status& status);

/// What the status message says besides its values.
struct StatusHeadline {
  int level = 0;  ///< diagnostic_msgs/DiagnosticStatus: 0 OK, 1 WARN, 2 ERROR
  std::string message;
};

/// The supervisor is not started (no pose yet): level WARN, "no pose yet on
/// <topic>: commanding zero".
StatusHeadline WaitingHeadline(const std::string& pose_topic);
/// A running supervisor: OK in F, WARN outside F (with the budget left),
/// ERROR when the excursion is late or a bound is exceeded.
StatusHeadline RunningHeadline(const supervisor::Status& status);
/// The same two, written into `level` and `message` in place: no allocation
/// once `message` has the capacity of its longest text (256 characters).
void SetWaitingHeadline(const std::string& pose_topic, int& level, std::string& message);
void SetRunningHeadline(const supervisor::Status& status, int& level, std::string& message);

/// The key/value pairs of one status message (doubles with 17 significant
/// digits, so a recorder can compare them bit for bit): t_s, tick, mode,
/// phase, cycle, budget_kind, budget_left_s, min_dwell_s, max_dwell_s,
/// excursion_began, late, return_now, bounded_value, worst_case_bound,
/// upper_bound, threshold, x_hat, x_sigma, command (space-separated
/// components), the pose counts, the supervisor's refused inputs and
/// commands_limited.
///
/// In place, for the per-tick path: the keys are built (and each value's
/// capacity reserved) the first time `out` does not hold them; after that a
/// tick rewrites the values only, without allocating.
void SetStatusValues(const supervisor::Status& status, double t_s, std::int64_t tick, const PoseCounts& poses,
                     std::int64_t commands_limited, KeyValues& out);
/// The pairs said before the first pose: t_s, tick, mode "none", the pose counts, commands_limited. In place.
void SetWaitingValues(double t_s, std::int64_t tick, const PoseCounts& poses, std::int64_t commands_limited,
                      KeyValues& out);
/// SetStatusValues and SetWaitingValues into new vectors (commands_limited 0).
KeyValues StatusValues(const supervisor::Status& status, double t_s, std::int64_t tick, const PoseCounts& poses);
KeyValues WaitingValues(double t_s, std::int64_t tick, const PoseCounts& poses);

/// The simulated world of a scenario, one control period at a time, in the
/// order of sim::Simulate's loops (the holonomic one, or chapter 2's unicycle
/// loop for `design: chapter2`, whose plant is sim::UnicyclePlant and whose
/// sensor sees the pose (x, y, θ)): at tick k (t = k T) the sensor
/// samples x (every sensor period, from tick 0), the odometry gives the
/// velocity of the last period (from tick 1, when `odometry.enabled`), the
/// supervisor steps, then the plant advances over [t, t + T] with the command
/// and d(t) held. So a loop that feeds Measure's and Odometry's output to a
/// Supervisor and its command to Advance computes the bits of `dwell run`
/// (tested in bridge_test.cpp).
class SimWorld {
 public:
  /// Throws std::invalid_argument for a scenario the simulator's loop does not
  /// run (its checks), and for chapter 2 with odometry enabled (its encoders'
  /// velocity is mapped by the supervisor's estimate S(θ̂) in sim::Simulate,
  /// which the world does not have).
  explicit SimWorld(const scenario::Scenario& scenario);

  /// The sensor's output at tick k (t = k T), if it measures then. Call once per tick, in order.
  std::optional<estimation::Measurement> Measure(std::int64_t k);
  /// The odometry at tick k (call once per tick, in order, after Measure): as
  /// sim::Simulate, the true velocity f(x, t) + v + d over the last period
  /// (evaluated at its end) plus N(0, noise_std²) per component from the
  /// odometry's own stream; null at tick 0 and when odometry is not enabled.
  const Vec* Odometry();
  /// Advances the true state over [k T, (k + 1) T] with command v (dim input_dim()) held.
  void Advance(std::int64_t k, const Vec& v);

  /// The true state the sensor sees (dim n; chapter 2: the pose (x, y, θ), θ unwrapped as integrated).
  const Vec& x() const { return x_; }
  /// The command's dimension: n for the holonomic designs, 2 (v1, v2) for the unicycle.
  int input_dim() const { return input_dim_; }
  bool inside() const { return inside_; }
  double period_s() const { return period_s_; }
  std::int64_t ticks() const { return ticks_; }  ///< the last tick of duration_s

 private:
  const scenario::Scenario& scenario_;
  std::optional<sim::Plant> plant_;               ///< the holonomic designs' plant
  std::unique_ptr<sim::UnicyclePlant> unicycle_;  ///< chapter 2's base (its state: the pose, and wheel rates with a lag)
  Vec state_;                                     ///< the unicycle's plant state
  int input_dim_ = 0;
  sim::Disturbance disturbance_;
  sim::Sensor sensor_;
  long sensor_every_ = 1;
  long sensor_countdown_ = 1;
  double period_s_ = 0.0;
  std::int64_t ticks_ = 0;
  Vec x_;
  bool inside_ = true;
  sim::CrossingList crossings_;
  sim::Rng odometry_rng_;
  Vec velocity_, drift_;
  bool have_velocity_ = false;
};

}  // namespace dwell::ros_bridge
