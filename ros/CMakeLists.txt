# The ROS 1 nodes around the supervisor (ros/README.md): dwell_node and
# dwell_sim_node, built with plain CMake against Debian 12's ROS 1 packages
# found by pkg-config (no catkin workspace). Added by the top-level
# CMakeLists.txt when DWELL_ROS is ON, or AUTO and the packages are found.

# The ROS-free half (bridge.hpp): unit-tested without a master.
add_library(dwell_ros_bridge STATIC src/bridge.cpp src/node_api.cpp)
target_include_directories(dwell_ros_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(dwell_ros_bridge PUBLIC dwell::scenario dwell::sim dwell::supervisor fmt::fmt)

foreach(node dwell_node dwell_sim_node)
  add_executable(${node} src/${node}.cpp)
  target_link_libraries(${node} PRIVATE dwell_ros_bridge PkgConfig::DWELL_ROS1)
  # Debian 12's generated messages name std::allocator<void>::rebind, gone in
  # C++20: the ROS files are C++17 and see dwell through node_api.hpp only.
  set_target_properties(${node} PROPERTIES CXX_STANDARD 17)
  install(TARGETS ${node} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()

# roslaunch finds the nodes through a package.xml beside them (ROS_PACKAGE_PATH=build/release/ros).
configure_file(package.xml ${CMAKE_CURRENT_BINARY_DIR}/package.xml COPYONLY)

if(BUILD_TESTING)
  find_package(GTest REQUIRED)  # imported targets are directory-scoped: tests/ found them for itself
  include(GoogleTest)
  dwell_add_test(ros_bridge_test SOURCES tests/bridge_test.cpp DEPENDS dwell_ros_bridge dwell::scenario dwell::sim)
  # Closed loops over a real ROS master on 127.0.0.1 (tests/closed_loop_test.py
  # starts rosmaster --core on a free port, both nodes, and tears them down).
  find_program(DWELL_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  foreach(case ch4-reset ch3-quadcopter pose-loss)
    add_test(NAME ros_closed_loop_${case}
             COMMAND ${DWELL_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/tests/closed_loop_test.py ${case}
                     --node $<TARGET_FILE:dwell_node> --sim $<TARGET_FILE:dwell_sim_node>
                     --dwell $<TARGET_FILE:dwell>)
    set_tests_properties(ros_closed_loop_${case} PROPERTIES TIMEOUT 400 LABELS ros)
  endforeach()
endif()
