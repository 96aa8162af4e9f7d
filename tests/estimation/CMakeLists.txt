# tests of the estimation layer
# The reference plant integrator and test drifts (test_support.hpp), compiled
# once for the estimation and control tests.
add_library(dwell_test_support STATIC test_support.cpp)
target_link_libraries(dwell_test_support PUBLIC dwell::models Boost::headers dwell_options)
target_compile_options(dwell_test_support PRIVATE ${DWELL_TEST_OPT})
set_target_properties(dwell_test_support PROPERTIES DWELL_ADDRESS_SANITIZER_ONLY ON)  # as the tests
dwell_add_test(estimation_robustifying_term_test
  SOURCES robustifying_term_test.cpp
  DEPENDS dwell::estimation)
dwell_add_test(estimation_update_laws_test
  SOURCES update_laws_test.cpp
  DEPENDS dwell::estimation dwell_test_support)
dwell_add_test(estimation_estimator_test
  SOURCES estimator_test.cpp
  DEPENDS dwell::estimation dwell::theory dwell_test_support)
dwell_add_test(estimation_unicycle_estimator_test
  SOURCES unicycle_estimator_test.cpp
  DEPENDS dwell::estimation dwell_test_support)
# Replaces the global allocation functions: its own executable.
dwell_add_test(estimation_no_allocation_test
  SOURCES no_allocation_test.cpp
  DEPENDS dwell::estimation dwell_test_support)
