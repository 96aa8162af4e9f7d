// dwell_node: the supervisor of a scenario (the one `dwell run` simulates) on
// ROS 1. Poses in (geometry_msgs/PoseStamped, optionally nav_msgs/Odometry),
// Supervisor::Step on a timer at the scenario's control period on ROS time
// (use_sim_time works), the command out (geometry_msgs/Twist and
// TwistStamped) and the status (diagnostic_msgs/DiagnosticArray). What it
// decides is node_api.hpp's Controller; this file only moves messages.
// Parameters: ros/README.md. C++17: see node_api.hpp.

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "node_api.hpp"
#include "params.hpp"
#include "messages.hpp"

namespace dwell::ros_bridge {
namespace {

class DwellNode {
 public:
  DwellNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    Params p(pnh);
    ControllerConfig c;
    c.scenario = p.RequiredString("scenario", "a built-in scenario name or a YAML file");
    c.overrides = p.StringList("set");
    c.state_fields = p.StringList("state_fields");
    c.command_fields = p.StringList("command_fields");
    c.deny_outside_region = p.Bool("deny_outside_region", false);
    c.pose_frame = p.String("pose_frame", "");
    c.command_scale = p.DoubleList("command_scale");
    c.command_limit = p.DoubleList("command_limit");
    const std::string initial = p.String("initial_estimate", "first_pose");
    if (initial != "first_pose" && initial != "scenario") {
      throw ParamError(fmt::format("~initial_estimate = '{}'; expected first_pose or scenario", initial));
    }
    c.initial_estimate_from_scenario = initial == "scenario";
    const std::string pose_topic = p.String("pose_topic", "pose");
    const std::string odometry_topic = p.String("odometry_topic", "");
    const std::string command_topic = p.String("command_topic", "cmd_vel");
    const std::string stamped_topic = p.String("command_stamped_topic", "cmd_vel_stamped");
    const std::string status_topic = p.String("status_topic", "dwell/status");
    command_frame_ = p.String("command_frame", "base_link");
    status_every_ = p.Int("status_every", 1, 1);
    const auto queue = static_cast<std::uint32_t>(p.Int("queue_size", 100, 1));
    latency_report_ = p.Bool("latency_report", false);
    lockstep_pose_wait_s_ = p.Double("lockstep_pose_wait_s", 0.0, [](double v) { return v >= 0.0; },
                                     ">= 0 (wall seconds; 0: off)");
    p.RejectUnknown();
    if (latency_report_) latencies_ns_.reserve(kLatencyCapacity);  // no allocation per tick
    c.pose_topic = ros::names::resolve(pose_topic);
    controller_ = std::make_unique<Controller>(c);

    // Poses and odometry go to their own queue, drained at each tick before the step.
    ros::NodeHandle input(nh);
    input.setCallbackQueue(&input_queue_);
    pose_sub_ = input.subscribe(pose_topic, queue, &DwellNode::OnPose, this, ros::TransportHints().tcpNoDelay());
    if (!odometry_topic.empty()) {
      odometry_sub_ =
          input.subscribe(odometry_topic, queue, &DwellNode::OnOdometry, this, ros::TransportHints().tcpNoDelay());
    }
    if (!command_topic.empty()) command_pub_ = nh.advertise<geometry_msgs::Twist>(command_topic, queue);
    if (!stamped_topic.empty()) stamped_pub_ = nh.advertise<geometry_msgs::TwistStamped>(stamped_topic, queue);
    status_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>(status_topic, queue);
    status_.status.resize(1);
    status_.status[0].name = "dwell: " + controller_->scenario_name();
    status_.status[0].hardware_id = ros::this_node::getName();

    ros::Time::waitForValid();  // with use_sim_time: the first /clock
    timer_ = nh.createTimer(ros::Duration(controller_->period_s()), &DwellNode::Tick, this);
    ROS_INFO("dwell_node: scenario %s (%s), control period %g s, poses on %s", controller_->scenario_name().c_str(),
             controller_->scenario_source().c_str(), controller_->period_s(), pose_sub_.getTopic().c_str());
  }

 private:
  void OnPose(const geometry_msgs::PoseStamped::ConstPtr& msg) {
    const std::string why = controller_->OfferPose(PoseOfMessage(*msg), now_ns_);
    if (latency_report_ && why.empty()) {
      pose_received_ = Clock::now();
      pose_this_tick_ = true;
    }
    if (!why.empty()) {
      ROS_WARN_THROTTLE(1.0, "dwell_node: pose stamped %.9f s ignored: %s", msg->header.stamp.toSec(), why.c_str());
    }
  }

  void OnOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    controller_->OfferOdometry(TwistOfMessage(msg->twist.twist), static_cast<std::int64_t>(msg->header.stamp.toNSec()));
  }

  void Tick(const ros::TimerEvent& event) {
    const auto tick_ns = static_cast<std::int64_t>(event.current_expected.toNSec());
    now_ns_ = tick_ns;
    input_queue_.callAvailable();  // every pose that has arrived, judged at this tick's time
    if (lockstep_pose_wait_s_ > 0.0 && controller_->PoseDue(tick_ns)) {
      // A simulated world in lockstep sent this tick's pose before its clock, on another
      // connection: it may still be on its way. Outside F none comes, and the wait ends.
      const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(lockstep_pose_wait_s_);
      while (controller_->PoseDue(tick_ns) && ros::WallTime::now() < until) {
        input_queue_.callAvailable(ros::WallDuration(0.0005));
      }
      ++pose_waits_;
      if (!controller_->PoseDue(tick_ns)) ++poses_waited_for_;
    }
    const TickOutput& out = controller_->Tick(tick_ns);
    if (!out.stepped) {
      ROS_WARN_THROTTLE(1.0, "dwell_node: ROS time went back (%.9f s); tick skipped", event.current_expected.toSec());
      return;
    }
    // The status first: a simulator waiting for the command then finds this tick's status already sent.
    // One message, its strings rewritten in place (the keys change once, at the first pose).
    if (ticks_ % status_every_ == 0) {
      diagnostic_msgs::DiagnosticStatus& s = status_.status[0];
      status_.header.stamp = event.current_expected;
      s.level = static_cast<std::uint8_t>(out.level);
      s.message.assign(out.message);
      if (s.values.size() != out.values.size()) s.values.resize(out.values.size());
      for (std::size_t i = 0; i < out.values.size(); ++i) {
        s.values[i].key.assign(out.values[i].first);
        s.values[i].value.assign(out.values[i].second);
      }
      status_pub_.publish(status_);
    }
    geometry_msgs::TwistStamped cmd;
    cmd.header.stamp = event.current_expected;
    cmd.header.frame_id = command_frame_;
    FillTwistMessage(out.twist, cmd.twist);
    if (command_pub_) command_pub_.publish(cmd.twist);
    if (stamped_pub_) stamped_pub_.publish(cmd);
    if (pose_this_tick_) {
      pose_this_tick_ = false;
      if (latencies_ns_.size() < latencies_ns_.capacity()) {
        latencies_ns_.push_back(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - pose_received_).count());
      }
    }
    ++ticks_;
  }

 public:
  /// ~latency_report: one line with the median, p99 and maximum (wall time)
  /// from a pose's receipt (its callback, at the tick that takes it) to the
  /// publish of the command computed from it.
  void ReportLatency() {
    if (lockstep_pose_wait_s_ > 0.0) {
      std::printf("dwell_node: lockstep: %lld waits for a due pose, %lld of them answered\n",
                  static_cast<long long>(pose_waits_), static_cast<long long>(poses_waited_for_));
      std::fflush(stdout);
    }
    if (!latency_report_) return;
    std::vector<std::int64_t> v = latencies_ns_;
    if (v.empty()) {
      std::printf("dwell_node: latency: no tick took a pose\n");
      return;
    }
    std::sort(v.begin(), v.end());
    const auto at = [&](double q) {
      return static_cast<double>(v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))]) * 1e-3;
    };
    std::printf("dwell_node: latency from pose receipt to command publish over %zu ticks: median %.1f us, p99 %.1f us, "
                "max %.1f us\n",
                v.size(), at(0.5), at(0.99), static_cast<double>(v.back()) * 1e-3);
    std::fflush(stdout);
  }

 private:
  using Clock = std::chrono::steady_clock;
  static constexpr std::size_t kLatencyCapacity = std::size_t{1} << 20;
  bool latency_report_ = false, pose_this_tick_ = false;
  double lockstep_pose_wait_s_ = 0.0;
  std::int64_t pose_waits_ = 0, poses_waited_for_ = 0;
  Clock::time_point pose_received_;
  std::vector<std::int64_t> latencies_ns_;

  std::unique_ptr<Controller> controller_;
  ros::CallbackQueue input_queue_;
  ros::Subscriber pose_sub_, odometry_sub_;
  ros::Publisher command_pub_, stamped_pub_, status_pub_;
  ros::Timer timer_;
  std::string command_frame_;
  diagnostic_msgs::DiagnosticArray status_;
  int status_every_ = 1;
  std::int64_t now_ns_ = 0, ticks_ = 0;
};

}  // namespace
}  // namespace dwell::ros_bridge

int main(int argc, char** argv) {
  ros::init(argc, argv, "dwell_node");
  try {
    ros::NodeHandle nh, pnh("~");
    dwell::ros_bridge::DwellNode node(nh, pnh);
    ros::spin();
    node.ReportLatency();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dwell_node: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
