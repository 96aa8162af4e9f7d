cmake_minimum_required(VERSION 3.25)
project(dwell VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Switched-systems control and simulation for agents with intermittent state feedback")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(CTest)  # defines BUILD_TESTING (ON by default)
option(BUILD_BENCHMARKS "Build the Google Benchmark suite in bench/" ON)
option(BUILD_PYTHON "Build the pybind11 Python module" OFF)
option(DWELL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DWELL_FUZZ "Build the libFuzzer targets of fuzz/ (clang) and their short runs as tests" OFF)
set(DWELL_ROS AUTO CACHE STRING "Build the ROS 1 nodes in ros/: AUTO (when Debian's ROS 1 packages are found), ON, OFF")
set_property(CACHE DWELL_ROS PROPERTY STRINGS AUTO ON OFF)

include(GNUInstallDirs)
include(cmake/DwellOptions.cmake)
# Where `cmake --install` puts the Python package (python/dwell) and its module
# _dwell, relative to the prefix: Debian's layout, on sys.path with prefix /usr;
# with another prefix, PYTHONPATH=<prefix>/<this>. The installed `dwell report`
# finds it there, relative to its own executable (apps/dwell/report_command.cpp).
set(DWELL_INSTALL_PYTHONDIR "lib/python3/dist-packages" CACHE STRING
    "Python package directory, relative to the install prefix")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)  # SHA-256 of the scenario in summary.json (provenance.hpp)

add_subdirectory(src)
add_subdirectory(apps)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(DWELL_FUZZ)
  add_subdirectory(fuzz)
endif()
if(BUILD_PYTHON)
  add_subdirectory(python)
endif()
# ROS 1 (roscpp and the messages, by pkg-config; ros/README.md).
if(NOT DWELL_ROS MATCHES "^(AUTO|ON|OFF)$")
  message(FATAL_ERROR "DWELL_ROS = ${DWELL_ROS}; expected AUTO, ON or OFF")
endif()
if(NOT DWELL_ROS STREQUAL "OFF")
  find_package(PkgConfig)
  if(PkgConfig_FOUND)
    pkg_check_modules(DWELL_ROS1 QUIET IMPORTED_TARGET roscpp geometry_msgs nav_msgs diagnostic_msgs rosgraph_msgs)
  endif()
  if(DWELL_ROS1_FOUND)
    message(STATUS "dwell: ROS 1 nodes in ros/ (roscpp ${DWELL_ROS1_roscpp_VERSION})")
    add_subdirectory(ros)
  elseif(DWELL_ROS STREQUAL "ON")
    message(FATAL_ERROR "DWELL_ROS = ON; expected the ROS 1 packages of scripts/install-deps.sh "
                        "(pkg-config roscpp geometry_msgs nav_msgs diagnostic_msgs rosgraph_msgs)")
  else()
    message(STATUS "dwell: ROS 1 not found, ros/ skipped (DWELL_ROS = AUTO)")
  endif()
endif()

# ---- install / export: find_package(dwell) gives dwell::<layer> targets ----
include(CMakePackageConfigHelpers)
install(DIRECTORY include/dwell DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT dwellTargets NAMESPACE dwell:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dwell)
configure_package_config_file(cmake/dwellConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/dwellConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dwell)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/dwellConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dwellConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/dwellConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dwell)
