<?xml version="1.0"?>
<!-- Lets roslaunch find dwell_node and dwell_sim_node: CMake copies this file
     next to the binaries (build/release/ros); put that directory on
     ROS_PACKAGE_PATH. Not a catkin package: the build is plain CMake. -->
<package format="2">
  <name>dwell</name>
  <version>0.1.0</version>
  <description>The dwell supervisor (switched systems with intermittent state feedback) as ROS 1 nodes</description>
  <maintainer email="dwell@example.invalid">dwell</maintainer>
  <license>see the repository</license>
</package>
