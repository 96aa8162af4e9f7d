# The ROS 1 nodes around the supervisor (ros/README.md): dwell_node and
# dwell_sim_node, built with plain CMake against Debian 12's ROS 1 packages
# found by pkg-config (no catkin workspace). Added by the top-level
# CMakeLists.txt when DWELL_ROS is ON, or AUTO and the packages are found.

# The ROS-free half (bridge.hpp, bag_export.hpp): unit-tested without a master.
add_library(dwell_ros_bridge STATIC src/bridge.cpp src/node_api.cpp src/bag_export.cpp)
target_include_directories(dwell_ros_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(dwell_ros_bridge PUBLIC dwell::scenario dwell::sim dwell::supervisor fmt::fmt
                      PRIVATE nlohmann_json::nlohmann_json)

foreach(node dwell_node dwell_sim_node)
  add_executable(${node} src/${node}.cpp)
  target_link_libraries(${node} PRIVATE dwell_ros_bridge PkgConfig::DWELL_ROS1)
  # Debian 12's generated messages name std::allocator<void>::rebind, gone in
  # C++20: the ROS files are C++17 and see dwell through node_api.hpp only.
  set_target_properties(${node} PROPERTIES CXX_STANDARD 17)
  install(TARGETS ${node} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()

# dwell_bag_export: a run directory as a bag (rosbag::Bag, librosbag-dev), run by
# `dwell export --bag`. Debian 12's rosbag_storage.pc requires a pluginlib.pc
# that Debian's pluginlib (ROS 2's, which rosbag/bag.h includes) does not ship:
# the library and the include directories bag.h needs are found one by one.
find_library(DWELL_ROSBAG_STORAGE_LIB rosbag_storage)
find_library(DWELL_CONSOLE_BRIDGE_LIB console_bridge)
set(dwell_rosbag_includes "")
set(dwell_rosbag_missing "")
foreach(header pluginlib/class_loader.hpp class_loader/class_loader.hpp rcutils/allocator.h
               rcpputils/filesystem_helper.hpp ament_index_cpp/get_package_prefix.hpp)
  string(REGEX REPLACE "/.*" "" package "${header}")
  string(MAKE_C_IDENTIFIER "DWELL_INCLUDE_${package}" var)
  find_path(${var} ${header} PATH_SUFFIXES ${package})
  if(${var})
    list(APPEND dwell_rosbag_includes ${${var}})
  else()
    list(APPEND dwell_rosbag_missing ${header})
  endif()
endforeach()
pkg_check_modules(DWELL_ROS1_BAG QUIET IMPORTED_TARGET visualization_msgs tf2_msgs)
if(NOT DWELL_ROSBAG_STORAGE_LIB OR NOT DWELL_CONSOLE_BRIDGE_LIB OR dwell_rosbag_missing OR NOT DWELL_ROS1_BAG_FOUND)
  message(FATAL_ERROR "ros/: dwell_bag_export needs librosbag-dev, libvisualization-msgs-dev and libtf2-msgs-dev "
                      "(scripts/install-deps.sh); missing: ${dwell_rosbag_missing} "
                      "${DWELL_ROSBAG_STORAGE_LIB} ${DWELL_CONSOLE_BRIDGE_LIB}")
endif()
add_executable(dwell_bag_export src/dwell_bag_export.cpp)
target_include_directories(dwell_bag_export SYSTEM PRIVATE ${dwell_rosbag_includes})
target_link_libraries(dwell_bag_export PRIVATE dwell_ros_bridge PkgConfig::DWELL_ROS1 PkgConfig::DWELL_ROS1_BAG
                      ${DWELL_ROSBAG_STORAGE_LIB} ${DWELL_CONSOLE_BRIDGE_LIB})
set_target_properties(dwell_bag_export PROPERTIES CXX_STANDARD 17)
install(TARGETS dwell_bag_export RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# `dwell export --bag` runs it: installed beside dwell, or here in a build tree
# (export_command.cpp only is told where).
add_dependencies(dwell dwell_bag_export)
set_property(SOURCE ${PROJECT_SOURCE_DIR}/apps/dwell/export_command.cpp TARGET_DIRECTORY dwell_cli APPEND PROPERTY
             COMPILE_DEFINITIONS "DWELL_BAG_EXPORT_BUILD=\"$<TARGET_FILE:dwell_bag_export>\"")

# roslaunch finds the nodes through a package.xml beside them (ROS_PACKAGE_PATH=build/release/ros).
configure_file(package.xml ${CMAKE_CURRENT_BINARY_DIR}/package.xml COPYONLY)

if(BUILD_TESTING)
  find_package(GTest REQUIRED)  # imported targets are directory-scoped: tests/ found them for itself
  include(GoogleTest)
  dwell_add_test(ros_bridge_test SOURCES tests/bridge_test.cpp DEPENDS dwell_ros_bridge dwell::scenario dwell::sim)
  # Closed loops over a real ROS master on 127.0.0.1 (tests/closed_loop_test.py
  # starts rosmaster --core on a free port, both nodes, and tears them down).
  find_program(DWELL_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  # dwell export --bag: short runs exported and read back with the rosbag Python API.
  add_test(NAME ros_bag_export
           COMMAND ${DWELL_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/tests/bag_export_test.py --dwell $<TARGET_FILE:dwell>)
  set_tests_properties(ros_bag_export PROPERTIES TIMEOUT 120 LABELS ros)
  if(TARGET export_cli_test)
    target_compile_definitions(export_cli_test PRIVATE DWELL_TEST_WITH_BAG_EXPORT=1)
  endif()
  foreach(case ch4-reset ch3-quadcopter pose-loss odometry)
    add_test(NAME ros_closed_loop_${case}
             COMMAND ${DWELL_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/tests/closed_loop_test.py ${case}
                     --node $<TARGET_FILE:dwell_node> --sim $<TARGET_FILE:dwell_sim_node>
                     --dwell $<TARGET_FILE:dwell>)
    # COST (seconds, as dwell_add_test's): started first, beside the short tests, not left as the
    # suite's tail (35 s the longest).
    set_tests_properties(ros_closed_loop_${case} PROPERTIES TIMEOUT 400 LABELS ros COST 40)
  endforeach()
endif()
