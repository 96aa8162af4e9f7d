#pragma once
/// A PoseSample as a geometry_msgs/PoseStamped and back, and a TwistArray
/// (linear.x/y/z, angular.x/y/z) as a geometry_msgs/Twist and back: the one
/// conversion of each that dwell_node, dwell_sim_node and dwell_bag_export
/// share. C++17, as the generated ROS 1 messages need (node_api.hpp).

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>

#include <cstdint>

#include "node_api.hpp"

namespace dwell::ros_bridge {

inline void FillPoseMessage(const PoseSample& p, geometry_msgs::PoseStamped& msg) {
  msg.header.stamp.fromNSec(static_cast<std::uint64_t>(p.stamp_ns));
  msg.header.frame_id = p.frame_id;
  msg.pose.position.x = p.position[0];
  msg.pose.position.y = p.position[1];
  msg.pose.position.z = p.position[2];
  msg.pose.orientation.x = p.orientation[0];
  msg.pose.orientation.y = p.orientation[1];
  msg.pose.orientation.z = p.orientation[2];
  msg.pose.orientation.w = p.orientation[3];
}

inline geometry_msgs::PoseStamped PoseMessage(const PoseSample& p) {
  geometry_msgs::PoseStamped msg;
  FillPoseMessage(p, msg);
  return msg;
}

inline PoseSample PoseOfMessage(const geometry_msgs::PoseStamped& msg) {
  PoseSample pose;
  pose.stamp_ns = static_cast<std::int64_t>(msg.header.stamp.toNSec());
  pose.frame_id = msg.header.frame_id;
  pose.position = {msg.pose.position.x, msg.pose.position.y, msg.pose.position.z};
  pose.orientation = {msg.pose.orientation.x, msg.pose.orientation.y, msg.pose.orientation.z, msg.pose.orientation.w};
  return pose;
}

inline void FillTwistMessage(const TwistArray& v, geometry_msgs::Twist& msg) {
  msg.linear.x = v[0];
  msg.linear.y = v[1];
  msg.linear.z = v[2];
  msg.angular.x = v[3];
  msg.angular.y = v[4];
  msg.angular.z = v[5];
}

inline TwistArray TwistOfMessage(const geometry_msgs::Twist& msg) {
  return {msg.linear.x, msg.linear.y, msg.linear.z, msg.angular.x, msg.angular.y, msg.angular.z};
}

}  // namespace dwell::ros_bridge
