# Header-only for now: root finding over Boost.Math.
add_library(dwell_math INTERFACE)
add_library(dwell::math ALIAS dwell_math)
set_target_properties(dwell_math PROPERTIES EXPORT_NAME math)
target_include_directories(dwell_math INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dwell_math INTERFACE dwell_options Boost::headers Eigen3::Eigen fmt::fmt)
install(TARGETS dwell_math EXPORT dwellTargets)
