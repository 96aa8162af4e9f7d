<!-- dwell_node on a real robot: motion capture in, velocity commands out.
     roslaunch ros/launch/dwell_robot.launch scenario:=ch3-quadcopter
     (or a YAML file: scenario:=$(pwd)/my-scenario.yaml)
     Remap to your drivers: a vrpn_client_ros / mocap_optitrack pose topic, a
     bebop_autonomy (/bebop/cmd_vel) or TurtleBot (/cmd_vel_mux/input/navi,
     /mobile_base/commands/velocity) command topic. See ros/README.md. -->
<launch>
  <arg name="scenario" default="ch3-quadcopter"/>
  <arg name="pose" default="/vrpn_client_node/bebop/pose"/>
  <arg name="cmd_vel" default="/bebop/cmd_vel"/>
  <arg name="odom" default=""/>
  <arg name="deny_outside_region" default="true"/>
  <node pkg="dwell" type="dwell_node" name="dwell_node" output="screen" required="true">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="odometry_topic" value="$(arg odom)"/>
    <!-- the experiments: motion capture covered the room, the controller ignored it outside F -->
    <param name="deny_outside_region" value="$(arg deny_outside_region)"/>
    <param name="pose_frame" value="world"/>
    <rosparam param="state_fields">[position.x, position.y, position.z, yaw]</rosparam>
    <rosparam param="command_fields">[linear.x, linear.y, linear.z, angular.z]</rosparam>
    <remap from="pose" to="$(arg pose)"/>
    <remap from="cmd_vel" to="$(arg cmd_vel)"/>
  </node>
</launch>
