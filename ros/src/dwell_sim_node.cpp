// dwell_sim_node: the simulator's world of a scenario (true plant, disturbance,
// sensor; bridge.hpp's SimWorld) as a ROS 1 node that owns the clock. It
// publishes /clock, the sensor's pose when the sensor measures (only in F),
// optionally the true state, and integrates the command it receives over each
// control period. Lockstep: tick k's clock is published after its pose, and
// the plant advances once the command stamped with tick k's time has arrived
// (or ~lockstep_timeout_s of wall time passed: the previous command is held and
// counted), so the loop runs as fast as the two nodes exchange messages. A pose
// is published ~pose_lead_s (wall) before its clock.
//
// Start-up: it advances the clock by one control period every
// ~preroll_period_s (wall) with no pose until a command arrives; the scenario's
// t = 0 is the tick after that command's, so the controller's timer is on the
// world's tick grid. Parameters: ros/README.md.

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "node_api.hpp"
#include "params.hpp"
#include "messages.hpp"

namespace dwell::ros_bridge {
namespace {

int Run(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
  Params p(pnh);
  const std::string scenario_name = p.RequiredString("scenario", "a built-in scenario name or a YAML file");
  const std::vector<std::string> overrides = p.StringList("set");
  const std::string pose_topic = p.String("pose_topic", "pose");
  const std::string truth_topic = p.String("truth_topic", "true_pose");
  const std::string odometry_topic = p.String("odometry_topic", "odom");
  const std::string command_topic = p.String("command_topic", "cmd_vel_stamped");
  const std::string world_frame = p.String("world_frame", "world");
  const std::vector<std::string> state_fields = p.StringList("state_fields");
  const std::vector<std::string> command_fields = p.StringList("command_fields");
  const auto positive = [](double v) { return v > 0.0; };
  const auto non_negative = [](double v) { return v >= 0.0; };
  const double clock_start_s = p.Double("clock_start_s", 1.0, positive, "> 0");
  const double lockstep_timeout_s = p.Double("lockstep_timeout_s", 5.0, positive, "> 0");
  const double preroll_period_s = p.Double("preroll_period_s", 0.05, positive, "> 0");
  const double connect_timeout_s = p.Double("connect_timeout_s", 30.0, positive, "> 0");
  const double real_time_factor = p.Double("real_time_factor", 0.0, non_negative, ">= 0 (0: as fast as the loop runs)");
  const double pose_off_after_s = p.Double("pose_off_after_s", -1.0, [](double) { return true; },
                                           "(the scenario time after which no pose is published; < 0: never)");
  const double pose_lead_s = p.Double("pose_lead_s", 0.001, non_negative, ">= 0");
  const int queue_size = p.Int("queue_size", 1000, 1);
  const int truth_subscribers = p.Int("truth_subscribers", 0, 0);
  p.RejectUnknown();

  World world(scenario_name, overrides, state_fields, command_fields);
  const double T = world.period_s();
  const auto period_ns = static_cast<std::int64_t>(std::llround(T * 1e9));

  ros::CallbackQueue commands;
  ros::NodeHandle input(nh);
  input.setCallbackQueue(&commands);
  std::optional<std::int64_t> command_stamp_ns;
  TwistArray command_twist{};
  const auto on_command = [&](const geometry_msgs::TwistStamped::ConstPtr& msg) {
    command_stamp_ns = static_cast<std::int64_t>(msg->header.stamp.toNSec());
    command_twist = TwistOfMessage(msg->twist);
  };
  ros::Subscriber command_sub = input.subscribe<geometry_msgs::TwistStamped>(
      command_topic, static_cast<std::uint32_t>(queue_size), on_command, ros::VoidConstPtr(),
      ros::TransportHints().tcpNoDelay());
  ros::Publisher clock_pub = nh.advertise<rosgraph_msgs::Clock>("/clock", static_cast<std::uint32_t>(queue_size));
  ros::Publisher pose_pub = nh.advertise<geometry_msgs::PoseStamped>(pose_topic, static_cast<std::uint32_t>(queue_size));
  // The odometry (nav_msgs/Odometry, its twist the velocity in the world frame)
  // when the scenario enables it: §3.7's velocity feed-forward in closed loop.
  ros::Publisher odometry_pub;
  if (!odometry_topic.empty() && world.odometry_enabled()) {
    odometry_pub = nh.advertise<nav_msgs::Odometry>(odometry_topic, static_cast<std::uint32_t>(queue_size));
  }
  ros::Publisher truth_pub;
  if (!truth_topic.empty()) {
    truth_pub = nh.advertise<geometry_msgs::PoseStamped>(truth_topic, static_cast<std::uint32_t>(queue_size));
  }

  const auto publish_clock = [&](std::int64_t ns) {
    rosgraph_msgs::Clock c;
    c.clock.fromNSec(static_cast<std::uint64_t>(ns));
    clock_pub.publish(c);
  };
  // Waits (wall time) until the command stamped `ns` has arrived.
  const auto await_command = [&](std::int64_t ns, double timeout_s) {
    const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(timeout_s);
    while (ros::ok() && !(command_stamp_ns && *command_stamp_ns >= ns)) {
      const double left = (until - ros::WallTime::now()).toSec();
      if (left <= 0.0) return false;
      commands.callAvailable(ros::WallDuration(std::min(left, 0.1)));
    }
    return command_stamp_ns && *command_stamp_ns == ns;
  };

  // Wait for the controller: someone takes the poses and gives commands.
  const ros::WallTime connect_until = ros::WallTime::now() + ros::WallDuration(connect_timeout_s);
  auto clock_ns = static_cast<std::int64_t>(std::llround(clock_start_s * 1e9));
  // And for ~truth_subscribers recorders of the true state (a test's), so that none misses tick 0.
  const auto truth_listened = [&] {
    return truth_subscribers == 0 || (truth_pub && static_cast<int>(truth_pub.getNumSubscribers()) >= truth_subscribers);
  };
  while (ros::ok() && (pose_pub.getNumSubscribers() == 0 || command_sub.getNumPublishers() == 0 || !truth_listened())) {
    if (ros::WallTime::now() > connect_until) {
      std::fprintf(stderr, "dwell_sim_node: error: no controller on %s and %s, or fewer than %d subscribers of %s, "
                   "after %g s (~connect_timeout_s)\n",
                   pose_pub.getTopic().c_str(), command_sub.getTopic().c_str(), truth_subscribers,
                   truth_pub ? truth_pub.getTopic().c_str() : "(no truth topic)", connect_timeout_s);
      return 1;
    }
    publish_clock(clock_ns);
    ros::WallDuration(0.02).sleep();
  }
  // Pre-roll: clock ticks without a pose until the controller answers one.
  while (ros::ok()) {
    if (ros::WallTime::now() > connect_until) {
      std::fprintf(stderr, "dwell_sim_node: error: no command on %s after %g s (~connect_timeout_s)\n",
                   command_sub.getTopic().c_str(), connect_timeout_s);
      return 1;
    }
    publish_clock(clock_ns);
    if (await_command(clock_ns, preroll_period_s)) break;
    clock_ns += period_ns;
  }
  const std::int64_t start_ns = clock_ns + period_ns;
  ROS_INFO("dwell_sim_node: scenario %s, t = 0 at ROS time %.9f s, %lld ticks", world.scenario_name().c_str(),
           static_cast<double>(start_ns) * 1e-9, static_cast<long long>(world.ticks()));

  TwistArray v{};
  std::int64_t missed = 0, poses = 0, odometries = 0;
  const ros::WallTime wall_start = ros::WallTime::now();
  for (std::int64_t k = 0; k <= world.ticks() && ros::ok(); ++k) {
    const std::int64_t t_ns = start_ns + k * period_ns;
    const double t = static_cast<double>(k) * T;
    const std::optional<PoseSample> m = world.Measure(k, t_ns, world_frame);
    const std::optional<TwistArray> odometry = world.Odometry();
    if (odometry && odometry_pub) {
      nav_msgs::Odometry msg;
      msg.header.stamp.fromNSec(static_cast<std::uint64_t>(t_ns));
      msg.header.frame_id = world_frame;
      msg.child_frame_id = world_frame;  // the twist is the world-frame velocity; the pose is not estimated (identity)
      msg.pose.pose.orientation.w = 1.0;
      FillTwistMessage(*odometry, msg.twist.twist);
      odometry_pub.publish(msg);
      ++odometries;
    }
    if (m && (pose_off_after_s < 0.0 || t < pose_off_after_s)) {
      pose_pub.publish(PoseMessage(*m));
      ++poses;
      // roscpp writes both messages from its poll thread, on two connections: the
      // pose goes first by this much wall time, so it is in the controller's queue
      // when the clock makes its timer fire (a pose that loses the race is
      // counted late by the controller and used one tick later).
      // The first pose starts the controller's supervisor: it leads by at least 0.1 s.
      const double lead_s = k == 0 ? std::max(pose_lead_s, 0.1) : pose_lead_s;
      if (lead_s > 0.0) ros::WallDuration(lead_s).sleep();
    } else if (odometry && odometry_pub && pose_lead_s > 0.0) {
      ros::WallDuration(pose_lead_s).sleep();  // the odometry leads its clock as a pose does
    }
    if (truth_pub) truth_pub.publish(PoseMessage(world.Truth(t_ns, world_frame)));
    publish_clock(t_ns);
    if (await_command(t_ns, lockstep_timeout_s)) {
      v = command_twist;
    } else {
      ++missed;  // the previous command is held
    }
    if (k == world.ticks()) break;
    world.Advance(k, v);
    if (real_time_factor > 0.0) {
      const ros::WallTime due = wall_start + ros::WallDuration(t / real_time_factor);
      if (due > ros::WallTime::now()) (due - ros::WallTime::now()).sleep();
    }
  }
  const double wall_s = (ros::WallTime::now() - wall_start).toSec();
  std::printf("dwell_sim_node: %s: %lld ticks (%.3f s simulated) in %.3f s wall, %lld poses, %lld odometry, %lld commands "
              "missed\n",
              world.scenario_name().c_str(), static_cast<long long>(world.ticks() + 1), static_cast<double>(world.ticks()) * T,
              wall_s, static_cast<long long>(poses), static_cast<long long>(odometries), static_cast<long long>(missed));
  std::fflush(stdout);
  return 0;
}

}  // namespace
}  // namespace dwell::ros_bridge

int main(int argc, char** argv) {
  ros::init(argc, argv, "dwell_sim_node");
  try {
    ros::NodeHandle nh, pnh("~");
    return dwell::ros_bridge::Run(nh, pnh);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dwell_sim_node: error: %s\n", e.what());
    return 2;
  }
}
