# Tests mirror the source tree: tests/<layer>/<concept>_test.cpp.
find_package(GTest REQUIRED)
find_package(rapidcheck CONFIG QUIET)
include(GoogleTest)

# The tests' own flags: -O1 in release (see dwell_add_test). Under the
# sanitizers (the asan preset) the test code is instrumented by AddressSanitizer
# only (DWELL_ADDRESS_SANITIZER_ONLY, cmake/DwellOptions.cmake): UBSan checks the
# libraries and the CLI, the code under test. It takes 40 % off the compile time
# of a test file (tests/scenario/sweep_test.cpp 43 s -> 25 s), which is most of
# the asan build.
set(DWELL_TEST_OPT $<$<CONFIG:Release>:-O1>)

# The precompiled header every test reuses (support/precompiled.hpp). REUSE_FROM
# needs the same flags: the tests' (-O1 in release, dwell_options, GoogleTest's
# and dwell::math's definitions), which dwell_add_test gives each test too.
add_library(dwell_test_pch OBJECT support/precompiled.cpp)
target_link_libraries(dwell_test_pch PRIVATE GTest::gtest dwell::math dwell_options)
target_compile_options(dwell_test_pch PRIVATE ${DWELL_TEST_OPT})
set_target_properties(dwell_test_pch PROPERTIES DWELL_ADDRESS_SANITIZER_ONLY ON)
target_precompile_headers(dwell_test_pch PRIVATE support/precompiled.hpp)

# dwell_add_test(<name> SOURCES ... DEPENDS ...): a GoogleTest executable whose
# cases are registered with CTest one by one.
function(dwell_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS} GTest::gtest GTest::gtest_main dwell_options)
  # The test's own code at -O1 (a third less compile time than -O3): what it
  # checks runs in the libraries, built with the preset's flags. Without
  # -ffast-math and with -ffp-contract=off the optimisation level does not
  # change a floating-point result, so an inline library function compiled
  # here computes the same bits (golden_test holds it).
  target_compile_options(${name} PRIVATE ${DWELL_TEST_OPT} -Winvalid-pch)
  set_target_properties(${name} PROPERTIES DWELL_ADDRESS_SANITIZER_ONLY ON)
  target_link_libraries(${name} PRIVATE dwell::math)  # the definitions the precompiled header was built with
  target_precompile_headers(${name} REUSE_FROM dwell_test_pch)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 300)
endfunction()

add_subdirectory(math)
add_subdirectory(theory)
add_subdirectory(models)
add_subdirectory(regions)
add_subdirectory(learning)
add_subdirectory(estimation)
add_subdirectory(control)
add_subdirectory(planning)
add_subdirectory(supervisor)
add_subdirectory(supervisor/designs)  # the chapter 5 explorer design
add_subdirectory(sim)
add_subdirectory(scenario)
add_subdirectory(apps)
add_subdirectory(golden)
if(NOT DWELL_SANITIZE)  # the installed archives would need the sanitizer runtime
  add_subdirectory(install)
endif()
